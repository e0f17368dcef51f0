// The solvers on a track with massless internal DOFs (DIFF track model B:
// three-parameter pads, four-parameter ballast; docs/theory.md §1.6): static
// equilibrium, Newmark (static start, hammer test vs frequency response),
// modes with a singular mass matrix, the infinite periodic track, and the
// seed-002 target "track models A and B give nearly the same contact force".
#include <gtest/gtest.h>

#include "raildyn/core/error.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdio>
#include <numbers>

#include "../support/cases.hpp"
#include "../support/track_b.hpp"
#include "raildyn/solver/frequency_response.hpp"
#include "raildyn/solver/hammer_test.hpp"
#include "raildyn/solver/modes.hpp"
#include "raildyn/solver/periodic_track.hpp"
#include "raildyn/solver/static_equilibrium.hpp"

namespace raildyn {
namespace {

using Complex = std::complex<double>;
using testing::diff_case;
using testing::diff_support_a;
using testing::diff_support_b;
using testing::diff_track_a;
using testing::diff_track_b;
using testing::MemoryRecorder;
using testing::with_support;

constexpr double kBay = 0.65;
double rel(Complex a, Complex b) { return std::abs(a - b) / std::abs(b); }

TEST(SupportModelsSolver, StaticEquilibriumEqualsKelvinWithTheSeriesStiffness) {
  // Model B's static stiffnesses are those of model A (120 and 100 MN/m):
  // the same static contact force, compression and rail deflection.
  CaseSpec a = diff_case(100 / 3.6, 0.0), b = a;
  b.track = diff_track_b();
  const CoupledModel ma = assemble(a), mb = assemble(b);
  const CoupledState sa = static_equilibrium(ma), sb = static_equilibrium(mb);
  EXPECT_NEAR(sb.force[0], 66.2e3, 1e-9 * 66.2e3);
  EXPECT_NEAR(sb.compression[0], sa.compression[0], 1e-10 * sa.compression[0]);
  const double wa = ma.track.rail_value(sa.track_u, ma.track.rail_at(20.0)),
               wb = mb.track.rail_value(sb.track_u, mb.track.rail_at(20.0));
  EXPECT_NEAR(wb, wa, 1e-9 * wa);
  // The sleeper deflection too (pad and ballast carry the same static force).
  const int ka = ma.track.nearest_support(20.0);
  EXPECT_NEAR(sb.track_u[mb.track.sleeper_dof(ka)], sa.track_u[ma.track.sleeper_dof(ka)],
              1e-9 * sa.track_u[ma.track.sleeper_dof(ka)]);
}

TEST(SupportModelsSolver, SlowRunOnSmoothTrackBStaysStaticFromTheFirstStep) {
  // Inconsistent start (SPEC §4) with massless DOFs: the static state is a
  // consistent start (all rates zero), nothing is computed from M⁻¹.
  CaseSpec c = diff_case(1.0, 0.05);
  c.track = diff_track_b();
  MemoryRecorder rec;
  run(c, &rec);
  const std::vector<double> f = rec.column("F_w1_N");
  ASSERT_GT(f.size(), 100u);
  double worst = 0;
  for (double v : f) worst = std::max(worst, std::abs(v - 66.2e3));
  std::printf("track B, 1 m/s: max |F - W| = %.3e N\n", worst);
  EXPECT_LT(worst, 1e-3 * 66.2e3);
  // The first steps are static to round-off (at 1 m/s the wheel moves 20 µm per step).
  for (std::size_t i = 0; i < 5; ++i) EXPECT_NEAR(f[i], 66.2e3, 1e-4 * 66.2e3) << "step " << i;
}

TEST(SupportModelsSolver, HammerTestAgreesWithTheFrequencyResponse) {
  // The Newmark hammer test on track B (massless DOFs: the initial
  // acceleration only on the DOFs with mass) against the direct solve. Newmark
  // (trapezoidal) maps ω to Ω = (2/Δt) tan(ωΔt/2) for the first-order
  // (massless) equations as for the second-order ones, so at Ω they agree to
  // the truncation of the record. (Track B keeps more slowly decaying
  // high-frequency rail motion than track A, whose pad dashpot acts on the
  // rail directly: its truncation error is 1e-3 at 0.5 s, 2e-4 at 1 s, against
  // 3e-6 for track A at 0.25 s.)
  const Track t(diff_track_b(30));
  const double x_f = 15.5 * kBay, x_t = x_f + 1.3;
  HammerOptions o;
  o.time_step = 1e-5;
  o.duration = 0.5;
  const HammerTestResult h = simulated_hammer_test(t, x_f, {x_f, x_t}, o);
  for (std::size_t s = 0; s < 2; ++s) {
    std::vector<double> f, warped;
    std::vector<std::size_t> k_of;
    for (std::size_t k = 0; k < h.frequency.size(); ++k)
      if (h.frequency[k] >= 20 && h.frequency[k] <= 1500) {
        f.push_back(h.frequency[k]);
        warped.push_back(std::tan(std::numbers::pi * h.frequency[k] * o.time_step) / (std::numbers::pi * o.time_step));
        k_of.push_back(k);
      }
    const double xr = s == 0 ? x_f : x_t;
    const auto direct = track_receptance(t, x_f, xr, f), direct_w = track_receptance(t, x_f, xr, warped);
    double mag = 0, exact = 0;
    for (std::size_t i = 0; i < f.size(); ++i) {
      const Complex a = h.frf[s][k_of[i]];
      mag = std::max(mag, std::abs(std::abs(a) / std::abs(direct[i]) - 1));
      exact = std::max(exact, rel(a, direct_w[i]));
    }
    std::printf("sensor %zu: |H| error %.3e, vs warped direct solve %.3e\n", s, mag, exact);
    // |H| at ω: Newmark's frequency warping (ωΔt)²/12 ≈ 7e-4 at 1.5 kHz, a few %
    // near the sharp features at 1.42 / 1.49 kHz; at Ω: the record truncation.
    EXPECT_LT(mag, 0.1) << "sensor " << s;
    EXPECT_LT(exact, 2e-3) << "sensor " << s;
  }
}

/// Finite eigenvalues ω² of (K, M) by the dense QZ algorithm (independent of
/// the condensation in modes.cpp), ascending.
std::vector<double> qz_finite_eigenvalues(const Track& t, int* infinite) {
  const Eigen::MatrixXd K(t.stiffness()), M(t.mass());
  Eigen::GeneralizedEigenSolver<Eigen::MatrixXd> qz(K, M, false);
  std::vector<double> lam;
  *infinite = 0;
  for (Eigen::Index i = 0; i < K.rows(); ++i) {
    const Complex a = qz.alphas()(i);
    const double b = qz.betas()(i);
    if (std::abs(b) <= 1e-12 * std::abs(a)) {
      ++*infinite;
      continue;
    }
    lam.push_back((a / b).real());
  }
  std::sort(lam.begin(), lam.end());
  return lam;
}

TEST(SupportModelsSolver, ModesWithMasslessDofsAgreeWithTheQzAlgorithm) {
  const Track t(diff_track_b(12));
  ASSERT_EQ(t.massless_dofs(), 24);
  int infinite = 0;
  const std::vector<double> lam = qz_finite_eigenvalues(t, &infinite);
  EXPECT_EQ(infinite, t.massless_dofs());
  EXPECT_EQ(static_cast<int>(lam.size()), t.dofs() - t.massless_dofs());
  // All finite modes (dense, condensed) and the Spectra ones up to 3 kHz.
  const Modes dense = dense_modes(t.mass(), t.stiffness());
  ASSERT_EQ(dense.omega.size(), static_cast<Eigen::Index>(lam.size()));
  for (std::size_t j = 0; j < lam.size(); ++j)
    EXPECT_NEAR(dense.omega(static_cast<Eigen::Index>(j)) * dense.omega(static_cast<Eigen::Index>(j)), lam[j],
                1e-8 * lam[j])
        << "mode " << j + 1;
  ModeOptions o;
  o.f_max = 3000;
  o.block = 16;  // several shifts
  const Modes sparse = sparse_modes(t.mass(), t.stiffness(), o);
  int below = 0;
  while (below < static_cast<int>(lam.size()) && std::sqrt(lam[below]) / (2 * std::numbers::pi) <= 3000) ++below;
  ASSERT_EQ(sparse.omega.size(), below);
  ASSERT_GT(below, 30);
  EXPECT_EQ(modes_below(t.mass(), t.stiffness(), 3000), below);
  for (int j = 0; j < below; ++j) EXPECT_NEAR(sparse.omega(j) * sparse.omega(j), lam[j], 1e-8 * lam[j]) << j + 1;
  // Full shapes (massless entries restored): K φ = ω² M φ in every row, Φᵀ M Φ = I.
  const Eigen::MatrixXd& P = sparse.shapes;
  ASSERT_EQ(P.rows(), t.dofs());
  const Eigen::MatrixXd R = t.stiffness() * P - t.mass() * P * sparse.omega.cwiseAbs2().asDiagonal();
  const Eigen::MatrixXd KP = t.stiffness() * P;
  EXPECT_LT(R.cwiseAbs().maxCoeff(), 1e-8 * KP.cwiseAbs().maxCoeff());
  const Eigen::MatrixXd G = P.transpose() * (t.mass() * P);
  EXPECT_LT((G - Eigen::MatrixXd::Identity(below, below)).cwiseAbs().maxCoeff(), 1e-8);
  for (int i = 0; i < t.supports(); ++i)  // the massless nodes move with the modes
    EXPECT_GT(P.row(t.pad_node_dof(i)).cwiseAbs().maxCoeff(), 0.0);
}

TEST(SupportModelsSolver, UndampedModesOfTrackBAreThoseOfTrackA) {
  // Without damping, a massless node between two springs is a series spring:
  // (K, M) of model B condenses exactly to model A (120 and 100 MN/m). The
  // real modes therefore do not see the difference between the models (it is
  // all in the damping, docs/validation.md).
  ModeOptions o;
  o.f_max = 2000;
  const Track a(diff_track_a(40)), b(diff_track_b(40));
  const Modes ma = sparse_modes(a.mass(), a.stiffness(), o), mb = sparse_modes(b.mass(), b.stiffness(), o);
  ASSERT_EQ(ma.omega.size(), mb.omega.size());
  for (Eigen::Index j = 0; j < ma.omega.size(); ++j) EXPECT_NEAR(mb.omega(j), ma.omega(j), 1e-8 * ma.omega(j)) << j;
}

TEST(SupportModelsSolver, InfinitePeriodicTrackBAgreesWithALongFiniteTrack) {
  const TrackSpec spec = diff_track_b(200, 6);
  const std::vector<double> f = {0, 30, 107, 307, 600, 945, 2000};
  const double x = 100 * kBay + 0.1;
  const auto finite = track_receptance(Track(spec), x, x + 0.05, f);
  const auto infinite = infinite_track_receptance(spec, x, x + 0.05, f);
  const PropagationConstants mu = PeriodicTrack(periodic_cell(spec)).propagation_constants(f);
  // The finite track's end reflections come back attenuated by e^{−2·100 Re μ}
  // (the point is 100 bays from each end): near pinned–pinned (945 Hz) and at
  // 2 kHz the waves hardly decay, elsewhere the two agree to 1e-4 or better.
  for (std::size_t i = 0; i < f.size(); ++i) {
    const double bound = 5 * std::exp(-200 * mu.mu[i][0].real());
    EXPECT_LT(rel(finite[i], infinite[i]), bound + 1e-10) << f[i] << " Hz";
    if (bound < 1e-5) {
      EXPECT_LT(rel(finite[i], infinite[i]), 1e-4) << f[i] << " Hz";
    }
  }
  int tight = 0;
  for (std::size_t i = 0; i < f.size(); ++i) tight += 5 * std::exp(-200 * mu.mu[i][0].real()) < 1e-5;
  EXPECT_GE(tight, 4);
  // The cell keeps the model: a periodic track A differs from B.
  const auto infinite_a = infinite_track_receptance(diff_track_a(200, 6), x, x + 0.05, f);
  EXPECT_GT(rel(infinite_a[3], infinite[3]), 0.01);
  // Mixed supports are not periodic.
  TrackSpec mixed = spec;
  mixed.supports[7] = diff_support_a();
  mixed.supports[7].position = spec.supports[7].position;
  EXPECT_THROW(periodic_cell(mixed), raildyn::InputError);
}

TEST(SupportModelsSolver, TrackModelsAAndBGiveNearlyTheSameImpactForce) {
  // Seed 002 target (3) on the flagship dip (0.1 mm × 40 mm at 100 km/h,
  // vehicle B; docs/validation.md "Track model B"): the extremes agree to
  // 1 % (measured on the full example: 94.90 vs 95.30 kN, 38.95 vs 39.04 kN);
  // after the impact track B rings longer near pinned–pinned (its pad dashpot
  // is behind the series spring: less damping of the rail at 1 kHz).
  auto force = [](const TrackSpec& track) {
    CaseSpec c = diff_case(100 / 3.6, 1.5 / (100 / 3.6));
    c.track = track;
    c.vehicle.position = 29.0;
    c.irregularities = {testing::flagship_dip()};
    MemoryRecorder rec;
    run(c, &rec);
    return rec.column("F_w1_N");
  };
  const std::vector<double> a = force(diff_track_a()), b = force(diff_track_b());
  ASSERT_EQ(a.size(), b.size());
  const auto ia = std::max_element(a.begin(), a.end()) - a.begin();
  const double max_a = a[ia], max_b = *std::max_element(b.begin(), b.end());
  const double min_a = *std::min_element(a.begin(), a.end()), min_b = *std::min_element(b.begin(), b.end());
  std::printf("P_max A %.1f N, B %.1f N; P_min A %.1f N, B %.1f N\n", max_a, max_b, min_a, min_b);
  EXPECT_GT(max_a, 90e3);
  EXPECT_NEAR(max_b, max_a, 0.01 * max_a);
  EXPECT_NEAR(min_b, min_a, 0.01 * min_a);
  // Ringing 5–25 ms after the peak (250 steps = 5 ms).
  auto ringing = [&](const std::vector<double>& f) {
    double m = 0;
    for (auto k = ia + 250; k < ia + 1250 && k < static_cast<long>(f.size()); ++k)
      m = std::max(m, std::abs(f[k] - 66.2e3));
    return m;
  };
  std::printf("ringing 5-25 ms after the peak: A %.1f N, B %.1f N\n", ringing(a), ringing(b));
  EXPECT_GT(ringing(b), ringing(a));
}

}  // namespace
}  // namespace raildyn
