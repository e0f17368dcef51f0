// Non-reflecting rail ends (track.ends = "nonreflecting", docs/theory.md §7.4):
// a finite track of a few bays with the semi-infinite periodic track's boundary
// stiffness at its ends is the infinite periodic track.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "../support/diff_track.hpp"
#include "../support/seed001_track.hpp"
#include "../support/track_b.hpp"
#include "raildyn/core/error.hpp"
#include "raildyn/solver/frequency_response.hpp"
#include "raildyn/solver/nonreflecting_ends.hpp"
#include "raildyn/solver/periodic_track.hpp"

namespace raildyn {
namespace {

using testing::diff_track_a;
using testing::diff_track_b;
using testing::seed001_track;

TrackSpec nonreflecting(TrackSpec t) {
  t.left_end = t.right_end = RailEnd::free;
  t.nonreflecting_ends = "test: track.ends";
  return t;
}

/// 20 Hz – 3 kHz, log-spaced, plus 1 Hz steps over the band edges of the
/// pinned–pinned type of the 0.60–0.65 m tracks (Timoshenko ≈ 945 Hz and
/// 2.68 kHz, Euler–Bernoulli (seed 001) ≈ 1.44 kHz).
std::vector<double> band_with_edges() {
  std::vector<double> f;
  for (int i = 0; i < 200; ++i) f.push_back(20 * std::pow(3000.0 / 20, i / 199.0));
  for (double x = 880; x <= 1600; x += 1) f.push_back(x);
  for (double x = 2500; x <= 2900; x += 1) f.push_back(x);
  return f;
}

/// The frequency of f at which the least attenuated wave of `spec`'s
/// infinite track decays least within [lo, hi] (a band edge: the slow wave).
double slowest_decay(const TrackSpec& spec, const std::vector<double>& f, double lo, double hi) {
  const PropagationConstants p = PeriodicTrack(periodic_cell(spec)).propagation_constants(f);
  double best = lo, least = 1e300;
  for (std::size_t i = 0; i < f.size(); ++i)
    if (f[i] >= lo && f[i] <= hi && p.mu[i][0].real() < least) {
      least = p.mu[i][0].real();
      best = f[i];
    }
  return best;
}

struct Worst {
  double relative = 0;  ///< max |α_finite − α_infinite| / |α_infinite|
  double db = 0;        ///< max |ΔdB|
};

Worst compare(const TrackSpec& spec, const std::vector<double>& f) {
  const Track track(nonreflecting(spec));
  const int centre = static_cast<int>(spec.supports.size()) / 2;
  const double L = spec.supports[1].position - spec.supports[0].position;
  Worst w;
  for (double x : {spec.supports[centre].position, spec.supports[centre].position - L / 2}) {
    const auto finite = track_receptance(track, x, x, f);
    const auto infinite = infinite_track_receptance(spec, x, x, f);
    for (std::size_t i = 0; i < f.size(); ++i) {
      w.relative = std::max(w.relative, std::abs(finite[i] - infinite[i]) / std::abs(infinite[i]));
      w.db = std::max(w.db, std::abs(20 * std::log10(std::abs(finite[i]) / std::abs(infinite[i]))));
    }
  }
  return w;
}

// The issue-23 target, exactly: on seed-002 tracks A and B and the seed-001
// track, a 4-bay track with non-reflecting ends has the infinite periodic
// track's direct receptance (above the centre sleeper and at the mid-span
// before it) to round-off from 20 Hz to 3 kHz, including the pinned–pinned
// band edges where the absorbing layers miss by 1–7 dB (measured 1.7e-12,
// 4.2e-12, 3.9e-11 relative, ≤ 3.4e-10 dB).
TEST(NonreflectingEnds, FewBaysAreTheInfiniteTrack) {
  const std::vector<double> f = band_with_edges();
  struct Case {
    const char* name;
    TrackSpec spec;
  };
  for (const Case& k : {Case{"seed-002 track A", diff_track_a(4, 6)}, Case{"seed-002 track B", diff_track_b(4, 6)},
                        Case{"seed-001 track", seed001_track(4, 0.6)}}) {
    std::vector<double> g = f;
    const double edge = slowest_decay(k.spec, f, 880, 1600);
    g.push_back(edge);  // the band edge itself (the grid's slowest-decaying frequency)
    const Worst w = compare(k.spec, g);
    std::printf("%s, 4 bays, non-reflecting ends: worst %.3g relative, %.3g dB (band edge at %.0f Hz)\n", k.name,
                w.relative, w.db, edge);
    EXPECT_LT(w.relative, 1e-8) << k.name;
  }
}

// The shortest tracks (2 and 3 bays) and a long one give the same receptance:
// the continuation, not the track length, decides.
TEST(NonreflectingEnds, LengthDoesNotMatter) {
  const std::vector<double> f = {20, 100, 500, 945, 1500, 2680, 3000};
  for (int bays : {2, 3, 9}) {
    const Worst w = compare(diff_track_a(bays, 6), f);
    EXPECT_LT(w.relative, 1e-8) << bays << " bays";
  }
}

// Without the continuation the same short track is far off (the test can
// fail): 4 free-ended bays differ from the infinite track by more than 3 dB.
TEST(NonreflectingEnds, FreeEndsAloneAreFarOff) {
  const std::vector<double> f = band_with_edges();
  TrackSpec spec = diff_track_a(4, 6);
  spec.left_end = spec.right_end = RailEnd::free;
  const Track track(spec);
  const double x = spec.supports[2].position;
  const auto finite = track_receptance(track, x, x, f);
  const auto infinite = infinite_track_receptance(spec, x, x, f);
  double worst = 0;
  for (std::size_t i = 0; i < f.size(); ++i)
    worst = std::max(worst, std::abs(20 * std::log10(std::abs(finite[i]) / std::abs(infinite[i]))));
  EXPECT_GT(worst, 3.0);
}

// A non-periodic track (a soft support in the middle): with non-reflecting
// ends, 6 and 14 bays around it give the same receptance at the soft support
// (the track beyond the ends is the same periodic track), and it differs from
// the uniform track's.
TEST(NonreflectingEnds, NonPeriodicTrackIndependentOfLength) {
  const std::vector<double> f = {50, 200, 600, 945, 1400, 2680};
  std::vector<std::vector<std::complex<double>>> r;
  for (int bays : {6, 14}) {
    TrackSpec spec = diff_track_a(bays, 6);
    spec.supports[bays / 2].pad.stiffness *= 0.1;  // a worn pad
    const double x = spec.supports[bays / 2].position;
    r.push_back(track_receptance(Track(nonreflecting(spec)), x, x, f));
    if (bays == 6) {
      const auto uniform = infinite_track_receptance(diff_track_a(bays, 6), x, x, f);
      EXPECT_GT(std::abs(r[0][0]) / std::abs(uniform[0]), 1.2);  // the worn pad shows
    }
  }
  for (std::size_t i = 0; i < f.size(); ++i) EXPECT_LT(std::abs(r[1][i] - r[0][i]) / std::abs(r[1][i]), 1e-8) << f[i];
}

// The boundary stiffness is symmetric and passive: Im(uᴴ Z u) ≥ 0 for the
// energy flowing out of the finite track (ω/2 Im(uᴴ Z u) is the power the
// continuation absorbs).
TEST(NonreflectingEnds, BoundaryStiffnessIsPassive) {
  for (const TrackSpec& spec : {diff_track_b(4, 6), seed001_track(4, 0.6)}) {
    const Track track(nonreflecting(spec));
    const NonreflectingEnds ends(track);
    for (int side = 0; side < 2; ++side)
      for (double f : {30.0, 300.0, 945.0, 2000.0}) {
        const Eigen::MatrixXcd z = ends.stiffness(side, f);
        EXPECT_LT((z - z.transpose()).norm(), 1e-12 * z.norm());
        const Eigen::MatrixXcd h = (z - z.adjoint()) / std::complex<double>(0, 2);  // the Hermitian "Im Z"
        const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXcd> es(h);
        EXPECT_GT(es.eigenvalues().minCoeff(), -1e-9 * es.eigenvalues().cwiseAbs().maxCoeff()) << side << " " << f;
      }
  }
}

TEST(NonreflectingEnds, RefusesWhatIsNotDefined) {
  // (Two rails are defined since session 13: test_nonreflecting_two_rails.cpp.)
  TrackSpec overhang = nonreflecting(diff_track_a(4, 6));
  overhang.length += 0.7;  // the rail runs past the last sleeper by more than a bay
  EXPECT_THROW(check_nonreflecting_ends(overhang), InputError);
  TrackSpec one = nonreflecting(diff_track_a(1, 6));
  EXPECT_THROW(check_nonreflecting_ends(one), InputError);
  TrackSpec zone = nonreflecting(diff_track_a(4, 6));
  zone.rail_zones.push_back(RailSectionZone{0.0, 0.2, zone.section});
  EXPECT_THROW(check_nonreflecting_ends(zone), InputError);
  TrackSpec coarse = nonreflecting(diff_track_a(4, 1));
  EXPECT_THROW(check_nonreflecting_ends(coarse), InputError);
  EXPECT_NO_THROW(check_nonreflecting_ends(nonreflecting(diff_track_a(4, 6))));
  EXPECT_THROW(refuse_nonreflecting_ends(nonreflecting(diff_track_a(4, 6)), "a run"), InputError);
  EXPECT_NO_THROW(refuse_nonreflecting_ends(diff_track_a(4, 6), "a run"));
}

}  // namespace
}  // namespace raildyn
