// Measured profile (raildyn/excitation/profile.hpp): linear interpolation, zero
// outside, exact integral, rejected data.

#include "raildyn/excitation/profile.hpp"

#include <gtest/gtest.h>

#include "raildyn/core/error.hpp"

#include <cmath>
#include <stdexcept>

namespace raildyn {
namespace {

TEST(MeasuredProfile, InterpolatesLinearly) {
  const MeasuredProfile p({1.0, 1.5, 2.5}, {1e-5, -3e-5, 2e-5});
  EXPECT_DOUBLE_EQ(p.depth(1.0), 1e-5);
  EXPECT_DOUBLE_EQ(p.depth(1.5), -3e-5);
  EXPECT_DOUBLE_EQ(p.depth(2.5), 2e-5);
  EXPECT_NEAR(p.depth(1.25), -1e-5, 1e-20);
  EXPECT_NEAR(p.depth(2.0), -0.5e-5, 1e-20);
  EXPECT_EQ(p.depth(0.99), 0.0);
  EXPECT_EQ(p.depth(2.51), 0.0);
  // ∫ over [1, 2.5] by trapezoids, and a partial cell.
  EXPECT_NEAR(p.integral(0.0, 3.0), 0.5 * (1e-5 - 3e-5) * 0.5 + 0.5 * (-3e-5 + 2e-5) * 1.0, 1e-20);
  EXPECT_NEAR(p.integral(1.0, 1.25), 0.25 * 0.5 * (1e-5 + -1e-5), 1e-20);
  EXPECT_NEAR(p.integral(1.2, 1.2), 0.0, 0);
}

TEST(MeasuredProfile, RejectsBadData) {
  EXPECT_THROW(MeasuredProfile({1.0}, {0.0}), raildyn::InputError);
  EXPECT_THROW(MeasuredProfile({1.0, 2.0}, {0.0}), raildyn::InputError);
  EXPECT_THROW(MeasuredProfile({1.0, 1.0}, {0.0, 0.0}), raildyn::InputError);
  EXPECT_THROW(MeasuredProfile({1.0, 2.0}, {0.0, std::nan("")}), raildyn::InputError);
}

}  // namespace
}  // namespace raildyn
