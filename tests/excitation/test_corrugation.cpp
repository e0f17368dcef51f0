// Corrugation (raildyn/excitation/corrugation.hpp): peak amplitude, extent,
// taper and the closed-form integral used by the contact filter.

#include "raildyn/excitation/corrugation.hpp"

#include <gtest/gtest.h>

#include "raildyn/core/error.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>

namespace raildyn {
namespace {

constexpr double kPi = std::numbers::pi;

/// Composite 3-point Gauss–Legendre rule with n panels (never evaluates f at
/// the panel ends, so a jump at a or b does not matter).
template <class F>
double gauss3(F f, double a, double b, int n) {
  const double h = (b - a) / n, g = std::sqrt(0.6) / 2;
  double s = 0;
  for (int i = 0; i < n; ++i) {
    const double m = a + (i + 0.5) * h;
    s += (5 * f(m - g * h) + 8 * f(m) + 5 * f(m + g * h)) / 18;
  }
  return s * h;
}

TEST(Corrugation, AmplitudeIsThePeakValue) {
  const double a = 10e-6, lambda = 0.05;
  const Corrugation c(lambda, a, 10.0, 12.0);
  double hi = -1, lo = 1;
  for (int i = 0; i <= 200000; ++i) {
    const double r = c.depth(10.0 + 2.0 * i / 200000);
    hi = std::max(hi, r);
    lo = std::min(lo, r);
  }
  EXPECT_NEAR(hi, a, 1e-12 * a + 1e-15);
  EXPECT_NEAR(lo, -a, 1e-12 * a + 1e-15);
  EXPECT_NEAR(hi - lo, 2 * a, 1e-9 * a);  // peak-to-peak = 2a
  EXPECT_NEAR(c.depth(10.0 + lambda / 4), a, 1e-18);
  EXPECT_NEAR(c.depth(10.0 + 0.37), a * std::sin(2 * kPi * 0.37 / lambda), 1e-18);
  EXPECT_EQ(c.depth(9.999), 0.0);
  EXPECT_EQ(c.depth(12.001), 0.0);
}

TEST(Corrugation, TaperRampsTheAmplitude) {
  const double a = 1e-5, lambda = 0.04, T = 0.2;
  const Corrugation c(lambda, a, 5.0, 6.0, T);
  // Window ½(1 − cos(π u/T)): ½ at u = T/2, 1 from T to L − T.
  const double u = T / 2;
  EXPECT_NEAR(c.depth(5.0 + u), 0.5 * a * std::sin(2 * kPi * u / lambda), 1e-18);
  EXPECT_NEAR(c.depth(5.37), a * std::sin(2 * kPi * 0.37 / lambda), 1e-18);
  EXPECT_EQ(c.depth(5.0), 0.0);
  EXPECT_NEAR(c.depth(6.0), 0.0, 1e-20);
  EXPECT_NEAR(c.depth(6.0 - 0.01), 0.5 * (1 - std::cos(kPi * 0.01 / T)) * a * std::sin(2 * kPi * 0.99 / lambda), 1e-18);
  EXPECT_THROW(Corrugation(lambda, a, 5.0, 6.0, 0.6), raildyn::InputError);
  EXPECT_THROW(Corrugation(lambda, -a, 5.0, 6.0), raildyn::InputError);
  EXPECT_THROW(Corrugation(lambda, a, 6.0, 5.0), raildyn::InputError);
}

TEST(Corrugation, IntegralMatchesQuadrature) {
  const double a = 1e-5;
  for (double T : {0.0, 0.05, 0.12}) {
    // λ = 2T makes k = π/T (the degenerate term of the ramp).
    for (double lambda : {0.04, 0.063, 0.1, 0.24}) {
      const Corrugation c(lambda, a, 1.0, 1.5, T);
      for (auto [x0, x1] : {std::pair{0.9, 1.7}, std::pair{1.01, 1.03}, std::pair{1.2, 1.49}, std::pair{1.45, 1.6}}) {
        const double exact = c.integral(x0, x1);
        // Gauss on each smooth piece (split at the ends and at the ends of the tapers).
        double num = 0, p = x0;
        for (double q : {1.0, 1.0 + T, 1.5 - T, 1.5, x1}) {
          q = std::min(std::max(q, x0), x1);
          if (q > p) num += gauss3([&](double x) { return c.depth(x); }, p, q, 2000);
          p = std::max(p, q);
        }
        EXPECT_NEAR(exact, num, 1e-9 * a * (x1 - x0) + 1e-16)
            << "T " << T << " λ " << lambda << " [" << x0 << ", " << x1 << "]";
      }
    }
  }
}

}  // namespace
}  // namespace raildyn
