// Tests of radiation.hpp: the exact cylinder radiation efficiencies (two
// closed forms against each other and their limits) and the baffled
// rectangular piston (closed-form reduction vs its limits and vs a direct
// quadrature of the Rayleigh double integral).
#include <gtest/gtest.h>

#include "raildyn/core/error.hpp"

#include <cmath>
#include <numbers>

#include "raildyn/analysis/radiation.hpp"

#include "../support/signals.hpp"

namespace raildyn::analysis {
namespace {

using raildyn::testing::message_of;
constexpr double kPi = std::numbers::pi;

TEST(CylinderRadiation, WronskianFormEqualsImpedanceForm) {
  for (int n = 0; n <= 3; ++n)
    for (double ka : {0.05, 0.3, 1.0, 2.405, 3.8317, 7.0, 25.0}) {
      const double impedance = std::real(std::complex<double>(0, 1) * hankel1(n, ka) / hankel1_derivative(n, ka));
      EXPECT_NEAR(cylinder_radiation_efficiency(n, ka), impedance, 1e-10 * std::max(1.0, impedance))
          << "n=" << n << " ka=" << ka;
    }
}

TEST(CylinderRadiation, LowAndHighFrequencyLimits) {
  EXPECT_NEAR(cylinder_radiation_efficiency(0, 1e-3) / (kPi / 2 * 1e-3), 1.0, 1e-4);
  EXPECT_NEAR(cylinder_radiation_efficiency(1, 1e-2) / (kPi / 2 * 1e-6), 1.0, 1e-3);
  for (int n = 0; n <= 2; ++n) EXPECT_NEAR(cylinder_radiation_efficiency(n, 200.0), 1.0, 2e-4) << n;
}

TEST(CylinderRadiation, EquivalentCylinderUsesThePerimeterRadius) {
  const double P = 0.6, f = 1000;
  const double ka = 2 * kPi * f / Air{}.speed_of_sound * P / (2 * kPi);
  EXPECT_DOUBLE_EQ(equivalent_cylinder_radiation_efficiency(f, P), cylinder_radiation_efficiency(1, ka));
  EXPECT_NE(message_of([] { equivalent_cylinder_radiation_efficiency(100, -1); }).find("perimeter"), std::string::npos);
}

/// σ by direct tensor Gauss quadrature of (k/(2πS)) ∫∫ sin(kR)/R dS dS'
/// (sin(kR)/R is smooth, so this converges without singular treatment).
double piston_direct(double a, double b, double k, int n) {
  static constexpr double x[4] = {-0.8611363115940526, -0.3399810435848563, 0.3399810435848563, 0.8611363115940526};
  static constexpr double w[4] = {0.3478548451374538, 0.6521451548625461, 0.6521451548625461, 0.3478548451374538};
  std::vector<double> pa, wa, pb, wb;
  for (int p = 0; p < n; ++p)
    for (int i = 0; i < 4; ++i) {
      pa.push_back(a * (p + 0.5 * (1 + x[i])) / n), wa.push_back(w[i] * 0.5 * a / n);
      pb.push_back(b * (p + 0.5 * (1 + x[i])) / n), wb.push_back(w[i] * 0.5 * b / n);
    }
  double s = 0;
  for (std::size_t i = 0; i < pa.size(); ++i)
    for (std::size_t j = 0; j < pb.size(); ++j)
      for (std::size_t m = 0; m < pa.size(); ++m)
        for (std::size_t l = 0; l < pb.size(); ++l) {
          const double R = std::hypot(pa[i] - pa[m], pb[j] - pb[l]);
          s += wa[i] * wb[j] * wa[m] * wb[l] * (R > 0 ? std::sin(k * R) / R : k);
        }
  return k / (2 * kPi * a * b) * s;
}

TEST(RectangularPiston, LowFrequencyLimitIsK2SOver2Pi) {
  const double a = 2.6, b = 0.25, k = 0.01;  // a sleeper at very low frequency
  EXPECT_NEAR(rectangular_piston_radiation_efficiency(a, b, k) / (k * k * a * b / (2 * kPi)), 1.0, 1e-4);
}

TEST(RectangularPiston, TendsToOneAtHighFrequency) {
  EXPECT_NEAR(rectangular_piston_radiation_efficiency(1.0, 1.0, 400.0), 1.0, 0.01);
  EXPECT_NEAR(rectangular_piston_radiation_efficiency(2.6, 0.25, 800.0), 1.0, 0.01);
}

TEST(RectangularPiston, AgreesWithDirectRayleighQuadrature) {
  for (double k : {1.0, 5.0, 12.0, 30.0}) {
    const double a = 0.6, b = 0.25;
    EXPECT_NEAR(rectangular_piston_radiation_efficiency(a, b, k), piston_direct(a, b, k, 6), 2e-4) << "k=" << k;
  }
}

TEST(RectangularPiston, IsSymmetricInItsSides) {
  EXPECT_NEAR(rectangular_piston_radiation_efficiency(0.3, 1.7, 9.0),
              rectangular_piston_radiation_efficiency(1.7, 0.3, 9.0), 1e-12);
}

TEST(CircularPiston, LimitsAndRectangleOfEqualAreaAtLowFrequency) {
  EXPECT_NEAR(circular_piston_radiation_efficiency(0.4, 0.01) / (0.5 * 0.004 * 0.004), 1.0, 1e-5);
  EXPECT_NEAR(circular_piston_radiation_efficiency(0.4, 0.5) / (0.5 * 0.2 * 0.2), 1.0, 0.01);
  EXPECT_NEAR(circular_piston_radiation_efficiency(0.4, 500.0), 1.0, 1e-3);
  // Below ka ≈ 0.3 every baffled piston radiates as k²S/(2π): a square of the same area agrees.
  const double a = 0.4, k = 0.5, side = std::sqrt(kPi) * a;
  EXPECT_NEAR(circular_piston_radiation_efficiency(a, k) / rectangular_piston_radiation_efficiency(side, side, k), 1.0,
              0.01);
}

}  // namespace
}  // namespace raildyn::analysis
