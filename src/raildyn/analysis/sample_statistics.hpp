#pragma once
/// @file
/// Statistics over independent samples of one quantity, as a Monte-Carlo
/// study reports them (`raildyn study` with `samples`, docs/input.md §10.6,
/// docs/theory.md §13): mean, sample standard deviation, percentiles and the
/// confidence interval of the mean.
///
/// With x_0 … x_{n−1} (n ≥ 1), in the order given:
///     mean  m = (1/n) Σ x_i                          (summed in index order)
///     std   s = sqrt( Σ (x_i − m)² / (n − 1) )       (n ≥ 2; NaN for n = 1)
///     p_q   percentile q by linear interpolation between order statistics,
///           Hyndman & Fan type 7 (numpy's default; analysis/statistics.hpp)
///     CI    m ± t_{(1+c)/2, n−1} · s/√n              (n ≥ 2; NaN for n = 1)
/// where t_{p,ν} is the p-quantile of Student's t distribution with ν degrees
/// of freedom: the two-sided confidence interval of level c of the mean of
/// normally distributed samples (for others, approximately, by the central
/// limit theorem). Units: those of x. Functions are pure and deterministic
/// (the same samples in the same order give the same bits).

#include <cstddef>
#include <span>

namespace raildyn::analysis {

/// The summary of n samples (see the file comment for the definitions).
struct SampleSummary {
  std::size_t n = 0;
  double mean = 0;
  double std = 0;                   ///< sample standard deviation (n − 1 in the denominator); NaN if n = 1
  double p5 = 0, p50 = 0, p95 = 0;  ///< percentiles 5, 50, 95 (type 7)
  double min = 0, max = 0;
  double ci_low = 0, ci_high = 0;  ///< confidence interval of the mean at `confidence`; NaN if n = 1
};

/// Summarises the samples x.
/// @throws InputError if x is empty or contains a NaN or an infinity, or
///         confidence is not in (0, 1).
SampleSummary summarize_samples(std::span<const double> x, double confidence = 0.95);

/// The p-quantile of Student's t distribution with ν degrees of freedom:
/// the t with P(T ≤ t) = p. Exact to a few units of the last digit: the CDF
///     P(T ≤ t) = 1 − ½ I_{ν/(ν+t²)}(ν/2, ½)   (t ≥ 0; symmetric)
/// (I the regularised incomplete beta function, by its continued fraction)
/// inverted by bisection. Closed forms it meets: ν = 1: tan(π(p − ½));
/// ν = 2: (2p − 1)/√(2p(1 − p)); ν → ∞: the normal quantile.
/// @throws InputError if p is not in (0, 1) or ν is not finite and > 0.
double student_t_quantile(double p, double nu);

}  // namespace raildyn::analysis
