// Voided (hanging) sleepers as local nonlinearities of the static
// equilibrium and of the direct time integrators (docs/theory.md §1.9).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <memory>

#include "../support/diff_track.hpp"
#include "../support/diff_vehicle.hpp"
#include "raildyn/core/error.hpp"
#include "raildyn/solver/generalized_alpha.hpp"
#include "raildyn/solver/newmark.hpp"
#include "raildyn/solver/nonlinear_supports.hpp"
#include "raildyn/solver/static_equilibrium.hpp"
#include "raildyn/solver/time_integrator.hpp"

namespace raildyn {
namespace {

constexpr double kHertz = 9.3e10;
constexpr int kBays = 40;
constexpr double kSpacing = 0.65;

// DIFF track A, 40 bays; the wheel starts `start` [m] from x = 0.
CoupledModel model(const TrackSpec& t, double speed = 30.0, double start = 12.5 * kSpacing) {
  VehicleSpec vs;
  vs.speed = speed;
  vs.position = start;
  vs.wheels = {testing::diff_wheel_b()};
  return CoupledModel{Track(t), assemble_vehicle(vs), Excitation{}, {kHertz}, speed, start};
}

TrackSpec track_with_voids(const std::vector<int>& sleepers, double gap) {
  TrackSpec t = testing::diff_track_a(kBays);
  for (int i : sleepers) t.supports[i].ballast_gap = gap;
  return t;
}

TrackSpec track_without_ballast(const std::vector<int>& sleepers) {
  TrackSpec t = testing::diff_track_a(kBays);
  for (int i : sleepers) t.supports[i].ballast = {0.0, 0.0};
  return t;
}

double max_abs(const Eigen::VectorXd& v) { return v.cwiseAbs().maxCoeff(); }

// Runs `steps` steps of scheme `kind` from the static equilibrium; calls
// `each(state)` after every step.
template <class F>
CoupledState run(const CoupledModel& m, Scheme kind, double dt, int steps, F each) {
  IntegratorSettings s;
  s.time.time_step = dt;
  s.scheme.kind = kind;
  const auto integ = make_integrator(m, s);
  integ->start(static_equilibrium(m));
  for (int n = 0; n < steps; ++n) {
    integ->step();
    each(integ->state());
  }
  return integ->state();
}
CoupledState run(const CoupledModel& m, Scheme kind, double dt, int steps) {
  return run(m, kind, dt, steps, [](const CoupledState&) {});
}

// The ballast force of support i (full law) in a state.
double ballast_force(const Track& t, int i, const CoupledState& s) {
  NonlinearElement e;
  e.support = i;
  e.kind = NonlinearKind::ballast;
  e.dof = {t.sleeper_dof(i), -1, t.ballast_dof(i), -1, -1};  // Δ = z_s − z_b (z_b = 0: the ground)
  e.coef = {1.0, 0.0, -1.0, 0.0, 0.0};
  return ballast_force_law(t.spec().supports[i], element_compression(e, s.track_u), element_compression(e, s.track_v))
      .force;
}

TEST(NonlinearSupports, ListsThePadsAndVoidsWithTheirDofs) {
  TrackSpec t = track_with_voids({3, 7}, 1e-3);
  t.supports[5].pad_model = PadModel::bilinear;
  t.supports[5].pad_knee = 1e-3;
  t.supports[5].pad_upper_stiffness = 500e6;
  const Track track(t);
  const std::vector<NonlinearElement> e = nonlinear_elements(track);
  ASSERT_EQ(e.size(), 3u);
  EXPECT_EQ(e[0].support, 3);
  EXPECT_EQ(e[0].kind, NonlinearKind::ballast);
  // Δ = bᵀu: ballast b = e_sleeper (no ballast mass: the ground has no entry).
  EXPECT_EQ(e[0].dof[0], track.sleeper_dof(3));
  EXPECT_EQ(e[0].coef[0], 1.0);
  EXPECT_EQ(e[0].dof[1], -1);
  EXPECT_EQ(e[0].dof[2], -1);
  EXPECT_EQ(e[1].support, 5);
  EXPECT_EQ(e[1].kind, NonlinearKind::pad);  // pad b = e_rail − e_sleeper
  EXPECT_EQ(e[1].dof[0], track.support_rail_dof(5));
  EXPECT_EQ(e[1].coef[0], 1.0);
  EXPECT_EQ(e[1].dof[1], track.sleeper_dof(5));
  EXPECT_EQ(e[1].coef[1], -1.0);
  EXPECT_EQ(e[2].support, 7);
  EXPECT_TRUE(nonlinear_elements(Track(testing::diff_track_a(kBays))).empty());
}

// The wheel starts over sleeper 12; sleepers 11–13 are voided.
const std::vector<int> kVoided{11, 12, 13};

TEST(Voids, ZeroGapEqualsTheBondedSupportInStatics) {
  const CoupledState ref = static_equilibrium(model(testing::diff_track_a(kBays)));
  const CoupledModel m = model(track_with_voids(kVoided, 0.0));
  const CoupledState s = static_equilibrium(m);
  for (int i : kVoided) ASSERT_GT(s.track_u[m.track.sleeper_dof(i)], 0.0);  // all in compression
  EXPECT_LE(max_abs(s.track_u - ref.track_u), 1e-9 * max_abs(ref.track_u));
  EXPECT_NEAR(s.force[0], ref.force[0], 1e-9 * ref.force[0]);
}

TEST(Voids, ZeroGapEqualsTheBondedSupportInTimeWhileInCompression) {
  // 30 m/s, 0.2 ms steps, 100 steps: the wheel rolls 0.6 m from sleeper 12 to 13.
  const CoupledModel lin = model(testing::diff_track_a(kBays));
  const CoupledModel m = model(track_with_voids(kVoided, 0.0));
  for (Scheme k : {Scheme::newmark, Scheme::generalized_alpha}) {
    double min_compression = 1;
    const CoupledState ref = run(lin, k, 2e-4, 100);
    const CoupledState s = run(m, k, 2e-4, 100, [&](const CoupledState& st) {
      for (int i : kVoided) min_compression = std::min(min_compression, st.track_u[m.track.sleeper_dof(i)]);
    });
    ASSERT_GT(min_compression, 0.0);  // the precondition: the sleepers never lift
    EXPECT_LE(max_abs(s.track_u - ref.track_u), 1e-9 * max_abs(ref.track_u)) << scheme_name(k);
    EXPECT_LE(max_abs(s.track_v - ref.track_v), 1e-9 * max_abs(ref.track_v)) << scheme_name(k);
    EXPECT_NEAR(s.force[0], ref.force[0], 1e-9 * ref.force[0]) << scheme_name(k);
  }
}

TEST(Voids, GapWiderThanTheDeflectionEqualsNoBallastInStatics) {
  // 5 mm: far more than the ≈ 0.5 mm static sleeper deflection. The
  // reference: the same track whose sleepers 11–13 hang on their pads only
  // (ballast stiffness and damping exactly 0).
  const CoupledState ref = static_equilibrium(model(track_without_ballast(kVoided)));
  const CoupledModel m = model(track_with_voids(kVoided, 5e-3));
  const CoupledState s = static_equilibrium(m);
  for (int i : kVoided) ASSERT_LT(s.track_u[m.track.sleeper_dof(i)], 5e-3);
  EXPECT_LE(max_abs(s.track_u - ref.track_u), 1e-9 * max_abs(ref.track_u));
  EXPECT_NEAR(s.force[0], ref.force[0], 1e-9 * ref.force[0]);
  // …and differs from the intact track by far more than that.
  const CoupledState intact = static_equilibrium(model(testing::diff_track_a(kBays)));
  EXPECT_GT(max_abs(s.track_u - intact.track_u), 0.1 * max_abs(intact.track_u));
}

TEST(Voids, GapWiderThanTheDeflectionEqualsNoBallastInTime) {
  const CoupledModel ref_m = model(track_without_ballast(kVoided));
  const CoupledModel m = model(track_with_voids(kVoided, 5e-3));
  for (Scheme k : {Scheme::newmark, Scheme::generalized_alpha}) {
    double max_compression = -1;
    const CoupledState ref = run(ref_m, k, 2e-4, 300);
    const CoupledState s = run(m, k, 2e-4, 300, [&](const CoupledState& st) {
      for (int i : kVoided) max_compression = std::max(max_compression, st.track_u[m.track.sleeper_dof(i)]);
    });
    ASSERT_LT(max_compression, 5e-3);  // never closes
    EXPECT_LE(max_abs(s.track_u - ref.track_u), 1e-9 * max_abs(ref.track_u)) << scheme_name(k);
    EXPECT_LE(max_abs(s.track_v - ref.track_v), 1e-9 * max_abs(ref.track_v)) << scheme_name(k);
    EXPECT_NEAR(s.force[0], ref.force[0], 1e-9 * ref.force[0]) << scheme_name(k);
  }
}

TEST(Voids, IntermediateGapLetsSomeSleepersTouchInStatics) {
  // Gap 0.3 mm on sleepers 18–22; the wheel over sleeper 20, in the middle
  // of the track (the clamped rail ends 13 m away carry nothing). The middle
  // three close and the outer two stay open.
  const std::vector<int> voided{18, 19, 20, 21, 22};
  const double gap = 0.3e-3, mid = 20.5 * kSpacing;
  const CoupledModel m = model(track_with_voids(voided, gap), 30.0, mid);
  const CoupledState s = static_equilibrium(m);
  const Track& t = m.track;
  for (int i : voided) {
    const double d = s.track_u[t.sleeper_dof(i)];
    const bool touches = i >= 19 && i <= 21;
    EXPECT_EQ(d >= gap, touches) << "sleeper " << i << " at " << d * 1e3 << " mm";
    const double f = ballast_force(t, i, s);
    std::printf("sleeper %d: deflection %.4g mm, ballast force %.4g N\n", i, d * 1e3, f);
    if (touches) {
      EXPECT_GT(f, 0.0) << i;
    } else {
      EXPECT_EQ(f, 0.0) << i;
    }
  }
  const auto state = voided_contact_state(t, s.track_u);
  ASSERT_EQ(state.size(), 5u);
  EXPECT_FALSE(state[0].second);
  EXPECT_TRUE(state[2].second);
  // Vertical equilibrium: the ballast forces (full laws) carry the wheel load.
  double sum = 0;
  for (int i = 0; i < t.supports(); ++i) sum += ballast_force(t, i, s);
  EXPECT_NEAR(sum, s.force[0], 1e-6 * s.force[0]);
  // The open sleepers' pads carry nothing, so their sleepers follow the rail.
  for (int i : {18, 22})
    EXPECT_NEAR(s.track_u[t.sleeper_dof(i)], s.track_u[t.support_rail_dof(i)], 1e-9 * max_abs(s.track_u));
  // Between the bonded and the fully hanging cases.
  const double w = s.track_u[t.support_rail_dof(20)];
  EXPECT_GT(w, static_equilibrium(model(testing::diff_track_a(kBays), 30.0, mid)).track_u[t.support_rail_dof(20)]);
  EXPECT_LT(w, static_equilibrium(model(track_without_ballast(voided), 30.0, mid)).track_u[t.support_rail_dof(20)]);
}

TEST(Voids, SleeperImpactsTheBallastInTime) {
  // A hanging sleeper 2.5 bays ahead of the wheel, gap 0.3 mm: it closes as the
  // wheel comes. Its ballast force is zero whenever it is open and positive
  // once it has closed; the sleeper arrives with a speed (an impact).
  const int i = 15;
  const double gap = 0.3e-3;
  const CoupledModel m = model(track_with_voids({i}, gap));
  const Track& t = m.track;
  for (Scheme k : {Scheme::newmark, Scheme::generalized_alpha}) {
    double max_force = 0, impact_speed = 0;
    int open_steps = 0, closed_steps = 0;
    bool was_open = true;
    run(m, k, 1e-4, 1000, [&](const CoupledState& st) {
      const double d = st.track_u[t.sleeper_dof(i)], f = ballast_force(t, i, st);
      if (d < gap) {
        EXPECT_EQ(f, 0.0);
        ++open_steps;
        was_open = true;
      } else {
        ++closed_steps;
        if (was_open) impact_speed = std::max(impact_speed, st.track_v[t.sleeper_dof(i)]);
        was_open = false;
      }
      max_force = std::max(max_force, f);
    });
    std::printf("%s: open %d steps, closed %d, max ballast force %.4g N, impact speed %.3g m/s\n",
                std::string(scheme_name(k)).c_str(), open_steps, closed_steps, max_force, impact_speed);
    EXPECT_GT(open_steps, 10) << scheme_name(k);
    EXPECT_GT(closed_steps, 10) << scheme_name(k);
    EXPECT_GT(max_force, 5e3) << scheme_name(k);
    EXPECT_GT(impact_speed, 1e-3) << scheme_name(k);  // [m/s]
  }
}

TEST(Voids, TimeStepConvergesForAVoidedSleeper) {
  // Gap 0.2 mm under sleepers 14 and 16; the rail deflection at sleeper 15 and
  // the contact force after 20 ms, against Δt/16: the error falls with Δt.
  const CoupledModel m = model(track_with_voids({14, 16}, 0.2e-3));
  const int dof = m.track.support_rail_dof(15);
  const double T = 0.02;
  auto at_T = [&](double dt) {
    const CoupledState s = run(m, Scheme::newmark, dt, static_cast<int>(std::lround(T / dt)));
    return std::pair<double, double>{s.track_u[dof], s.force[0]};
  };
  const auto ref = at_T(0.4e-3 / 16);
  double last = HUGE_VAL;
  for (double dt : {0.4e-3, 0.2e-3, 0.1e-3}) {
    const auto r = at_T(dt);
    const double err = std::abs(r.first - ref.first) / std::abs(ref.first);
    std::printf("void, dt = %g s: relative error of the rail displacement %.3g\n", dt, err);
    EXPECT_LT(err, 0.7 * last) << "dt = " << dt;
    last = err;
  }
  EXPECT_LT(last, 1e-3);
}

TEST(Voids, ModalSchemeRefusesNonlinearSupports) {
  const CoupledModel m = model(track_with_voids({12}, 1e-3));
  IntegratorSettings s;
  s.time.time_step = 1e-4;
  s.scheme.kind = Scheme::modal;
  s.scheme.modal_cutoff = 2000;
  try {
    make_integrator(m, s);
    FAIL() << "no InputError";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("scheme = \"modal\""), std::string::npos) << what;
    EXPECT_NE(what.find("sleeper 13"), std::string::npos) << what;  // support index 12, counted from 1
    EXPECT_NE(what.find("newmark"), std::string::npos) << what;
  }
}

TEST(Voids, LinearisationOpensOrClosesEachVoid) {
  const CoupledModel m = model(track_with_voids({10, 12}, 0.3e-3));
  const CoupledState s = static_equilibrium(m);
  const TrackSpec loaded = linearised_track_spec(m.track, &s.track_u);
  EXPECT_FALSE(loaded.supports[10].ballast_gap.has_value());
  EXPECT_EQ(loaded.supports[10].ballast.stiffness, 0.0);                      // open under the load (2 bays away)
  EXPECT_EQ(loaded.supports[12].ballast, testing::diff_support_a().ballast);  // closed
  const TrackSpec unloaded = linearised_track_spec(m.track);
  EXPECT_EQ(unloaded.supports[12].ballast.stiffness, 0.0);
  const TrackSpec zero = linearised_track_spec(Track(track_with_voids({12}, 0.0)));
  EXPECT_EQ(zero.supports[12].ballast, testing::diff_support_a().ballast);  // a zero gap touches
  EXPECT_EQ(zero.supports, testing::diff_track_a(kBays).supports);
}

}  // namespace
}  // namespace raildyn
