// Absorbing rail ends (docs/theory.md §1.11) in the frequency domain: a short
// finite track with absorbing ends against the infinite periodic track.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "../support/diff_track.hpp"
#include "../support/seed001_track.hpp"
#include "../support/track_b.hpp"
#include "raildyn/solver/frequency_response.hpp"
#include "raildyn/solver/periodic_track.hpp"
#include "raildyn/track/absorbing_layer.hpp"

namespace raildyn {
namespace {

using testing::diff_track_a;
using testing::diff_track_b;
using testing::seed001_track;

std::vector<double> log_grid(double lo, double hi, int n) {
  std::vector<double> f;
  for (int i = 0; i < n; ++i) f.push_back(lo * std::pow(hi / lo, i / (n - 1.0)));
  return f;
}

TrackSpec with_layer(TrackSpec t, const AbsorbingTarget& target = {}) {
  AbsorbingTarget tg = target;
  tg.spacing = t.supports[1].position - t.supports[0].position;
  t.absorbing = absorbing_layer_design(t.section, tg);
  return t;
}

struct Comparison {
  double reached = 0;     ///< worst |dB| where the track's own waves decay ≥ 20 dB before the layers
  double everywhere = 0;  ///< worst |dB| over the whole band
};

/// `spec` (with or without layers) against the infinite track, above the
/// centre sleeper and at the mid-span after it. "Reached": the frequencies at
/// which the least attenuated wave of the infinite track loses ≥ 20 dB on the
/// way from the centre to the inner edge of a layer of length `layer` and
/// back (2 · 8.686 Re μ₁ · cells); elsewhere the infinite track's response
/// depends on track farther away than the short track has.
Comparison compare(const TrackSpec& spec, double spacing, double layer, const std::vector<double>& f) {
  TrackSpec plain = spec;
  plain.absorbing = {};
  const PeriodicTrack inf(periodic_cell(plain));
  const PropagationConstants mu = inf.propagation_constants(f);
  const double cells = (0.5 * spec.length - layer) / spacing;
  const Track track(spec);
  const int centre = static_cast<int>(spec.supports.size()) / 2;
  Comparison c;
  for (double x : {spec.supports[centre].position, spec.supports[centre].position + spacing / 2}) {
    const auto finite = track_receptance(track, x, x, f);
    const auto infinite = infinite_track_receptance(plain, x, x, f);
    for (std::size_t i = 0; i < f.size(); ++i) {
      const double db = std::abs(20 * std::log10(std::abs(finite[i]) / std::abs(infinite[i])));
      c.everywhere = std::max(c.everywhere, db);
      if (2 * 8.686 * mu.mu[i][0].real() * cells >= 20) c.reached = std::max(c.reached, db);
    }
  }
  return c;
}

// On seed-002 tracks A and B and the seed-001 track, a 60-bay track with the
// default absorbing ends is closer to the infinite track's direct receptance
// (20 Hz – 3 kHz) than the same track with clamped ends — measured 2.7, 5.7,
// 1.3 dB against 4.2, 11.0, 1.8 dB — and within 1 dB (measured 0.68, 0.95,
// 0.45 dB) wherever the track's own waves decay by ≥ 20 dB on the way to the
// layers and back. Not within the 0.5 dB everywhere: at the
// pinned–pinned band edges the slowly decaying waves see the layer's onset
// from far away, as they see a clamped end (docs/validation.md "Absorbing ends").
TEST(AbsorbingEnds, ShortTrackHasTheInfiniteTracksReceptance) {
  const std::vector<double> f = log_grid(20, 3000, 300);
  struct Case {
    const char* name;
    TrackSpec spec;
    double spacing;
  };
  for (const Case& k :
       {Case{"seed-002 track A", diff_track_a(60, 6), 0.65}, Case{"seed-002 track B", diff_track_b(60, 6), 0.65},
        Case{"seed-001 track", seed001_track(60, 0.6), 0.6}}) {
    const TrackSpec absorbing = with_layer(k.spec);
    const Comparison a = compare(absorbing, k.spacing, absorbing.absorbing.length, f);
    const Comparison c = compare(k.spec, k.spacing, absorbing.absorbing.length, f);
    std::printf("%s, 60 bays, layer %.2f m: absorbing %.3f dB (reached) %.3f dB (all); clamped %.3f / %.3f dB\n",
                k.name, absorbing.absorbing.length, a.reached, a.everywhere, c.reached, c.everywhere);
    EXPECT_LT(a.reached, 1.0) << k.name;
    EXPECT_LT(a.everywhere, 0.75 * c.everywhere) << k.name;
  }
}

// Convergence with the track length at a fixed layer: the remaining
// difference (at the band edges) falls as the track between the layers grows,
// though not monotonically (measured 1.61, 3.19, 0.66 dB for 40, 80, 160
// bays: the slow waves' interference between the two layers).
TEST(AbsorbingEnds, DifferenceFallsWithTheTrackBetweenTheLayers) {
  const std::vector<double> f = log_grid(20, 3000, 300);
  std::vector<double> worst;
  for (int bays : {40, 80, 160}) {
    const TrackSpec spec = with_layer(diff_track_a(bays, 6));
    worst.push_back(compare(spec, 0.65, spec.absorbing.length, f).everywhere);
    std::printf("track A, %d bays, absorbing ends: worst %.3f dB\n", bays, worst.back());
  }
  EXPECT_LT(worst[2], 0.5 * worst[0]);
  EXPECT_LT(worst[2], 1.0);
}

}  // namespace
}  // namespace raildyn
