// Non-reflecting track ends in `raildyn run` (track.ends = "nonreflecting",
// docs/theory.md §7.4, docs/validation.md "Absorbing ends"): a short track
// with the ends' discrete-time boundary against a long clamped track whose end
// reflections do not come back within the run, for a wheel over a dip (seed
// 002 track B, vehicle B, 100 km/h), on the same mesh under the same wheel
// (the short track is the long one's middle, whole bays cut at both ends).
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "../support/cases.hpp"
#include "raildyn/core/error.hpp"
#include "raildyn/io/case_reader.hpp"

namespace raildyn {
namespace {

using raildyn::testing::MemoryRecorder;

const std::string kExample = RAILDYN_SOURCE_DIR "/examples/seed002_track_b_dip.toml";

/// Overrides of examples/seed002_track_b_dip.toml (seed 002's track B and
/// vehicle B): `bays` bays with `ends`, the wheel `lead` bays of 0.65 m from
/// the rail's left end plus 0.3 m, the 0.1 mm × 40 mm dip 1 m ahead of it,
/// `distance` of travel (the probes moved onto the track).
std::vector<std::string> dip_case(int bays, const std::string& ends, int lead, double distance) {
  const double x0 = 0.65 * lead + 0.3;
  return {fmt::format("track.bays={}", bays),
          fmt::format("track.ends=\"{}\"", ends),
          fmt::format("vehicle.position=\"{} m\"", x0),
          fmt::format("irregularity.0.start=\"{} m\"", x0 + 1.0),
          fmt::format("solver.distance=\"{} m\"", distance),
          fmt::format("output.probe.0.x=\"{} m\"", x0 + 1.0),
          fmt::format("output.probe.1.x=\"{} m\"", x0 + 1.0)};
}

std::vector<double> force(const std::vector<std::string>& overrides) {
  CaseSpec c = load_case(kExample, overrides).spec;
  MemoryRecorder rec;
  run(c, &rec);
  return rec.column("F_w1_N");
}

/// max |f − ref| as a share of ref's dynamic range (max − min).
double range_error(const std::vector<double>& f, const std::vector<double>& ref) {
  EXPECT_EQ(f.size(), ref.size());
  double d = 0;
  for (std::size_t i = 0; i < std::min(f.size(), ref.size()); ++i) d = std::max(d, std::abs(f[i] - ref[i]));
  const auto [lo, hi] = std::minmax_element(ref.begin(), ref.end());
  return d / (*hi - *lo);
}

// 2 m of travel (3 600 steps: the kernel covers the run, exact), the dip after
// 1 m. The reference: 300 bays (195 m) with the wheel 142 bays further on
// (its ends 92 m away: their reflections return after the run even at the
// Timoshenko rail's shear-wave speed ≈ 2 km/s).
TEST(NonreflectingRun, SixteenBaysFollowALongClampedTrackOverADip) {
  const std::vector<double> ref = force(dip_case(300, "clamped", 148, 2.0));
  const double e_nr = range_error(force(dip_case(16, "nonreflecting", 6, 2.0)), ref);
  const double e_clamped = range_error(force(dip_case(16, "clamped", 6, 2.0)), ref);
  const double e_absorbing = range_error(force(dip_case(16, "absorbing", 6, 2.0)), ref);
  std::printf("16 bays against 300 clamped bays, max |dF| / range: nonreflecting %.3g, clamped %.3g, absorbing %.3g\n",
              e_nr, e_clamped, e_absorbing);
  EXPECT_LT(e_nr, 1e-3);
  EXPECT_GT(e_clamped, 10 * e_nr);
  EXPECT_GT(e_absorbing, 10 * e_nr);
}

// A wheel starting two bays from the rail end: the short track is the long
// one's interior even there (8 bays).
TEST(NonreflectingRun, EightBaysFollowALongClampedTrack) {
  const std::vector<double> ref = force(dip_case(300, "clamped", 144, 2.0));
  const double e_nr = range_error(force(dip_case(8, "nonreflecting", 2, 2.0)), ref);
  std::printf("8 bays against 300 clamped bays: %.3g\n", e_nr);
  EXPECT_LT(e_nr, 1e-3);
}

// What run refuses, naming track.ends and why.
TEST(NonreflectingRun, RefusesTheMovingWindowGeneralizedAlphaAndALossFactor) {
  auto message = [&](const std::vector<std::string>& more) {
    std::vector<std::string> overrides = dip_case(16, "nonreflecting", 6, 2.0);
    overrides.insert(overrides.end(), more.begin(), more.end());
    try {
      load_case(kExample, overrides);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  const std::string window = message({"solver.window=\"moving\""});
  EXPECT_NE(window.find("track.ends = \"nonreflecting\": not with solver.window = \"moving\""), std::string::npos)
      << window;
  const std::string alpha = message({"solver.scheme=\"generalized_alpha\""});
  EXPECT_NE(alpha.find("track.ends = \"nonreflecting\": not with solver.scheme = \"generalized_alpha\""),
            std::string::npos)
      << alpha;
  const std::string beta = message({"solver.beta=0.3", "solver.gamma=0.6"});
  EXPECT_NE(beta.find("not with solver.beta = 0.3, gamma = 0.6"), std::string::npos) << beta;
  const std::string eta = message({"track.rail.loss_factor=0.02"});
  EXPECT_NE(eta.find("not with a rail loss factor"), std::string::npos) << eta;
  EXPECT_EQ(window.rfind("--set track.ends", 0), 0u) << window;  // given as an override
  EXPECT_EQ(message({}), "");
}

}  // namespace
}  // namespace raildyn
