#pragma once
/// @file
/// Peaks of a power spectrum and the characteristic frequencies of a signal's
/// local wavelet power spectrum (seed 001, Tao & Zhang 2022 §3.2, Fig. 4b and
/// Fig. 6). Definitions in full: docs/analysis.md §2 "Characteristic frequencies".
///
/// ## Peaks of a power spectrum (spectrum_peaks)
///
/// Power P_j ≥ 0 [unit²] on a strictly ascending frequency grid f_j > 0 [Hz].
/// The curve analysed is the level L_j = 10 log10(max(P_j, P_floor)) [dB],
/// P_floor = 1e-30 · max_j P_j (so a zero sample cannot give −∞). A peak is a
/// local maximum of L (peaks.hpp: interior samples only, a flat top is one peak)
/// whose topographic prominence (peaks.hpp) is ≥ min_prominence_dB and whose
/// sampled frequency lies in [f_min, f_max]. Its frequency and level are the
/// vertex of the parabola through the three samples around it in (ln f, L), so
/// that on a log-spaced grid the refinement is symmetric:
///     f_peak = exp(x_v),  P_peak = 10^(L_v/10).
/// A spectrum with max P = 0 has no peaks.
///
/// ## Characteristic frequencies (characteristic_frequencies)
///
/// Seed 001 calls the frequencies of the peaks of the *local* wavelet power
/// spectrum at one time t_c (its Fig. 4b: t_c = 3.001 s, 1 ms after the wheel
/// reaches the defect, the time of P_max) the "characteristic frequencies" of the
/// impact: f1 … f4 = 45, 100, 260, 810 Hz. Here: the peaks (above) of
///     P_j(t_c) = |W(s_j, t_c)|²      (wavelet.hpp, T&C normalisation)
/// at the stored CWT column nearest to t_c, plus the *dominant* frequency (the peak
/// with the largest power). Each peak says whether it lies in the cone of
/// influence at t_c (f_peak < f_coi(t_c), wavelet.hpp): there the local spectrum
/// is affected by the ends of the record and the peak is not reliable.
///
/// All functions are pure and throw InputError naming the argument and
/// its valid range (sizes differ, grid not strictly ascending or not > 0, NaN or
/// negative power, bad options, t outside the record).

#include <cstddef>
#include <limits>
#include <span>
#include <vector>

#include "raildyn/analysis/wavelet.hpp"

namespace raildyn::analysis {

/// Which peaks spectrum_peaks() reports.
struct SpectrumPeakOptions {
  double min_prominence_dB = 1.0;                          ///< ≥ 0 [dB]: minimum prominence of 10 log10 P
  double f_min = 0.0;                                      ///< only peaks whose sampled frequency is ≥ f_min [Hz]
  double f_max = std::numeric_limits<double>::infinity();  ///< … and ≤ f_max [Hz], f_max ≥ f_min
};

/// One peak of a power spectrum.
struct SpectrumPeak {
  double frequency = 0;      ///< refined peak frequency [Hz]
  double power = 0;          ///< refined peak power [unit of P]
  double prominence_dB = 0;  ///< prominence of 10 log10 P [dB]
  std::size_t index = 0;     ///< grid index of the sampled maximum
  bool in_coi = false;       ///< characteristic_frequencies(): f < f_coi(t_c) (edge-affected)
};

/// Peaks of P on the grid f (see the file comment), ascending in frequency.
std::vector<SpectrumPeak> spectrum_peaks(std::span<const double> frequencies, std::span<const double> power,
                                         const SpectrumPeakOptions& options = {});

/// The local wavelet power spectrum at one time and its peaks.
struct CharacteristicFrequencies {
  double time = 0;           ///< time of the CWT column used [s] (on the CWT's axis, 0 = first sample)
  double coi_frequency = 0;  ///< f_coi at that column [Hz]: below it the spectrum is edge-affected (+inf at an edge)
  std::vector<double> frequencies;  ///< f_j [Hz], ascending (the CWT's)
  std::vector<double> power;        ///< P_j(t_c) [unit of the CWT power]
  std::vector<SpectrumPeak> peaks;  ///< ascending in frequency
  /// Index into `peaks` of the one with the largest power; peaks.size() if there is none.
  std::size_t dominant = 0;
};

/// Characteristic frequencies of `cwt` at time t [s] (CWT axis, in [0, (N−1)/fs]):
/// the peaks of local_spectrum(cwt, t). The CWT frequencies must be strictly ascending.
CharacteristicFrequencies characteristic_frequencies(const CwtResult& cwt, double t,
                                                     const SpectrumPeakOptions& options = {});

/// Streaming form for long records: the characteristic frequencies of x (sampled
/// at fs [Hz]) at each of `times` [s] (0 = first sample, each in [0, (N−1)/fs]),
/// computed with cwt_visit() (wavelet.hpp) at the strictly ascending `frequencies`
/// [Hz], so that memory is O(N) instead of N_f × N. The result for times[k] equals
/// characteristic_frequencies(cwt(x, fs, frequencies, cwt_options), times[k],
/// options) (same column: the sample nearest to t; decimation is ignored here).
std::vector<CharacteristicFrequencies> characteristic_frequencies(std::span<const double> x, double fs,
                                                                  std::span<const double> frequencies,
                                                                  std::span<const double> times,
                                                                  const CwtOptions& cwt_options = {},
                                                                  const SpectrumPeakOptions& options = {});

}  // namespace raildyn::analysis
