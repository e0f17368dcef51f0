// Rail sections on one rail of a two-rail track (TrackSpec::rail_zones with
// rail 0 or 1; docs/theory.md §1.12): each rail's elements take their own
// rail's section. Checks: a section on the left rail mirrors exactly to the
// same section on the right rail; the same section on both rails, given per
// rail, is the both-rail zone; one rail's section leaves the other rail's
// elements as they were.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <vector>

#include "../support/diff_track.hpp"
#include "raildyn/core/error.hpp"
#include "raildyn/solver/frequency_response.hpp"
#include "raildyn/track/track.hpp"

namespace raildyn {
namespace {

using Complex = std::complex<double>;

TrackSpec two_rails(std::vector<RailSectionZone> zones) {
  TrackSpec t = raildyn::testing::two_rails_of(raildyn::testing::diff_track_a(40));
  t.rail_zones = std::move(zones);
  return t;
}

/// A heavier, stiffer section (a check rail or a grown crossing nose, say).
RailSection heavy() {
  RailSection s = testing::diff_track_a(1).section;
  s.bending_stiffness *= 2.5;
  s.mass_per_length *= 1.6;
  s.shear_stiffness *= 1.4;
  return s;
}

double max_abs_diff(const Eigen::SparseMatrix<double>& a, const Eigen::SparseMatrix<double>& b) {
  return Eigen::MatrixXd(a - b).cwiseAbs().maxCoeff();
}

TEST(TwoRailSections, ASectionOnTheLeftRailMirrorsToTheRightRail) {
  const double from = 10.4, to = 14.3, x = 12.025, xr = 13.0;
  const Track left(two_rails({{from, to, heavy(), 0}})), right(two_rails({{from, to, heavy(), 1}}));
  const Track none(two_rails({}));
  const std::vector<double> f = {50, 200, 600, 1000, 2000};
  auto alpha = [&](const Track& t, int rf, int rr) {
    return track_point_receptances(t, {{x, rf, false}}, {{x, rr, false}, {xr, rr, false}}, f);
  };
  const auto ll = alpha(left, 0, 0), rr = alpha(right, 1, 1), lr = alpha(left, 0, 1), rl = alpha(right, 1, 0);
  const auto plain = alpha(none, 0, 0);
  for (std::size_t k = 0; k < f.size(); ++k)
    for (Eigen::Index j = 0; j < 2; ++j) {
      EXPECT_LT(std::abs(ll[k](0, j) - rr[k](0, j)), 1e-12 * std::abs(ll[k](0, 0))) << f[k];
      EXPECT_LT(std::abs(lr[k](0, j) - rl[k](0, j)), 1e-12 * std::abs(ll[k](0, 0))) << f[k];
    }
  // The heavier, stiffer left rail: its static-like receptance at 50 Hz is
  // lower than the plain rail's, and above the rail-on-pad resonance it moves
  // less too (more mass and stiffness per metre).
  EXPECT_LT(std::abs(ll[0](0, 0)), std::abs(plain[0](0, 0)));
  EXPECT_LT(std::abs(ll[4](0, 0)), std::abs(plain[4](0, 0)));
}

TEST(TwoRailSections, PerRailZonesOnBothRailsAreTheBothRailZone) {
  const Track both(two_rails({{10.4, 14.3, heavy(), -1}}));
  const Track each(two_rails({{10.4, 14.3, heavy(), 0}, {10.4, 14.3, heavy(), 1}}));
  EXPECT_EQ(max_abs_diff(both.stiffness(), each.stiffness()), 0.0);
  EXPECT_EQ(max_abs_diff(both.mass(), each.mass()), 0.0);
  // One rail's section leaves the other rail's elements as they were: the
  // left-only track differs from the plain track (the same mesh: a zone of the
  // track's own section) only in left-rail DOFs.
  const Track left(two_rails({{10.4, 14.3, heavy(), 0}}));
  const Track none(two_rails({{10.4, 14.3, testing::diff_track_a(1).section, 0}}));
  ASSERT_EQ(left.dofs(), none.dofs());
  const Eigen::MatrixXd dk = Eigen::MatrixXd(left.stiffness() - none.stiffness());
  const Eigen::MatrixXd dm = Eigen::MatrixXd(left.mass() - none.mass());
  std::vector<bool> left_rail(static_cast<std::size_t>(left.dofs()), false);
  for (double x = 0.01; x < 40 * 0.65; x += 0.05) {
    const RailInterpolation p = left.rail_at(x, 0);
    for (int k = 0; k < 4; ++k)
      if (p.dofs[k] >= 0) left_rail[static_cast<std::size_t>(p.dofs[k])] = true;
  }
  int changed = 0;
  for (Eigen::Index i = 0; i < dk.rows(); ++i)
    for (Eigen::Index j = 0; j < dk.cols(); ++j)
      if (dk(i, j) != 0 || dm(i, j) != 0) {
        ++changed;
        EXPECT_TRUE(left_rail[static_cast<std::size_t>(i)] && left_rail[static_cast<std::size_t>(j)]) << i << ", " << j;
      }
  EXPECT_GT(changed, 20);
  // Shear parameter and section per rail.
  const RailInterpolation in0 = left.rail_at(12.0, 0), in1 = left.rail_at(12.0, 1);
  EXPECT_DOUBLE_EQ(left.element_section(in0.element, 0).bending_stiffness, heavy().bending_stiffness);
  EXPECT_DOUBLE_EQ(left.element_section(in1.element, 1).bending_stiffness,
                   testing::diff_track_a(1).section.bending_stiffness);
  EXPECT_NE(left.element_phi(in0.element, 0), left.element_phi(in1.element, 1));
}

TEST(TwoRailSections, OverlapsOnOneRailAreRefused) {
  EXPECT_THROW(Track(two_rails({{10.0, 14.0, heavy(), 0}, {12.0, 16.0, heavy(), 0}})), InputError);
  EXPECT_THROW(Track(two_rails({{10.0, 14.0, heavy(), -1}, {12.0, 16.0, heavy(), 1}})), InputError);
  EXPECT_NO_THROW(Track(two_rails({{10.0, 14.0, heavy(), 0}, {12.0, 16.0, heavy(), 1}})));
  TrackSpec one = testing::diff_track_a(40);
  one.rail_zones = {{10.0, 14.0, heavy(), 1}};
  EXPECT_THROW(Track{one}, InputError);
}

}  // namespace
}  // namespace raildyn
