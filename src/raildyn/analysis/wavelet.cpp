#include "raildyn/analysis/wavelet.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <iterator>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>

#include "raildyn/analysis/fft.hpp"
#include "raildyn/core/error.hpp"

namespace raildyn::analysis {

namespace {

constexpr double kPi = std::numbers::pi;
/// Half-width of the retained band in sω − ω0: e^{−9.5²/2} ≈ 2e-20 of the peak.
constexpr double kBandHalfWidth = 9.5;
/// Padding beyond the record for CwtPadding::linear, in units of s/δt (e^{−32} ≈ 1e-14).
constexpr double kLinearPadScales = 8.0;

void check_omega0(const char* func, double omega0) {
  if (!std::isfinite(omega0) || omega0 < 5.0 || omega0 > 1000.0) {
    throw InputError(
        fmt::format("{}: omega0 = {:g}: must lie in [5, 1000] (Morlet admissibility needs omega0 >= 5)", func, omega0));
  }
}

void check_positive(const char* func, const char* name, double v, const char* unit) {
  if (!std::isfinite(v) || v <= 0.0) {
    throw InputError(fmt::format("{}: {} = {:g}{}{}: must be finite and > 0", func, name, v, *unit ? " " : "", unit));
  }
}

/// Validates the inputs shared by cwt() and cwt_visit().
void check_inputs(const char* func, std::span<const double> x, double fs, std::span<const double> frequencies,
                  const CwtOptions& options) {
  if (x.empty()) throw InputError(fmt::format("{}: signal x is empty: needs at least 1 sample", func));
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (!std::isfinite(x[i])) {
      throw InputError(fmt::format("{}: sample x[{}] = {:g}: must be finite", func, i, x[i]));
    }
  }
  check_positive(func, "sample rate fs", fs, "Hz");
  check_omega0(func, options.omega0);
  if (frequencies.empty()) {
    throw InputError(fmt::format("{}: frequencies is empty: needs at least 1 frequency", func));
  }
  for (std::size_t j = 0; j < frequencies.size(); ++j) {
    const double f = frequencies[j];
    if (!std::isfinite(f) || f <= 0.0 || f > fs / 2.0) {
      throw InputError(
          fmt::format("{}: frequencies[{}] = {:g} Hz: must lie in (0, fs/2] = (0, {:g}] Hz", func, j, f, fs / 2.0));
    }
  }
  if (options.decimation == 0) {
    throw InputError(fmt::format("{}: decimation = 0: must be >= 1", func));
  }
}

/// Padded length: m · fast_size(⌈n_min/m⌉) ≥ n_min, divisible by m. For `linear`,
/// n_min = N + ⌈8 min(s_max, s_coi)/δt⌉ with s_coi = (N−1)δt/(2√2), the largest scale
/// that has any sample outside the COI (larger scales lie wholly inside it).
std::size_t padded_length(std::size_t n, double s_max, double fs, const CwtOptions& options) {
  std::size_t n_min = n;
  if (options.padding == CwtPadding::linear) {
    const double s_coi = static_cast<double>(n - 1) / fs / (2.0 * std::numbers::sqrt2);
    n_min += static_cast<std::size_t>(std::ceil(kLinearPadScales * std::min(s_max, s_coi) * fs));
  }
  const std::size_t m = options.decimation;
  return m * fast_size((n_min + m - 1) / m);
}

}  // namespace

double morlet_fourier_factor(double omega0) {
  check_omega0("morlet_fourier_factor", omega0);
  return 4.0 * kPi / (omega0 + std::sqrt(2.0 + omega0 * omega0));
}

double morlet_scale(double frequency, double omega0) {
  check_positive("morlet_scale", "frequency", frequency, "Hz");
  return 1.0 / (frequency * morlet_fourier_factor(omega0));
}

double morlet_frequency(double scale, double omega0) {
  check_positive("morlet_frequency", "scale", scale, "s");
  return 1.0 / (scale * morlet_fourier_factor(omega0));
}

std::vector<double> log_spaced_frequencies(double f_min, double f_max, std::size_t count) {
  check_positive("log_spaced_frequencies", "f_min", f_min, "Hz");
  check_positive("log_spaced_frequencies", "f_max", f_max, "Hz");
  if (f_max <= f_min) {
    throw InputError(fmt::format("log_spaced_frequencies: f_max = {:g} Hz: must be > f_min = {:g} Hz", f_max, f_min));
  }
  if (count < 2) {
    throw InputError(fmt::format("log_spaced_frequencies: count = {}: must be >= 2", count));
  }
  std::vector<double> f(count);
  const double ratio = std::log(f_max / f_min);
  for (std::size_t i = 0; i < count; ++i) {
    f[i] = f_min * std::exp(ratio * static_cast<double>(i) / static_cast<double>(count - 1));
  }
  f.front() = f_min;
  f.back() = f_max;
  return f;
}

