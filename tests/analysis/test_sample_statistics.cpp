// Tests of sample_statistics.hpp: Student t quantiles against their closed
// forms (ν = 1, 2, 4) and tabulated values, the normal limit; the sample
// summary against hand-computed values and its invariances.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "raildyn/analysis/sample_statistics.hpp"
#include "raildyn/core/error.hpp"

namespace raildyn::analysis {
namespace {

TEST(StudentT, QuantileOfOneDegreeOfFreedomIsTheCauchyQuantile) {
  for (double p : {0.6, 0.75, 0.9, 0.975, 0.995, 0.3, 0.025}) {
    SCOPED_TRACE(p);
    const double exact = std::tan(std::numbers::pi * (p - 0.5));
    EXPECT_NEAR(student_t_quantile(p, 1), exact, 1e-12 * std::max(1.0, std::abs(exact)));
  }
}

TEST(StudentT, QuantileOfTwoDegreesOfFreedomHasItsClosedForm) {
  for (double p : {0.55, 0.8, 0.95, 0.975, 0.999, 0.1}) {
    SCOPED_TRACE(p);
    const double exact = (2 * p - 1) / std::sqrt(2 * p * (1 - p));
    EXPECT_NEAR(student_t_quantile(p, 2), exact, 1e-12 * std::max(1.0, std::abs(exact)));
  }
}

TEST(StudentT, QuantileOfFourDegreesOfFreedomHasItsClosedForm) {
  // ν = 4: with α = 4p(1 − p), q = cos(⅓ arccos √α)/√α, t = sign(p − ½) 2 √(q − 1).
  for (double p : {0.6, 0.9, 0.975, 0.99}) {
    SCOPED_TRACE(p);
    const double a = 4 * p * (1 - p), q = std::cos(std::acos(std::sqrt(a)) / 3) / std::sqrt(a);
    const double exact = 2 * std::sqrt(q - 1);
    EXPECT_NEAR(student_t_quantile(p, 4), exact, 1e-11 * exact);
    EXPECT_NEAR(student_t_quantile(1 - p, 4), -exact, 1e-11 * exact);
  }
}

TEST(StudentT, TabulatedQuantilesAndTheNormalLimit) {
  // t(p, ν) to 10 digits (mpmath, 30 digits: the root of the CDF by betainc).
  EXPECT_NEAR(student_t_quantile(0.975, 3), 3.182446305, 1e-9);
  EXPECT_NEAR(student_t_quantile(0.975, 9), 2.262157163, 1e-9);
  EXPECT_NEAR(student_t_quantile(0.975, 199), 1.971956544, 1e-9);
  EXPECT_NEAR(student_t_quantile(0.95, 30), 1.697260887, 1e-9);  // mpmath: 1.6972608866
  // ν → ∞: the normal quantile Φ⁻¹(0.975) = 1.959963985; 1/ν correction ≈ 2.4e-6 at ν = 1e6.
  EXPECT_NEAR(student_t_quantile(0.975, 1e6), 1.959963985, 1e-5);
  EXPECT_EQ(student_t_quantile(0.5, 7), 0.0);
}

TEST(StudentT, RejectsProbabilitiesAndDegreesOutOfRange) {
  EXPECT_THROW(student_t_quantile(0, 3), InputError);
  EXPECT_THROW(student_t_quantile(1, 3), InputError);
  EXPECT_THROW(student_t_quantile(0.9, 0), InputError);
  EXPECT_THROW(student_t_quantile(0.9, std::nan("")), InputError);
}

TEST(SampleSummary, MatchesHandComputedValues) {
  // x = 4, 1, 3, 2: mean 2.5, Σ(x − m)² = 5, std = √(5/3); sorted 1 2 3 4:
  // p5: h = 3·0.05 = 0.15 → 1.15; p50: h = 1.5 → 2.5; p95: h = 2.85 → 3.85.
  const std::vector<double> x{4, 1, 3, 2};
  const SampleSummary s = summarize_samples(x);
  EXPECT_EQ(s.n, 4u);
  EXPECT_DOUBLE_EQ(s.mean, 2.5);
  EXPECT_DOUBLE_EQ(s.std, std::sqrt(5.0 / 3.0));
  EXPECT_DOUBLE_EQ(s.p5, 1.15);
  EXPECT_DOUBLE_EQ(s.p50, 2.5);
  EXPECT_DOUBLE_EQ(s.p95, 3.85);
  EXPECT_EQ(s.min, 1.0);
  EXPECT_EQ(s.max, 4.0);
  const double half = 3.182446305284263 * std::sqrt(5.0 / 3.0) / 2;  // t(0.975, 3) s/√4
  EXPECT_NEAR(s.ci_low, 2.5 - half, 1e-12);
  EXPECT_NEAR(s.ci_high, 2.5 + half, 1e-12);
  // A wider confidence gives a wider interval.
  const SampleSummary s99 = summarize_samples(x, 0.99);
  EXPECT_LT(s99.ci_low, s.ci_low);
  EXPECT_GT(s99.ci_high, s.ci_high);
}

TEST(SampleSummary, OneSampleHasNoSpreadAndEqualSamplesNoWidth) {
  const std::vector<double> one{7.5};
  const SampleSummary s = summarize_samples(one);
  EXPECT_EQ(s.mean, 7.5);
  EXPECT_EQ(s.p5, 7.5);
  EXPECT_EQ(s.p95, 7.5);
  EXPECT_TRUE(std::isnan(s.std));
  EXPECT_TRUE(std::isnan(s.ci_low));
  const std::vector<double> same(5, 3.0);
  const SampleSummary t = summarize_samples(same);
  EXPECT_EQ(t.std, 0.0);
  EXPECT_EQ(t.ci_low, 3.0);
  EXPECT_EQ(t.ci_high, 3.0);
}

TEST(SampleSummary, ShiftAndScaleCarryThrough) {
  const std::vector<double> x{0.3, -1.2, 2.5, 0.9, 1.1, -0.4, 3.3};
  std::vector<double> y;
  for (double v : x) y.push_back(2 * v + 10);
  const SampleSummary a = summarize_samples(x), b = summarize_samples(y);
  EXPECT_NEAR(b.mean, 2 * a.mean + 10, 1e-12);
  EXPECT_NEAR(b.std, 2 * a.std, 1e-12);
  EXPECT_NEAR(b.p5, 2 * a.p5 + 10, 1e-12);
  EXPECT_NEAR(b.p95, 2 * a.p95 + 10, 1e-12);
  EXPECT_NEAR(b.ci_high - b.ci_low, 2 * (a.ci_high - a.ci_low), 1e-12);
}

TEST(SampleSummary, RejectsEmptyAndNonFiniteSamples) {
  EXPECT_THROW(summarize_samples(std::vector<double>{}), InputError);
  EXPECT_THROW(summarize_samples(std::vector<double>{1, std::nan("")}), InputError);
  EXPECT_THROW(summarize_samples(std::vector<double>{1, INFINITY}), InputError);
  EXPECT_THROW(summarize_samples(std::vector<double>{1, 2}, 1.0), InputError);
}

}  // namespace
}  // namespace raildyn::analysis
