#include "raildyn/analysis/indicators.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "raildyn/analysis/filter.hpp"
#include "raildyn/core/error.hpp"

namespace raildyn::analysis {

namespace {

constexpr double nan = std::numeric_limits<double>::quiet_NaN();

double median(std::vector<double> v) {
  const std::size_t n = v.size();
  const auto mid = v.begin() + static_cast<std::ptrdiff_t>(n / 2);
  std::nth_element(v.begin(), mid, v.end());
  if (n % 2 == 1) return *mid;
  const double upper = *mid;
  const double lower = *std::max_element(v.begin(), mid);
  return 0.5 * (lower + upper);
}

/// Time where the straight line through (ta, a), (tb, b) reaches `level` (a ≠ b assumed; a on one side).
double crossing(double ta, double a, double tb, double b, double level) {
  if (a == b) return ta;
  return ta + (level - a) / (b - a) * (tb - ta);
}

void check_fraction(const char* name, double v) {
  if (!(std::isfinite(v) && v > 0 && v < 1))
    throw InputError(fmt::format("impact_indicators: {} = {} must be in (0, 1)", name, v));
}

}  // namespace

double duration_at_or_below(std::span<const double> x, double fs, double threshold) {
  if (!(std::isfinite(fs) && fs > 0))
    throw InputError(fmt::format("duration_at_or_below: sampling rate fs = {} Hz must be finite and > 0", fs));
  if (!std::isfinite(threshold))
    throw InputError(fmt::format("duration_at_or_below: threshold = {} must be finite", threshold));
  const double dt = 1.0 / fs;
  double total = 0.0;
  for (std::size_t i = 0; i + 1 < x.size(); ++i) {
    const double a = x[i] - threshold, b = x[i + 1] - threshold;
    if (a <= 0 && b <= 0)
      total += dt;
    else if (a <= 0 && b > 0)
      total += dt * (-a) / (b - a);
    else if (a > 0 && b <= 0)
      total += dt * (-b) / (a - b);
  }
  return total;
}

ImpactIndicators impact_indicators(std::span<const double> x, double fs, const ImpactOptions& o) {
  const char* who = "impact_indicators";
  if (!(std::isfinite(fs) && fs > 0))
    throw InputError(fmt::format("{}: sampling rate fs = {} Hz must be finite and > 0", who, fs));
  if (x.empty()) throw InputError(fmt::format("{}: empty signal", who));
  for (std::size_t i = 0; i < x.size(); ++i)
    if (!std::isfinite(x[i])) throw InputError(fmt::format("{}: sample {} = {} is not finite", who, i, x[i]));
  if (!std::isfinite(o.t0)) throw InputError(fmt::format("{}: t0 = {} s must be finite", who, o.t0));
  check_fraction("onset_threshold", o.onset_threshold);
  check_fraction("settle_band", o.settle_band);
  if (!(std::isfinite(o.p1_window) && o.p1_window >= 1.0 / fs))
    throw InputError(
        fmt::format("{}: p1_window = {} s must be >= one sample interval 1/fs = {} s", who, o.p1_window, 1.0 / fs));
  if (!(std::isfinite(o.p2_window) && o.p2_window > o.p1_window))
    throw InputError(fmt::format("{}: p2_window = {} s must be > p1_window = {} s", who, o.p2_window, o.p1_window));
  if (!(std::isfinite(o.p2_cutoff_Hz) && o.p2_cutoff_Hz > 0 && o.p2_cutoff_Hz < fs / 2))
    throw InputError(fmt::format("{}: p2_cutoff_Hz = {} Hz must be in (0, fs/2 = {} Hz)", who, o.p2_cutoff_Hz, fs / 2));
  if (o.p2_filter_order < 1)
    throw InputError(fmt::format("{}: p2_filter_order = {} must be >= 1", who, o.p2_filter_order));
  if (!std::isfinite(o.contact_loss_threshold))
    throw InputError(fmt::format("{}: contact_loss_threshold = {} must be finite", who, o.contact_loss_threshold));
  if (!std::isnan(o.static_level) && !(std::isfinite(o.static_level) && o.static_level > 0))
    throw InputError(fmt::format("{}: static_level = {} must be > 0 (compression positive)", who, o.static_level));
  if (!std::isnan(o.excitation_duration) && !(std::isfinite(o.excitation_duration) && o.excitation_duration >= 0))
    throw InputError(fmt::format("{}: excitation_duration = {} s must be >= 0", who, o.excitation_duration));

  const std::size_t n = x.size();
  const double dt = 1.0 / fs;
  const double t_end = o.t0 + static_cast<double>(n - 1) * dt;
  const double t_eps = 1e-9 * dt;  // round-off allowance when mapping times to samples
  auto t_of = [&](std::size_t i) { return o.t0 + static_cast<double>(i) * dt; };
  // First sample with t_i ≥ t (t within the record).
  auto first_at_or_after = [&](double t) {
    const double r = std::ceil((t - o.t0) * fs - 1e-9);
    return static_cast<std::size_t>(std::max(0.0, r));
  };
  // Last sample with t_i ≤ t, clipped to the record.
  auto last_at_or_before = [&](double t) {
    const double r = std::floor((t - o.t0) * fs + 1e-9);
    return std::min(n - 1, static_cast<std::size_t>(std::max(0.0, r)));
  };

  ImpactIndicators r{};

  // --- quasi-static reference for the onset, and P_s when given or from a window -------------
  const bool has_wb = !std::isnan(o.static_window_begin), has_we = !std::isnan(o.static_window_end);
  if (has_wb != has_we)
    throw InputError(fmt::format("{}: static_window_begin = {} s and static_window_end = {} s: give both or neither",
                                 who, o.static_window_begin, o.static_window_end));
  double ps = nan;
  if (!std::isnan(o.static_level)) {
    ps = o.static_level;
    r.static_source = StaticLevelSource::given;
  } else if (has_wb) {
    if (!(std::isfinite(o.static_window_begin) && std::isfinite(o.static_window_end) &&
          o.static_window_begin < o.static_window_end))
      throw InputError(fmt::format("{}: static window [{}, {}] s must have begin < end", who, o.static_window_begin,
                                   o.static_window_end));
    std::vector<double> w;
    for (std::size_t i = 0; i < n; ++i)
      if (t_of(i) >= o.static_window_begin - t_eps && t_of(i) <= o.static_window_end + t_eps) w.push_back(x[i]);
    if (w.empty())
      throw InputError(fmt::format("{}: static window [{}, {}] s contains no sample of the record [{}, {}] s", who,
                                   o.static_window_begin, o.static_window_end, o.t0, t_end));
    ps = median(std::move(w));
    if (!(ps > 0))
      throw InputError(
          fmt::format("{}: quasi-static level from the window, {}, must be > 0 (compression positive)", who, ps));
    r.static_source = StaticLevelSource::window_median;
  } else {
    r.static_source = StaticLevelSource::pre_onset_median;
  }

  // --- onset -----------------------------------------------------------------------------------
  std::size_t i_on = n;  // first sample at or after the onset; n = no impact
  double t_on = nan;
  if (!std::isnan(o.onset_time)) {
    if (!(std::isfinite(o.onset_time) && o.onset_time >= o.t0 - t_eps && o.onset_time <= t_end + t_eps))
      throw InputError(
          fmt::format("{}: onset_time = {} s must be within the record [{}, {}] s", who, o.onset_time, o.t0, t_end));
    t_on = o.onset_time;
    i_on = std::min(n - 1, first_at_or_after(t_on));
  } else {
    const double ref = std::isnan(ps) ? median(std::vector<double>(x.begin(), x.end())) : ps;
    double range = 0;
    for (double v : x) range = std::max(range, std::abs(v));
    // A zero-mean signal (an acceleration) has no quasi-static level: its
    // median is near zero, not a level to detect an onset against (a force has
    // median ≈ static level ≥ 5 % of its peak unless the impact factor exceeds 20).
    if (!(ref > 0.05 * range))
      throw InputError(fmt::format(
          "{}: the signal has no positive quasi-static level (median {} vs peak {}): impact indicators are for a "
          "compressive force; give static_level",
          who, ref, range));
    for (std::size_t i = 0; i < n; ++i)
      if (std::abs(x[i] - ref) > o.onset_threshold * ref) {
        i_on = i;
        break;
      }
    if (i_on < n) {
      if (i_on == 0) {
        t_on = o.t0;
      } else {
        const double level = x[i_on] > ref ? ref * (1 + o.onset_threshold) : ref * (1 - o.onset_threshold);
        t_on = crossing(t_of(i_on - 1), x[i_on - 1], t_of(i_on), x[i_on], level);
      }
    }
  }
  r.impact_detected = i_on < n;

  if (std::isnan(ps)) {
    // Median of the samples strictly before the onset (all samples if no impact was found).
    std::vector<double> before;
    for (std::size_t i = 0; i < n && (i_on == n || t_of(i) < t_on - t_eps); ++i) before.push_back(x[i]);
    if (before.empty())
      throw InputError(fmt::format(
          "{}: no sample before the onset at t = {} s to estimate the quasi-static level; give static_level or a "
          "static window",
          who, t_on));
    ps = median(std::move(before));
    if (!(ps > 0))
      throw InputError(
          fmt::format("{}: quasi-static level before the onset, {}, must be > 0 (compression positive)", who, ps));
  }
  r.static_level = ps;

  // --- extremes over the record ----------------------------------------------------------------
  const auto imax = static_cast<std::size_t>(std::max_element(x.begin(), x.end()) - x.begin());
  const auto imin = static_cast<std::size_t>(std::min_element(x.begin(), x.end()) - x.begin());
  r.max_value = x[imax];
  r.t_max = t_of(imax);
  r.min_value = x[imin];
  r.t_min = t_of(imin);
  r.impact_factor = r.max_value / ps;
  r.max_loading_pct = (r.max_value - ps) / ps * 100.0;
  r.max_unloading_pct = (ps - r.min_value) / ps * 100.0;

  // --- contact loss ----------------------------------------------------------------------------
  const double thr = o.contact_loss_threshold;
  r.contact_loss_duration = duration_at_or_below(x, fs, thr);
  r.contact_loss_episodes = 0;
  r.t_contact_loss_start = nan;
  for (std::size_t i = 0; i < n; ++i) {
    if (x[i] <= thr && (i == 0 || x[i - 1] > thr)) {
      if (r.contact_loss_episodes == 0)
        r.t_contact_loss_start = i == 0 ? t_of(0) : crossing(t_of(i - 1), x[i - 1], t_of(i), x[i], thr);
      ++r.contact_loss_episodes;
    }
  }

  r.t_onset = r.p1 = r.t_p1 = r.p2 = r.t_p2 = r.t_forced_end = r.t_free_end = nan;
  if (!r.impact_detected) return r;
  r.t_onset = t_on;

  // --- P1: max of the raw signal in [t_onset, t_onset + T1] ------------------------------------
  const std::size_t i1_end = std::max(i_on, last_at_or_before(t_on + o.p1_window));
  std::size_t ip1 = i_on;
  for (std::size_t i = i_on; i <= i1_end; ++i)
    if (x[i] > x[ip1]) ip1 = i;
  r.p1 = x[ip1];
  r.t_p1 = t_of(ip1);

  // --- P2: max of the low-pass-filtered signal in [t_P1, t_onset + T2] ------------------------
  const Sos lp = butterworth_lowpass(o.p2_filter_order, o.p2_cutoff_Hz, fs);
  if (n <= sosfiltfilt_padlen(lp))
    throw InputError(
        fmt::format("{}: signal of {} samples is too short for the P2 low-pass (zero-phase padding needs > {})", who, n,
                    sosfiltfilt_padlen(lp)));
  const std::vector<double> y = sosfiltfilt(lp, x);
  const std::size_t i2_end = std::max(ip1, last_at_or_before(t_on + o.p2_window));
  std::size_t ip2 = ip1;
  for (std::size_t i = ip1; i <= i2_end; ++i)
    if (y[i] > y[ip2]) ip2 = i;
  r.p2 = y[ip2];
  r.t_p2 = t_of(ip2);

  // --- stages ----------------------------------------------------------------------------------
  const double band = o.settle_band * ps;
  auto inside = [&](std::size_t i) { return std::abs(x[i] - ps) <= band; };
  auto boundary = [&](std::size_t i_outside) { return x[i_outside] > ps ? ps + band : ps - band; };
  if (!std::isnan(o.excitation_duration)) {
    r.t_forced_end = t_on + o.excitation_duration;
  } else {
    for (std::size_t j = ip1; j < n; ++j)
      if (inside(j)) {
        r.t_forced_end = j == ip1 ? t_of(j) : crossing(t_of(j - 1), x[j - 1], t_of(j), x[j], boundary(j - 1));
        break;
      }
  }
  std::size_t last_out = n;
  for (std::size_t j = n; j-- > i_on;)
    if (!inside(j)) {
      last_out = j;
      break;
    }
  double t_settle = nan;
  if (last_out == n)
    t_settle = t_on;  // never outside the band after the onset
  else if (last_out + 1 < n)
    t_settle = crossing(t_of(last_out), x[last_out], t_of(last_out + 1), x[last_out + 1], boundary(last_out));
  if (!std::isnan(t_settle)) r.t_free_end = std::isnan(r.t_forced_end) ? t_settle : std::max(r.t_forced_end, t_settle);
  return r;
}

std::vector<double> spectrum_difference_dB(std::span<const double> a, std::span<const double> b,
                                           SpectrumQuantity quantity) {
  if (a.size() != b.size())
    throw InputError(
        fmt::format("spectrum_difference_dB: spectra have {} and {} bands, expected equal sizes", a.size(), b.size()));
  std::vector<double> d(a.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (quantity == SpectrumQuantity::level_dB) {
      if (!(std::isfinite(a[i]) && std::isfinite(b[i])))
        throw InputError(
            fmt::format("spectrum_difference_dB: band {}: levels {} dB and {} dB must be finite", i, a[i], b[i]));
      d[i] = a[i] - b[i];
    } else {
      if (!(std::isfinite(a[i]) && std::isfinite(b[i]) && a[i] > 0 && b[i] > 0))
        throw InputError(
            fmt::format("spectrum_difference_dB: band {}: values {} and {} must be finite and > 0 for a {} quantity", i,
                        a[i], b[i], quantity == SpectrumQuantity::power ? "power" : "amplitude"));
      d[i] = (quantity == SpectrumQuantity::power ? 10.0 : 20.0) * std::log10(a[i] / b[i]);
    }
  }
  return d;
}

SpectrumComparison compare_spectra(const BandValues& a, const BandValues& b, double tolerance_dB,
                                   SpectrumQuantity quantity) {
  if (!(std::isfinite(tolerance_dB) && tolerance_dB >= 0))
    throw InputError(fmt::format("compare_spectra: tolerance {} dB must be finite and >= 0", tolerance_dB));
  if (a.centre_Hz.size() != a.value.size() || b.centre_Hz.size() != b.value.size())
    throw InputError(fmt::format(
        "compare_spectra: spectrum a has {} centres and {} values, spectrum b {} centres and {} values; expected one "
        "value per centre",
        a.centre_Hz.size(), a.value.size(), b.centre_Hz.size(), b.value.size()));
  if (a.centre_Hz.size() != b.centre_Hz.size())
    throw InputError(fmt::format("compare_spectra: spectra have {} and {} bands, expected the same bands",
                                 a.centre_Hz.size(), b.centre_Hz.size()));
  for (std::size_t i = 0; i < a.centre_Hz.size(); ++i) {
    const double ca = a.centre_Hz[i], cb = b.centre_Hz[i];
    if (!(std::abs(ca - cb) <= 1e-6 * std::max(std::abs(ca), std::abs(cb))))
      throw InputError(fmt::format(
          "compare_spectra: band {}: centre {} Hz of a differs from centre {} Hz of b (must agree to 1e-6 relative)", i,
          ca, cb));
  }
  SpectrumComparison c;
  c.centre_Hz = a.centre_Hz;
  c.difference_dB = spectrum_difference_dB(a.value, b.value, quantity);
  c.tolerance_dB = tolerance_dB;
  c.max_abs_difference_dB = 0.0;
  for (std::size_t i = 0; i < c.difference_dB.size(); ++i) {
    const double ad = std::abs(c.difference_dB[i]);
    c.max_abs_difference_dB = std::max(c.max_abs_difference_dB, ad);
    if (ad > tolerance_dB) c.failing.push_back(i);
  }
  c.pass = c.failing.empty();
  return c;
}

SpectrumComparison compare_spectra(const BandSpectrum& a, const BandSpectrum& b, double tolerance_dB) {
  if (a.reference != b.reference)
    throw InputError(fmt::format("compare_spectra: levels are re {} and re {}; expected the same reference",
                                 a.reference, b.reference));
  BandValues va, vb;
  for (const auto& l : a.bands) {
    va.centre_Hz.push_back(l.band.centre);
    va.value.push_back(l.level);
  }
  for (const auto& l : b.bands) {
    vb.centre_Hz.push_back(l.band.centre);
    vb.value.push_back(l.level);
  }
  return compare_spectra(va, vb, tolerance_dB, SpectrumQuantity::level_dB);
}

}  // namespace raildyn::analysis
