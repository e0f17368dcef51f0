// A wheelset with two wheels on two rails through the time integrators
// (docs/theory.md §1.12): the symmetric run is the one-rail run, and a dip on
// one rail only is what the symmetric and antisymmetric problems add up to.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>

#include "../support/diff_track.hpp"
#include "raildyn/contact/hertz.hpp"
#include "raildyn/solver/static_equilibrium.hpp"
#include "raildyn/solver/time_integrator.hpp"

namespace raildyn {
namespace {

constexpr double kSeat = 1.5, kRoll = 95.0;    // track: s [m], sleeper roll inertia [kg m²]
constexpr double kWheelMass = 900.0;           // per wheel (half the wheelset) [kg]
constexpr double kWheelsetRoll = 700.0;        // wheelset roll inertia [kg m²]
constexpr double kLoad = 100e3;                // static load per wheel [N]
constexpr double kHertz = 9.3e10;              // C_H [N/m^1.5]
constexpr double kSpeed = 30.0, kStart = 9.0;  // [m/s], [m]

TrackSpec one_rail() { return testing::diff_track_a(40); }

TrackSpec two_rails(TrackSpec t, double sleeper_roll = kRoll) {
  t.rails = 2;
  t.rail_seat_spacing = kSeat;
  t.sleeper.roll_inertia = sleeper_roll;
  for (SupportSpec& s : t.supports) s.sleeper_mass *= 2;
  return t;
}

/// One rigid wheel of mass m under the load W.
Vehicle one_wheel(double mass) {
  VehicleBuilder b;
  const int w = b.add_mass("w1", mass, kLoad - mass * kGravity);
  b.add_wheel("w1", 0.0, w, w);
  return b.build();
}

/// A rigid wheelset (bounce z, roll φ; mass 2m, roll inertia J) with its
/// left wheel on rail 0 at y = −s/2 and its right wheel on rail 1 at +s/2.
Vehicle wheelset(double roll_inertia) {
  VehicleBuilder b;
  const BodyDofs ws = b.add_body("ws", 2 * kWheelMass, roll_inertia, 2 * (kLoad - kWheelMass * kGravity));
  b.add_wheel("w1_left", 0.0, {{ws.bounce, 1.0}, {ws.pitch, -0.5 * kSeat}}, ws.bounce);
  b.add_wheel("w1_right", 0.0, {{ws.bounce, 1.0}, {ws.pitch, 0.5 * kSeat}}, ws.bounce);
  Vehicle v = b.build();
  v.wheels[1].rail = 1;
  return v;
}

/// Contact forces [N] per step (columns: wheels) of a Newmark run of `steps` steps.
std::vector<std::vector<double>> run(const TrackSpec& t, Vehicle v, const std::vector<CosineDip>& dips_left,
                                     const std::vector<CosineDip>& dips_right, int steps = 1200) {
  CoupledModel m{Track(t), std::move(v), {}, {}, kSpeed, kStart};
  m.hertz_coefficient.assign(m.wheels(), kHertz);
  m.excitation.rail_per_wheel.resize(m.wheels());
  for (int j = 0; j < m.wheels(); ++j)
    for (const CosineDip& d : m.wheel_rail(j) == 0 ? dips_left : dips_right)
      m.excitation.rail_per_wheel[j].push_back(std::make_shared<CosineDip>(d));
  IntegratorSettings s;
  s.time.time_step = 2e-5;
  auto integrator = make_integrator(m, s);
  integrator->start(static_equilibrium(m));
  std::vector<std::vector<double>> force(m.wheels());
  for (int k = 0; k < steps; ++k) {
    integrator->step();
    for (int j = 0; j < m.wheels(); ++j) force[j].push_back(integrator->state().force[j]);
  }
  return force;
}

double max_difference(const std::vector<double>& a, const std::vector<double>& b) {
  double d = 0;
  for (std::size_t i = 0; i < a.size(); ++i) d = std::max(d, std::abs(a[i] - b[i]));
  return d;
}

const CosineDip kDip(0.1e-3, 0.04, 9.6);

TEST(TwoRailRun, SymmetricWheelsetAndDipIsTheOneRailRun) {
  // Both rails dipped alike: the wheelset does not roll, the sleepers do not
  // roll, and each wheel's force is the one-rail wheel's (mass m, half sleeper).
  const auto f1 = run(one_rail(), one_wheel(kWheelMass), {kDip}, {});
  const auto f2 = run(two_rails(one_rail()), wheelset(kWheelsetRoll), {kDip}, {kDip});
  const double peak = *std::max_element(f1[0].begin(), f1[0].end());
  EXPECT_GT(peak, 1.2 * kLoad);  // the dip excites an impact
  EXPECT_LT(max_difference(f2[0], f1[0]), 1e-9 * peak);
  EXPECT_LT(max_difference(f2[1], f1[0]), 1e-9 * peak);
}

TEST(TwoRailRun, DipOnOneRailIsTheSymmetricPlusTheAntisymmetricProblem) {
  // A dip of depth A on the left rail only = a dip A/2 on both rails
  // (symmetric: the one-rail model) + ±A/2 in anti-phase (antisymmetric: the
  // one-rail model with sleeper mass 2J_s/s² and wheel mass 2J_w/s²). The
  // contact is nonlinear, so the sum holds to first order in the dip: a
  // shallow dip (2 µm) keeps the contact near its linearisation.
  // Each response is taken against the same model's run without the dip, so
  // that the passing of the sleepers (the same on both rails) cancels.
  const CosineDip dip(2e-6, 0.04, 9.6), half(1e-6, 0.04, 9.6);
  const auto f2 = run(two_rails(one_rail()), wheelset(kWheelsetRoll), {dip}, {});
  const auto f2_0 = run(two_rails(one_rail()), wheelset(kWheelsetRoll), {}, {});
  const auto sym = run(one_rail(), one_wheel(kWheelMass), {half}, {});
  const auto sym_0 = run(one_rail(), one_wheel(kWheelMass), {}, {});
  TrackSpec anti = one_rail();
  for (SupportSpec& s : anti.supports) s.sleeper_mass = 2 * kRoll / (kSeat * kSeat);
  // The antisymmetric wheel: mass 2J_w/s², its contact linearised at the same static load.
  const Vehicle anti_wheel = one_wheel(2 * kWheelsetRoll / (kSeat * kSeat));
  const auto asym = run(anti, anti_wheel, {half}, {});
  const auto asym_0 = run(anti, anti_wheel, {}, {});
  double range = 0, err_left = 0, err_right = 0;
  for (std::size_t k = 0; k < sym[0].size(); ++k) {
    const double ds = sym[0][k] - sym_0[0][k], da = asym[0][k] - asym_0[0][k];
    range = std::max(range, std::abs(ds + da));
    err_left = std::max(err_left, std::abs((f2[0][k] - f2_0[0][k]) - (ds + da)));
    err_right = std::max(err_right, std::abs((f2[1][k] - f2_0[1][k]) - (ds - da)));
  }
  EXPECT_GT(range, 100.0);  // [N] the dip does excite the wheels
  // Measured: range 765 N, errors 1.97 N (left) and 1.89 N (right), 0.26 %:
  // the second-order part of the Hertz contact.
  EXPECT_LT(err_left, 0.01 * range);
  EXPECT_LT(err_right, 0.01 * range);
}

/// The two-rail track with the right rail seat of the given sleepers changed by `change`.
template <class F>
TrackSpec with_right_seats(TrackSpec t, const std::vector<int>& sleepers, F change) {
  for (int i : sleepers) {
    SupportModel seat = t.supports[static_cast<std::size_t>(i)].model();
    change(seat);
    t.supports[static_cast<std::size_t>(i)].right_seat = seat;
  }
  return t;
}

// The wheelset starts at 9.0 m, between sleepers 13 and 14 (x = 8.775, 9.425 m) of DIFF track A.
const std::vector<int> kUnderWheel{13, 14};

TEST(TwoRailRun, VoidUnderOneRailSeatWiderThanTheDeflectionIsThatSeatWithoutBallast) {
  // A 10 mm void under the right seats of sleepers 13 and 14 never closes
  // (a rigid sleeper with ballast under one seat only pivots about it: the
  // right rail spans the two sleepers, ≈ 3 mm down): the run is the linear
  // track whose right seats there have no ballast at all (the Newton
  // corrections cancel the reference ballast exactly), in statics and in
  // time; the sleepers roll, so both wheels differ from the intact track.
  const TrackSpec voided =
      with_right_seats(two_rails(one_rail()), kUnderWheel, [](SupportModel& s) { s.ballast_gap = 10e-3; });
  const TrackSpec hanging =
      with_right_seats(two_rails(one_rail()), kUnderWheel, [](SupportModel& s) { s.ballast = Kelvin{}; });
  const auto fv = run(voided, wheelset(kWheelsetRoll), {kDip}, {}, 600);
  const auto fh = run(hanging, wheelset(kWheelsetRoll), {kDip}, {}, 600);
  const auto fi = run(two_rails(one_rail()), wheelset(kWheelsetRoll), {kDip}, {}, 600);
  for (int j : {0, 1}) {
    EXPECT_LT(max_difference(fv[j], fh[j]), 1e-9 * kLoad) << "wheel " << j;
    EXPECT_GT(max_difference(fv[j], fi[j]), 1e-3 * kLoad) << "wheel " << j;
  }
  CoupledModel m{Track(voided), wheelset(kWheelsetRoll), {}, {}, kSpeed, kStart};
  m.hertz_coefficient.assign(m.wheels(), kHertz);
  CoupledModel h{Track(hanging), wheelset(kWheelsetRoll), {}, {}, kSpeed, kStart};
  h.hertz_coefficient.assign(h.wheels(), kHertz);
  const CoupledState sv = static_equilibrium(m), sh = static_equilibrium(h);
  for (int i : kUnderWheel) {  // the precondition: the right seats stay inside their gap
    const SeatDofs& seat = m.track.seat(i, 1);
    ASSERT_LT(sv.track_u[seat.dof[0]] + seat.coef[1] * sv.track_u[seat.dof[1]], 10e-3) << "sleeper " << i;
  }
  EXPECT_LT((sv.track_u - sh.track_u).cwiseAbs().maxCoeff(), 1e-9 * sh.track_u.cwiseAbs().maxCoeff());
  // The wheelset's roll has no spring: moment balance about its centre
  // leaves each wheel its own static load, while the right rail, on the
  // seats without ballast, sinks further than the left.
  EXPECT_NEAR(sv.force[0], kLoad, 1e-6 * kLoad);
  EXPECT_NEAR(sv.force[1], kLoad, 1e-6 * kLoad);
  const Track& t = m.track;
  EXPECT_GT(t.rail_value(sv.track_u, t.rail_at(kStart, 1)), 1.2 * t.rail_value(sv.track_u, t.rail_at(kStart, 0)));
}

TEST(TwoRailRun, ZeroGapVoidOnOneRailIsTheBondedTrackInStatics) {
  const TrackSpec voided =
      with_right_seats(two_rails(one_rail()), kUnderWheel, [](SupportModel& s) { s.ballast_gap = 0.0; });
  CoupledModel m{Track(voided), wheelset(kWheelsetRoll), {}, {}, kSpeed, kStart};
  m.hertz_coefficient.assign(m.wheels(), kHertz);
  CoupledModel b{Track(two_rails(one_rail())), wheelset(kWheelsetRoll), {}, {}, kSpeed, kStart};
  b.hertz_coefficient.assign(b.wheels(), kHertz);
  const CoupledState sv = static_equilibrium(m), sb = static_equilibrium(b);
  EXPECT_LT((sv.track_u - sb.track_u).cwiseAbs().maxCoeff(), 1e-9 * sb.track_u.cwiseAbs().maxCoeff());
  EXPECT_NEAR(sv.force[0], sb.force[0], 1e-9 * kLoad);
}

TEST(TwoRailRun, SoftPadsUnderOneRailMirrorToTheOtherRail) {
  // Soft pads (a third of the stiffness) under the left rail and a dip on the
  // left rail = the mirror image of the same under the right rail: the wheels'
  // forces swap, to round-off. A check that each seat reads its own model.
  TrackSpec left = two_rails(one_rail()), right = left;
  const double kp = left.supports.front().pad.stiffness;
  for (SupportSpec& s : left.supports) {
    s.right_seat = s.model();  // the right seat keeps the standard pad
    s.pad.stiffness = kp / 3;
  }
  for (SupportSpec& s : right.supports) {
    s.right_seat = s.model();
    s.right_seat->pad.stiffness = kp / 3;
  }
  const auto fl = run(left, wheelset(kWheelsetRoll), {kDip}, {}, 600);
  const auto fr = run(right, wheelset(kWheelsetRoll), {}, {kDip}, 600);
  const auto fs = run(two_rails(one_rail()), wheelset(kWheelsetRoll), {kDip}, {}, 600);
  EXPECT_LT(max_difference(fl[0], fr[1]), 1e-9 * kLoad);
  EXPECT_LT(max_difference(fl[1], fr[0]), 1e-9 * kLoad);
  EXPECT_GT(max_difference(fl[0], fs[0]), 2e-3 * kLoad);  // the soft pads do change the impact (measured 639 N)
}

}  // namespace
}  // namespace raildyn
