// The wheel's geometric contact filter on a rigid rail profile
// (excitation/wheel_envelope.hpp, docs/theory.md §3.11).
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <numbers>
#include <vector>

#include "raildyn/core/error.hpp"
#include "raildyn/excitation/wheel_envelope.hpp"

namespace raildyn {
namespace {

constexpr double kRadius = 0.46;  // [m], seed 000's wheel

/// A gap of width g from x0 with level edges (1 m deep inside: no rail).
class Gap final : public Irregularity {
 public:
  Gap(double start, double width) : start_(start), width_(width) {}
  double depth(double x) const override { return x > start_ && x < start_ + width_ ? 1.0 : 0.0; }
  std::string describe() const override { return "gap"; }

 private:
  double start_, width_;
};

class Flat final : public Irregularity {
 public:
  double depth(double) const override { return 0; }
  std::string describe() const override { return "flat"; }
};

TEST(WheelEnvelope, FlatRailStaysFlat) {
  const WheelEnvelope w(std::make_shared<Flat>(), kRadius, 0.02, 1e-4);
  for (double x : {0.0, 1.2345, -3.0}) {
    EXPECT_EQ(w.depth(x), 0.0);
    EXPECT_EQ(w.contact(x).point, x);
  }
}

/// A ramp r = a + b s (depth growing with s: the surface descends to +x).
class Ramp final : public Irregularity {
 public:
  Ramp(double a, double b) : a_(a), b_(b) {}
  double depth(double s) const override { return a_ + b_ * s; }
  std::string describe() const override { return "ramp"; }

