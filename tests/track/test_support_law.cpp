// The force laws of nonlinear pads and voided ballast (track/support_law.hpp)
// and their validation.
#include <gtest/gtest.h>

#include "raildyn/core/error.hpp"
#include "raildyn/track/support_law.hpp"

namespace raildyn {
namespace {

SupportModel kelvin() {
  SupportModel s;
  s.pad = {120e6, 25e3};
  s.sleeper_mass = 125;
  s.ballast = {100e6, 82e3};
  return s;
}

TEST(SupportLaw, TablePadInterpolatesAndExtendsBothEnds) {
  SupportModel s = kelvin();
  s.pad_model = PadModel::table;
  s.pad_curve = {{0, 0}, {1e-3, 40e3}, {2e-3, 120e3}};
  s.pad.stiffness = 40e6;
  EXPECT_NEAR(pad_force_law(s, 0.5e-3, 0).force, 20e3, 1e-9);
  EXPECT_NEAR(pad_force_law(s, 1.5e-3, 0).force, 80e3, 1e-9);
  EXPECT_NEAR(pad_force_law(s, 1.5e-3, 0).stiffness, 80e6, 1e-3);
  EXPECT_NEAR(pad_force_law(s, 3e-3, 0).force, 200e3, 1e-9);                // last slope beyond
  EXPECT_NEAR(pad_force_law(s, -1e-3, 0).force, -40e3, 1e-9);               // first slope in tension
  EXPECT_NEAR(pad_force_law(s, 1e-3, 0.1).force, 40e3 + 25e3 * 0.1, 1e-9);  // + c_p Δ̇
  EXPECT_EQ(pad_force_law(s, 1e-3, 0).stiffness, 80e6);                     // at a point: the slope to the right
}

// A nonlinear pad's linearisation at Δ = 0 is its first slope ‖ c_p in every
// linear use of the support (dynamic stiffness, the critical speed's foundation
// stiffness): it was once taken for a three-parameter pad without its series
// spring (stiffness 0, critical speed 0 km/h).
TEST(SupportLaw, NonlinearPadsLineariseAtTheirFirstSlope) {
  SupportSpec table;
  static_cast<SupportModel&>(table) = kelvin();
  table.pad_model = PadModel::table;
  table.pad_curve = {{0, 0}, {1e-3, 40e3}, {2e-3, 120e3}};
  table.pad.stiffness = 40e6;
  SupportSpec bilinear;
  static_cast<SupportModel&>(bilinear) = kelvin();
  bilinear.pad_model = PadModel::bilinear;
  bilinear.pad_knee = 1e-3;
  bilinear.pad_upper_stiffness = 300e6;
  for (const double w : {0.0, 100.0, 5000.0}) {
    EXPECT_EQ(pad_dynamic_stiffness(table, w), std::complex<double>(40e6, w * 25e3));
    EXPECT_EQ(pad_dynamic_stiffness(bilinear, w), std::complex<double>(120e6, w * 25e3));
  }
  EXPECT_EQ(pad_static_stiffness(table), 40e6);
}

TEST(SupportLaw, BilinearPadChangesStiffnessAtTheKnee) {
  SupportModel s = kelvin();
  s.pad_model = PadModel::bilinear;
  s.pad_knee = 0.5e-3;
  s.pad_upper_stiffness = 400e6;
  EXPECT_NEAR(pad_force_law(s, 0.4e-3, 0).force, 120e6 * 0.4e-3, 1e-9);
  EXPECT_NEAR(pad_force_law(s, 1e-3, 0).force, 120e6 * 0.5e-3 + 400e6 * 0.5e-3, 1e-9);
  EXPECT_EQ(pad_force_law(s, 1e-3, 0).stiffness, 400e6);
  EXPECT_EQ(pad_force_law(s, 0.4e-3, 0).stiffness, 120e6);
}

TEST(SupportLaw, VoidedBallastPushesOnlyBeyondTheGapAndNeverPulls) {
  SupportModel s = kelvin();
  s.ballast_gap = 1e-3;
  EXPECT_EQ(ballast_force_law(s, 0.9e-3, 0.5).force, 0.0);  // open
  EXPECT_EQ(ballast_force_law(s, 1e-3, 0.5).force, 0.0);    // exactly at the gap: open
  const ElementForce f = ballast_force_law(s, 1.2e-3, 0.01);
  EXPECT_NEAR(f.force, 100e6 * 0.2e-3 + 82e3 * 0.01, 1e-9);
  EXPECT_EQ(f.stiffness, 100e6);
  EXPECT_EQ(f.damping, 82e3);
  // Separating faster than the spring recovers: no tension, no slope.
  const ElementForce t = ballast_force_law(s, 1.01e-3, -1.0);
  EXPECT_EQ(t.force, 0.0);
  EXPECT_EQ(t.stiffness, 0.0);
  // Bonded ballast: linear, also in tension.
  EXPECT_NEAR(ballast_force_law(kelvin(), -1e-3, 0).force, -100e3, 1e-9);
  EXPECT_TRUE(ballast_is_nonlinear(s));
  EXPECT_FALSE(ballast_is_nonlinear(kelvin()));
}

TEST(SupportLaw, ValidationNamesTheSupportAndWhatIsExpected) {
  auto fails = [](const SupportModel& s, const char* what) {
    try {
      validate_support_law(s, 7);
      ADD_FAILURE() << "accepted: " << what;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("support 7"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
    }
  };
  SupportModel t = kelvin();
  t.pad_model = PadModel::table;
  t.pad_curve = {{0, 0}, {1e-3, 40e3}, {0.9e-3, 50e3}};
  t.pad.stiffness = 40e6;
  fails(t, "must both increase strictly");
  t.pad_curve = {{1e-4, 0}, {1e-3, 40e3}};
  fails(t, "must start at compression 0");
  t.pad_curve = {{0, 0}, {1e-3, 40e3}};
  t.pad.stiffness = 50e6;
  fails(t, "first slope");
  SupportModel b = kelvin();
  b.pad_model = PadModel::bilinear;
  fails(b, "knee compression > 0");
  SupportModel v = kelvin();
  v.ballast_gap = -1e-3;
  fails(v, "gap must be a finite length >= 0");
  v.ballast_gap = 1e-3;
  v.ballast_model = BallastModel::four_parameter;
  fails(v, "Kelvin ballast");
  EXPECT_NO_THROW(validate_support_law(kelvin(), 0));
}

}  // namespace
}  // namespace raildyn
