// Wheel flats (raildyn/excitation/wheel_flat.hpp): geometry of the chordal and
// rounded flat, recurrence every 2πR, phase.

#include "raildyn/excitation/wheel_flat.hpp"

#include <gtest/gtest.h>

#include "raildyn/core/error.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>

namespace raildyn {
namespace {

constexpr double kPi = std::numbers::pi;

/// Largest depth over a fine scan of [a, b].
double scan_max(const WheelFlat& f, double a, double b, int n = 200001) {
  double m = 0;
  for (int i = 0; i < n; ++i) m = std::max(m, f.depth(a + (b - a) * i / (n - 1)));
  return m;
}

TEST(WheelFlat, ChordalDepthIsTheSagittaOfTheChord) {
  const double R = 0.44, l = 0.1;
  const double d = chordal_flat_depth(l, R);
  EXPECT_NEAR(d, R - std::sqrt(R * R - l * l / 4), 1e-15);
  // The sagitta is l²/8R to leading order (relative error ≈ l²/(16R²) = 0.3 % here) —
  // twice the l²/16R quoted in SPEC §1.4 / issue 6, which does not describe a chord of length l.
  EXPECT_NEAR(d / (l * l / (8 * R)), 1.0, l * l / (16 * R * R) * 1.01);
  EXPECT_GT(d, 1.9 * l * l / (16 * R));
  EXPECT_NEAR(d, 2.8502e-3, 1e-7);
  // The profile's deepest point (flat centre) is the sagitta.
  const WheelFlat f = WheelFlat::chordal(l, R, 0.0);
  EXPECT_NEAR(scan_max(f, 0, f.extent()), d, 1e-12);
  EXPECT_NEAR(f.depth(0.5 * f.extent()), d, 1e-15);
  EXPECT_NEAR(f.max_depth(), d, 0);
}

TEST(WheelFlat, ChordalProfileIsTheRadialDistanceToTheChord) {
  // Independent geometry: the chord lies at distance R cos α from the centre;
  // a ray at angle θ from the flat's centre meets it at R cos α / cos θ.
  const double R = 0.46, l = 0.08;
  const double alpha = std::asin(l / (2 * R));
  const WheelFlat f = WheelFlat::chordal(l, R, 0.0);
  EXPECT_NEAR(f.extent(), 2 * R * alpha, 1e-15);
  EXPECT_GT(f.extent(), l);
  for (double theta : {-0.99 * alpha, -0.5 * alpha, 0.0, 0.3 * alpha, 0.9 * alpha}) {
    const double s = R * (theta + alpha);
    // Chord point along the ray: p(t) = t (sin θ, cos θ) with t cos θ = R cos α.
    const double t = R * std::cos(alpha) / std::cos(theta);
    EXPECT_NEAR(f.depth(s), R - t, 1e-15) << "theta = " << theta;
  }
  // Near the edges the depth grows linearly with slope tan α ≈ l/2R (the edge kink).
  const double eps = 1e-6;
  EXPECT_NEAR(f.depth(eps) / eps, std::tan(alpha), 1e-5);
  EXPECT_NEAR(f.depth(f.extent() - eps) / eps, std::tan(alpha), 1e-5);
  EXPECT_EQ(f.depth(-eps), 0.0);
  EXPECT_EQ(f.depth(f.extent() + eps), 0.0);
}

TEST(WheelFlat, RoundedFlatIsTheCosineOfLengthAndDepth) {
  const double R = 0.44, l = 0.1, d = 0.9e-3;  // seed 002 §4
  const WheelFlat f = WheelFlat::rounded(l, d, R, 0.0);
  EXPECT_NEAR(f.depth(l / 2), d, 1e-18);
  EXPECT_NEAR(f.depth(l / 4), d / 2, 1e-15);
  EXPECT_NEAR(f.depth(3 * l / 4), d / 2, 1e-15);
  for (double u : {0.013, 0.031, 0.077}) EXPECT_NEAR(f.depth(u), 0.5 * d * (1 - std::cos(2 * kPi * u / l)), 1e-18) << u;
  EXPECT_EQ(f.depth(0.0), 0.0);
  EXPECT_EQ(f.depth(l + 1e-9), 0.0);
  EXPECT_EQ(f.depth(0.5), 0.0);
  EXPECT_NEAR(scan_max(f, 0, 2 * kPi * R), d, 1e-10);  // scan step 14 µm
}

TEST(WheelFlat, RecursEveryRevolutionAtItsPhase) {
  const double R = 0.44, C = 2 * kPi * R, phase = 1.234;
  for (const WheelFlat& f : {WheelFlat::rounded(0.1, 0.9e-3, R, phase), WheelFlat::chordal(0.06, R, phase)}) {
    EXPECT_NEAR(f.circumference(), C, 1e-15);
    for (double u : {0.003, 0.02, 0.05, 0.3, 2.0}) {
      const double r0 = f.depth(phase + u);
      for (int n : {-3, -1, 1, 2, 7, 40})
        EXPECT_NEAR(f.depth(phase + u + n * C), r0, 1e-12) << "u = " << u << ", n = " << n;
    }
    // The leading edge is at s = phase (+ n C): nothing just before, depth just after.
    for (int n : {0, 1, 5}) {
      EXPECT_EQ(f.depth(phase + n * C - 1e-6), 0.0);
      EXPECT_GT(f.depth(phase + n * C + 1e-3), 0.0);
    }
  }
}

TEST(WheelFlat, RejectsImpossibleGeometry) {
  EXPECT_THROW(chordal_flat_depth(0.9, 0.44), raildyn::InputError);  // chord longer than the diameter
  EXPECT_THROW(chordal_flat_depth(0.0, 0.44), raildyn::InputError);
  EXPECT_THROW(WheelFlat::rounded(0.1, 0.0, 0.44, 0), raildyn::InputError);
  EXPECT_THROW(WheelFlat::rounded(3.0, 1e-3, 0.44, 0), raildyn::InputError);  // longer than 2πR
  EXPECT_THROW(WheelFlat::rounded(0.1, 1e-3, -0.44, 0), raildyn::InputError);
  EXPECT_THROW(WheelFlat::chordal(0.1, 0.44, std::nan("")), raildyn::InputError);
}

}  // namespace
}  // namespace raildyn
