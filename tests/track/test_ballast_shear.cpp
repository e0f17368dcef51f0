// Zhai's shear coupling between neighbouring ballast blocks (seed 001).
#include <gtest/gtest.h>

#include "raildyn/core/error.hpp"

#include <stdexcept>

#include "../support/seed001_track.hpp"

namespace raildyn {
namespace {

TEST(BallastShear, CouplesNeighbouringBallastMassesInKAndC) {
  // Two supports: K and C restricted to the ballast DOFs must be, by hand,
  //   [Kb + Kf + Kw, −Kw; −Kw, Kb + Kf + Kw]   (and the same with Cb, Cf, Cw).
  TrackSpec t = testing::seed001_track(2, 0.6);
  const Track track(t);
  const int b0 = track.ballast_dof(0), b1 = track.ballast_dof(1);
  const int s0 = track.sleeper_dof(0), s1 = track.sleeper_dof(1);
  ASSERT_GE(b0, 0);
  ASSERT_GE(b1, 0);
  const Eigen::MatrixXd K(track.stiffness()), C(track.damping()), M(track.mass());
  const double kb = 1.5e8, kf = 1.13e8, kw = 7.84e7, cb = 5.88e4, cf = 1.96e5, cw = 8.0e4;
  EXPECT_DOUBLE_EQ(K(b0, b0), kb + kf + kw);
  EXPECT_DOUBLE_EQ(K(b1, b1), kb + kf + kw);
  EXPECT_DOUBLE_EQ(K(b0, b1), -kw);
  EXPECT_DOUBLE_EQ(K(b1, b0), -kw);
  EXPECT_DOUBLE_EQ(C(b0, b0), cb + cf + cw);
  EXPECT_DOUBLE_EQ(C(b0, b1), -cw);
  EXPECT_DOUBLE_EQ(K(s0, b0), -kb);
  EXPECT_DOUBLE_EQ(K(s0, b1), 0.0);  // no sleeper–neighbour-ballast coupling
  EXPECT_DOUBLE_EQ(K(s1, s1), 1.2e8 + kb);
  EXPECT_DOUBLE_EQ(M(b0, b0), 623.0);
}

TEST(BallastShear, OnlyBetweenNeighbours) {
  const Track track(testing::seed001_track(3, 0.6));
  const Eigen::MatrixXd K(track.stiffness());
  EXPECT_DOUBLE_EQ(K(track.ballast_dof(0), track.ballast_dof(2)), 0.0);
  EXPECT_DOUBLE_EQ(K(track.ballast_dof(1), track.ballast_dof(1)), 1.5e8 + 1.13e8 + 2 * 7.84e7);
}

TEST(BallastShear, NeedsABallastMass) {
  TrackSpec t = testing::seed001_track(2, 0.6);
  for (auto& s : t.supports) s.ballast_mass = 0;
  EXPECT_THROW(Track{t}, raildyn::InputError);
}

}  // namespace
}  // namespace raildyn
