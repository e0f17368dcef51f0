#pragma once
/// @file
/// Amplitude statistics of sampled signals: mean, RMS, peaks with their time,
/// percentiles, and the same over sliding windows. Definitions:
/// docs/analysis.md §1.
///
/// Conventions: x_n, n = 0 … N−1, sampled at fs [Hz], sample n at time
/// t_n = t_0 + n/fs [s]; "unit" is the unit of x. Functions are pure.
/// Invalid arguments throw InputError naming the function, the
/// argument, its value and the valid range. NaN samples propagate through
/// mean and rms; extremes, peak and percentile reject them (throw), because a
/// NaN has no order.

#include <cstddef>
#include <span>
#include <vector>

namespace raildyn::analysis {

/// Arithmetic mean (1/N) Σ x_n [unit].
/// @throws InputError if x is empty.
double mean(std::span<const double> x);

/// Root mean square sqrt((1/N) Σ x_n²) [unit] (the mean is not removed).
/// @throws InputError if x is empty.
double rms(std::span<const double> x);

/// Peak value max_n |x_n| [unit].
/// @throws InputError if x is empty or contains NaN.
double peak(std::span<const double> x);

/// One extreme sample.
struct Extreme {
  double value = 0;       ///< [unit] sample value (for Extremes::abs_max: |x|, ≥ 0)
  std::size_t index = 0;  ///< sample index n (first occurrence on ties)
  double time = 0;        ///< [s] t_0 + n/fs
};

/// Maximum, minimum and maximum absolute value of a record.
struct Extremes {
  Extreme max;      ///< largest x_n
  Extreme min;      ///< smallest x_n
  Extreme abs_max;  ///< largest |x_n| (= peak); value is |x_n|
};

/// Extremes of x with their indices and times t_0 + n/fs.
/// @throws InputError if x is empty or contains NaN, or fs is not
///         finite and > 0.
Extremes extremes(std::span<const double> x, double fs, double t0 = 0.0);

/// q-th percentile, q ∈ [0, 100], by linear interpolation between order
/// statistics as numpy.percentile's default (method='linear', type 7 of
/// Hyndman & Fan, Am. Stat. 50 (1996) 361–365): with the sorted values
/// a_0 ≤ … ≤ a_{N−1}, h = (N−1) q/100, j = ⌊h⌋:
///     P(q) = a_j + (h − j)(a_{j+1} − a_j)    (P(100) = a_{N−1}).
/// Cost O(N log N) (a sorted copy).
/// @throws InputError if x is empty or contains NaN, or q is not in [0, 100].
double percentile(std::span<const double> x, double q);

/// Several percentiles of one record (one sort), in the order of q.
/// @throws as percentile, for every q.
std::vector<double> percentiles(std::span<const double> x, std::span<const double> q);

/// Sliding window for windowed_rms / windowed_peak.
struct RunningWindow {
  double duration = 1.0;    ///< [s] window length T; L = round(T·fs) samples, 1 ≤ L ≤ N
  double hop = 0.5;         ///< [s] step between window starts; H = round(hop·fs) ≥ 1 samples
  double start_time = 0.0;  ///< [s] t_0, time of sample 0
};

/// A statistic evaluated over successive windows.
struct WindowedSeries {
  std::vector<double> time;        ///< [s] window centres t_0 + (jH + (L−1)/2)/fs
  std::vector<double> value;       ///< [unit] statistic of window j (samples jH … jH+L−1)
  std::size_t window_samples = 0;  ///< L actually used
  std::size_t hop_samples = 0;     ///< H actually used
};

/// RMS of x over windows j = 0 … M−1, M = 1 + ⌊(N − L)/H⌋ (only complete
/// windows; trailing samples that do not fill a window are unused):
///     r_j = sqrt((1/L) Σ_{n=jH}^{jH+L−1} x_n²).
/// Window and hop are rounded to whole samples (L = round(T·fs),
/// H = round(hop·fs); the values used are returned). Sums are formed without
/// running subtraction (van Herk / Gil–Werman block prefix/suffix sums), so a
/// quiet window after a loud one keeps its full relative accuracy; cost O(N)
/// for any hop, memory O(L).
/// @throws InputError if fs is not finite and > 0, T or hop is not
///         finite and > 0, L < 1, H < 1, or L > N.
WindowedSeries windowed_rms(std::span<const double> x, double fs, const RunningWindow& window);

/// Peak max |x_n| over the same windows as windowed_rms [unit].
/// @throws as windowed_rms, and InputError if x contains NaN.
WindowedSeries windowed_peak(std::span<const double> x, double fs, const RunningWindow& window);

}  // namespace raildyn::analysis
