// Complex modal superposition of the track (solver/modal_solver.hpp, DIFF's
// method, seed 002 §3): the exact free decay of one complex mode, the static
// equilibrium as a fixed point (residual-flexibility correction) and its loss
// without the correction, and the contact force against direct Newmark on the
// seed-002 dip (vehicles B and D) converging as the cut-off rises
// (docs/theory.md §6.1, docs/validation.md).

#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <cstdio>
#include <numbers>

#include "raildyn/core/error.hpp"
#include "raildyn/io/case_reader.hpp"
#include "raildyn/io/result_writer.hpp"
#include "raildyn/solver/modal_solver.hpp"
#include "raildyn/solver/newmark.hpp"
#include "raildyn/solver/static_equilibrium.hpp"

#include "../support/cases.hpp"

namespace {

using namespace raildyn;
using cd = std::complex<double>;

/// Track A (`bays` bays) with vehicle B, or D (two B wheels 2.9 m apart), and
/// the flagship-like dip on the mid-span at x = 0.65·bays/2.
CaseSpec short_dip_case(int bays, bool two_wheels, double dt = 2e-5) {
  CaseSpec c = raildyn::testing::diff_case(100 / 3.6, 0.0, dt);
  c.track = raildyn::testing::diff_track_a(bays, 6);
  const double mid = 0.65 * (bays / 2);
  c.irregularities = {CosineDipSpec{0.1e-3, 0.04, mid - 0.02}};
  if (two_wheels) {
    c.vehicle.wheels = {raildyn::testing::diff_wheel_b("w1", 0.0), raildyn::testing::diff_wheel_b("w2", -2.9)};
    c.vehicle.position = mid - 0.5;
    c.duration = 3.5 / c.vehicle.speed;  // w2 passes the dip 0.6 m before the end
  } else {
    c.vehicle.position = mid - 0.5;
    c.duration = 1.0 / c.vehicle.speed;
  }
  return c;
}

/// The modes up to 4 kHz of the 24-bay track A (computed once for the tests).
const ComplexModes& track24_modes(const Track& t) {
  static const ComplexModes m = ModalSolver::track_modes(t, ModalSettings{{2e-5, 0.25, 0.5}, 4000, 0, true});
  return m;
}

template <class Solver>
std::vector<std::vector<double>> forces(Solver& solver, const CoupledModel& m, long steps) {
  solver.start(static_equilibrium(m, 0.0));
  std::vector<std::vector<double>> f(m.wheels());
  for (long n = 0; n < steps; ++n) {
    solver.step();
    for (int j = 0; j < m.wheels(); ++j) f[j].push_back(solver.state().force[j]);
  }
  return f;
}

/// max |P − P_ref| over all wheels and steps, relative to the largest dynamic
/// excursion max |P_ref − P_static| of the reference.
double force_error(const std::vector<std::vector<double>>& p, const std::vector<std::vector<double>>& ref,
                   double p_static) {
  double e = 0, range = 0;
  for (std::size_t j = 0; j < ref.size(); ++j)
    for (std::size_t n = 0; n < ref[j].size(); ++n) {
      e = std::max(e, std::abs(p[j][n] - ref[j][n]));
      range = std::max(range, std::abs(ref[j][n] - p_static));
    }
  return e / range;
}

ModalSettings modal(double dt, double cutoff, bool residual = true) {
  ModalSettings s;
  s.time.time_step = dt;
  s.cutoff = cutoff;
  s.residual = residual;
  return s;
}

// A state made of one complex mode, u = 2 Re(φ a e^{λt}), with the wheel
// lifted off the rail (no contact force), decays exactly as e^{λt} in every
// DOF; velocity and acceleration are 2 Re(λ φ a e^{λt}) and 2 Re(λ² φ a e^{λt}).
// This checks the projection (bi-orthogonality: no other mode is excited) and
// the exact modal integration.
TEST(ModalSolver, FreeDecayOfOneComplexModeIsExact) {
  CaseSpec c = short_dip_case(12, false);
  c.irregularities.clear();
  c.vehicle.position = 3.0;
  const CoupledModel m = assemble(c);
  ModalSolver solver(m, modal(2e-5, 3000));
  ASSERT_GT(solver.pair_count(), 30);
  for (int k : {0, 7, solver.pair_count() - 1}) {
    const ComplexMode& mode = solver.modes()[k];
    const cd a = 1e-4 / mode.shape.cwiseAbs().maxCoeff();  // 0.1 mm amplitude
    CoupledState s0 = static_equilibrium(m, 0.0);
    s0.track_u = 2 * (mode.shape * a).real();
    s0.track_v = 2 * (mode.shape * (mode.lambda * a)).real();
    s0.track_a = 2 * (mode.shape * (mode.lambda * mode.lambda * a)).real();
    s0.vehicle_u.array() -= 0.02;  // 20 mm above the rail
    s0.force.setZero();
    solver.start(s0);
    double err_u = 0, err_v = 0, err_a = 0, top_u = 0, top_v = 0, top_a = 0;
    for (int n = 1; n <= 300; ++n) {
      solver.step();
      ASSERT_EQ(solver.state().force[0], 0.0);
      const cd e = a * std::exp(mode.lambda * (n * 2e-5));
      const Eigen::VectorXd u = 2 * (mode.shape * e).real(), v = 2 * (mode.shape * (mode.lambda * e)).real(),
                            acc = 2 * (mode.shape * (mode.lambda * mode.lambda * e)).real();
      err_u = std::max(err_u, (solver.state().track_u - u).cwiseAbs().maxCoeff());
      err_v = std::max(err_v, (solver.state().track_v - v).cwiseAbs().maxCoeff());
      err_a = std::max(err_a, (solver.state().track_a - acc).cwiseAbs().maxCoeff());
      top_u = std::max(top_u, u.cwiseAbs().maxCoeff());
      top_v = std::max(top_v, v.cwiseAbs().maxCoeff());
      top_a = std::max(top_a, acc.cwiseAbs().maxCoeff());
    }
    EXPECT_LE(err_u, 1e-8 * top_u) << "mode " << k << " at " << mode.damped_frequency() << " Hz";
    EXPECT_LE(err_v, 1e-8 * top_v) << "mode " << k;
    EXPECT_LE(err_a, 1e-8 * top_a) << "mode " << k;
  }
}

// With the residual-flexibility correction the static equilibrium (computed by
// the direct static solver, K u = f) is a fixed point of the modal solver for a
// wheel at rest on a smooth rail: the contact compliance is the exact static
// one. Without the correction the truncated modes' static deflection is
// missing, the rail under the wheel is too stiff and the contact force jumps.
TEST(ModalSolver, ResidualCorrectionKeepsTheStaticEquilibrium) {
  CaseSpec c = short_dip_case(12, false);
  c.irregularities.clear();
  c.vehicle.position = 3.9 - 0.1;  // 0.1 m off the mid-span: inside an element
  c.vehicle.speed = 1e-6;          // at rest (speed must be > 0)
  const CoupledModel m = assemble(c);
  const CoupledState s0 = static_equilibrium(m, 0.0);
  const double p0 = s0.force[0];
  const ComplexModes modes = ModalSolver::track_modes(m.track, modal(2e-5, 2000));
  for (bool residual : {true, false}) {
    ModalSolver solver(m, modal(2e-5, 2000, residual), modes);
    solver.start(s0);
    double dev = 0;
    for (int n = 0; n < 200; ++n) {
      solver.step();
      dev = std::max(dev, std::abs(solver.state().force[0] - p0));
    }
    std::printf("  static wheel, 2 kHz, residual %d: max |P - P_static| = %.3g N (%.3g %%)\n", residual, dev,
                100 * dev / p0);
    if (residual) {
      EXPECT_LE(dev, 1e-7 * p0);
    } else {
      EXPECT_GE(dev, 0.01 * p0);  // > 1 % of the static load: badly wrong
    }
  }
}

// Flagship-like case on a 24-bay track (vehicle B, 0.1 mm × 40 mm dip at
// 100 km/h): the contact force of the modal solver approaches that of direct
// Newmark (same Δt = 2e-5 s) as the cut-off rises; without the residual
// correction it is far off even at the highest cut-off.
TEST(ModalSolver, ContactForceConvergesToNewmarkWithTheCutoff) {
  const CaseSpec c = short_dip_case(24, false);
  const CoupledModel m = assemble(c);
  const long steps = step_count(c);
  NewmarkSolver direct(m, c.time);
  const auto ref = forces(direct, m, steps);
  const double ps = static_equilibrium(m, 0.0).force[0];
  const ComplexModes& modes = track24_modes(m.track);
  std::vector<double> err;
  for (double fc : {1000.0, 2000.0, 4000.0}) {
    ModalSolver s(m, modal(2e-5, fc), modes);
    err.push_back(force_error(forces(s, m, steps), ref, ps));
    std::printf("  vehicle B, cut-off %5.0f Hz (%d modes): max |P_modal - P_newmark| / max |P - P_static| = %.3g\n", fc,
                static_cast<int>(s.modes().size()), err.back());
  }
  for (std::size_t i = 1; i < err.size(); ++i) EXPECT_LT(err[i], err[i - 1]) << "cut-off step " << i;
  EXPECT_LE(err[1], 0.03);  // 2 kHz: within 3 % of the dynamic force range
  EXPECT_LE(err[2], 0.01);  // 4 kHz: within 1 %
  for (int i : {1, 2}) {
    const double fc = i == 1 ? 2000.0 : 4000.0;
    ModalSolver bare(m, modal(2e-5, fc, false), modes);
    const double e_bare = force_error(forces(bare, m, steps), ref, ps);
    std::printf("  vehicle B, %.0f Hz without residual correction: %.3g\n", fc, e_bare);
    EXPECT_GE(e_bare, 3 * err[i]) << fc << " Hz";
  }
}

// Vehicle D (two wheels 2.9 m apart, coupled through the track) over the dip.
TEST(ModalSolver, VehicleDMatchesNewmark) {
  const CaseSpec c = short_dip_case(24, true);
  const CoupledModel m = assemble(c);
  const long steps = step_count(c);
  NewmarkSolver direct(m, c.time);
  const auto ref = forces(direct, m, steps);
  const double ps = static_equilibrium(m, 0.0).force[0];
  const ComplexModes& modes = track24_modes(m.track);
  std::vector<double> err;
  for (double fc : {1000.0, 4000.0}) {
    ModalSolver s(m, modal(2e-5, fc), modes);
    err.push_back(force_error(forces(s, m, steps), ref, ps));
    std::printf("  vehicle D, cut-off %5.0f Hz: max |P_modal - P_newmark| / max |P - P_static| = %.3g\n", fc,
                err.back());
  }
  EXPECT_LT(err[1], err[0]);
  EXPECT_LE(err[1], 0.015);
}

// The run with [solver] scheme = "modal": probes and contact force as direct
// Newmark; input errors name file, line and key.
TEST(ModalSolver, RunWithModalSchemeAndStrictInput) {
  CaseSpec c = short_dip_case(12, false);
  c.output.probes = {ProbeSpec{"rail", ProbeTarget::rail, 0.65 * 6, {ProbeQuantity::displacement}},
                     ProbeSpec{"sl", ProbeTarget::sleeper, 0.65 * 6.5, {ProbeQuantity::displacement}}};
  raildyn::testing::MemoryRecorder rn, rm;
  const RunSummary sn = run(c, &rn);
  c.scheme.kind = Scheme::modal;
  c.scheme.modal_cutoff = 4000;
  const RunSummary sm = run(c, &rm);
  // summary.json says how the run was integrated.
  EXPECT_EQ(summary_json(sn, CaseSpec{}, {}, "")["solver"]["scheme"], "newmark");
  const auto js = summary_json(sm, c, {}, "")["solver"];
  EXPECT_EQ(js["scheme"], "modal");
  EXPECT_GT(sm.modal_modes, 10);
  EXPECT_EQ(js["modes"], sm.modal_modes);
  EXPECT_GT(sm.modal_highest_frequency, 3000);
  EXPECT_LT(sm.modal_highest_frequency, 8000);  // |λ|/2π of the kept modes, cut at 4 kHz (damped)
  EXPECT_EQ(js["window"], "fixed");
  for (const char* ch : {"F_w1_N", "zr_w1_m", "rail_u_m", "sl_u_m"}) {
    const auto a = rn.column(ch), b = rm.column(ch);
    ASSERT_EQ(a.size(), b.size()) << ch;
    double e = 0, top = 0, lo = HUGE_VAL;
    for (std::size_t i = 0; i < a.size(); ++i) {
      ASSERT_TRUE(std::isfinite(b[i])) << ch << " row " << i;
      e = std::max(e, std::abs(a[i] - b[i]));
      top = std::max(top, a[i]);
      lo = std::min(lo, a[i]);
    }
    EXPECT_LE(e, 0.01 * (top - lo)) << ch;
  }

  const std::string base = R"(
[track]
bays = 20
spacing = "0.65 m"
[track.rail]
model = "timoshenko"
bending_stiffness = "6.4 MN m^2"
mass_per_length = "60 kg/m"
shear_stiffness = "250 MN"
rotary_inertia = "0.24 kg m"
[track.pad]
stiffness = "120 MN/m"
damping = "25 kN s/m"
[track.sleeper]
mass = "125 kg"
[track.ballast]
stiffness = "100 MN/m"
damping = "82 kN s/m"
[vehicle]
model = "A"
speed = "100 km/h"
position = "5 m"
[vehicle.wheel]
mass = "567.5 kg"
static_load = "66.2 kN"
[contact]
coefficient = 9.3e10
[solver]
time_step = "2e-5 s"
distance = "1 m"
)";
  const LoadedCase ok =
      load_case_text(base + "scheme = \"modal\"\nmodal_cutoff = \"5 kHz\"\nmodal_count = 50\n", "m.toml");
  EXPECT_EQ(ok.spec.scheme.kind, Scheme::modal);
  EXPECT_DOUBLE_EQ(ok.spec.scheme.modal_cutoff, 5000.0);
  EXPECT_EQ(ok.spec.scheme.modal_count, 50);
  auto message = [&](const std::string& extra) {
    try {
      load_case_text(base + extra, "m.toml");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message("scheme = \"modal\"\n").find("m.toml:"), std::string::npos);
  EXPECT_NE(message("scheme = \"modal\"\n").find("modal_cutoff"), std::string::npos);
  EXPECT_NE(message("scheme = \"modal\"\nmodal_cutoff = \"5 m\"\n").find("solver.modal_cutoff"), std::string::npos);
  EXPECT_NE(message("scheme = \"modal\"\nmodal_count = 0\n").find("solver.modal_count"), std::string::npos);
  EXPECT_NE(message("modal_cutoff = \"5 kHz\"\n").find("only with scheme = \"modal\""), std::string::npos);
  EXPECT_NE(message("scheme = \"modal\"\nmodal_cutoff = \"-1 kHz\"\n").find("solver.modal_cutoff"), std::string::npos);
}

}  // namespace
