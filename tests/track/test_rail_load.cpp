// The wheel's load on the rail: a point force or a box of one element length
// (track/rail_load.hpp, docs/theory.md §1.13).
#include <gtest/gtest.h>

#include <Eigen/SparseCholesky>
#include <array>
#include <cmath>

#include "../support/diff_track.hpp"
#include "raildyn/core/error.hpp"
#include "raildyn/track/rail_load.hpp"

namespace raildyn {
namespace {

using testing::diff_track_a;

constexpr double kElement = 0.65 / 6;  // [m]

TrackSpec spread(TrackSpec t) {
  t.wheel_load = WheelLoad::element;
  return t;
}

TEST(RailLoad, PointLoadIsTheRailInterpolation) {
  const Track t(diff_track_a(20, 6));
  for (const RailLoadRule& rule : {RailLoadRule(), RailLoadRule(t)}) {
    EXPECT_FALSE(rule.spread());
    for (double x : {0.0, 3.0, 3.25 + kElement, 6.51, 13.0}) {
      const RailLoad l = rule.at(t, x, 0);
      const RailInterpolation p = t.rail_at(x);
      ASSERT_EQ(l.parts, 1);
      EXPECT_EQ(l.width, 0.0);
      EXPECT_EQ(l.part[0].element, p.element);
      EXPECT_EQ(l.part[0].dofs, p.dofs);
      EXPECT_EQ(l.part[0].w, p.w);
    }
  }
}

TEST(RailLoad, BoxOfOneElementReadsLinearFieldsExactly) {
  // The IIE shape functions reproduce w = a + b x, θ = b exactly, so the box
  // average of such a field is its value at the box centre, and the
  // w-weights (the load's resultant) sum to 1.
  TrackSpec s = spread(diff_track_a(20, 6));
  // A probe node 25 mm beyond a sleeper (3.575 m): its own 25 mm element
  // there, which splits the box once more but does not change its width.
  s.extra_nodes = {3.6};
  const Track t(s);
  const RailLoadRule rule(t);
  ASSERT_TRUE(rule.spread());
  Eigen::VectorXd u = Eigen::VectorXd::Zero(t.dofs());
  const double a = 1e-3, b = 2e-4;
  for (std::size_t i = 0; i < t.nodes().size(); ++i) {
    const RailInterpolation p = t.rail_at(t.nodes()[i]);
    const int k = p.xi < 0.5 ? 0 : 2;  // the node's w, θ in its element
    if (p.dofs[k] >= 0) u[p.dofs[k]] = a + b * t.nodes()[i];
    if (p.dofs[k + 1] >= 0) u[p.dofs[k + 1]] = b;
  }
  for (double x : {3.0, 3.25, 3.25 + 0.3 * kElement, 3.6, 3.59, 6.5 + 1e-9}) {
    const RailLoad l = rule.at(t, x, 0);
    EXPECT_NEAR(l.width, kElement, 1e-12) << x;
    EXPECT_GE(l.parts, 2) << x;
    double resultant = 0;
    for (int p = 0; p < l.parts; ++p) resultant += l.part[p].w[0] + l.part[p].w[2];
    EXPECT_NEAR(resultant, 1.0, 1e-14) << x;
    EXPECT_NEAR(rail_value(t, u, l), a + b * x, 1e-15) << x;
    Eigen::VectorXd f = Eigen::VectorXd::Zero(t.dofs());
    add_rail_load(l, 2.0, f);
    EXPECT_NEAR(f.dot(u), 2.0 * (a + b * x), 1e-15) << "load and reading use the same weights";
  }
  EXPECT_EQ(rule.at(t, 3.59, 0).parts, 3) << "the probe node splits the box once more";
}

TEST(RailLoad, BoxShrinksToAPointAtRailEndsAndJoints) {
  TrackSpec s = spread(diff_track_a(20, 6));
  JointSpec j;
  j.position = 6.5;
  j.rotational_stiffness = 0;
  j.shear_stiffness = 0;
  j.gap = 6e-3;
  s.joints = {j};
  const Track t(s);
  const RailLoadRule rule(t);
  EXPECT_DOUBLE_EQ(rule.width(0.01, 0), 0.02);
  EXPECT_DOUBLE_EQ(rule.width(0.0, 0), 0.0);
  EXPECT_DOUBLE_EQ(rule.width(13.0, 0), 0.0);
  EXPECT_NEAR(rule.width(6.5 - 3e-3 - 0.02, 0), 0.04, 1e-12);
  EXPECT_NEAR(rule.width(6.5 + 3e-3 + 0.01, 0), 0.02, 1e-12);
  EXPECT_EQ(rule.width(6.5, 0), 0.0) << "inside the gap";
  EXPECT_NEAR(rule.width(5.0, 0), kElement, 1e-12);
  const RailLoad gap = rule.at(t, 6.5, 0);
  EXPECT_EQ(gap.parts, 1);
  EXPECT_LT(gap.part[0].element, -1);
  const RailLoad end = rule.at(t, 6.5 - 3e-3, 0);
  EXPECT_EQ(end.parts, 1);
  EXPECT_EQ(end.width, 0.0);
}

TEST(RailLoad, BoxComplianceIsTheBoxAverageOfTheExactPointCompliance) {
  // With the bubble term, the point-force compliance c(x_r, x_f) is the exact
  // static one for any mesh (§1.3); the box's compliance must then be its
  // average over both boxes. The reference: composite 2-point Gauss over 64
  // cells in each direction of the point compliances (kinked on the diagonal).
  const Track t(spread(diff_track_a(20, 6)));
  const RailLoadRule rule(t), point;
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> k(t.stiffness());
  ASSERT_EQ(k.info(), Eigen::Success);
  for (double x : {6.5 + 0.5 * kElement, 6.5 + 0.1 * kElement, 6.5, 6.175}) {
    const RailLoad l = rule.at(t, x, 0);
    Eigen::VectorXd f = Eigen::VectorXd::Zero(t.dofs());
    add_rail_load(l, 1.0, f);
    const double box = rail_value(t, k.solve(f), l) + rail_load_bubble(t, l, l);
    const int cells = 64;
    const double h = l.width / cells, x0 = x - 0.5 * l.width;
    std::vector<double> xs;
    for (int c = 0; c < cells; ++c)
      for (double g : {0.5 - 0.28867513459481287, 0.5 + 0.28867513459481287}) xs.push_back(x0 + (c + g) * h);
    std::vector<RailLoad> pts;
    std::vector<Eigen::VectorXd> us;
    for (double xf : xs) {
      pts.push_back(point.at(t, xf, 0));
      Eigen::VectorXd g = Eigen::VectorXd::Zero(t.dofs());
      add_rail_load(pts.back(), 1.0, g);
      us.push_back(k.solve(g));
    }
    double ref = 0;
    for (std::size_t r = 0; r < xs.size(); ++r)
      for (std::size_t q = 0; q < xs.size(); ++q)
        ref += rail_value(t, us[q], pts[r]) + rail_load_bubble(t, pts[r], pts[q]);
    ref /= static_cast<double>(xs.size() * xs.size());
    EXPECT_NEAR(box, ref, 2e-6 * ref) << x;
    // The bubble is a visible part of it (the box is not a point load).
    EXPECT_GT(rail_load_bubble(t, l, l), 1e-3 * box) << x;
  }
}

}  // namespace
}  // namespace raildyn
