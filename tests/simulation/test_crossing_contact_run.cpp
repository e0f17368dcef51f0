// The tabulated multi-point contact of a crossing in the time-domain run
// (issue 20, seed 003 Method A's contact; docs/theory.md §15.4) and Method
// B's impact velocity as the run's initial condition (§15.5).

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "../support/cases.hpp"
#include "raildyn/contact/hertz.hpp"
#include "raildyn/core/error.hpp"
#include "raildyn/excitation/crossing_geometry.hpp"
#include "raildyn/solver/static_equilibrium.hpp"

namespace raildyn {
namespace {

/// A table of `rails` identical flat candidates (depth 0, the given
/// curvatures) over [x0, x1] in steps dx.
std::shared_ptr<CrossingTable> flat_table(int rails, double x0, double x1, double dx) {
  auto t = std::make_shared<CrossingTable>();
  const char* names[] = {"r0", "r1", "r2"};
  for (int r = 0; r < rails; ++r) t->rails.push_back(names[r]);
  for (double x = x0; x <= x1 + 1e-12; x += dx) t->x.push_back(x);
  ContactCandidate p;
  p.wheel_radius = 0.46;
  p.rail_curvature_y = 1 / 0.3;
  t->points.assign(static_cast<std::size_t>(rails), std::vector<std::optional<ContactCandidate>>(t->x.size(), p));
  return t;
}

/// Track A, vehicle B at 100 km/h over the flagship dip (8 ms from 29.7 m).
CaseSpec dip_case() {
  CaseSpec c = raildyn::testing::diff_case(100 / 3.6, 0.008, 1e-5);
  c.vehicle.position = 29.7;
  c.irregularities.push_back(raildyn::testing::flagship_dip());
  return c;
}

CrossingContactSpec crossing_of(std::shared_ptr<CrossingTable> t, std::vector<double> hertz, double position) {
  CrossingContactSpec x;
  x.table = std::move(t);
  x.hertz = std::move(hertz);
  x.position = position;
  return x;
}

std::vector<double> column(const raildyn::testing::MemoryRecorder& r, const std::string& name) {
  std::vector<double> v = r.column(name);
  EXPECT_FALSE(v.empty()) << name;
  return v;
}

TEST(CrossingContactRun, OneFlatCandidateIsThePointContact) {
  // A table with one flat candidate of the point contact's C_H: the same run
  // as the point contact, bit for bit (same equations, the Hertz law as a
  // contact spring, depth 0 added to the irregularity).
  const CaseSpec point = dip_case();
  CaseSpec table = point;
  table.crossing = crossing_of(flat_table(1, -1, 1, 0.01), {point.contact.coefficient}, 29.8);
  raildyn::testing::MemoryRecorder a, b;
  const RunSummary sa = run(point, &a), sb = run(table, &b);
  const std::vector<double> fa = column(a, "F_w1_N"), fb = column(b, "F_w1.r0_N");
  ASSERT_EQ(fa.size(), fb.size());
  double worst = 0;
  for (std::size_t i = 0; i < fa.size(); ++i) worst = std::max(worst, std::abs(fa[i] - fb[i]));
  EXPECT_EQ(worst, 0.0) << worst;  // the same floating-point operations: identical bits
  EXPECT_NEAR(sb.wheels[0].max_force, sa.wheels[0].max_force, 1e-12 * sa.wheels[0].max_force);
  EXPECT_EQ(sb.wheels.size(), 1u);
}

TEST(CrossingContactRun, TwoIdenticalCandidatesShareTheLoadAndActAsOneOfTwiceTheHertzConstant) {
  // Two identical candidates at one point: each carries half, and together
  // they are one Hertz spring of 2 C_H (P = 2 C δ^1.5).
  const CaseSpec base = dip_case();
  const double ch = base.contact.coefficient;
  CaseSpec two = base, one = base;
  two.crossing = crossing_of(flat_table(2, -1, 1, 0.01), {ch, ch}, 29.8);
  one.crossing = crossing_of(flat_table(1, -1, 1, 0.01), {2 * ch}, 29.8);
  raildyn::testing::MemoryRecorder a, b;
  const RunSummary s2 = run(two, &a);
  run(one, &b);
  const std::vector<double> f0 = column(a, "F_w1.r0_N"), f1 = column(a, "F_w1.r1_N"), f = column(b, "F_w1.r0_N");
  ASSERT_EQ(f0.size(), f.size());
  double share = 0, total = 0;
  for (std::size_t i = 0; i < f.size(); ++i) {
    share = std::max(share, std::abs(f0[i] - f1[i]));
    total = std::max(total, std::abs(f0[i] + f1[i] - f[i]));
  }
  const double w = base.vehicle.wheels[0].static_load;
  EXPECT_LE(share, 1e-9 * w) << share;
  EXPECT_LE(total, 1e-8 * w) << total;
  EXPECT_NEAR(s2.wheels[0].static_force, w, 1e-9 * w);
  // And it is stiffer than one candidate of C_H: the dip's peak is higher.
  raildyn::testing::MemoryRecorder c;
  CaseSpec single = base;
  single.crossing = crossing_of(flat_table(1, -1, 1, 0.01), {ch}, 29.8);
  const RunSummary s1 = run(single, &c);
  EXPECT_GT(s2.wheels[0].max_force, s1.wheels[0].max_force);
}

/// The generated crossing of docs/validation.md "Seed 003" (new wheel, new
/// nose), the IP at x = 30 m of track A, wheel B at `speed` from 0.3 m before
/// the IP for `duration`.
CaseSpec crossing_case(double speed, double duration, double rail_wear = 0) {
  CaseSpec c = raildyn::testing::diff_case(speed, duration, 1e-5);
  c.vehicle.position = 29.7;
  WheelTread wheel;
  wheel.radius = 0.46;
  CrossingGeometry g;
  g.flangeway = 0.04;
  g.rail_wear = rail_wear;
  auto t = std::make_shared<CrossingTable>(crossing_contact_table(wheel, g, -0.5, 1.0, 1e-3));
  std::vector<double> hertz(t->rails.size(), c.contact.coefficient);
  c.crossing = crossing_of(std::move(t), hertz, 30.0);
  return c;
}

TEST(CrossingContactRun, TheWheelPassesFromWingToNoseThroughTwoPointContact) {
  // 55 km/h over the transfer at about 0.24 m past the IP: the wing carries
  // the wheel first, then both, then the nose alone; neither force jumps (the
  // nose is met at zero compression), and the phase with both in contact
  // lasts a while.
  const double speed = 55 / 3.6;
  const CaseSpec c = crossing_case(speed, 0.8 / speed);
  raildyn::testing::MemoryRecorder r;
  const RunSummary s = run(c, &r);
  const std::vector<double> t = column(r, "t_s"), wing = column(r, "F_w1.wing_N"), nose = column(r, "F_w1.nose_N");
  const double w = c.vehicle.wheels[0].static_load;
  EXPECT_NEAR(wing.front(), w, 1e-9 * w);
  EXPECT_EQ(nose.front(), 0.0);
  EXPECT_EQ(wing.back(), 0.0);
  EXPECT_GT(nose.back(), 0.5 * w);
  long both = 0;
  double jump = 0;
  for (std::size_t i = 1; i < t.size(); ++i) {
    if (wing[i] > 0.05 * w && nose[i] > 0.05 * w) ++both;
    jump = std::max({jump, std::abs(wing[i] - wing[i - 1]), std::abs(nose[i] - nose[i - 1])});
  }
  EXPECT_GT(both, 20) << "steps with both rails carrying > 5 % of the static load";
  EXPECT_LT(jump, 0.05 * w) << jump;
  // The sum is a dynamic load: above and below the static load, finite.
  EXPECT_GT(s.wheels[0].max_force, w);
  EXPECT_TRUE(std::isfinite(s.wheels[0].max_force));
}

TEST(CrossingContactRun, StaticTwoPointContactIsInEquilibriumWithTheGeometry) {
  // Static equilibrium in the two-point phase: the candidates' forces sum to
  // the wheel load, each is its Hertz law, and the compressions differ by the
  // depths' difference (one wheel, one rail point).
  CaseSpec c = crossing_case(1.0, 1e-3);
  const CrossingTable& t = *c.crossing->table;
  const CrossingFeatures f = crossing_features(t);
  ASSERT_TRUE(f.transfer_x.has_value());
  c.vehicle.position = 30.0 + *f.transfer_x + 0.003;
  const CoupledModel m = assemble(c);
  ASSERT_EQ(m.wheels(), 2);
  const CoupledState s = static_equilibrium(m, 0.0);
  const double w = c.vehicle.wheels[0].static_load;
  EXPECT_NEAR(s.force[0] + s.force[1], w, 1e-9 * w);
  EXPECT_GT(s.force[0], 0.05 * w);
  EXPECT_GT(s.force[1], 0.05 * w);
  for (int j = 0; j < 2; ++j)
    EXPECT_NEAR(s.force[j], hertz_force(m.hertz_coefficient[j], s.compression[j]).force, 1e-9 * w);
  const double x = c.vehicle.position - 30.0;
  EXPECT_NEAR(s.compression[0] - s.compression[1], *t.depth(1, x) - *t.depth(0, x), 1e-12);
}

TEST(CrossingContactRun, ImpactVelocityStartsTheWheelMovingDown) {
  // Method B's initial condition: the wheel's unsprung DOFs start at V
  // downwards; the peak force grows with V.
  const double speed = 55 / 3.6;
  CaseSpec c = crossing_case(speed, 0.01);
  c.vehicle.position = 30.3;
  const RunSummary s0 = run(c, nullptr);
  double last = s0.wheels[0].max_force;
  for (double v : {0.2, 0.4, 0.8}) {
    CaseSpec cv = c;
    cv.crossing->impact_velocity = v;
    raildyn::testing::MemoryRecorder rv;
    const RunSummary sv = run(cv, &rv);
    EXPECT_GT(sv.wheels[0].max_force, last) << v;
    last = sv.wheels[0].max_force;
    // The wheel moves down by about V Δt in the first step (the contact
    // force barely changes in one step).
    const std::vector<double> zw = column(rv, "zw_w1.nose_m");
    ASSERT_GE(zw.size(), 2u);
    EXPECT_NEAR(zw[1] - zw[0], v * c.time.time_step, 0.05 * v * c.time.time_step);
  }
}

}  // namespace
}  // namespace raildyn
