#include "raildyn/contact/hertz.hpp"

#include <gtest/gtest.h>

#include "raildyn/core/error.hpp"

#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <iomanip>
#include <iostream>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>

namespace raildyn {
namespace {

constexpr double pi = std::numbers::pi;
const ElasticMaterial steel{210e9, 0.3};

double rel_err(double value, double reference) { return std::abs(value - reference) / std::abs(reference); }

/// Nielsen (2008) / DIFF seed 002: wheel rolling radius 0.44 m, cylindrical
/// tread, straight rail with a 0.3 m head radius.
HertzGeometry seed002_geometry() {
  HertzGeometry g;
  g.wheel_curvature_x = 1.0 / 0.44;
  g.wheel_curvature_y = 0.0;
  g.rail_curvature_x = 0.0;
  g.rail_curvature_y = 1.0 / 0.3;
  return g;
}

/// Sum of the squared "Johnson residuals" for a returned ellipse: the three
/// relations A' = p0 b (K−E)/(E* a² e²), B' = p0 b ((a/b)²E − K)/(E* a² e²),
/// δ = p0 b K/E*, evaluated with std::comp_ellint_1/2 (independent of the
/// Carlson integrals used inside the library).
struct JohnsonResiduals {
  double small_curvature, large_curvature, approach;
};

JohnsonResiduals johnson_residuals(const HertzEllipse& el, double A, double B, double e_star, double force) {
  const double a = el.a, b = el.b;
  const double e2 = 1.0 - (b * b) / (a * a);
  const double e = std::sqrt(e2);
  const double K = std::comp_ellint_1(e);
  const double E = std::comp_ellint_2(e);
  const double p0 = 3.0 * force / (2.0 * pi * a * b);
  const double a_small = el.major_axis_along_x ? A : B;
  const double b_large = el.major_axis_along_x ? B : A;
  const double a_pred = p0 * b * (K - E) / (e_star * a * a * e2);
  const double b_pred = p0 * b * ((a * a) / (b * b) * E - K) / (e_star * a * a * e2);
  const double d_pred = p0 * b * K / e_star;
  return {rel_err(a_pred, a_small), rel_err(b_pred, b_large), rel_err(d_pred, el.delta)};
}

/// Normal surface displacement u1 + u2 at (x0, y0) inside the contact produced
/// by the Hertz pressure p = p0 sqrt(1 − x²/ax² − y²/by²), by integrating the
/// Boussinesq point-load solution u = p dA / (π E* r) in polar coordinates
/// centred on (x0, y0). The radial integral is done in closed form, the angular
/// one by the (spectrally accurate, periodic) trapezoidal rule.
double boussinesq_displacement(double ax, double by, double p0, double e_star, double x0, double y0) {
  const int n = 4096;
  const double alpha = 1.0 - x0 * x0 / (ax * ax) - y0 * y0 / (by * by);
  double sum = 0.0;
  for (int i = 0; i < n; ++i) {
    const double th = 2.0 * pi * i / n;
    const double c = std::cos(th), s = std::sin(th);
    const double beta = x0 * c / (ax * ax) + y0 * s / (by * by);
    const double gamma = c * c / (ax * ax) + s * s / (by * by);
    // ∫_0^{ρ+} sqrt(alpha − 2 beta ρ − gamma ρ²) dρ
    const double c0 = -beta / gamma;
    const double r2 = alpha / gamma + c0 * c0;
    const double r = std::sqrt(r2);
    const double radial =
        std::sqrt(gamma) * (r2 * pi / 4.0 + 0.5 * c0 * std::sqrt(r2 - c0 * c0) + 0.5 * r2 * std::asin(c0 / r));
    sum += radial;
  }
  return p0 / (pi * e_star) * sum * (2.0 * pi / n);
}

// ---------------------------------------------------------------------------
// Hertz constant from geometry
// ---------------------------------------------------------------------------

TEST(HertzCoefficient, Seed002NielsenWheelOnRailGivesAbout9p3e10) {
  const double c_h = hertz_coefficient(seed002_geometry(), steel, steel);
  std::cout << "[ seed 002 ] C_H = " << std::setprecision(10) << c_h << " N/m^1.5\n";
  RecordProperty("C_H", std::to_string(c_h));
  EXPECT_NEAR(c_h, 9.3e10, 0.02 * 9.3e10);
}

TEST(HertzCoefficient, Seed002MajorAxisAlongRollingDirection) {
  // A = 1/(2·0.44) < B = 1/(2·0.3): the smaller relative curvature is along x.
  const HertzEllipse el = hertz_ellipse(seed002_geometry(), steel, steel, 100e3);
  EXPECT_TRUE(el.major_axis_along_x);
  EXPECT_GT(el.a, el.b);
  // Typical wheel–rail patch at 100 kN: semi-axes of several millimetres.
  EXPECT_GT(el.a, 5e-3);
  EXPECT_LT(el.a, 10e-3);
  EXPECT_GT(el.b, 3e-3);
}

TEST(HertzCoefficient, SphereOnFlatMatchesClosedForm) {
  const double R = 0.5;
  const ElasticMaterial wheel{210e9, 0.3};
  const ElasticMaterial rail{180e9, 0.27};
  const double e_star = hertz_contact_modulus(wheel, rail);
  EXPECT_NEAR(e_star, 1.0 / ((1 - 0.09) / 210e9 + (1 - 0.27 * 0.27) / 180e9), 1e-6);

  HertzGeometry sphere_on_wheel;
  sphere_on_wheel.wheel_curvature_x = 1.0 / R;
  sphere_on_wheel.wheel_curvature_y = 1.0 / R;
  HertzGeometry sphere_on_rail;
  sphere_on_rail.rail_curvature_x = 1.0 / R;
  sphere_on_rail.rail_curvature_y = 1.0 / R;

  const double expected = 4.0 / 3.0 * e_star * std::sqrt(R);
  EXPECT_LT(rel_err(hertz_coefficient(sphere_on_wheel, wheel, rail), expected), 1e-9);
  EXPECT_LT(rel_err(hertz_coefficient(sphere_on_rail, wheel, rail), expected), 1e-9);

  // Approach and radius: δ = (9P²/(16E*²R))^{1/3}, a = b = (3PR/(4E*))^{1/3}.
  const double P = 50e3;
  const HertzEllipse el = hertz_ellipse(sphere_on_wheel, wheel, rail, P);
  EXPECT_LT(rel_err(el.delta, std::cbrt(9.0 * P * P / (16.0 * e_star * e_star * R))), 1e-9);
  EXPECT_LT(rel_err(el.a, std::cbrt(3.0 * P * R / (4.0 * e_star))), 1e-9);
  EXPECT_DOUBLE_EQ(el.a, el.b);
  EXPECT_TRUE(el.major_axis_along_x);
}

TEST(HertzCoefficient, NearlyCircularContactIsContinuousWithCircular) {
  const double R = 0.46;
  const double e_star = hertz_contact_modulus(steel, steel);
  for (const double eps : {1e-6, 1e-9, 1e-12}) {
    HertzGeometry g;
    g.wheel_curvature_x = 1.0 / R;
    g.wheel_curvature_y = (1.0 + eps) / R;  // B/A = 1 + eps
    const double c_h = hertz_coefficient(g, steel, steel);
    EXPECT_LT(rel_err(c_h, 4.0 / 3.0 * e_star * std::sqrt(R)), 1e-5) << "eps = " << eps;
    const HertzEllipse el = hertz_ellipse(g, steel, steel, 1e4);
    EXPECT_TRUE(el.major_axis_along_x);
    EXPECT_LE(el.b, el.a);
    EXPECT_LT(rel_err(el.b, el.a), 1e-3) << "eps = " << eps;
  }
}

TEST(HertzCoefficient, CrossedEqualCylindersGiveCircularContact) {
  const double R = 0.3;
  HertzGeometry g;
  g.wheel_curvature_x = 1.0 / R;  // wheel: cylinder with axis along y
  g.rail_curvature_y = 1.0 / R;   // rail: cylinder with axis along x
  const double e_star = hertz_contact_modulus(steel, steel);
  EXPECT_LT(rel_err(hertz_coefficient(g, steel, steel), 4.0 / 3.0 * e_star * std::sqrt(R)), 1e-9);
  const HertzEllipse el = hertz_ellipse(g, steel, steel, 1e5);
  EXPECT_DOUBLE_EQ(el.a, el.b);
}

TEST(HertzEllipse, SatisfiesJohnsonRelationsForStronglyEllipticalContacts) {
  const double e_star = hertz_contact_modulus(steel, steel);
  const double P = 80e3;
  for (const double ratio : {1.5, 3.0, 10.0, 50.0, 300.0}) {
    for (const bool long_in_x : {true, false}) {
      HertzGeometry g;
      const double small = 1.0 / 0.9;  // 2A' [1/m]
      if (long_in_x) {
        g.wheel_curvature_x = small;
        g.rail_curvature_y = small * ratio;
      } else {
        g.wheel_curvature_y = small;
        g.rail_curvature_x = small * ratio;
      }
      const double A = 0.5 * (g.wheel_curvature_x + g.rail_curvature_x);
      const double B = 0.5 * (g.wheel_curvature_y + g.rail_curvature_y);
      const HertzEllipse el = hertz_ellipse(g, steel, steel, P);
      EXPECT_EQ(el.major_axis_along_x, long_in_x) << "ratio " << ratio;
      EXPECT_GT(el.a, el.b);
      const JohnsonResiduals r = johnson_residuals(el, A, B, e_star, P);
      EXPECT_LT(r.small_curvature, 1e-10) << "ratio " << ratio;
      EXPECT_LT(r.large_curvature, 1e-10) << "ratio " << ratio;
      EXPECT_LT(r.approach, 1e-10) << "ratio " << ratio;
    }
  }
}

TEST(HertzEllipse, SwappingAxesSwapsOrientationOnly) {
  HertzGeometry g = seed002_geometry();
  HertzGeometry swapped;
  swapped.wheel_curvature_y = g.wheel_curvature_x;
  swapped.wheel_curvature_x = g.wheel_curvature_y;
  swapped.rail_curvature_y = g.rail_curvature_x;
  swapped.rail_curvature_x = g.rail_curvature_y;
  const HertzEllipse e1 = hertz_ellipse(g, steel, steel, 1e5);
  const HertzEllipse e2 = hertz_ellipse(swapped, steel, steel, 1e5);
  EXPECT_TRUE(e1.major_axis_along_x);
  EXPECT_FALSE(e2.major_axis_along_x);
  EXPECT_DOUBLE_EQ(e1.a, e2.a);
  EXPECT_DOUBLE_EQ(e1.b, e2.b);
  EXPECT_DOUBLE_EQ(e1.delta, e2.delta);
}

TEST(HertzEllipse, BoussinesqDisplacementOfHertzPressureMatchesGapInsideContact) {
  // Independent of elliptic integrals: integrate the Boussinesq point-load
  // solution over the Hertz pressure of the returned ellipse and check that
  // the total surface displacement closes the gap, u(x, y) = δ − A x² − B y².
  const double e_star = hertz_contact_modulus(steel, steel);
  const double P = 100e3;
  for (const double ratio : {1.0, 1.47, 4.0, 25.0}) {
    for (const bool long_in_x : {true, false}) {
      HertzGeometry g;
      const double small = 1.0 / 0.44;
      if (long_in_x) {
        g.wheel_curvature_x = small;
        g.rail_curvature_y = small * ratio;
      } else {
        g.wheel_curvature_y = small;
        g.rail_curvature_x = small * ratio;
      }
      const double A = 0.5 * (g.wheel_curvature_x + g.rail_curvature_x);
      const double B = 0.5 * (g.wheel_curvature_y + g.rail_curvature_y);
      const HertzEllipse el = hertz_ellipse(g, steel, steel, P);
      const double ax = el.major_axis_along_x ? el.a : el.b;
      const double by = el.major_axis_along_x ? el.b : el.a;
      const double p0 = 3.0 * P / (2.0 * pi * el.a * el.b);
      const double pts[][2] = {{0.0, 0.0}, {0.5, 0.0}, {0.0, 0.6}, {-0.3, 0.4}, {0.7, -0.5}};
      for (const auto& pt : pts) {
        const double x = pt[0] * ax, y = pt[1] * by;
        const double u = boussinesq_displacement(ax, by, p0, e_star, x, y);
        EXPECT_NEAR(u, el.delta - A * x * x - B * y * y, 1e-9 * el.delta)
            << "ratio " << ratio << " long_in_x " << long_in_x << " at (" << pt[0] << ", " << pt[1] << ")";
      }
    }
  }
}

TEST(HertzEllipse, AxisRatioAgreesWithHamrockBreweApproximation) {
  // Brewe & Hamrock (1977): a/b ≈ 1.0339 (B'/A')^0.636, K ≈ 1.5277 + 0.6023 ln(B'/A'),
  // E ≈ 1.0003 + 0.5968 A'/B'; stated accurate to a few per cent.
  for (const double ratio : {2.0, 5.0, 10.0, 30.0}) {
    HertzGeometry g;
    g.wheel_curvature_x = 1.0;
    g.rail_curvature_y = ratio;
    const HertzEllipse el = hertz_ellipse(g, steel, steel, 1e5);
    const double e = std::sqrt(1.0 - el.b * el.b / (el.a * el.a));
    EXPECT_LT(rel_err(el.a / el.b, 1.0339 * std::pow(ratio, 0.636)), 0.03) << "ratio " << ratio;
    EXPECT_LT(rel_err(std::comp_ellint_1(e), 1.5277 + 0.6023 * std::log(ratio)), 0.03) << "ratio " << ratio;
    EXPECT_LT(rel_err(std::comp_ellint_2(e), 1.0003 + 0.5968 / ratio), 0.03) << "ratio " << ratio;
  }
}

TEST(HertzEllipse, ZeroForceGivesPointContact) {
  const HertzEllipse el = hertz_ellipse(seed002_geometry(), steel, steel, 0.0);
  EXPECT_EQ(el.a, 0.0);
  EXPECT_EQ(el.b, 0.0);
  EXPECT_EQ(el.delta, 0.0);
}

TEST(HertzEllipse, SemiAxesScaleWithCubeRootOfForce) {
  const HertzEllipse e1 = hertz_ellipse(seed002_geometry(), steel, steel, 1e4);
  const HertzEllipse e8 = hertz_ellipse(seed002_geometry(), steel, steel, 8e4);
  EXPECT_NEAR(e8.a / e1.a, 2.0, 1e-12);
  EXPECT_NEAR(e8.b / e1.b, 2.0, 1e-12);
  EXPECT_NEAR(e8.delta / e1.delta, 4.0, 1e-12);
}

TEST(HertzCoefficient, IndependentOfForceUsed) {
  const double c_h = hertz_coefficient(seed002_geometry(), steel, steel);
  for (const double P : {1e-3, 1.0, 1e3, 1e5, 1e7}) {
    const HertzEllipse el = hertz_ellipse(seed002_geometry(), steel, steel, P);
    EXPECT_LT(rel_err(P / std::pow(el.delta, 1.5), c_h), 1e-12) << "P = " << P;
  }
}

// ---------------------------------------------------------------------------
// One-sided spring law
// ---------------------------------------------------------------------------

TEST(HertzForceLaw, CompressionInvertsForce) {
  const double c_h = 9.3e10;
  for (const double P : {0.0, 1.0, 5e3, 1e5, 3e5}) {
    const double delta = hertz_compression(c_h, P);
    EXPECT_NEAR(hertz_force(c_h, delta).force, P, 1e-12 * std::max(P, 1.0)) << "P = " << P;
  }
  EXPECT_NEAR(hertz_compression(c_h, 1e5), std::pow(1e5 / c_h, 2.0 / 3.0), 1e-18);
  // ~0.1 mm static compression at 100 kN.
  EXPECT_NEAR(hertz_compression(c_h, 1e5), 1.0496e-4, 1e-8);
}

TEST(HertzForceLaw, ZeroAndNegativeCompressionGiveExactlyZeroForceAndStiffness) {
  const double c_h = 9.3e10;
  for (const double d : {0.0, -0.0, -1e-12, -1e-4, -1.0, -1e300, -std::numeric_limits<double>::infinity()}) {
    const HertzForce f = hertz_force(c_h, d);
    EXPECT_EQ(f.force, 0.0) << "delta = " << d;
    EXPECT_EQ(f.stiffness, 0.0) << "delta = " << d;
    EXPECT_FALSE(std::isnan(f.force));
    EXPECT_FALSE(std::isnan(f.stiffness));
  }
}

TEST(HertzForceLaw, NeverTensileAndMonotone) {
  const double c_h = 9.3e10;
  double previous = 0.0;
  for (double d = -1e-4; d <= 2e-4; d += 1e-6) {
    const HertzForce f = hertz_force(c_h, d);
    EXPECT_GE(f.force, 0.0);
    EXPECT_GE(f.force, previous);
    previous = f.force;
  }
}

TEST(HertzForceLaw, ForceValueAtKnownCompression) {
  const HertzForce f = hertz_force(9.3e10, 1e-4);  // C_H δ^1.5 = 9.3e10 · 1e-6
  EXPECT_NEAR(f.force, 9.3e4, 1e-6);
  EXPECT_NEAR(f.stiffness, 1.5 * 9.3e10 * 1e-2, 1e-3);
}

TEST(HertzForceLaw, StiffnessEqualsCentralFiniteDifferenceOfForce) {
  const double c_h = 9.3e10;
  for (const double d : {1e-6, 2e-5, 1e-4, 3e-4}) {
    const double h = 1e-4 * d;
    const double fd = (hertz_force(c_h, d + h).force - hertz_force(c_h, d - h).force) / (2.0 * h);
    EXPECT_LT(rel_err(hertz_force(c_h, d).stiffness, fd), 1e-6) << "delta = " << d;
  }
}

TEST(HertzForceLaw, NanCompressionIsNotMaskedAsLossOfContact) {
  const HertzForce f = hertz_force(9.3e10, std::numeric_limits<double>::quiet_NaN());
  EXPECT_TRUE(std::isnan(f.force));
}

TEST(HertzForceLaw, LinearStiffnessIsTangentAtPreload) {
  const double c_h = 9.3e10;
  for (const double p0 : {0.0, 1e4, 1e5, 2.5e5}) {
    const double k_lin = hertz_linear_stiffness(c_h, p0);
    EXPECT_NEAR(k_lin, 1.5 * std::pow(c_h, 2.0 / 3.0) * std::cbrt(p0), 1e-9 * std::max(k_lin, 1.0));
    EXPECT_NEAR(k_lin, hertz_force(c_h, hertz_compression(c_h, p0)).stiffness, 1e-9 * std::max(k_lin, 1.0));
  }
  // Typical value: ~1.4 GN/m at a 100 kN static wheel load.
  EXPECT_NEAR(hertz_linear_stiffness(c_h, 1e5), 1.42917e9, 1e5);
}

// ---------------------------------------------------------------------------
// Invalid input
// ---------------------------------------------------------------------------

TEST(HertzInvalidInput, LineContactThrows) {
  HertzGeometry g;  // cylinder on a flat: B = 0
  g.wheel_curvature_x = 1.0 / 0.44;
  EXPECT_THROW(hertz_coefficient(g, steel, steel), raildyn::InputError);
  HertzGeometry h;  // A = 0
  h.rail_curvature_y = 1.0 / 0.3;
  EXPECT_THROW(hertz_coefficient(h, steel, steel), raildyn::InputError);
  EXPECT_THROW(hertz_ellipse(h, steel, steel, 1e5), raildyn::InputError);
}

TEST(HertzInvalidInput, NonConvexContactThrowsWithMessage) {
  HertzGeometry g = seed002_geometry();
  g.wheel_curvature_y = -1.0 / 0.2;  // concave tread more conformal than the rail head: B < 0
  try {
    hertz_coefficient(g, steel, steel);
    FAIL() << "expected raildyn::InputError";
  } catch (const raildyn::InputError& ex) {
    EXPECT_NE(std::string(ex.what()).find("B = "), std::string::npos) << ex.what();
  }
  // A concave tread that stays less curved than the rail head is still convex overall.
  g.wheel_curvature_y = -1.0 / 0.5;
  EXPECT_GT(hertz_coefficient(g, steel, steel), 0.0);
}

TEST(HertzInvalidInput, InvalidMaterialThrows) {
  const HertzGeometry g = seed002_geometry();
  EXPECT_THROW(hertz_coefficient(g, ElasticMaterial{0.0, 0.3}, steel), raildyn::InputError);
  EXPECT_THROW(hertz_coefficient(g, steel, ElasticMaterial{-210e9, 0.3}), raildyn::InputError);
  EXPECT_THROW(hertz_coefficient(g, ElasticMaterial{210e9, 0.5}, steel), raildyn::InputError);
  EXPECT_THROW(hertz_coefficient(g, steel, ElasticMaterial{210e9, -1.0}), raildyn::InputError);
  EXPECT_THROW(hertz_coefficient(g, steel, ElasticMaterial{std::nan(""), 0.3}), raildyn::InputError);
  EXPECT_THROW(hertz_contact_modulus(steel, ElasticMaterial{210e9, 0.6}), raildyn::InputError);
}

TEST(HertzInvalidInput, NegativeForceOrNonPositiveConstantThrows) {
  EXPECT_THROW(hertz_compression(9.3e10, -1.0), raildyn::InputError);
  EXPECT_THROW(hertz_compression(0.0, 1.0), raildyn::InputError);
  EXPECT_THROW(hertz_linear_stiffness(9.3e10, -1.0), raildyn::InputError);
  EXPECT_THROW(hertz_linear_stiffness(-9.3e10, 1e5), raildyn::InputError);
  EXPECT_THROW(hertz_ellipse(seed002_geometry(), steel, steel, -1.0), raildyn::InputError);
}

}  // namespace
}  // namespace raildyn
