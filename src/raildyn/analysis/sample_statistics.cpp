#include "raildyn/analysis/sample_statistics.hpp"

#include <fmt/format.h>

#include <cmath>
#include <limits>
#include <vector>

#include "raildyn/analysis/statistics.hpp"
#include "raildyn/core/error.hpp"

namespace raildyn::analysis {

namespace {

/// Continued fraction of the incomplete beta function (modified Lentz; Press
/// et al., Numerical Recipes, 3rd ed., §6.4), for x < (a + 1)/(a + b + 2).
double beta_fraction(double a, double b, double x) {
  constexpr double kTiny = 1e-300, kEps = 1e-16;
  const double qab = a + b, qap = a + 1, qam = a - 1;
  double c = 1, d = 1 - qab * x / qap;
  if (std::abs(d) < kTiny) d = kTiny;
  d = 1 / d;
  double h = d;
  for (int m = 1; m <= 100000; ++m) {
    const double m2 = 2.0 * m;
    double aa = m * (b - m) * x / ((qam + m2) * (a + m2));
    d = 1 + aa * d;
    if (std::abs(d) < kTiny) d = kTiny;
    c = 1 + aa / c;
    if (std::abs(c) < kTiny) c = kTiny;
    d = 1 / d;
    h *= d * c;
    aa = -(a + m) * (qab + m) * x / ((a + m2) * (qap + m2));
    d = 1 + aa * d;
    if (std::abs(d) < kTiny) d = kTiny;
    c = 1 + aa / c;
    if (std::abs(c) < kTiny) c = kTiny;
    d = 1 / d;
    const double del = d * c;
    h *= del;
    if (std::abs(del - 1) < kEps) break;
  }
  return h;
}

/// The regularised incomplete beta function I_x(a, b), 0 ≤ x ≤ 1.
double incomplete_beta(double a, double b, double x) {
  if (x <= 0) return 0;
  if (x >= 1) return 1;
  const double front =
      std::exp(std::lgamma(a + b) - std::lgamma(a) - std::lgamma(b) + a * std::log(x) + b * std::log1p(-x));
  if (x < (a + 1) / (a + b + 2)) return front * beta_fraction(a, b, x) / a;
  return 1 - front * beta_fraction(b, a, 1 - x) / b;
}

/// P(T ≤ t) for t ≥ 0.
double student_t_cdf_upper(double t, double nu) { return 1 - 0.5 * incomplete_beta(nu / 2, 0.5, nu / (nu + t * t)); }

}  // namespace

double student_t_quantile(double p, double nu) {
  if (!(p > 0 && p < 1)) throw InputError(fmt::format("student_t_quantile: p = {}: must be in (0, 1)", p));
  if (!std::isfinite(nu) || !(nu > 0))
    throw InputError(fmt::format("student_t_quantile: nu = {}: the degrees of freedom must be finite and > 0", nu));
  if (p == 0.5) return 0;
  if (p < 0.5) return -student_t_quantile(1 - p, nu);
  double hi = 1;
  while (student_t_cdf_upper(hi, nu) < p && hi < 1e300) hi *= 2;
  double lo = 0;
  // Bisection to the last bit: the CDF is monotonic, so this cannot fail.
  for (int i = 0; i < 2200; ++i) {
    const double mid = 0.5 * (lo + hi);
    if (mid == lo || mid == hi) break;
    (student_t_cdf_upper(mid, nu) < p ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

SampleSummary summarize_samples(std::span<const double> x, double confidence) {
  if (x.empty()) throw InputError("summarize_samples: no samples");
  if (!(confidence > 0 && confidence < 1))
    throw InputError(fmt::format("summarize_samples: confidence = {}: must be in (0, 1)", confidence));
  for (std::size_t i = 0; i < x.size(); ++i)
    if (!std::isfinite(x[i]))
      throw InputError(fmt::format("summarize_samples: sample {} = {}: must be finite", i, x[i]));
  SampleSummary s;
  s.n = x.size();
  s.mean = mean(x);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  s.std = s.ci_low = s.ci_high = nan;
  if (s.n >= 2) {
    double ss = 0;
    for (double v : x) ss += (v - s.mean) * (v - s.mean);
    s.std = std::sqrt(ss / static_cast<double>(s.n - 1));
    // The quantile depends only on (n, confidence): a PSD summarises thousands of frequencies with the same n.
    thread_local std::size_t last_n = 0;
    thread_local double last_confidence = 0, last_t = 0;
    if (last_n != s.n || last_confidence != confidence) {
      last_t = student_t_quantile(0.5 * (1 + confidence), static_cast<double>(s.n - 1));
      last_n = s.n;
      last_confidence = confidence;
    }
    const double half = last_t * s.std / std::sqrt(static_cast<double>(s.n));
    s.ci_low = s.mean - half;
    s.ci_high = s.mean + half;
  }
  const double q[] = {0, 5, 50, 95, 100};
  const std::vector<double> p = percentiles(x, q);
  s.min = p[0];
  s.p5 = p[1];
  s.p50 = p[2];
  s.p95 = p[3];
  s.max = p[4];
  return s;
}

}  // namespace raildyn::analysis
