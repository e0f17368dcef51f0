// Reading two-rail tracks (docs/input.md §4.2.10): rails, rail_seat_spacing,
// the rigid and the beam sleeper, distributed ballast, the `rail` key of
// probes, irregularities and receptance points; bad input names file:line:key.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>

#include "raildyn/core/error.hpp"
#include "raildyn/io/case_reader.hpp"

namespace raildyn {
namespace {

std::string example(const std::string& name) {
  std::ifstream in(std::string(RAILDYN_SOURCE_DIR) + "/examples/" + name, std::ios::binary);
  std::stringstream buf;
  buf << in.rdbuf();
  return buf.str();
}

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const auto p = text.find(from);
  EXPECT_NE(p, std::string::npos) << from;
  if (p != std::string::npos) text.replace(p, from.size(), to);
  return text;
}

const std::string kBeam = example("two_rail_concrete_sleeper.toml");

std::string track_error(const std::string& text, const std::vector<std::string>& overrides = {}) {
  try {
    load_track_case_text(text, "case.toml", overrides, true);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

std::string run_error(const std::string& text) {
  try {
    load_case_text(text, "case.toml", {});
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(TwoRailInput, TheBeamSleeperExampleReadsAsWritten) {
  const LoadedTrackCase c = load_track_case_text(kBeam, "case.toml", {}, true);
  const TrackSpec& t = c.track;
  EXPECT_EQ(t.rails, 2);
  EXPECT_DOUBLE_EQ(t.rail_seat_spacing, 1.5);
  EXPECT_EQ(t.sleeper.model, SleeperModel::beam);
  EXPECT_DOUBLE_EQ(t.sleeper.length, 2.6);
  EXPECT_DOUBLE_EQ(t.sleeper.bending_stiffness, 6.3e6);
  EXPECT_DOUBLE_EQ(t.sleeper.shear_stiffness, 670e6);
  EXPECT_EQ(t.sleeper.elements, 12);
  EXPECT_TRUE(t.sleeper.distributed_ballast);
  EXPECT_DOUBLE_EQ(t.sleeper.foundation.stiffness, 75e6);
  EXPECT_DOUBLE_EQ(t.sleeper.foundation.damping, 60e3);
  EXPECT_EQ(t.supports.front().ballast, Kelvin{});
  ASSERT_EQ(c.receptance.points.size(), 4u);
  EXPECT_EQ(c.receptance.points[2].rail, 1);
  EXPECT_TRUE(c.receptance.points[3].sleeper);
  EXPECT_FALSE(c.receptance.points[0].sleeper);
}

TEST(TwoRailInput, RigidSleeperNeedsItsRollInertia) {
  const std::string rigid =
      replaced(kBeam, "model = \"beam\"\nlength = \"2.6 m\"", "model = \"rigid\"\nmass = \"280 kg\"");
  const std::string e = track_error(rigid);
  EXPECT_NE(e.find("case.toml:"), std::string::npos) << e;
  EXPECT_NE(e.find("roll_inertia"), std::string::npos) << e;
}

TEST(TwoRailInput, BadSleepersAreRefusedNamingTheKey) {
  std::string e = track_error(kBeam, {"track.sleeper.length=\"1.2 m\""});
  EXPECT_NE(e.find("longer than the rail seat spacing"), std::string::npos) << e;
  EXPECT_NE(e.find("length"), std::string::npos) << e;
  e = track_error(replaced(kBeam, "bending_stiffness = \"6.3 MN m^2\"\n", ""));
  EXPECT_NE(e.find("missing required key 'bending_stiffness'"), std::string::npos) << e;
  EXPECT_NE(e.find("case.toml:"), std::string::npos) << e;
  e = track_error(replaced(kBeam, "rail_seat_spacing = \"1.5 m\"", ""));
  EXPECT_NE(e.find("rail_seat_spacing"), std::string::npos) << e;
}

TEST(TwoRailInput, DistributedBallastOnBallastBlocksNeedsTheSubgrade) {
  const std::string with_mass =
      replaced(kBeam, "damping = \"60 kN s/m^2\"\n", "damping = \"60 kN s/m^2\"\nmass = \"350 kg\"\n");
  std::string e = track_error(with_mass);
  EXPECT_NE(e.find("[track.subgrade] table"), std::string::npos) << e;
  const std::string both = with_mass + "\n[track.subgrade]\nstiffness = \"90 MN/m\"\ndamping = \"60 kN s/m\"\n";
  const LoadedTrackCase c = load_track_case_text(both, "case.toml", {}, true);
  for (const SupportSpec& s : c.track.supports) {
    EXPECT_DOUBLE_EQ(s.ballast_mass, 350.0);
    EXPECT_DOUBLE_EQ(s.subgrade.stiffness, 90e6);
  }
  e = track_error(both, {"track.sleeper.reduction_frequency=\"8 kHz\""});
  EXPECT_NE(e.find("track.ballast.mass"), std::string::npos) << e;
  EXPECT_NE(e.find("keeps no ballast masses"), std::string::npos) << e;
}

TEST(TwoRailInput, RailKeysNeedTwoRailsAndPointsNeedASide) {
  // A receptance point on a two-rail track names its rail.
  std::string e = track_error(replaced(kBeam, "at = \"midspan 40\"\nrail = \"left\"", "at = \"midspan 40\""));
  EXPECT_NE(e.find("rail"), std::string::npos) << e;
  EXPECT_NE(e.find("\"left\" or \"right\""), std::string::npos) << e;
  // One rail: `rail` and `rail_seat_spacing` are refused.
  const std::string flagship = example("flagship_diff_dip.toml");
  e = run_error(flagship + "\n[[output.probe]]\nname = \"p\"\nx = \"30 m\"\nrail = \"left\"\n");
  EXPECT_NE(e.find("one rail"), std::string::npos) << e;
  EXPECT_NE(e.find("case.toml:"), std::string::npos) << e;
  e = run_error(replaced(flagship, "[track]\n", "[track]\nrail_seat_spacing = \"1.5 m\"\n"));
  EXPECT_NE(e.find("rails = 2"), std::string::npos) << e;
  // Distributed ballast lies under beam sleepers only.
  e = run_error(replaced(flagship, "[track.ballast]", "[track.ballast]\nmodel = \"distributed\"\n"));
  EXPECT_NE(e.find("beam"), std::string::npos) << e;
}

/// examples/two_rail_dip_left.toml on rigid sleepers with the ballast per rail seat.
std::string rigid_dip_case() {
  std::string t = example("two_rail_dip_left.toml");
  t = replaced(t,
               "model = \"beam\"\nlength = \"2.6 m\"\nbending_stiffness = \"6.3 MN m^2\"\nshear_stiffness = "
               "\"670 MN\"\nmass_per_length = \"108 kg/m\"\nrotary_inertia = \"0.40 kg m\"\nelements = 12\n",
               "model = \"rigid\"\nmass = \"280 kg\"\nroll_inertia = \"130 kg m^2\"\n");
  return replaced(t,
                  "model = \"distributed\"\nstiffness = \"75 MN/m^2\"       # per metre of sleeper\n"
                  "damping = \"60 kN s/m^2\"",
                  "stiffness = \"100 MN/m\"\ndamping = \"60 kN s/m\"");
}

TEST(TwoRailInput, ZonesAndVoidsNameTheRailWhoseSeatsTheyChange) {
  std::string text = rigid_dip_case();
  text +=
      "\n[[track.zone]]\nfrom = \"sleeper 30\"\nto = \"sleeper 40\"\nrail = \"left\"\n[track.zone.pad]\n"
      "stiffness = \"40 MN/m\"\n"
      "\n[[track.void]]\nsleeper = 35\ngap = \"1 mm\"\nrail = \"right\"\n"
      "\n[[track.void]]\nsleeper = 50\ngap = \"0.5 mm\"\n";
  const TrackSpec t = load_case_text(text, "case.toml", {}).spec.track;
  const SupportSpec &in = t.supports[29], &out = t.supports[28], &voided = t.supports[34], &both = t.supports[49];
  EXPECT_DOUBLE_EQ(in.seat_model(0).pad.stiffness, 40e6);   // sleeper 30, left seat: the zone's pad
  EXPECT_DOUBLE_EQ(in.seat_model(1).pad.stiffness, 120e6);  // right seat: the track's
  EXPECT_DOUBLE_EQ(in.seat_model(1).pad.damping, 25e3);
  EXPECT_FALSE(out.right_seat.has_value());  // sleeper 29: outside the zone
  EXPECT_DOUBLE_EQ(out.pad.stiffness, 120e6);
  EXPECT_FALSE(voided.seat_model(0).ballast_gap.has_value());  // sleeper 35: a void on the right only
  ASSERT_TRUE(voided.seat_model(1).ballast_gap.has_value());
  EXPECT_DOUBLE_EQ(*voided.seat_model(1).ballast_gap, 1e-3);
  EXPECT_DOUBLE_EQ(voided.seat_model(0).pad.stiffness, 40e6);  // and inside the left-rail zone
  for (int r : {0, 1}) {                                       // sleeper 50: both seats
    ASSERT_TRUE(both.seat_model(r).ballast_gap.has_value()) << r;
    EXPECT_DOUBLE_EQ(*both.seat_model(r).ballast_gap, 0.5e-3) << r;
  }
}

TEST(TwoRailInput, ARailSectionCanLieOnOneRail) {
  // [track.zone.rail] rail = "left": the section on the left rail only; a
  // later left-rail zone over part of a both-rail section keeps the right
  // rail's section there (docs/input.md §4.2.10).
  const std::string heavy =
      "\n[[track.zone]]\nfrom = \"20 m\"\nto = \"26 m\"\n[track.zone.rail]\nmass_per_length = \"70 kg/m\"\n"
      "\n[[track.zone]]\nfrom = \"22 m\"\nto = \"24 m\"\npriority = 1\n[track.zone.rail]\nrail = \"left\"\n"
      "bending_stiffness = \"30 MN m^2\"\n";
  const TrackSpec t = load_case_text(rigid_dip_case() + heavy, "case.toml", {}).spec.track;
  ASSERT_EQ(t.rail_zones.size(), 4u);  // [20, 22] both, [22, 24] left, [22, 24] right (the first zone's), [24, 26] both
  EXPECT_EQ(t.rail_zones[0].rail, -1);
  EXPECT_DOUBLE_EQ(t.rail_zones[0].to, 22.0);
  int left = 0, right = 0;
  for (const RailSectionZone& z : t.rail_zones)
    if (z.from == 22.0) {
      if (z.rail == 0) {
        ++left;
        EXPECT_DOUBLE_EQ(z.section.bending_stiffness, 30e6);
        EXPECT_DOUBLE_EQ(z.section.mass_per_length, 60.0);  // the zone gives EI only: the track's ρA
      } else {
        ++right;
        EXPECT_EQ(z.rail, 1);
        EXPECT_DOUBLE_EQ(z.section.mass_per_length, 70.0);  // the both-rail zone's, kept on the right
      }
    }
  EXPECT_EQ(left, 1);
  EXPECT_EQ(right, 1);
  EXPECT_EQ(t.rail_zones[3].rail, -1);
  const std::string e = run_error(example("flagship_diff_dip.toml") +
                                  "\n[[track.zone]]\nfrom = \"3 m\"\nto = \"4 m\"\n[track.zone.rail]\n"
                                  "rail = \"left\"\nmass_per_length = \"70 kg/m\"\n");
  EXPECT_NE(e.find("one rail"), std::string::npos) << e;
  EXPECT_NE(e.find("rail.rail"), std::string::npos) << e;
}

TEST(TwoRailInput, PerRailZonesAndVoidsRefuseWhatIsShared) {
  const std::string base = rigid_dip_case();
  std::string e = run_error(base +
                            "\n[[track.zone]]\nfrom = \"sleeper 30\"\nto = \"sleeper 40\"\nrail = \"left\"\n"
                            "[track.zone.sleeper]\nmass = \"200 kg\"\n");
  EXPECT_NE(e.find("shared by both rails"), std::string::npos) << e;
  EXPECT_NE(e.find("case.toml:"), std::string::npos) << e;
  e = run_error(base +
                "\n[[track.void]]\nsleeper = 35\ngap = \"1 mm\"\nrail = \"right\"\n"
                "\n[[track.void]]\nsleeper = 35\ngap = \"2 mm\"\n");
  EXPECT_NE(e.find("already voided"), std::string::npos) << e;
  EXPECT_NE(e.find("right rail"), std::string::npos) << e;
  const std::string flagship = example("flagship_diff_dip.toml");
  e = run_error(flagship + "\n[[track.void]]\nsleeper = 35\ngap = \"1 mm\"\nrail = \"left\"\n");
  EXPECT_NE(e.find("one rail"), std::string::npos) << e;
  e = run_error(flagship +
                "\n[[track.zone]]\nfrom = \"sleeper 3\"\nto = \"sleeper 4\"\nrail = \"left\"\n"
                "[track.zone.pad]\nstiffness = \"40 MN/m\"\n");
  EXPECT_NE(e.find("one rail"), std::string::npos) << e;
}

// A void under the distributed ballast of the beam-sleeper example: the
// seat's half by default, a `length` centred under the seat; `length` on
// ballast per rail seat and a void on the reduced sleeper name file:line:key.
TEST(TwoRailInput, VoidsUnderDistributedBallast) {
  const std::string text = kBeam +
                           "\n[[track.void]]\nsleeper = 40\ngap = \"1 mm\"\nrail = \"left\"\n"
                           "\n[[track.void]]\nsleeper = 41\ngap = \"0.5 mm\"\nlength = \"0.6 m\"\n";
  const TrackSpec t = load_track_case_text(text, "case.toml", {}, true).track;
  const SupportSpec &half = t.supports[39], &part = t.supports[40];
  ASSERT_TRUE(half.seat_model(0).ballast_gap.has_value());
  EXPECT_DOUBLE_EQ(*half.seat_model(0).ballast_gap, 1e-3);
  EXPECT_FALSE(half.seat_model(0).void_length.has_value());  // the seat's half
  EXPECT_FALSE(half.seat_model(1).ballast_gap.has_value());
  for (int r : {0, 1}) {
    ASSERT_TRUE(part.seat_model(r).void_length.has_value()) << r;
    EXPECT_DOUBLE_EQ(*part.seat_model(r).void_length, 0.6) << r;
  }
  std::string e = run_error(rigid_dip_case() + "\n[[track.void]]\nsleeper = 5\ngap = \"1 mm\"\nlength = \"0.6 m\"\n");
  EXPECT_NE(e.find("track.void.0.length = \"0.6 m\": a void's length along the sleeper needs a beam sleeper on "
                   "distributed ballast"),
            std::string::npos)
      << e;
  EXPECT_EQ(e.rfind("case.toml:", 0), 0u) << e;
  e = track_error(replaced(kBeam, "elements = 12\n", "elements = 12\nreduction_frequency = \"500 Hz\"\n") +
                  "\n[[track.void]]\nsleeper = 40\ngap = \"1 mm\"\n");
  EXPECT_NE(e.find("track.void.0.sleeper = 40: a void on the distributed ballast acts on the layer under each "
                   "element of the beam sleeper"),
            std::string::npos)
      << e;
  EXPECT_EQ(e.rfind("case.toml:", 0), 0u) << e;
}

TEST(TwoRailInput, AJointNamesTheRailItCuts) {
  // Sleepers every 0.6 m from 0.3 m: x = 20.0 m lies in a bay.
  const std::string joint =
      "\n[[track.joint]]\nx = \"20.0 m\"\ntype = \"fishplate\"\ngap = \"6 mm\"\nbending_stiffness = \"2 MN m^2\"\n"
      "mass_per_length = \"30 kg/m\"\nlength = \"0.6 m\"\nbolt_stiffness = \"300 MN/m\"\n";
  const std::string base = rigid_dip_case();
  TrackSpec t = load_case_text(base + joint + "rail = \"right\"\n", "case.toml", {}).spec.track;
  ASSERT_EQ(t.joints.size(), 1u);
  EXPECT_EQ(t.joints.front().rail, 1);
  EXPECT_EQ(t.joints.front().type, JointType::fishplate);
  t = load_case_text(base + joint, "case.toml", {}).spec.track;
  EXPECT_EQ(t.joints.front().rail, -1);  // both rails, each with its own bar
  const std::string e = run_error(example("flagship_diff_dip.toml") + joint + "rail = \"left\"\n");
  EXPECT_NE(e.find("one rail"), std::string::npos) << e;
  EXPECT_NE(e.find("case.toml:"), std::string::npos) << e;
}

TEST(TwoRailInput, PointsOnTheSleeperNeedTheFiniteTrack) {
  const std::string e = track_error(kBeam, {"receptance.rail=\"infinite\""});
  EXPECT_FALSE(e.empty());
}

}  // namespace
}  // namespace raildyn
