// The frequency-domain commands on a track with nonlinear supports use the
// tangent of the unloaded track (docs/theory.md §1.9) and say so.
#include <gtest/gtest.h>

#include "../support/diff_track.hpp"
#include "raildyn/commands/modes.hpp"

namespace raildyn {
namespace {

TEST(LinearisedCommands, ModesOfAVoidedTrackAreThoseOfTheTrackWithoutThatBallast) {
  ModesRequest voided, hanging, intact;
  intact.track = testing::diff_track_a(20);
  voided.track = hanging.track = intact.track;
  voided.track.supports[9].ballast_gap = 1e-3;     // open when unloaded
  hanging.track.supports[9].ballast = {0.0, 0.0};  // the sleeper hangs on its pad
  for (ModesRequest* r : {&voided, &hanging, &intact}) r->options.count = 6;
  const ModesResult v = compute_modes(voided), h = compute_modes(hanging), i = compute_modes(intact);
  ASSERT_EQ(v.f.size(), h.f.size());
  for (Eigen::Index k = 0; k < v.f.size(); ++k) EXPECT_NEAR(v.f[k], h.f[k], 1e-9 * h.f[k]) << k;
  EXPECT_NE(v.linearisation.find("unloaded track"), std::string::npos) << v.linearisation;
  EXPECT_TRUE(h.linearisation.empty());
  EXPECT_TRUE(i.linearisation.empty());
  EXPECT_LT(v.f[0], i.f[0]);  // one support fewer: a lower first mode
}

}  // namespace
}  // namespace raildyn