std::vector<double> dyadic_scales(double s0, double dj, std::size_t count) {
  check_positive("dyadic_scales", "s0", s0, "s");
  check_positive("dyadic_scales", "dj", dj, "");
  if (count == 0) throw InputError("dyadic_scales: count = 0: must be >= 1");
  std::vector<double> s(count);
  for (std::size_t j = 0; j < count; ++j) s[j] = s0 * std::exp2(static_cast<double>(j) * dj);
  return s;
}

std::vector<double> frequencies_from_scales(std::span<const double> scales, double omega0) {
  std::vector<double> f(scales.size());
  for (std::size_t j = 0; j < scales.size(); ++j) f[j] = morlet_frequency(scales[j], omega0);
  return f;
}

bool CwtResult::in_coi(std::size_t j, std::size_t c) const { return std::numbers::sqrt2 * scales[j] > coi_time[c]; }

void cwt_visit(std::span<const double> x, double fs, std::span<const double> frequencies, const CwtOptions& options,
               const std::function<void(std::size_t, std::span<const std::complex<double>>)>& visit) {
  check_inputs("cwt", x, fs, frequencies, options);
  const std::size_t n = x.size();
  const std::size_t m = options.decimation;
  const std::size_t n_out = (n + m - 1) / m;
  const double factor = morlet_fourier_factor(options.omega0);
  double s_max = 0.0;
  for (double f : frequencies) s_max = std::max(s_max, 1.0 / (f * factor));

  const std::size_t n_pad = padded_length(n, s_max, fs, options);
  const std::size_t n_fold = n_pad / m;  // length of each inverse FFT

  // Mean-removed, zero-padded signal and its spectrum (FFTW convention: no 1/N).
  double mean = 0.0;
  for (double v : x) mean += v;
  mean /= static_cast<double>(n);
  std::vector<double> y(n_pad, 0.0);
  for (std::size_t i = 0; i < n; ++i) y[i] = x[i] - mean;
  const std::vector<Complex> X = rfft(y);
  y.clear();
  y.shrink_to_fit();

  const double d_omega = 2.0 * kPi * fs / static_cast<double>(n_pad);  // ω_{k+1} − ω_k [rad/s]
  const std::size_t k_nyq = n_pad / 2;                                 // largest "positive" bin (T&C Eq. 5: k ≤ N/2)
  const double norm0 = std::pow(kPi, -0.25) / static_cast<double>(n_pad);  // π^{-1/4}, and the 1/N of x̂
  std::vector<Complex> z(n_fold);

  for (std::size_t j = 0; j < frequencies.size(); ++j) {
    const double s = 1.0 / (frequencies[j] * factor);
    const double norm = norm0 * std::sqrt(2.0 * kPi * s * fs);
    // Bins with |sω − ω0| ≤ kBandHalfWidth (ψ̂ is negligible elsewhere), k ≥ 1 (H(ω)).
    const double k_lo_d = std::ceil((options.omega0 - kBandHalfWidth) / (s * d_omega));
    const double k_hi_d = std::floor((options.omega0 + kBandHalfWidth) / (s * d_omega));
    const std::size_t k_lo = k_lo_d < 1.0 ? 1 : static_cast<std::size_t>(k_lo_d);
    const std::size_t k_hi =
        k_hi_d >= static_cast<double>(k_nyq) ? k_nyq : static_cast<std::size_t>(std::max(k_hi_d, 0.0));

    std::fill(z.begin(), z.end(), Complex(0.0, 0.0));
    // Fold bin k onto k mod (N_pad/m): sampling every m-th output is exact.
    std::size_t kf = k_lo % n_fold;
    for (std::size_t k = k_lo; k <= k_hi; ++k) {
      const double a = s * d_omega * static_cast<double>(k) - options.omega0;
      z[kf] += X[k] * (norm * std::exp(-0.5 * a * a));
      if (++kf == n_fold) kf = 0;
    }
    fft(z, /*inverse=*/true);
    visit(j, std::span<const Complex>(z.data(), n_out));
  }
}

