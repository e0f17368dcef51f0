// One definition of "the same support": SupportModel's defaulted operator==
// compares every field of the model (and nothing else); SupportSpec's
// compares the position too. The periodic cell and the moving window both use
// it, so a field that only one of them compared (the ballast shear coupling,
// once) cannot happen again.
#include <gtest/gtest.h>

#include <functional>
#include <vector>

#include "../support/seed001_track.hpp"
#include "raildyn/simulation/window.hpp"
#include "raildyn/solver/periodic_track.hpp"
#include "raildyn/track/track.hpp"

namespace raildyn {
namespace {

TEST(SupportModel, EqualityComparesEveryFieldOfTheModel) {
  const SupportSpec base = testing::seed001_support();
  const std::vector<std::function<void(SupportModel&)>> changes = {
      [](SupportModel& s) { s.pad.stiffness *= 2; },
      [](SupportModel& s) { s.pad.damping *= 2; },
      [](SupportModel& s) { s.sleeper_mass += 1; },
      [](SupportModel& s) { s.ballast.stiffness *= 2; },
      [](SupportModel& s) { s.ballast.damping *= 2; },
      [](SupportModel& s) { s.ballast_mass += 1; },
      [](SupportModel& s) { s.subgrade.stiffness *= 2; },
      [](SupportModel& s) { s.subgrade.damping *= 2; },
      [](SupportModel& s) { s.ballast_shear.stiffness *= 2; },
      [](SupportModel& s) { s.ballast_shear.damping *= 2; },
      [](SupportModel& s) { s.pad_model = PadModel::three_parameter; },
      [](SupportModel& s) { s.pad_series_stiffness = 1e9; },
      [](SupportModel& s) { s.ballast_model = BallastModel::four_parameter; },
      [](SupportModel& s) { s.ballast_lower.stiffness = 1e8; },
      [](SupportModel& s) { s.ballast_lower.damping = 1e4; },
  };
  for (std::size_t i = 0; i < changes.size(); ++i) {
    SupportSpec other = base;
    changes[i](other);
    EXPECT_FALSE(other.model() == base.model()) << "change " << i;
    EXPECT_FALSE(other == base) << "change " << i;
  }
  SupportSpec moved = base;
  moved.position += 0.6;
  EXPECT_TRUE(moved.model() == base.model());  // the same support elsewhere
  EXPECT_FALSE(moved == base);                 // but not the same SupportSpec
}

TEST(SupportModel, PeriodicCellAndMovingWindowAgreeOnWhatDiffers) {
  // A track whose support 3 differs only in the ballast shear coupling: both
  // users of "same support" reject it (the periodic cell used to accept it).
  TrackSpec t = testing::seed001_track(20);
  t.supports[3].ballast_shear.stiffness *= 1.5;
  EXPECT_THROW(periodic_cell(t), InputError);
  EXPECT_THROW(TrackWindow(Track(t), 1), InputError);
  t.supports[3].ballast_shear = t.supports[0].ballast_shear;
  EXPECT_NO_THROW(periodic_cell(t));
  EXPECT_NO_THROW(TrackWindow(Track(t), 1));
}

}  // namespace
}  // namespace raildyn
