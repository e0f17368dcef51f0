#include "raildyn/commands/analyze.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "raildyn/core/error.hpp"

namespace raildyn {

namespace an = raildyn::analysis;

namespace {

constexpr std::size_t kCwtMaxRows = 8192;   ///< default decimation keeps at most this many CWT columns
constexpr double kDefaultP2Cutoff = 200.0;  ///< [Hz], ImpactOptions' default
const std::vector<double> kDefaultCutoffs = {100, 200, 500, 1000, 2000};  ///< [Hz]

/// Runs f(); an InputError from the analysis library is prefixed with
/// `context` (file, column, option).
template <class F>
auto guarded(const std::string& context, F&& f) -> decltype(f()) {
  try {
    return f();
  } catch (const InputError& e) {
    throw InputError(fmt::format("{}: {}", context, e.what()));
  }
}

AnalyzeStatistics statistics(const AnalyzeSignal& s) {
  AnalyzeStatistics st;
  st.extremes = an::extremes(s.x, s.fs, s.t0);
  st.percent = {1, 5, 50, 95, 99};
  st.percentiles = an::percentiles(s.x, st.percent);
  st.mean = an::mean(s.x);
  st.rms = an::rms(s.x);
  st.peak = an::peak(s.x);
  return st;
}

// ------------------------------------------------------------------- PSD --

/// Welch options from the command-line options, validated with option names.
an::WelchOptions welch_options(const AnalyzePsdOptions& o, const AnalyzeSignal& s) {
  const std::size_t n = s.x.size();
  an::WelchOptions w;
  if (o.segment_samples && o.segment_duration)
    throw InputError(fmt::format("{}: give --segment or --segment-samples, not both", s.context));
  if (o.segment_samples) {
    w.segment_length = *o.segment_samples;
    if (w.segment_length < 2 || w.segment_length > n)
      throw InputError(fmt::format("{}: --segment-samples = {}: must be in [2, {}] (the signal has {} samples)",
                                   s.context, w.segment_length, n, n));
  } else if (o.segment_duration) {
    const double t = *o.segment_duration;
    const double l = std::isfinite(t) ? std::round(t * s.fs) : -1;
    if (!(t > 0) || l < 2 || l > static_cast<double>(n))
      throw InputError(fmt::format(
          "{}: --segment = {:g} s is {:g} samples at fs = {:g} Hz: must be between 2 samples ({:g} s) and the "
          "record ({} samples, {:g} s)",
          s.context, t, l, s.fs, 2 / s.fs, n, static_cast<double>(n) / s.fs));
    w.segment_length = static_cast<std::size_t>(l);
  } else {
    w.segment_length = std::max<std::size_t>(8, std::bit_floor(n / 8));
  }
  if (!(std::isfinite(o.overlap) && o.overlap >= 0 && o.overlap < 1))
    throw InputError(fmt::format("{}: --overlap = {:g}: must be in [0, 1)", s.context, o.overlap));
  w.overlap_fraction = o.overlap;
  w.window = guarded(s.context + ": --window", [&] { return an::parse_window(o.window); });
  w.detrend = guarded(s.context + ": --detrend", [&] { return an::parse_detrend(o.detrend); });
  w.scaling = an::PsdScaling::density;
  return w;
}

AnalyzePsdResult compute_psd(const AnalyzePsdOptions& o, const AnalyzeSignal& s) {
  AnalyzePsdResult r;
  r.welch = welch_options(o, s);
  r.psd = guarded(s.context + ": --psd", [&] { return an::welch_psd(s.x, s.fs, r.welch); });
  const an::Psd& p = r.psd;
  r.peak_index = 1;
  for (std::size_t k = 1; k < p.value.size(); ++k)
    if (p.value[k] > p.value[r.peak_index]) r.peak_index = k;
  r.integral = an::integrate_psd(p.frequency, p.value, p.frequency.front(), p.frequency.back());
  return r;
}

// ---------------------------------------------------------------- octave --

double default_reference(const std::string& unit) {
  if (unit == "N") return an::level_reference::force;
  if (unit == "m") return an::level_reference::displacement;
  if (unit == "m_per_s") return an::level_reference::velocity;
  if (unit == "m_per_s2") return an::level_reference::acceleration;
  if (unit == "Pa") return an::level_reference::sound_pressure;
  return 1.0;
}

/// Bands for --octave: nominal centres in [f_min, f_max], none above f_top (the
/// highest spectral frequency); defaults from the resolution df.
std::vector<an::ThirdOctaveBand> octave_bands(const AnalyzeOctaveOptions& o, const AnalyzeSignal& s, double df,
                                              double f_top) {
  const std::string ctx = s.context + ": --octave";
  for (const auto& [name, v] : {std::pair{"--fmin", o.f_min}, std::pair{"--fmax", o.f_max}})
    if (v && !(std::isfinite(*v) && *v > 0))
      throw InputError(fmt::format("{}: {} = {:g} Hz: must be finite and > 0", ctx, name, *v));
  // Defaults: the lowest band at least one bin wide (bandwidth 0.2316 f_m ≥ df), the highest band below f_top.
  // The search range is widened by 20 % because the selection is by nominal frequency.
  const double lo = o.f_min.value_or(df / 0.2316 / 1.2);
  const double hi = o.f_max.value_or(f_top * 1.2);
  if (lo > hi) throw InputError(fmt::format("{}: --fmin = {:g} Hz is above --fmax = {:g} Hz", ctx, lo, hi));
  std::vector<an::ThirdOctaveBand> bands;
  for (const auto& b : guarded(ctx, [&] { return an::third_octave_bands(lo, hi); })) {
    const bool too_high = b.upper > f_top * (1 + 1e-12);
    if (too_high && o.f_max)
      throw InputError(fmt::format(
          "{}: --fmax = {:g} Hz: the {} Hz band reaches {:.6g} Hz, above the highest spectral frequency {:.6g} Hz "
          "(the Nyquist frequency fs/2 = {:g} Hz); lower --fmax",
          ctx, *o.f_max, an::nominal_label(b), b.upper, f_top, s.fs / 2));
    if (too_high) continue;
    if (!o.f_min && b.upper - b.lower < df) continue;
    bands.push_back(b);
  }
  if (bands.empty())
    throw InputError(
        fmt::format("{}: no one-third-octave band with a nominal centre in [{:g}, {:g}] Hz fits below {:.6g} Hz with a "
                    "resolution of {:.6g} Hz; give --fmin/--fmax, or a longer signal",
                    ctx, lo, hi, f_top, df));
  return bands;
}

AnalyzeOctaveResult compute_octave(const AnalyzeOctaveOptions& o, const AnalyzeSignal& s, const an::Psd* psd) {
  const std::string ctx = s.context + ": --octave";
  const double ref = o.reference.value_or(default_reference(s.unit));
  if (!(std::isfinite(ref) && ref > 0))
    throw InputError(fmt::format("{}: --reference = {:g} {}: must be finite and > 0", ctx, ref, s.unit));
  AnalyzeOctaveResult r;
  if (o.from_psd) {
    r.resolution = psd->resolution;
    r.method = "psd";
    const auto bands = octave_bands(o, s, psd->resolution, psd->frequency.back());
    r.spectrum = guarded(ctx, [&] { return an::third_octave_levels_from_psd(*psd, bands, ref); });
  } else {
    // One DFT of the whole, mean-removed record (the mean is not in any band).
    const double m = an::mean(s.x);
    std::vector<double> y(s.x);
    for (double& v : y) v -= m;
    const std::size_t n = y.size();
    r.resolution = s.fs / static_cast<double>(n);
    r.method = "fft";
    const double f_top = static_cast<double>(n / 2) * r.resolution;
    const auto bands = octave_bands(o, s, r.resolution, f_top);
    r.spectrum = guarded(ctx, [&] { return an::third_octave_levels(y, s.fs, bands, ref, an::BinSplit::proportional); });
  }
  return r;
}

/// The note for a one-third-octave band narrower than one spectral bin, if any.
std::optional<std::string> coarse_band_note(const AnalyzeOctaveResult& r) {
  const auto coarse =
      std::find_if(r.spectrum.bands.begin(), r.spectrum.bands.end(), [](const an::BandLevel& b) { return b.bins < 1; });
  if (coarse == r.spectrum.bands.end()) return std::nullopt;
  return fmt::format(
      "--octave: the {} Hz band (and any below) spans less than one spectral bin ({:.4g} Hz); its "
      "level is coarse",
      an::nominal_label(coarse->band), r.resolution);
}

// ------------------------------------------------------------------- CWT --

AnalyzeCwtResult compute_cwt(const AnalyzeCwtOptions& o, const AnalyzeSignal& s, std::vector<std::string>& notes) {
  const std::string ctx = s.context + ": --cwt";
  const std::size_t n = s.x.size();
  const double duration = static_cast<double>(n) / s.fs;
  for (const auto& [name, v] : {std::pair{"--fmin", o.f_min}, std::pair{"--fmax", o.f_max}})
    if (v && !(std::isfinite(*v) && *v > 0))
      throw InputError(fmt::format("{}: {} = {:g} Hz: must be finite and > 0", ctx, name, *v));
  const double f_max = o.f_max.value_or(s.fs / 4);
  if (f_max > s.fs / 2)
    throw InputError(fmt::format("{}: --fmax = {:g} Hz: must not exceed the Nyquist frequency fs/2 = {:g} Hz", ctx,
                                 f_max, s.fs / 2));
  const double f_min = o.f_min.value_or(std::max(f_max / 1000, 3 / duration));
  if (!(f_min < f_max))
    throw InputError(fmt::format("{}: --fmin = {:g} Hz must be below --fmax = {:g} Hz{}", ctx, f_min, f_max,
                                 o.f_min ? "" : " (the default --fmin is max(fmax/1000, 3/duration)); give --fmin"));
  if (o.n_frequencies < 2) throw InputError(fmt::format("{}: --nfreq = {}: must be >= 2", ctx, o.n_frequencies));
  if (o.decimation && *o.decimation == 0) throw InputError(fmt::format("{}: --decimate = 0: must be >= 1", ctx));
  if (o.at && !(std::isfinite(*o.at) && *o.at >= s.t0 && *o.at <= s.t_end()))
    throw InputError(
        fmt::format("{}: --at = {:g} s: must lie within the record [{:g}, {:g}] s", ctx, *o.at, s.t0, s.t_end()));
  if (f_max > s.fs / 4 * (1 + 1e-12))
    notes.push_back(
        fmt::format("--cwt: above fs/4 = {:g} Hz the Morlet wavelet is cut off by the Nyquist "
                    "frequency; the power there is underestimated",
                    s.fs / 4));
  if (f_min < 2.74 / duration)
    notes.push_back(
        fmt::format("--cwt: below {:.4g} Hz (2.74/duration) every coefficient lies inside the cone of "
                    "influence; the global spectrum outside the COI is empty (null) there",
                    2.74 / duration));

  an::CwtOptions co;
  co.omega0 = o.omega0;
  co.decimation = o.decimation.value_or((n + kCwtMaxRows - 1) / kCwtMaxRows);
  co.output = an::CwtOutput::power_only;
  co.normalisation = an::PowerNormalisation::none;
  AnalyzeCwtResult r;
  r.at = o.at;
  const std::vector<double> f = guarded(ctx, [&] { return an::log_spaced_frequencies(f_min, f_max, o.n_frequencies); });
  r.result = guarded(ctx, [&] { return an::cwt(s.x, s.fs, f, co); });
  r.global = an::global_spectrum(r.result, false);
  r.global_outside_coi = an::global_spectrum(r.result, true);
  if (o.at) {
    // The transform's time axis starts at 0; the signal's at t0.
    const double t_rel = std::clamp(*o.at - s.t0, 0.0, static_cast<double>(n - 1) / s.fs);
    r.local = guarded(ctx + ": --at", [&] { return an::local_spectrum(r.result, t_rel); });
    const double dt_col = static_cast<double>(r.result.decimation) / s.fs;
    const auto c =
        std::min<std::size_t>(static_cast<std::size_t>(std::llround(t_rel / dt_col)), r.result.n_times() - 1);
    r.local_time = s.t0 + r.result.time[c];
  }
  return r;
}

// ------------------------------------------------------------ low-pass --

AnalyzeLowpassResult compute_lowpass(const AnalyzeLowpassOptions& o, const AnalyzeSignal& s) {
  const std::string ctx = s.context + ": --lowpass-max";
  AnalyzeLowpassResult r;
  std::vector<double> cutoffs;
  if (o.cutoffs) {
    if (o.cutoffs->empty()) throw InputError(fmt::format("{}: --cutoffs: give at least one frequency", ctx));
    for (double fc : *o.cutoffs)
      if (!(std::isfinite(fc) && fc > 0 && fc < s.fs / 2))
        throw InputError(fmt::format(
            "{}: --cutoffs: {:g} Hz must be > 0 and below the Nyquist frequency fs/2 = {:g} Hz", ctx, fc, s.fs / 2));
    cutoffs = *o.cutoffs;
  } else {
    for (double fc : kDefaultCutoffs)
      if (fc < s.fs / 2) cutoffs.push_back(fc);
    if (cutoffs.empty())
      throw InputError(
          fmt::format("{}: none of the default cut-offs (100 … 2000 Hz) is below fs/2 = {:g} Hz; "
                      "give --cutoffs",
                      ctx, s.fs / 2));
  }
  if (o.order < 1) throw InputError(fmt::format("{}: --order = {}: must be >= 1", ctx, o.order));
  an::LowpassExtremaOptions lo;
  lo.order = o.order;
  lo.zero_phase = !o.causal;
  lo.t0 = s.t0;
  r.extrema = guarded(ctx, [&] { return an::lowpass_extrema(s.x, s.fs, cutoffs, lo); });
  r.order = o.order;
  r.zero_phase = !o.causal;
  return r;
}

// ---------------------------------------------------------- indicators --

AnalyzeIndicatorsResult compute_indicators(const AnalyzeIndicatorOptions& o, const AnalyzeSignal& s) {
  const std::string ctx = s.context + ": --indicators";
  an::ImpactOptions io;
  io.t0 = s.t0;
  if (o.static_level) {
    if (!(std::isfinite(*o.static_level) && *o.static_level > 0))
      throw InputError(
          fmt::format("{}: --static = {:g} {}: must be > 0 (compression positive)", ctx, *o.static_level, s.unit));
    io.static_level = *o.static_level;
  }
  if (o.static_window) {
    if (o.static_level) throw InputError(fmt::format("{}: give --static or --window-static, not both", ctx));
    const auto [a, b] = *o.static_window;
    if (!(std::isfinite(a) && std::isfinite(b) && a < b))
      throw InputError(fmt::format("{}: --window-static {:g},{:g}: needs T0 < T1 [s]", ctx, a, b));
    io.static_window_begin = a;
    io.static_window_end = b;
  }
  if (o.onset) io.onset_time = *o.onset;
  io.p2_cutoff_Hz = o.p2_cutoff.value_or(kDefaultP2Cutoff);
  if (!(io.p2_cutoff_Hz > 0 && io.p2_cutoff_Hz < s.fs / 2))
    throw InputError(fmt::format(
        "{}: {}P2 low-pass cut-off {:g} Hz must be > 0 and below the Nyquist frequency "
        "fs/2 = {:g} Hz{}",
        ctx, o.p2_cutoff ? "--p2-cutoff: " : "", io.p2_cutoff_Hz, s.fs / 2, o.p2_cutoff ? "" : "; give --p2-cutoff"));
  AnalyzeIndicatorsResult r;
  r.indicators = guarded(ctx, [&] { return an::impact_indicators(s.x, s.fs, io); });
  r.p2_cutoff_Hz = io.p2_cutoff_Hz;
  r.contact_loss_threshold = io.contact_loss_threshold;
  return r;
}

}  // namespace

AnalyzeResult compute_analyze(const AnalyzeOptions& o, AnalyzeSignal signal, std::vector<std::string> notes) {
  AnalyzeResult r;
  r.signal_file = o.signal_file;
  r.column = o.column;
  r.signal = std::move(signal);
  const AnalyzeSignal& s = r.signal;
  r.statistics = guarded(s.context, [&] { return statistics(s); });
  if (o.psd.enabled || (o.octave.enabled && o.octave.from_psd)) r.psd = compute_psd(o.psd, s);
  r.psd_file = o.psd.enabled;
  if (o.octave.enabled) r.octave = compute_octave(o.octave, s, r.psd ? &r.psd->psd : nullptr);
  if (o.cwt.enabled) r.cwt = compute_cwt(o.cwt, s, notes);
  if (o.lowpass.enabled) r.lowpass = compute_lowpass(o.lowpass, s);
  if (o.indicators.enabled) r.indicators = compute_indicators(o.indicators, s);
  if (r.octave)
    if (auto note = coarse_band_note(*r.octave)) notes.push_back(*note);
  r.notes = std::move(notes);
  r.files = analyze_files(r);
  return r;
}

AnalyzeResult analyze(const AnalyzeOptions& o) {
  if (!(o.psd.enabled || o.octave.enabled || o.cwt.enabled || o.lowpass.enabled || o.indicators.enabled))
    throw InputError("analyze: choose at least one analysis: --psd, --octave, --cwt, --lowpass-max, --indicators");
  if (o.signal_file.empty()) throw InputError("analyze: give the signal file (CSV)");
  check_analyze_output(o);
  std::vector<std::string> notes;
  AnalyzeSignal s = read_analyze_signal(o, notes);
  // Claimed before the (possibly long) analyses, so that an existing folder is
  // refused at once; nothing reaches the target unless everything below succeeds.
  OutputFolder folder(o.output, o.overwrite);
  const AnalyzeResult r = compute_analyze(o, std::move(s), std::move(notes));
  write_analyze(folder, r);
  folder.commit();
  return r;
}

}  // namespace raildyn
