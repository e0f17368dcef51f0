#include "raildyn/analysis/wavelet_peaks.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <stdexcept>

#include "raildyn/analysis/peaks.hpp"
#include "raildyn/core/error.hpp"

namespace raildyn::analysis {

std::vector<SpectrumPeak> spectrum_peaks(std::span<const double> frequencies, std::span<const double> power,
                                         const SpectrumPeakOptions& options) {
  if (frequencies.size() != power.size())
    throw InputError(
        fmt::format("spectrum_peaks: {} frequencies but {} power values: expected the same "
                    "number",
                    frequencies.size(), power.size()));
  if (!(options.min_prominence_dB >= 0))
    throw InputError(fmt::format("spectrum_peaks: min_prominence_dB = {}: must be >= 0", options.min_prominence_dB));
  if (!(options.f_min >= 0) || !(options.f_max >= options.f_min))
    throw InputError(
        fmt::format("spectrum_peaks: frequency range [{}, {}] Hz: expected 0 <= f_min <= "
                    "f_max",
                    options.f_min, options.f_max));
  const std::size_t n = frequencies.size();
  double p_max = 0;
  for (std::size_t j = 0; j < n; ++j) {
    if (!(frequencies[j] > 0) || !std::isfinite(frequencies[j]))
      throw InputError(
          fmt::format("spectrum_peaks: frequencies[{}] = {}: must be finite and > 0 [Hz]", j, frequencies[j]));
    if (j > 0 && !(frequencies[j] > frequencies[j - 1]))
      throw InputError(
          fmt::format("spectrum_peaks: frequencies[{}] = {} <= frequencies[{}] = {}: the "
                      "grid must be strictly ascending",
                      j, frequencies[j], j - 1, frequencies[j - 1]));
    if (!(power[j] >= 0) || !std::isfinite(power[j]))
      throw InputError(fmt::format("spectrum_peaks: power[{}] = {}: must be finite and >= 0", j, power[j]));
    p_max = std::max(p_max, power[j]);
  }
  std::vector<SpectrumPeak> out;
  if (!(p_max > 0) || n < 3) return out;
  const double floor = 1e-30 * p_max;
  std::vector<double> level(n), lnf(n);
  for (std::size_t j = 0; j < n; ++j) {
    level[j] = 10 * std::log10(std::max(power[j], floor));
    lnf[j] = std::log(frequencies[j]);
  }
  for (const CurvePeak& p : find_peaks(level, options.min_prominence_dB)) {
    const std::size_t j = p.index;  // interior: 0 < j < n − 1
    if (frequencies[j] < options.f_min || frequencies[j] > options.f_max) continue;
    const Vertex v = parabola_vertex(lnf[j - 1], level[j - 1], lnf[j], level[j], lnf[j + 1], level[j + 1]);
    // The vertex of a local maximum lies between the neighbours; keep it there
    // for a flat top (where the parabola may be degenerate).
    const double x = std::clamp(v.x, lnf[j - 1], lnf[j + 1]);
    SpectrumPeak s;
    s.frequency = std::exp(x);
    s.power = std::pow(10.0, std::max(v.y, level[j]) / 10);
    s.prominence_dB = p.prominence;
    s.index = j;
    out.push_back(s);
  }
  return out;
}

namespace {

/// Peaks of r.power, their COI flags and the dominant one.
void find_characteristic_peaks(CharacteristicFrequencies& r, const SpectrumPeakOptions& options) {
  r.peaks = spectrum_peaks(r.frequencies, r.power, options);
  r.dominant = r.peaks.size();
  for (std::size_t k = 0; k < r.peaks.size(); ++k) {
    r.peaks[k].in_coi = r.peaks[k].frequency < r.coi_frequency;
    if (r.dominant == r.peaks.size() || r.peaks[k].power > r.peaks[r.dominant].power) r.dominant = k;
  }
}

}  // namespace

CharacteristicFrequencies characteristic_frequencies(const CwtResult& cwt, double t,
                                                     const SpectrumPeakOptions& options) {
  CharacteristicFrequencies r;
  r.power = local_spectrum(cwt, t);  // checks t and an empty result
  const double dt_col = static_cast<double>(cwt.decimation) / cwt.sample_rate;
  const std::size_t c = std::min(static_cast<std::size_t>(std::llround(t / dt_col)), cwt.n_times() - 1);
  r.time = cwt.time[c];
  r.coi_frequency = cwt.coi_frequency[c];
  r.frequencies = cwt.frequencies;
  for (std::size_t j = 1; j < r.frequencies.size(); ++j)
    if (!(r.frequencies[j] > r.frequencies[j - 1]))
      throw InputError(
          fmt::format("characteristic_frequencies: CWT frequencies[{}] = {} Hz <= "
                      "frequencies[{}] = {} Hz: the CWT must use a strictly ascending grid",
                      j, r.frequencies[j], j - 1, r.frequencies[j - 1]));
  find_characteristic_peaks(r, options);
  return r;
}

std::vector<CharacteristicFrequencies> characteristic_frequencies(std::span<const double> x, double fs,
                                                                  std::span<const double> frequencies,
                                                                  std::span<const double> times,
                                                                  const CwtOptions& cwt_options,
                                                                  const SpectrumPeakOptions& options) {
  if (x.empty()) throw InputError("characteristic_frequencies: the signal is empty");
  if (!(fs > 0) || !std::isfinite(fs))
    throw InputError(fmt::format("characteristic_frequencies: fs = {}: must be finite and > 0 [Hz]", fs));
  for (std::size_t j = 1; j < frequencies.size(); ++j)
    if (!(frequencies[j] > frequencies[j - 1]))
      throw InputError(
          fmt::format("characteristic_frequencies: frequencies[{}] = {} Hz <= "
                      "frequencies[{}] = {} Hz: the grid must be strictly ascending",
                      j, frequencies[j], j - 1, frequencies[j - 1]));
  const std::size_t n = x.size();
  const double t_end = static_cast<double>(n - 1) / fs;
  std::vector<std::size_t> column(times.size());
  std::vector<CharacteristicFrequencies> out(times.size());
  const double factor = morlet_fourier_factor(cwt_options.omega0);
  for (std::size_t k = 0; k < times.size(); ++k) {
    const double t = times[k];
    if (!std::isfinite(t) || t < 0.0 || t > t_end)
      throw InputError(fmt::format(
          "characteristic_frequencies: times[{}] = {:g} s: must lie in [0, {:g}] s (the record)", k, t, t_end));
    column[k] = std::min(static_cast<std::size_t>(std::llround(t * fs)), n - 1);
    CharacteristicFrequencies& r = out[k];
    r.time = static_cast<double>(column[k]) / fs;
    const double d = static_cast<double>(std::min(column[k], n - 1 - column[k])) / fs;  // to the nearest edge [s]
    r.coi_frequency = d > 0 ? std::sqrt(2.0) / (factor * d) : std::numeric_limits<double>::infinity();
    r.frequencies.assign(frequencies.begin(), frequencies.end());
    r.power.assign(frequencies.size(), 0.0);
  }
  CwtOptions o = cwt_options;
  o.decimation = 1;
  cwt_visit(x, fs, frequencies, o, [&](std::size_t j, std::span<const std::complex<double>> w) {
    for (std::size_t k = 0; k < out.size(); ++k) out[k].power[j] = std::norm(w[column[k]]);
  });
  for (CharacteristicFrequencies& r : out) find_characteristic_peaks(r, options);
  return out;
}

}  // namespace raildyn::analysis
