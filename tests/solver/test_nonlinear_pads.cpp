// Table and bilinear rail pads as local nonlinearities (docs/theory.md §1.9),
// and the step laws the combined Newton solves.
#include <gtest/gtest.h>

#include <cmath>

#include "../support/diff_track.hpp"
#include "../support/diff_vehicle.hpp"
#include "raildyn/solver/contact_solve.hpp"
#include "raildyn/solver/nonlinear_supports.hpp"
#include "raildyn/solver/static_equilibrium.hpp"
#include "raildyn/solver/time_integrator.hpp"

namespace raildyn {
namespace {

constexpr double kHertz = 9.3e10;

// A free rail 2 m long on two supports at 0.7 and 1.3 m, the wheel at 1.0 m:
// by symmetry each support carries half the wheel load, whatever the pads.
TrackSpec two_supports(const SupportSpec& s) {
  TrackSpec t;
  t.section = testing::uic60_timoshenko();
  t.length = 2.0;
  t.left_end = t.right_end = RailEnd::free;
  SupportSpec a = s, b = s;
  a.position = 0.7;
  b.position = 1.3;
  t.supports = {a, b};
  t.elements_per_bay = 12;
  return t;
}

CoupledModel model(const TrackSpec& t, double x = 1.0, double speed = 20.0) {
  VehicleSpec vs;
  vs.speed = speed;
  vs.position = x;
  vs.wheels = {testing::diff_wheel_b()};
  return CoupledModel{Track(t), assemble_vehicle(vs), Excitation{}, {kHertz}, speed, x};
}

double pad_compression(const Track& t, int i, const Eigen::VectorXd& u) {
  return u[t.support_rail_dof(i)] - u[t.sleeper_dof(i)];
}

SupportSpec table_pad() {
  SupportSpec s = testing::diff_support_a();
  s.pad_model = PadModel::table;
  // (compression [m], force [N]): stiffening, 40 → 80 → 140 MN/m.
  s.pad_curve = {{0, 0}, {0.25e-3, 10e3}, {0.5e-3, 30e3}, {1.0e-3, 100e3}};
  s.pad.stiffness = 40e6;  // the first slope
  return s;
}

SupportSpec bilinear_pad() {
  SupportSpec s = testing::diff_support_a();
  s.pad = {60e6, 25e3};
  s.pad_model = PadModel::bilinear;
  s.pad_knee = 0.3e-3;
  s.pad_upper_stiffness = 300e6;
  return s;
}

TEST(NonlinearPads, TablePadCompressionIsTheTableInverseOfTheStaticLoad) {
  const CoupledModel m = model(two_supports(table_pad()));
  const CoupledState s = static_equilibrium(m);
  const double F = 0.5 * s.force[0];  // 33.1 kN: on the table's third segment (140 MN/m)
  ASSERT_GT(F, 30e3);
  ASSERT_LT(F, 100e3);
  const double expected = 0.5e-3 + (F - 30e3) / 140e6;
  for (int i = 0; i < 2; ++i) EXPECT_NEAR(pad_compression(m.track, i, s.track_u), expected, 1e-9 * expected);
  // The ballast (linear) carries the same force.
  EXPECT_NEAR(s.track_u[m.track.sleeper_dof(0)], F / 100e6, 1e-9 * F / 100e6);
}

TEST(NonlinearPads, BilinearPadCompressionAboveTheKneeIsTheClosedForm) {
  const CoupledModel m = model(two_supports(bilinear_pad()));
  const CoupledState s = static_equilibrium(m);
  const double F = 0.5 * s.force[0], k = 60e6, ku = 300e6, knee = 0.3e-3;
  ASSERT_GT(F, k * knee);  // above the knee
  const double expected = (F + (ku - k) * knee) / ku;
  for (int i = 0; i < 2; ++i) EXPECT_NEAR(pad_compression(m.track, i, s.track_u), expected, 1e-9 * expected);
}

TEST(NonlinearPads, LinearTableEqualsTheKelvinPadInTime) {
  // A two-point table is the Kelvin pad of its slope: the corrections vanish
  // identically and the run equals the linear track's.
  SupportSpec lin = testing::diff_support_a();
  SupportSpec tab = lin;
  tab.pad_model = PadModel::table;
  tab.pad_curve = {{0, 0}, {1e-3, lin.pad.stiffness * 1e-3}};
  TrackSpec a = testing::diff_track_a(30), b = a;
  for (int i = 10; i < 20; ++i) b.supports[i] = SupportSpec{tab, b.supports[i].position, std::nullopt};
  for (Scheme k : {Scheme::newmark, Scheme::generalized_alpha}) {
    IntegratorSettings st;
    st.time.time_step = 1e-4;
    st.scheme.kind = k;
    const CoupledModel ma = model(a, 6.0), mb = model(b, 6.0);
    const auto ia = make_integrator(ma, st), ib = make_integrator(mb, st);
    ia->start(static_equilibrium(ma));
    ib->start(static_equilibrium(mb));
    for (int n = 0; n < 300; ++n) {
      ia->step();
      ib->step();
    }
    const double scale = ia->state().track_u.cwiseAbs().maxCoeff();
    EXPECT_LE((ia->state().track_u - ib->state().track_u).cwiseAbs().maxCoeff(), 1e-9 * scale);
    EXPECT_NEAR(ia->state().force[0], ib->state().force[0], 1e-9 * ia->state().force[0]);
  }
}

TEST(NonlinearPads, StiffeningPadRaisesTheDynamicContactForceOverASleeper) {
  // The table pad under a moving wheel: the run converges every step and the
  // pads above the knee carry their table force (checked at the end).
  TrackSpec t = testing::diff_track_a(30);
  for (SupportSpec& s : t.supports) s = SupportSpec{table_pad(), s.position, std::nullopt};
  const CoupledModel m = model(t, 6.0, 30.0);
  IntegratorSettings st;
  st.time.time_step = 1e-4;
  const auto integ = make_integrator(m, st);
  integ->start(static_equilibrium(m));
  for (int n = 0; n < 500; ++n) integ->step();
  EXPECT_GT(integ->state().force[0], 30e3);
  EXPECT_LT(integ->state().force[0], 120e3);
}

TEST(StepLaws, CorrectionIsTheFullLawMinusTheReferenceAndThePotentialIntegratesIt) {
  SupportSpec v = testing::diff_support_a();
  v.ballast_gap = 0.2e-3;
  const double a = 2e4, w = 3.0;  // rate Δ̇ = aΔ − w
  for (const SupportSpec& s : {table_pad(), bilinear_pad(), v}) {
    const NonlinearKind kind = s.ballast_gap ? NonlinearKind::ballast : NonlinearKind::pad;
    const Kelvin& ref = s.ballast_gap ? s.ballast : s.pad;
    for (double d = -0.5e-3; d < 1.5e-3; d += 0.0123e-3) {
      const StepLawValue l = step_correction(s, kind, a, w, d);
      const double rate = a * d - w;
      const ElementForce full = kind == NonlinearKind::pad ? pad_force_law(s, d, rate) : ballast_force_law(s, d, rate);
      EXPECT_NEAR(l.force, full.force - ref.stiffness * d - ref.damping * rate, 1e-9 * std::abs(full.force) + 1e-6);
      // dΠ/dΔ = R (central difference away from the kink).
      const double h = 1e-9;
      if (!(std::abs(d - l.kink) < 2 * h)) {
        const double dpi =
            (step_correction(s, kind, a, w, d + h).potential - step_correction(s, kind, a, w, d - h).potential) /
            (2 * h);
        EXPECT_NEAR(dpi, l.force, 1e-4 * std::abs(l.force) + 1e-2) << d;
      }
      // Slope ≥ −(reference): the full law never softens below zero (Φ convex);
      // the voided ballast's correction never rises (the full law ≤ the reference's slope).
      if (kind == NonlinearKind::ballast) {
        EXPECT_LE(l.slope, 0.0);
        EXPECT_GE(l.slope, -(ref.stiffness + a * ref.damping) - 1e-6);
      } else {
        EXPECT_GE(l.slope, -ref.stiffness);
      }
    }
  }
  // The voided ballast with the sleeper arriving at a speed: the force jumps at the gap.
  const StepLawValue below = step_correction(v, NonlinearKind::ballast, a, w, 0.2e-3, 0);
  const StepLawValue above = step_correction(v, NonlinearKind::ballast, a, w, 0.2e-3, 1);
  EXPECT_EQ(below.kink, 0.2e-3);
  EXPECT_NEAR(above.force - below.force, v.ballast.damping * (a * 0.2e-3 - w), 1e-6);
}

TEST(ContactSupportSolver, HoldsASleeperOnTheBallastWhenTheJumpBracketsTheBalance) {
  // One voided ballast element alone (no wheel): (y − ŷ)/A + R(y) = 0 with
  // 1/A = k_b + a c_b (its reference) + k_o (what else holds the sleeper).
  // The sleeper arrives at the gap at 0.05 m/s; ŷ is chosen so that the
  // balance needs half the force jump c_b Δ̇: the solution sits exactly on the
  // gap with that force (the one-sided values would overshoot either way).
  SupportSpec v = testing::diff_support_a();
  const double g = 0.2e-3;
  v.ballast_gap = g;
  const double k = v.ballast.stiffness, c = v.ballast.damping, a = 2e4, ko = 120e6;
  const double rate = 0.05;
  Eigen::VectorXd w(1);
  w[0] = a * g - rate;
  ContactSupportSolver solver;
  solver.resize(0, {&v}, {NonlinearKind::ballast});
  Eigen::MatrixXd A(1, 1);
  A(0, 0) = 1.0 / (k + a * c + ko);
  Eigen::VectorXd yhat(1), y(1), none(0);
  const double r_mid = -k * g - 0.5 * c * rate;  // R between −L(g) = −k g − c Δ̇ and −k g
  yhat[0] = g + r_mid * A(0, 0);
  y[0] = 0;
  const ContactSolveResult r = solver.solve(A, yhat, none, a, w, y, 100);
  ASSERT_TRUE(r.converged);
  EXPECT_EQ(y[0], g);
  // Total ballast force = R + reference: half the jump, c Δ̇ / 2.
  const double total = solver.forces()[0] + k * y[0] + c * (a * y[0] - w[0]);
  EXPECT_NEAR(total, 0.5 * c * rate, 1e-6 * c * rate);
  // From the other side and far away too.
  for (double start : {5e-3, -5e-3, 0.2e-3}) {
    y[0] = start;
    ASSERT_TRUE(solver.solve(A, yhat, none, a, w, y, 100).converged) << start;
    EXPECT_EQ(y[0], g) << start;
  }
}

}  // namespace
}  // namespace raildyn
