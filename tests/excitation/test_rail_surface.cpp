// The running surface of a rail as one profile: the sum of its
// irregularities and "no rail" inside the joint gaps
// (excitation/rail_surface.hpp, docs/theory.md §3.11), and the wheel's
// envelope over it.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "raildyn/core/error.hpp"
#include "raildyn/excitation/rail_surface.hpp"
#include "raildyn/excitation/wheel_envelope.hpp"

namespace raildyn {
namespace {

TEST(RailSurface, SumsItsPartsAndHasNoRailInsideAGap) {
  auto dip = std::make_shared<CosineDip>(1e-4, 0.04, 1.0);
  auto bump = std::make_shared<CosineDip>(-2e-5, 0.02, 1.01);
  const RailSurface s({dip, bump}, {{2.0, 2.006}}, 0.01);
  for (double x : {0.5, 1.005, 1.02, 1.03}) EXPECT_DOUBLE_EQ(s.depth(x), dip->depth(x) + bump->depth(x)) << x;
  EXPECT_EQ(s.depth(2.003), 0.01);
  EXPECT_EQ(s.depth(2.0), 0.0);  // the edges are rail
  EXPECT_EQ(s.depth(2.006), 0.0);
  EXPECT_EQ(RailSurface({}, {}, 0.01).depth(3.0), 0.0);
}

TEST(RailSurface, BadPartsAreInputErrors) {
  EXPECT_THROW(RailSurface({nullptr}, {}, 0.01), InputError);
  EXPECT_THROW(RailSurface({}, {{2.0, 2.0}}, 0.01), InputError);
  EXPECT_THROW(RailSurface({}, {{2.0, 2.006}}, 0.0), InputError);
}

TEST(RailSurface, TheWheelBridgesTheGapTouchingAnEdge) {
  // Seed 000's 6 mm gap, R = 0.46 m: at mid-gap the centre sags by g²/(8R) =
  // 9.78 µm; the contact is on the nearer edge, never inside the gap, and
  // moves to the far edge once the centre passes mid-gap.
  const double g = 6e-3, r = 0.46, x0 = 17.817;
  auto surface = std::make_shared<RailSurface>(std::vector<std::shared_ptr<const Irregularity>>{},
                                               std::vector<RailSurface::Gap>{{x0, x0 + g}}, 0.01);
  const WheelEnvelope w(surface, r, 0.02, 1e-4);
  const WheelEnvelope::Contact mid = w.contact(x0 + 0.5 * g - 1e-7);
  EXPECT_NEAR(mid.depth, g * g / (8 * r), 2e-3 * g * g / (8 * r));
  for (double d = 0; d <= g; d += 1e-4) {
    const WheelEnvelope::Contact c = w.contact(x0 + d);
    EXPECT_FALSE(c.point > x0 && c.point < x0 + g) << "contact inside the gap at " << c.point;
    if (d < 0.5 * g - 1e-6) {
      EXPECT_LE(c.point, x0) << d;
    }
    if (d > 0.5 * g + 1e-6) {
      EXPECT_GE(c.point, x0 + g) << d;
    }
  }
}

}  // namespace
}  // namespace raildyn