 private:
  double a_, b_;
};

TEST(WheelEnvelope, OnASlopeTheWheelTouchesUphillAndRidesHigher) {
  // The centre is R from the line along its normal: r_w = r(x) − R(√(1 + b²) − 1),
  // contact at s* = x − R b/√(1 + b²). b = 7.85e-3 is the steepest slope of the
  // flagship dip (πA/L): s* is 3.6 mm uphill, r_w 14 µm less than r.
  for (double b : {7.85e-3, -0.02}) {
    auto ramp = std::make_shared<Ramp>(1e-4, b);
    const WheelEnvelope w(ramp, kRadius, 0.02, 1e-5);
    const double x = 0.3;
    const double q = std::sqrt(1 + b * b);
    const WheelEnvelope::Contact c = w.contact(x);
    EXPECT_NEAR(c.depth, ramp->depth(x) - kRadius * (q - 1), 1e-12) << b;
    EXPECT_NEAR(c.point, x - kRadius * b / q, 1e-7) << b;
  }
}

TEST(WheelEnvelope, ReachesTheBottomOfADipWhoseCurvatureIsBelowTheWheels) {
  // The flagship dip, 0.1 mm × 40 mm: at its bottom r'' = 2π²A/L² = 1.23 /m
  // < 1/R, so the wheel reaches it: r_w = A exactly, contact at the bottom.
  // Everywhere r_w ≤ r (the envelope never cuts into the rail).
  auto dip = std::make_shared<CosineDip>(0.1e-3, 0.04, 29.88);
  const WheelEnvelope w(dip, kRadius, 0.02, 1e-4);
  EXPECT_EQ(w.depth(29.9), dip->depth(29.9));
  EXPECT_EQ(w.contact(29.9).point, 29.9);
  for (double x = 29.85; x <= 29.95; x += 0.0007) EXPECT_LE(w.depth(x), dip->depth(x) + 1e-18) << x;
}

TEST(WheelEnvelope, BridgesAGapOnTheNearerEdge) {
  // r_w = R − √(R² − d²), d the distance to the nearer edge; g²/(8R) = 9.78 µm
  // at the middle of the seed's 6 mm gap.
  const double g = 0.006, x0 = 10.0;
  const WheelEnvelope w(std::make_shared<Gap>(x0, g), kRadius, 0.01, 1e-6);
  for (double x = x0 + 1e-4; x < x0 + g; x += 2.3e-4) {
    const double d = std::min(x - x0, x0 + g - x);
    const double exact = kRadius - std::sqrt(kRadius * kRadius - d * d);
    const WheelEnvelope::Contact c = w.contact(x);
    EXPECT_NEAR(c.depth, exact, 2e-3 * exact + 1e-11) << x;
    EXPECT_NEAR(c.point, x - d < x0 + 1e-12 ? x0 : x0 + g, 1.1e-6) << x;
  }
  EXPECT_NEAR(w.depth(x0 + g / 2), g * g / (8 * kRadius), 0.01 * g * g / (8 * kRadius));
  EXPECT_NEAR(g * g / (8 * kRadius), 9.78e-6, 0.01e-6);
  EXPECT_EQ(w.depth(x0 - 1e-3), 0.0) << "outside the gap the wheel is on the rail";
}

TEST(WheelEnvelope, PiecesAreTheContactOnEachRailEndOfAGap) {
  // The two rail ends of a gap in the window are two pieces: on each the wheel
  // rests on the edge, d from the centre, R − √(R² − d²) high; the lower of
  // the two is contact(x) exactly. Without a gap in the window, one piece,
  // contact(x) itself (the deformed-rail choice is then the rigid filter's).
  const double g = 0.006, x0 = 10.0, h = 1e-5;
  const RailSurface::Gap gap{x0, x0 + g};
  const WheelEnvelope w(std::make_shared<Gap>(x0, g), kRadius, 0.01, h, {gap});
  auto lift = [](double d) { return kRadius - std::sqrt(kRadius * kRadius - d * d); };
  for (double x = x0 - 3e-3; x < x0 + g + 3e-3; x += 4.7e-4) {
    const std::vector<WheelEnvelope::Contact> p = w.pieces(x);
    const WheelEnvelope::Contact c = w.contact(x);
    ASSERT_EQ(p.size(), 2u) << x;
    EXPECT_LE(p[0].point, x0) << x;
    EXPECT_GE(p[1].point, x0 + g) << x;
    if (x > x0) {  // on the left edge
      EXPECT_NEAR(p[0].point, x0, 1.01 * h) << x;
    }
    if (x < x0 + g) {
      EXPECT_NEAR(p[1].point, x0 + g, 1.01 * h) << x;
    }
    if (x > x0) {
      EXPECT_NEAR(p[0].depth, lift(x - x0), 2 * h * (x - x0) / kRadius + 1e-12) << x;
    }
    if (x < x0 + g) {
      EXPECT_NEAR(p[1].depth, lift(x0 + g - x), 2 * h * (x0 + g - x) / kRadius + 1e-12) << x;
    }
    const WheelEnvelope::Contact& lower = p[0].depth <= p[1].depth ? p[0] : p[1];
    EXPECT_EQ(lower.depth, c.depth) << x;
    EXPECT_EQ(lower.point, c.point) << x;
  }
  for (double x : {x0 - 0.02, x0 + g + 0.0101, 3.0}) {
    const std::vector<WheelEnvelope::Contact> p = w.pieces(x);
    ASSERT_EQ(p.size(), 1u) << x;
    EXPECT_EQ(p[0].depth, w.contact(x).depth) << x;
    EXPECT_EQ(p[0].point, w.contact(x).point) << x;
  }
  EXPECT_TRUE(w.has_gaps());
  EXPECT_FALSE(WheelEnvelope(std::make_shared<Flat>(), kRadius, 0.01, h).has_gaps());
}

TEST(WheelEnvelope, ShortSharpDipIsBridgedAndConvergesInTheStep) {
  // A 0.5 mm × 10 mm cosine dip: −r'' up to 2π²A/L² = 98.7 /m ≫ 1/R: the wheel
  // cannot reach its bottom. r_w ≤ r everywhere, < r at the bottom, and the
  // envelope converges as the sampling step is refined (at least second order
  // away from the grid: the parabolic refinement).
  auto dip = std::make_shared<CosineDip>(0.5e-3, 0.01, 5.0);
  const WheelEnvelope coarse(dip, kRadius, 0.01, 2e-4), fine(dip, kRadius, 0.01, 1e-4), ref(dip, kRadius, 0.01, 1e-6);
  double e_coarse = 0, e_fine = 0;
  for (double x = 4.998; x <= 5.012; x += 1.7e-4) {
    const double r = ref.depth(x);
    EXPECT_LE(r, dip->depth(x) + 1e-15);
    e_coarse = std::max(e_coarse, std::abs(coarse.depth(x) - r));
    e_fine = std::max(e_fine, std::abs(fine.depth(x) - r));
  }
  const double bottom = ref.depth(5.005);
  EXPECT_LT(bottom, 0.5 * 0.5e-3) << "bridged: far above the bottom of the dip";
  EXPECT_GT(bottom, 0.0);
  EXPECT_LT(e_fine, 0.3 * e_coarse) << e_coarse << " " << e_fine;
  EXPECT_GT(bottom, 0.9 * 0.01 * 0.01 / (8 * kRadius)) << "about L²/(8R): the wheel spans the dip";
  EXPECT_LT(e_fine, 3e-3 * bottom) << "h = 0.1 mm";
}

TEST(WheelEnvelope, BadParametersAreInputErrors) {
  auto flat = std::make_shared<Flat>();
  EXPECT_THROW(WheelEnvelope(nullptr, kRadius, 0.01, 1e-4), InputError);
  EXPECT_THROW(WheelEnvelope(flat, 0, 0.01, 1e-4), InputError);
  EXPECT_THROW(WheelEnvelope(flat, kRadius, 0, 1e-4), InputError);
  EXPECT_THROW(WheelEnvelope(flat, kRadius, 0.01, 0.02), InputError);
  try {
    WheelEnvelope(flat, kRadius, 0.5, 1e-4);
    FAIL() << "a search wider than the wheel must be refused";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("wider than the wheel"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace raildyn
