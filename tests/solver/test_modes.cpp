// Real modes of the track (solver/modes.hpp): Spectra shift-invert vs the dense
// generalized eigensolver, M-orthonormality, completeness by inertia, the
// count option, and the classic resonance bands of seed-002 track A
// (docs/validation.md).

#include <gtest/gtest.h>

#include "raildyn/core/error.hpp"

#include <cmath>
#include <stdexcept>

#include "raildyn/solver/modes.hpp"

#include "../support/diff_track.hpp"

namespace {

using namespace raildyn;

TEST(Modes, SpectraAgreesWithDenseSolverOnAShortTrack) {
  const Track track(raildyn::testing::diff_track_a(12));
  const Modes dense = dense_modes(track.mass(), track.stiffness());
  ModeOptions o;
  o.f_max = 3000;
  o.block = 16;  // several shifts
  const Modes sparse = sparse_modes(track.mass(), track.stiffness(), o);
  const Eigen::VectorXd fd = dense.frequencies(), fs = sparse.frequencies();
  int below = 0;
  while (below < fd.size() && fd(below) <= 3000) ++below;
  ASSERT_EQ(fs.size(), below);
  ASSERT_GT(below, 30);
  EXPECT_GT(sparse.shifts, 2);
  for (int j = 0; j < below; ++j) {
    EXPECT_NEAR(fs(j), fd(j), 1e-8 * fd(j)) << "mode " << j + 1;
    // Shapes up to sign, where the mode is separated from its neighbours.
    const double lo = j > 0 ? fd(j) - fd(j - 1) : HUGE_VAL, hi = j + 1 < fd.size() ? fd(j + 1) - fd(j) : HUGE_VAL;
    if (std::min(lo, hi) > 1e-4 * fd(j)) {
      const double overlap = dense.shapes.col(j).dot(track.mass() * sparse.shapes.col(j));
      EXPECT_NEAR(std::abs(overlap), 1.0, 1e-6) << "mode " << j + 1;
    }
  }
  EXPECT_EQ(modes_below(track.mass(), track.stiffness(), 3000), below);
}

TEST(Modes, AreMassOrthonormalAndCompleteOnTheFlagshipTrack) {
  const Track track(raildyn::testing::diff_track_a());
  ModeOptions o;
  o.f_min = 100;
  o.f_max = 1500;
  const Modes m = sparse_modes(track.mass(), track.stiffness(), o);
  const int n = static_cast<int>(m.omega.size());
  EXPECT_EQ(n, modes_below(track.mass(), track.stiffness(), 1500) - modes_below(track.mass(), track.stiffness(), 100));
  const Eigen::MatrixXd G = m.shapes.transpose() * (track.mass() * m.shapes);
  EXPECT_LT((G - Eigen::MatrixXd::Identity(n, n)).cwiseAbs().maxCoeff(), 1e-8);
  // K-orthogonality: Φᵀ K Φ = diag(ω²).
  const Eigen::MatrixXd H = m.shapes.transpose() * (track.stiffness() * m.shapes);
  const Eigen::VectorXd w2 = m.omega.cwiseProduct(m.omega);
  EXPECT_LT((H - Eigen::MatrixXd(w2.asDiagonal())).cwiseAbs().maxCoeff(), 1e-8 * w2.maxCoeff());
  for (int j = 1; j < n; ++j) EXPECT_LE(m.omega(j - 1), m.omega(j));
  EXPECT_GE(m.frequencies()(0), 100.0);
  EXPECT_LE(m.frequencies()(n - 1), 1500.0);
}

TEST(Modes, CountGivesTheLowestModesAboveFmin) {
  const Track track(raildyn::testing::diff_track_a(30));
  ModeOptions all;
  all.f_max = 1200;
  const Modes a = sparse_modes(track.mass(), track.stiffness(), all);
  ModeOptions some;
  some.f_min = 300;
  some.count = 7;
  const Modes s = sparse_modes(track.mass(), track.stiffness(), some);
  ASSERT_EQ(s.omega.size(), 7);
  int first = 0;
  while (a.frequencies()(first) < 300) ++first;
  for (int j = 0; j < 7; ++j) EXPECT_NEAR(s.frequencies()(j), a.frequencies()(first + j), 1e-9 * s.frequencies()(j));
}

TEST(Modes, RejectsBadOptions) {
  const Track track(raildyn::testing::diff_track_a(5));
  ModeOptions o;
  o.f_min = 500;
  o.f_max = 500;
  EXPECT_THROW(sparse_modes(track.mass(), track.stiffness(), o), raildyn::InputError);
  ModeOptions unbounded;  // neither f_max nor count
  EXPECT_THROW(sparse_modes(track.mass(), track.stiffness(), unbounded), raildyn::InputError);
}

// Seed-002 track A, 100 bays: a long track has one mode per bay in each
// propagating band (docs/validation.md: receptance peaks 107 Hz full track,
// 307 Hz rail on pads, pinned–pinned 945 Hz).
TEST(Modes, SeedTrackAHasTheClassicBands) {
  const Track track(raildyn::testing::diff_track_a());
  ModeOptions o;
  o.f_max = 1500;
  const Modes m = sparse_modes(track.mass(), track.stiffness(), o);
  const Eigen::VectorXd f = m.frequencies();
  std::vector<ModeParticipation> p;
  for (Eigen::Index j = 0; j < f.size(); ++j) p.push_back(mode_participation(track, m.shapes.col(j)));
  for (const auto& q : p) {
    EXPECT_NEAR(q.rail_energy + q.sleeper_energy + q.ballast_energy, 1.0, 1e-12);
    EXPECT_EQ(q.ballast_energy, 0.0);  // no ballast masses in track A
  }
  // Lower band: 100 modes (one per sleeper), rail and sleepers in phase; upper
  // band starts above a stop band; no modes between 210 and 320 Hz.
  int lower = 0, gap = 0, sleeper_mode = -1;
  for (Eigen::Index j = 0; j < f.size(); ++j) {
    if (f(j) >= 50 && f(j) <= 210) {
      ++lower;
      EXPECT_GT(p[j].rail_sleeper_correlation, 0.99) << f(j);
      if (sleeper_mode < 0 || p[j].sleeper_energy > p[sleeper_mode].sleeper_energy) sleeper_mode = static_cast<int>(j);
    }
    if (f(j) > 210 && f(j) < 320) ++gap;
  }
  EXPECT_EQ(lower, 100);
  EXPECT_EQ(gap, 0);
  ASSERT_GE(sleeper_mode, 0);
  EXPECT_GT(p[sleeper_mode].sleeper_energy, 0.99);  // sleepers bouncing between pad and ballast
  EXPECT_GT(f(sleeper_mode), 190.0);

  const std::vector<ClassicResonance> c = classic_resonances(f, p);
  ASSERT_EQ(c.size(), 3u);
  EXPECT_EQ(c[0].name, "full_track_on_ballast");
  EXPECT_EQ(c[0].mode, 0);
  // k = 0 two-mass estimate: rail 60·0.65 kg on the pad, sleeper 125 kg on the ballast → 121 Hz and 328 Hz.
  EXPECT_NEAR(c[0].f, 121.0, 2.0);
  EXPECT_GT(p[c[0].mode].sleeper_energy, 0.6);
  EXPECT_EQ(c[1].name, "rail_on_pads");
  EXPECT_NEAR(c[1].f, 323.5, 5.0);
  EXPECT_LT(p[c[1].mode].rail_sleeper_correlation, -0.99);
  EXPECT_EQ(c[2].name, "pinned_pinned");
  EXPECT_NEAR(c[2].f, 944.0, 0.01 * 944);  // Timoshenko span formula (docs/validation.md)
  EXPECT_GT(p[c[2].mode].midspan_share, 0.95);
  // Rail-on-pads band: about one mode per bay up to pinned–pinned, then a stop band.
  int upper = 0, stop = 0;
  for (Eigen::Index j = 0; j < f.size(); ++j) {
    if (f(j) >= 320 && f(j) <= c[2].f + 1e-9) ++upper;
    if (f(j) > c[2].f + 1e-9 && f(j) < 1000) ++stop;
  }
  EXPECT_NEAR(upper, 99, 2);
  EXPECT_EQ(stop, 0);
}

}  // namespace
