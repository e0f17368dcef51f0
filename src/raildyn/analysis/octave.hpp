#pragma once
/// @file
/// One-third-octave band analysis (IEC 61260-1:2014, base-10 system, band
/// designator b = 3; nominal mid-band frequencies of IEC 61260-1 Annex E /
/// ISO 266). Definitions and references: docs/analysis.md §1.
///
/// Band k (integer, k = 0 is the 1 kHz band):
///     exact mid-band frequency  f_m = 1000 · 10^{k/10} Hz
///     band edges                f_lo = f_m · 10^{−1/20},  f_hi = f_m · 10^{+1/20}
///     bandwidth                 f_hi − f_lo = f_m (10^{1/20} − 10^{−1/20}) ≈ 0.2316 f_m
/// Adjacent bands share their edges; f_hi/f_lo = 10^{0.1} exactly, so the
/// level of white noise rises by 10·log10(10^{0.1}) = 1 dB per band.
/// The nominal frequency is the label (… 800, 1000, 1250, 1600, 2000, 2500,
/// 3150, 4000, 5000, 6300, 8000 …): the ISO 266 R10 series
/// {1, 1.25, 1.6, 2, 2.5, 3.15, 4, 5, 6.3, 8} × 10^n; computations use f_m.
///
/// Band level of a mean square ⟨x²⟩_band [unit²] against a reference r [unit]:
///     L = 10 · log10(⟨x²⟩_band / r²) dB re r      (−∞ for a zero mean square)
/// The reference is given in the SI unit of the signal; common ones are
/// below. A level "re 1 µg" needs r = 1e-6 · g: state which g (9.80665 m/s²
/// standard gravity, or 9.81 m/s² as used elsewhere in raildyn; the two differ
/// by 0.0015 dB).
///
/// The independent variable need not be time: with fs in samples/m the bands
/// are in cycles/m.
/// Invalid arguments throw InputError naming the function, the
/// argument, its value and the valid range.

#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "raildyn/analysis/spectrum.hpp"

namespace raildyn::analysis {

/// Standard reference values for levels (in SI).
namespace level_reference {
inline constexpr double acceleration = 1e-6;     ///< [m/s²] ISO 1683:2015
inline constexpr double velocity = 1e-9;         ///< [m/s] ISO 1683:2015
inline constexpr double displacement = 1e-12;    ///< [m] ISO 1683:2015
inline constexpr double force = 1e-6;            ///< [N] ISO 1683:2015
inline constexpr double sound_pressure = 20e-6;  ///< [Pa] ISO 1683:2015 (in air)
inline constexpr double roughness = 1e-6;        ///< [m] rail/wheel roughness, EN 15610, ISO 3095
}  // namespace level_reference

/// One one-third-octave band.
struct ThirdOctaveBand {
  int index = 0;       ///< k in f_m = 1000·10^{k/10} Hz
  double centre = 0;   ///< [Hz] exact mid-band frequency f_m
  double nominal = 0;  ///< [Hz] nominal mid-band frequency (label only)
  double lower = 0;    ///< [Hz] lower edge f_m·10^{−1/20}
  double upper = 0;    ///< [Hz] upper edge f_m·10^{+1/20}
};

/// Band k. @throws InputError if |k| > 300 (f_m outside ~1e-27 … 1e33 Hz).
ThirdOctaveBand third_octave_band(int index);

/// The nominal frequency as printed, e.g. "31.5", "1000", "12500", "0.8".
std::string nominal_label(const ThirdOctaveBand& band);

/// All bands whose nominal mid-band frequency lies in [f_min, f_max], in
/// increasing order (third_octave_bands(20, 20000) gives the 31 bands
/// labelled 20 Hz … 20 kHz although the exact centre of the first is 19.95 Hz).
/// The result may be empty (e.g. [1010, 1200]).
/// @throws InputError unless 0 < f_min ≤ f_max, both finite.
std::vector<ThirdOctaveBand> third_octave_bands(double f_min, double f_max);

/// How the FFT-band method assigns DFT bins to bands.
enum class BinSplit {
  proportional,  ///< "proportional": bin k stands for [(k−½)Δf, (k+½)Δf) ∩ [0, fs/2] and contributes
                 ///< the fraction of that interval lying inside [f_lo, f_hi) (default)
  whole,         ///< "whole": bin k contributes fully iff f_lo ≤ kΔf < f_hi
};

/// "proportional" or "whole".
std::string_view to_string(BinSplit split);

/// @throws InputError listing the valid names.
BinSplit parse_bin_split(std::string_view name);

/// Level in one band.
struct BandLevel {
  ThirdOctaveBand band;
  double mean_square = 0;  ///< [unit²] ⟨x²⟩ in the band
  double level = 0;        ///< [dB re reference] 10·log10(mean_square/reference²)
  double bins = 0;  ///< number of spectral bins in the band, (f_hi − f_lo)/Δf (resolution check; ≲ 5 is coarse)
};

/// Levels in a set of bands and their energetic sum.
struct BandSpectrum {
  std::vector<BandLevel> bands;
  double reference = 1;            ///< [unit] reference r of the levels
  double overall_mean_square = 0;  ///< [unit²] Σ of the bands' mean squares (the selected bands only)
  double overall_level = 0;        ///< [dB re reference] 10·log10(overall_mean_square/r²)
};

/// 10·log10(mean_square / reference²) [dB]; −∞ if mean_square == 0.
/// @throws InputError if mean_square < 0 or NaN, or reference is not finite and > 0.
double level_dB(double mean_square, double reference);

/// Band levels of a time signal by the FFT-band method: one DFT of the whole
/// record (rectangular window, no detrending; the one-sided mean-square
/// spectrum P_k of power_spectrum, Σ_k P_k = ⟨x²⟩), then
///     ⟨x²⟩_band = Σ_k ω_k P_k
/// with the bin weights ω_k of `split`. With BinSplit::proportional the bands
/// of a contiguous set partition the bins' power exactly, and a tone on a bin
/// inside a band is counted once in full. Bin 0 (the mean) covers [0, Δf/2),
/// so subtract the mean first if a band reaches below Δf/2. Resolution
/// Δf = fs/N: bands with few bins (BandLevel::bins) are coarse; off-bin tones
/// leak into neighbouring bins (but the band total is kept when the tone is
/// well inside a band).
/// @throws InputError if x has < 2 samples, fs is not finite and
///         > 0, reference is not finite and > 0, bands is empty, or a band's
///         upper edge exceeds fs/2.
BandSpectrum third_octave_levels(std::span<const double> x, double fs, std::span<const ThirdOctaveBand> bands,
                                 double reference, BinSplit split = BinSplit::proportional);

/// Band levels from a one-sided PSD S(f) [unit²/Hz] sampled at increasing
/// frequencies: ⟨x²⟩_band = ∫_{f_lo}^{f_hi} S df by integrate_psd (trapezoid,
/// band edges interpolated). BandLevel::bins counts PSD intervals per band.
/// @throws InputError if the sizes differ or are < 2, frequency is
///         not strictly increasing, reference is not finite and > 0, bands is
///         empty, or a band is not inside [frequency.front(), frequency.back()].
BandSpectrum third_octave_levels_from_psd(std::span<const double> frequency, std::span<const double> psd,
                                          std::span<const ThirdOctaveBand> bands, double reference);

/// As above from a welch_psd result.
/// @throws InputError also if psd.scaling is not PsdScaling::density.
BandSpectrum third_octave_levels_from_psd(const Psd& psd, std::span<const ThirdOctaveBand> bands, double reference);

}  // namespace raildyn::analysis
