#pragma once
/// @file
/// Local maxima of a sampled curve ranked by topographic prominence, e.g. the
/// resonances of a frequency response |α(f)| in dB.
///
/// A sample i (0 < i < N−1) is a local maximum if y_{i−1} < y_i and the next
/// different value after a run of equal samples is lower (a flat top is one
/// peak, at the middle of the run). Its prominence is
///     y_i − max(min of y between i and the nearest higher sample on the left,
///               same on the right),
/// with the curve's end standing in for a higher sample that does not exist
/// (the definition of scipy.signal.peak_prominences). The end samples are never
/// peaks: a curve still rising at the end of the range has no maximum there.
/// Functions are pure; NaN samples throw InputError.

#include <cstddef>
#include <span>
#include <vector>

namespace raildyn::analysis {

struct CurvePeak {
  std::size_t index = 0;  ///< sample of the local maximum (middle of a flat top)
  double value = 0;       ///< y at index [unit of y]
  double prominence = 0;  ///< ≥ 0 [unit of y]
};

/// Local maxima of y with prominence ≥ min_prominence (≥ 0), in order of index.
/// @throws InputError for NaN in y or a negative/NaN min_prominence.
std::vector<CurvePeak> find_peaks(std::span<const double> y, double min_prominence);

/// Vertex of the parabola through (x0, y0), (x1, y1), (x2, y2) with x0 < x1 < x2
/// (any spacing): {x_vertex, y_vertex}. If the three points are collinear,
/// returns {x1, y1}. Used to place a peak between grid points.
struct Vertex {
  double x = 0, y = 0;
};
Vertex parabola_vertex(double x0, double y0, double x1, double y1, double x2, double y2);

/// A resonance (peak) or antiresonance (trough) of a spectrum level L(f) [dB]
/// located between the grid points: the vertex of the parabola through the
/// three samples around the extreme, in L vs ln f on a logarithmic grid and
/// L vs f on a linear one.
struct SpectrumExtremum {
  std::size_t index = 0;      ///< grid sample of the extreme
  double f = 0;               ///< vertex frequency [Hz]
  double magnitude = 0;       ///< 10^(L_vertex/20) [unit of the spectrum]
  double prominence_dB = 0;   ///< topographic prominence (find_peaks) [dB]
  double f_grid = 0;          ///< f[index] [Hz]
  double grid_magnitude = 0;  ///< 10^(L[index]/20) [unit of the spectrum]
};

/// Peaks (sign = +1) or troughs (sign = −1) of the level curve `level_dB` on
/// the frequencies `f` (same size, increasing) with prominence ≥
/// `min_prominence_dB`, in order of frequency. Used by `raildyn receptance` and
/// `raildyn freq`. @throws InputError as find_peaks.
std::vector<SpectrumExtremum> spectrum_extremes(std::span<const double> f, std::span<const double> level_dB,
                                                bool logarithmic, double min_prominence_dB, int sign);

/// 20 log10 m [dB] of a magnitude m ≥ 0, floored at −400 dB (m = 0, e.g. a
/// mobility at 0 Hz, has no logarithm).
double decibel(double magnitude);

}  // namespace raildyn::analysis