CwtResult cwt(std::span<const double> x, double fs, std::span<const double> frequencies, const CwtOptions& options) {
  check_inputs("cwt", x, fs, frequencies, options);
  const std::size_t n = x.size();
  const std::size_t m = options.decimation;
  const std::size_t n_out = (n + m - 1) / m;
  const std::size_t n_f = frequencies.size();

  CwtResult r;
  r.sample_rate = fs;
  r.n_samples = n;
  r.decimation = m;
  r.omega0 = options.omega0;
  r.normalisation = options.normalisation;
  for (double v : x) r.mean += v;
  r.mean /= static_cast<double>(n);
  for (double v : x) r.variance += (v - r.mean) * (v - r.mean);
  r.variance = n > 1 ? r.variance / static_cast<double>(n - 1) : 0.0;  // as var() in T&C's and Grinsted's code
  if (options.normalisation == PowerNormalisation::variance && !(r.variance > 0.0)) {
    throw InputError("cwt: normalisation = variance but the variance of x is 0: use PowerNormalisation::none");
  }

  const double factor = morlet_fourier_factor(options.omega0);
  r.frequencies.assign(frequencies.begin(), frequencies.end());
  r.scales.resize(n_f);
  double s_max = 0.0;
  for (std::size_t j = 0; j < n_f; ++j) {
    r.scales[j] = 1.0 / (frequencies[j] * factor);
    s_max = std::max(s_max, r.scales[j]);
  }
  r.padded_length = padded_length(n, s_max, fs, options);

  r.time.resize(n_out);
  r.coi_time.resize(n_out);
  r.coi_period.resize(n_out);
  r.coi_frequency.resize(n_out);
  for (std::size_t c = 0; c < n_out; ++c) {
    const std::size_t i = c * m;
    r.time[c] = static_cast<double>(i) / fs;
    r.coi_time[c] = static_cast<double>(std::min(i, n - 1 - i)) / fs;
    r.coi_period[c] = factor / std::numbers::sqrt2 * r.coi_time[c];
    r.coi_frequency[c] = r.coi_period[c] > 0.0 ? 1.0 / r.coi_period[c] : std::numeric_limits<double>::infinity();
  }

  // reserve + append rather than resize: each output page is touched once (no zero-fill
  // pass over N_f × N_t, which for 10^6 × 100 is 800 MB).
  const bool keep = options.output == CwtOutput::coefficients_and_power;
  if (keep) r.coefficients.reserve(n_f * n_out);
  r.power.reserve(n_f * n_out);
  const double scale_power = options.normalisation == PowerNormalisation::variance ? 1.0 / r.variance : 1.0;
  cwt_visit(x, fs, frequencies, options, [&](std::size_t, std::span<const Complex> w) {
    if (keep) r.coefficients.insert(r.coefficients.end(), w.begin(), w.end());
    std::transform(w.begin(), w.end(), std::back_inserter(r.power),
                   [scale_power](const Complex& c) { return std::norm(c) * scale_power; });
  });
  return r;
}

std::vector<std::uint8_t> coi_mask(const CwtResult& result) {
  const std::size_t nt = result.n_times();
  std::vector<std::uint8_t> mask(result.n_frequencies() * nt);
  for (std::size_t j = 0; j < result.n_frequencies(); ++j)
    for (std::size_t c = 0; c < nt; ++c) mask[j * nt + c] = result.in_coi(j, c) ? 1 : 0;
  return mask;
}

std::vector<double> local_spectrum(const CwtResult& result, double t) {
  if (result.n_times() == 0) throw InputError("local_spectrum: result is empty");
  const double t_end = static_cast<double>(result.n_samples - 1) / result.sample_rate;
  if (!std::isfinite(t) || t < 0.0 || t > t_end) {
    throw InputError(fmt::format("local_spectrum: time t = {:g} s: must lie in [0, {:g}] s (the record)", t, t_end));
  }
  const double dt_col = static_cast<double>(result.decimation) / result.sample_rate;
  const std::size_t c = std::min(static_cast<std::size_t>(std::llround(t / dt_col)), result.n_times() - 1);
  std::vector<double> p(result.n_frequencies());
  for (std::size_t j = 0; j < p.size(); ++j) p[j] = result.power_at(j, c);
  return p;
}

std::vector<double> global_spectrum(const CwtResult& result, bool exclude_coi) {
  const std::size_t nt = result.n_times();
  std::vector<double> g(result.n_frequencies(), 0.0);
  for (std::size_t j = 0; j < g.size(); ++j) {
    double sum = 0.0;
    std::size_t count = 0;
    for (std::size_t c = 0; c < nt; ++c) {
      if (exclude_coi && result.in_coi(j, c)) continue;
      sum += result.power_at(j, c);
      ++count;
    }
    g[j] = count ? sum / static_cast<double>(count) : std::numeric_limits<double>::quiet_NaN();
  }
  return g;
}

std::vector<double> time_averaged_spectrum(const CwtResult& result, double t_begin, double t_end) {
  if (!std::isfinite(t_begin) || !std::isfinite(t_end) || t_end < t_begin) {
    throw InputError(
        fmt::format("time_averaged_spectrum: window [t_begin, t_end] = [{:g}, {:g}] s: needs finite t_begin <= t_end",
                    t_begin, t_end));
  }
  // Stored times are ascending: the window is the column range [c0, c1).
  const auto c0 =
      static_cast<std::size_t>(std::lower_bound(result.time.begin(), result.time.end(), t_begin) - result.time.begin());
  const auto c1 =
      static_cast<std::size_t>(std::upper_bound(result.time.begin(), result.time.end(), t_end) - result.time.begin());
  const std::size_t count = c1 > c0 ? c1 - c0 : 0;
  if (count == 0) {
    throw InputError(fmt::format(
        "time_averaged_spectrum: window [{:g}, {:g}] s contains no stored sample (record [0, {:g}] s, step {:g} s)",
        t_begin, t_end, result.time.empty() ? 0.0 : result.time.back(),
        static_cast<double>(result.decimation) / result.sample_rate));
  }
  std::vector<double> g(result.n_frequencies(), 0.0);
  for (std::size_t j = 0; j < g.size(); ++j)
    for (std::size_t c = c0; c < c1; ++c) g[j] += result.power_at(j, c);
  for (double& v : g) v /= static_cast<double>(count);
  return g;
}

}  // namespace raildyn::analysis
