// hertz_contact_length (raildyn/contact/hertz.hpp): the length of the Hertz
// contact patch in the rolling direction, used by the contact filter.

#include <gtest/gtest.h>

#include "raildyn/core/error.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>

#include "raildyn/contact/hertz.hpp"

namespace raildyn {
namespace {

const ElasticMaterial kSteel{210e9, 0.3};

TEST(HertzContactLength, SphereOnAFlatIsTheHertzCircle) {
  // A = B = 1/(2R): a = (3PR / 4E*)^{1/3} (Johnson §4.2), length 2a.
  const double R = 0.3, P = 50e3;
  const HertzGeometry g{1 / R, 1 / R, 0, 0};
  const double e_star = hertz_contact_modulus(kSteel, kSteel);
  EXPECT_NEAR(hertz_contact_length(g, kSteel, kSteel, P), 2 * std::cbrt(3 * P * R / (4 * e_star)), 1e-12);
}

TEST(HertzContactLength, TakesTheSemiAxisAlongTheRollingDirection) {
  // Seed 002: wheel radius 0.44 m, rail-head radius 0.3 m: A = 1.14 < B = 1.67, so
  // the major axis a lies along x and the length is 2a.
  const HertzGeometry g{1 / 0.44, 0, 0, 1 / 0.3};
  const HertzEllipse e = hertz_ellipse(g, kSteel, kSteel, 117.7e3);
  ASSERT_TRUE(e.major_axis_along_x);
  EXPECT_DOUBLE_EQ(hertz_contact_length(g, kSteel, kSteel, 117.7e3), 2 * e.a);
  EXPECT_NEAR(2 * e.a, 14.80e-3, 0.01e-3);
  EXPECT_NEAR(hertz_contact_length(g, kSteel, kSteel, 66.2e3), 12.22e-3, 0.01e-3);
  // Swapping the curvatures turns the ellipse: the length along x is then 2b.
  const HertzGeometry turned{0, 1 / 0.44, 1 / 0.3, 0};
  const HertzEllipse t = hertz_ellipse(turned, kSteel, kSteel, 117.7e3);
  ASSERT_FALSE(t.major_axis_along_x);
  EXPECT_NEAR(hertz_contact_length(turned, kSteel, kSteel, 117.7e3), 2 * e.b, 1e-12);
  // The patch grows as P^{1/3}.
  EXPECT_NEAR(hertz_contact_length(g, kSteel, kSteel, 8 * 117.7e3), 2 * 2 * e.a, 1e-12);
  EXPECT_THROW(hertz_contact_length(HertzGeometry{1 / 0.44, 0, 0, 0}, kSteel, kSteel, 1e3), raildyn::InputError);
}

}  // namespace
}  // namespace raildyn
