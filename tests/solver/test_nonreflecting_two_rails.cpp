// Non-reflecting rail ends on two rails (track.ends = "nonreflecting",
// docs/theory.md §7.4): the continuation beyond each end is the semi-infinite
// periodic two-rail track, whose 4×4 boundary stiffness couples both rails'
// (w, θ) through the sleepers beyond the cut. A few bays with these ends are
// the infinite periodic two-rail track (direct and cross-rail), and a
// non-periodic interior on one rail embedded in it is independent of the
// finite track's length and converges to a long finite track.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <cstdio>
#include <vector>

#include "../support/diff_track.hpp"
#include "raildyn/core/error.hpp"
#include "raildyn/solver/frequency_response.hpp"
#include "raildyn/solver/nonreflecting_ends.hpp"
#include "raildyn/solver/periodic_track.hpp"

namespace raildyn {
namespace {

using Complex = std::complex<double>;

constexpr double kBay = 0.65;  // seed-002 sleeper spacing [m]

TrackSpec nonreflecting(TrackSpec t) {
  t.left_end = t.right_end = RailEnd::free;
  t.nonreflecting_ends = "test: track.ends";
  return t;
}

TrackSpec rigid_sleepers(int bays) { return raildyn::testing::two_rails_of(raildyn::testing::diff_track_a(bays, 6)); }

/// A concrete beam sleeper (2.6 m, 10 elements) on distributed ballast, with
/// ballast blocks of `blocks` kg per rail seat (0: none).
TrackSpec beam_sleepers(int bays, double blocks = 0) {
  TrackSpec t = raildyn::testing::on_concrete_beam_sleepers(rigid_sleepers(bays));
  if (blocks > 0)
    for (SupportSpec& s : t.supports) {
      s.ballast_mass = blocks;
      s.subgrade = {80e6, 60e3};
    }
  return t;
}

/// Pads of a quarter of the stiffness under the right rail (right_seat): the
/// two rails differ, so the rails' waves mix and Z_L, Z_R are fully coupled.
TrackSpec soft_right_pads(TrackSpec t) {
  for (SupportSpec& s : t.supports) {
    SupportModel r = s.model();
    r.pad.stiffness /= 4;
    s.right_seat = r;
  }
  return t;
}

/// 20 Hz – 3 kHz log-spaced, plus steps over the pinned–pinned band edge.
std::vector<double> band() {
  std::vector<double> f;
  for (int i = 0; i < 120; ++i) f.push_back(20 * std::pow(3000.0 / 20, i / 119.0));
  for (double x = 900; x <= 1000; x += 5) f.push_back(x);
  return f;
}

/// Worst relative difference between the finite track `spec` with
/// non-reflecting ends and the infinite periodic two-rail track, for a force on
/// either rail above the centre sleeper and at the mid-span before it, the
/// responses on both rails at both points; cross-rail values relative to the
/// direct receptance at the same frequency (they can be small).
double worst_against_infinite(const TrackSpec& spec, const std::vector<double>& f) {
  const Track track(nonreflecting(spec));
  const PeriodicTrack inf(periodic_cell(spec));
  const int centre = static_cast<int>(spec.supports.size()) / 2;
  const double x0 = spec.supports.front().position, xs = spec.supports[centre].position;
  const std::vector<double> xs_all = {xs, xs - kBay / 2};
  double worst = 0;
  for (int rf = 0; rf < 2; ++rf)
    for (double xf : xs_all) {
      std::vector<TrackPoint> pr;
      std::vector<RailPosition> resp;
      for (int rr = 0; rr < 2; ++rr)
        for (double x : xs_all) {
          pr.push_back({x, rr, false});
          resp.push_back({x - x0, rr});
        }
      const std::vector<Eigen::MatrixXcd> a = track_point_receptances(track, {{xf, rf, false}}, pr, f);
      const Eigen::MatrixXcd b = inf.receptances({xf - x0, rf}, resp, f);
      const Eigen::Index direct = rf * 2 + (xf == xs ? 0 : 1);
      for (std::size_t i = 0; i < f.size(); ++i)
        for (Eigen::Index j = 0; j < b.cols(); ++j) {
          const Complex fin = a[i](0, j), infi = b(static_cast<Eigen::Index>(i), j);
          worst = std::max(worst, std::abs(fin - infi) / std::abs(b(static_cast<Eigen::Index>(i), direct)));
        }
    }
  return worst;
}

// The issue-23 target on two rails: 4 bays with non-reflecting ends are the
// infinite periodic two-rail track to round-off, 20 Hz – 3 kHz, direct and
// cross-rail, on rigid sleepers, on beam sleepers on distributed ballast (with
// and without ballast blocks) and with different pads under the two rails.
TEST(NonreflectingTwoRails, FewBaysAreTheInfiniteTwoRailTrack) {
  const std::vector<double> f = band();
  struct Case {
    const char* name;
    TrackSpec spec;
  };
  for (const Case& k : {Case{"rigid sleepers", rigid_sleepers(4)},
                        Case{"rigid sleepers, soft right pads", soft_right_pads(rigid_sleepers(4))},
                        Case{"beam sleepers", beam_sleepers(4)},
                        Case{"beam sleepers, soft right pads", soft_right_pads(beam_sleepers(4))},
                        Case{"beam sleepers on ballast blocks", beam_sleepers(4, 150)}}) {
    const double w = worst_against_infinite(k.spec, f);
    std::printf("two rails, %s, 4 bays, non-reflecting ends: worst %.3g relative\n", k.name, w);
    EXPECT_LT(w, 1e-8) << k.name;
  }
}

/// The receptance between (x, rail rf) and (x, rail rr) of the finite track
/// with the ends' Z added, solved densely: with `cross` false only each
/// rail's own (w, θ) block of Z (no coupling through the sleepers beyond).
Complex dense_receptance(const Track& track, const NonreflectingEnds& ends, double x, int rf, int rr, double f,
                         bool cross) {
  const double w = 2 * 3.141592653589793 * f;
  Eigen::MatrixXcd D = Eigen::MatrixXd(track.stiffness()).cast<Complex>() -
                       w * w * Eigen::MatrixXd(track.mass()).cast<Complex>() +
                       Complex(0, w) * Eigen::MatrixXd(track.viscous_damping()).cast<Complex>();
  if (track.structural_damping().nonZeros() > 0)
    D += Complex(0, 1) * Eigen::MatrixXd(track.structural_damping()).cast<Complex>();
  for (int side = 0; side < 2; ++side) {
    const Eigen::MatrixXcd z = ends.stiffness(side, f);
    const std::vector<int>& d = ends.dofs(side);
    for (int a = 0; a < 4; ++a)
      for (int b = 0; b < 4; ++b)
        if (cross || a / 2 == b / 2) D(d[static_cast<std::size_t>(a)], d[static_cast<std::size_t>(b)]) += z(a, b);
  }
  const RailInterpolation pf = track.rail_at(x, rf), pr = track.rail_at(x, rr);
  Eigen::VectorXcd load = Eigen::VectorXcd::Zero(track.dofs());
  for (int k = 0; k < 4; ++k)
    if (pf.dofs[k] >= 0) load[pf.dofs[k]] += pf.w[k];
  const Eigen::VectorXcd u = D.partialPivLu().solve(load);
  Complex r = 0;
  for (int k = 0; k < 4; ++k)
    if (pr.dofs[k] >= 0) r += pr.w[k] * u[pr.dofs[k]];
  return r;
}

// The boundary stiffness is 4×4 on both rails' (w, θ), symmetric and passive,
// and its cross-rail block matters (the test can fail): the same 4 bays with
// only each rail's own block of Z (the rails uncoupled beyond the cut) miss
// the infinite track's receptances at 30–300 Hz by 2.9e-3 of the direct
// receptance, while the full Z, solved the same (dense) way, meets them to
// 3.7e-14 (measured).
TEST(NonreflectingTwoRails, CrossRailBlockOfTheBoundaryStiffnessMatters) {
  const TrackSpec spec = soft_right_pads(rigid_sleepers(4));
  const Track track(nonreflecting(spec));
  const NonreflectingEnds ends(track);
  for (int side = 0; side < 2; ++side) {
    ASSERT_EQ(ends.dofs(side).size(), 4u);
    for (double f : {30.0, 300.0, 945.0, 2000.0}) {
      const Eigen::MatrixXcd z = ends.stiffness(side, f);
      EXPECT_LT((z - z.transpose()).norm(), 1e-12 * z.norm());
      const Eigen::MatrixXcd h = (z - z.adjoint()) / Complex(0, 2);  // passive: ω/2 uᴴ Im Z u ≥ 0 absorbed
      const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXcd> es(h);
      EXPECT_GT(es.eigenvalues().minCoeff(), -1e-9 * es.eigenvalues().cwiseAbs().maxCoeff()) << side << " " << f;
    }
  }
  const PeriodicTrack inf(periodic_cell(spec));
  const double x = spec.supports[2].position, x0 = spec.supports.front().position;
  double full = 0, uncoupled = 0;
  for (double f : {30.0, 60.0, 100.0, 300.0})
    for (int rr = 0; rr < 2; ++rr) {
      const Complex exact = inf.receptances({x - x0, 0}, {{x - x0, rr}}, {f})(0, 0);
      const Complex scale = inf.receptances({x - x0, 0}, {{x - x0, 0}}, {f})(0, 0);
      full = std::max(full, std::abs(dense_receptance(track, ends, x, 0, rr, f, true) - exact) / std::abs(scale));
      uncoupled =
          std::max(uncoupled, std::abs(dense_receptance(track, ends, x, 0, rr, f, false) - exact) / std::abs(scale));
    }
  std::printf("4 bays, two rails: full Z %.3g, without its cross-rail block %.3g (relative)\n", full, uncoupled);
  EXPECT_LT(full, 1e-8);
  EXPECT_GT(uncoupled, 1e-3);
}

// A non-periodic interior on the left rail only (a hinge joint and a worn
// left pad at the centre sleeper), on beam sleepers: with non-reflecting ends
// 6 and 12 bays give the same receptances (the continuation, not the length,
// decides), and a long clamped finite track (300 bays) converges to them.
TEST(NonreflectingTwoRails, OneRailDefectEmbeddedInTheEndlessTrack) {
  const std::vector<double> f = {60, 150, 400, 700, 1500, 2500};
  auto defect = [](int bays) {
    TrackSpec t = beam_sleepers(bays);
    const int c = bays / 2;
    SupportSpec& s = t.supports[static_cast<std::size_t>(c)];
    s.right_seat = s.model();
    s.pad.stiffness *= 0.1;  // the left seat's pad, worn
    JointSpec j;
    j.position = s.position + 0.5 * kBay;
    j.rotational_stiffness = 2e5;
    j.shear_stiffness = 5e8;
    j.rail = 0;
    t.joints.push_back(j);
    t.non_periodic.push_back("test: a joint and a worn pad");
    return t;
  };
  std::vector<std::vector<Eigen::MatrixXcd>> r;
  for (int bays : {6, 12, 300}) {
    TrackSpec spec = defect(bays);
    const double xs = spec.supports[static_cast<std::size_t>(bays / 2)].position;
    const std::vector<TrackPoint> pr = {{xs, 0, false}, {xs, 1, false}, {xs + kBay, 0, false}, {xs + kBay, 1, false}};
    // Positions relative to the centre sleeper: the tracks have different lengths.
    const Track track(bays == 300 ? spec : nonreflecting(spec));
    r.push_back(track_point_receptances(track, {{xs, 0, false}, {xs + kBay, 1, false}}, pr, f));
  }
  for (std::size_t i = 0; i < f.size(); ++i)
    for (Eigen::Index e = 0; e < 2; ++e)
      for (Eigen::Index j = 0; j < 4; ++j) {
        const Complex scale = r[1][i](e, e == 0 ? 0 : 3);  // the direct receptance of that force
        EXPECT_LT(std::abs(r[0][i](e, j) - r[1][i](e, j)), 1e-8 * std::abs(scale)) << f[i] << " Hz";
        EXPECT_LT(std::abs(r[2][i](e, j) - r[1][i](e, j)), 0.01 * std::abs(scale)) << f[i] << " Hz";
      }
  // The defect shows: the left rail's direct receptance at the worn pad
  // differs from the uniform track's.
  const TrackSpec uniform = beam_sleepers(6);
  const double xs = uniform.supports[3].position;
  const auto u = track_point_receptances(Track(nonreflecting(uniform)), {{xs, 0, false}}, {{xs, 0, false}}, f);
  EXPECT_GT(std::abs(r[1][0](0, 0)) / std::abs(u[0](0, 0)), 1.1);
}

TEST(NonreflectingTwoRails, RefusesBallastShear) {
  TrackSpec shear = nonreflecting(rigid_sleepers(4));
  for (SupportSpec& s : shear.supports) {
    s.ballast_mass = 200;
    s.subgrade = {80e6, 60e3};
    s.ballast_shear = {10e6, 1e3};
  }
  EXPECT_THROW(check_nonreflecting_ends(shear), InputError);
  EXPECT_NO_THROW(check_nonreflecting_ends(nonreflecting(beam_sleepers(4))));
}

}  // namespace
}  // namespace raildyn
