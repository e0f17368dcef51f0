// Reading track layouts (docs/input.md §4.2.1–4.2.8): explicit sleeper
// positions and rail ends, [[track.zone]] (overrides, ramps, priorities,
// spacing, rail sections), [[track.joint]], [[track.void]], the table and
// bilinear pads, the rail loss factor, section modulus, bearing area and
// Rayleigh damping; the errors of bad layouts (file:line:key); the refusal of
// a non-periodic track by the periodic cell and the moving window; and a ramp
// zone k1 → k2 that reproduces the two uniform tracks far from the ramp.
#include <gtest/gtest.h>

#include <Eigen/SparseLU>
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "raildyn/core/error.hpp"
#include "raildyn/io/case_reader.hpp"
#include "raildyn/simulation/window.hpp"
#include "raildyn/solver/periodic_track.hpp"
#include "raildyn/track/track.hpp"

namespace raildyn {
namespace {

namespace fs = std::filesystem;

std::string flagship() {
  std::ifstream in(std::string(RAILDYN_SOURCE_DIR) + "/examples/flagship_diff_dip.toml", std::ios::binary);
  std::stringstream buf;
  buf << in.rdbuf();
  return buf.str();
}

const std::string kShorthand =
    "bays = 100                 # 100 cells of 0.65 m: rail 0 … 65 m, sleepers at 0.325 m + "
    "k·0.65 m\nspacing = \"0.65 m\"\n";

/// The flagship case with its `bays`/`spacing` lines replaced by `top` and `tail` appended.
std::string layout_case(const std::string& top, const std::string& tail = "") {
  std::string t = flagship();
  const auto p = t.find(kShorthand);
  EXPECT_NE(p, std::string::npos);
  t.replace(p, kShorthand.size(), top);
  return t + "\n" + tail;
}

std::string shorthand(const std::string& tail = "") { return layout_case(kShorthand, tail); }

/// The flagship case (shorthand) with its [track.pad] table replaced by `pad`.
std::string replaced_pad(const std::string& pad) {
  const std::string old =
      "[track.pad]                # pad model A (Kelvin)\nstiffness = \"120 MN/m\"\n"
      "damping = \"25 kN s/m\"\n";
  std::string t = shorthand();
  const auto p = t.find(old);
  EXPECT_NE(p, std::string::npos);
  return t.replace(p, old.size(), pad);
}

TrackSpec track_of(const std::string& text) { return load_case_text(text, "case.toml").spec.track; }

std::string error_of(const std::string& text, const std::string& file = "case.toml") {
  try {
    load_case_text(text, file);
  } catch (const InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no InputError";
  return {};
}

int line_of(const std::string& text, const std::string& needle) {
  const auto p = text.find(needle);
  EXPECT_NE(p, std::string::npos) << needle;
  return 1 + static_cast<int>(std::count(text.begin(), text.begin() + static_cast<long>(p), '\n'));
}

bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

std::string positions_list(const std::vector<double>& s) {
  std::string out = "sleeper_positions = [";
  for (std::size_t i = 0; i < s.size(); ++i) out += (i ? ", " : "") + fmt::format("{:.17g}", s[i]);
  return out + "]\n";
}

fs::path scratch(const std::string& name) {
  const char* base = std::getenv("RAILDYN_TEST_TMP");
  fs::path d = fs::path(base ? base : fs::temp_directory_path().string()) / ("layout_" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

void write(const fs::path& p, const std::string& text) { std::ofstream(p, std::ios::binary) << text; }

// ---------------------------------------------------------------------------
// Sleeper positions and rail ends

TEST(TrackLayoutInput, UniformShorthandEqualsExplicitPositionsOfTheSameLayout) {
  const TrackSpec a = track_of(shorthand());
  std::vector<double> s;
  for (int i = 0; i < 100; ++i) s.push_back((i + 0.5) * 0.65);
  const TrackSpec b =
      track_of(layout_case(positions_list(s) + fmt::format("rail_start = 0\nrail_end = {:.17g}\n", 100 * 0.65)));
  ASSERT_EQ(a.supports.size(), b.supports.size());
  EXPECT_EQ(a.supports, b.supports);  // positions and every support value, exactly
  EXPECT_EQ(a.length, b.length);
  EXPECT_TRUE(a.non_periodic.empty());
  ASSERT_EQ(b.non_periodic.size(), 1u);
  EXPECT_TRUE(contains(b.non_periodic[0], "explicit sleeper positions at case.toml:7")) << b.non_periodic[0];
  const Track ta(a), tb(b);
  EXPECT_EQ(ta.nodes(), tb.nodes());
  EXPECT_EQ((Eigen::MatrixXd(ta.stiffness()) - Eigen::MatrixXd(tb.stiffness())).cwiseAbs().maxCoeff(), 0.0);
}

TEST(TrackLayoutInput, ExplicitPositionsAreShiftedSoThatTheRailStartIsXZero) {
  std::vector<double> s;  // a chainage from 100 m, bays 0.6 m, then 0.7 m
  for (int i = 0; i < 40; ++i) s.push_back(100 + 0.6 * i);
  for (int i = 1; i <= 20; ++i) s.push_back(s[39] + 0.7 * i);
  const TrackSpec t = track_of(layout_case(positions_list(s)));
  ASSERT_EQ(t.supports.size(), 60u);
  // Default rail ends: half the first / last bay outside the end sleepers.
  EXPECT_NEAR(t.supports.front().position, 0.3, 1e-12);
  EXPECT_NEAR(t.supports[40].position, 0.3 + 39 * 0.6 + 0.7, 1e-12);
  EXPECT_NEAR(t.length, (s.back() + 0.35) - (100 - 0.3), 1e-12);
  for (std::size_t i = 0; i < s.size(); ++i) EXPECT_NEAR(t.supports[i].position, s[i] - 99.7, 1e-12);
}

TEST(TrackLayoutInput, ARailEndMaySitOnASleeper) {
  std::vector<double> s;
  for (int i = 0; i < 60; ++i) s.push_back(0.6 * i);
  const TrackSpec t = track_of(layout_case(positions_list(s) + "rail_start = 0\nrail_end = \"40 m\"\n"));
  EXPECT_EQ(t.supports.front().position, 0.0);
  EXPECT_DOUBLE_EQ(t.length, 40.0);
  for (const char* ends : {"free", "pinned", "clamped"}) {
    TrackSpec u = t;
    u.left_end = *find_name<RailEnd>(ends);
    const Track track(u);
    EXPECT_EQ(track.nodes().front(), 0.0);
    EXPECT_EQ(track.supports(), 60);
    EXPECT_EQ(track.support_rail_dof(0) >= 0, u.left_end == RailEnd::free) << ends;
  }
  // Both rail ends on a sleeper.
  TrackSpec v =
      track_of(layout_case(positions_list(s) + fmt::format("rail_start = 0\nrail_end = {:.17g}\n", s.back())));
  v.left_end = v.right_end = RailEnd::free;
  const Track track(v);
  EXPECT_EQ(track.nodes().back(), s.back());
  EXPECT_GE(track.support_rail_dof(59), 0);
}

TEST(TrackLayoutInput, SleeperPositionsFromACsvFile) {
  const fs::path d = scratch("csv");
  std::string csv = "# sleepers of a test layout\nposition_m\n";
  for (int i = 0; i < 60; ++i) csv += fmt::format("{}\n", 0.3 + 0.6 * i);
  write(d / "sleepers.csv", csv);
  const std::string text = layout_case("sleeper_positions_file = \"sleepers.csv\"\n");
  write(d / "case.toml", text);
  const TrackSpec t = load_case((d / "case.toml").string()).spec.track;
  ASSERT_EQ(t.supports.size(), 60u);
  EXPECT_NEAR(t.supports[10].position - t.supports[9].position, 0.6, 1e-12);
  EXPECT_NEAR(t.length, 36.0, 1e-12);
  // A position that does not increase: the CSV's file and line.
  std::string bad = "position_m\n0.3\n0.9\n0.9\n";
  for (int i = 3; i < 60; ++i) bad += fmt::format("{}\n", 0.3 + 0.6 * i);
  write(d / "sleepers.csv", bad);
  try {
    load_case((d / "case.toml").string());
    ADD_FAILURE() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_TRUE(contains(e.what(), "sleepers.csv:4: position_m: sleeper 3 at 0.9 m follows sleeper 2")) << e.what();
  }
}

TEST(TrackLayoutInput, BadPositionsAndRailEndsAreErrors) {
  EXPECT_TRUE(contains(error_of(layout_case("sleeper_positions = [1.0, 2.0, 1.5]\n")),
                       "case.toml:7: track.sleeper_positions: sleeper 3 at 1.5 m follows sleeper 2 at 2 m: the "
                       "positions must increase"));
  std::vector<double> s;
  for (int i = 0; i < 60; ++i) s.push_back(0.6 * i);
  EXPECT_TRUE(contains(error_of(layout_case(positions_list(s) + "rail_start = \"0.1 m\"\n")),
                       "case.toml:8: track.rail_start = \"0.1 m\": must be at or before the first sleeper (0 m)"));
  EXPECT_TRUE(contains(error_of(layout_case(positions_list(s) + "bays = 3\n")),
                       "track.bays = 3: the sleepers are given by sleeper_positions: leave out bays and spacing"));
  EXPECT_TRUE(contains(error_of(layout_case(kShorthand + "rail_end = \"70 m\"\n")),
                       "track.rail_end = \"70 m\": is only used with explicit sleeper positions"));
}

// ---------------------------------------------------------------------------
// Zones

TEST(TrackLayoutInput, ZoneOverridesTheValuesItNamesAndKeepsTheOthers) {
  const TrackSpec t =
      track_of(shorthand("[[track.zone]]\nfrom = \"10 m\"\nto = \"20 m\"\n"
                         "[track.zone.pad]\nstiffness = \"200 MN/m\"\n"));
  int inside = 0;
  for (const SupportSpec& s : t.supports) {
    const bool in = s.position >= 10 && s.position <= 20;
    inside += in;
    EXPECT_EQ(s.pad.stiffness, in ? 200e6 : 120e6) << s.position;
    EXPECT_EQ(s.pad.damping, 25e3);  // inherited from [track.pad]
    EXPECT_EQ(s.ballast.stiffness, 100e6);
  }
  EXPECT_EQ(inside, 16);  // sleepers 16 … 31 at 10.075 … 19.825 m
  ASSERT_EQ(t.non_periodic.size(), 1u);
  EXPECT_TRUE(contains(t.non_periodic[0], "[[track.zone]] at case.toml:")) << t.non_periodic[0];
}

TEST(TrackLayoutInput, RampZoneGivesSleeperValuesLinearInX) {
  for (const std::string ramp : {"in", "out"}) {
    const TrackSpec t = track_of(shorthand("[[track.zone]]\nfrom = \"sleeper 21\"\nto = \"sleeper 40\"\nramp = \"" +
                                           ramp + "\"\n[track.zone.ballast]\nstiffness = \"400 MN/m\"\n"));
    const double x0 = t.supports[20].position, x1 = t.supports[39].position;
    for (std::size_t k = 0; k < t.supports.size(); ++k) {
      const double x = t.supports[k].position;
      double expected = 100e6;
      if (k >= 20 && k <= 39) {
        const double u = (x - x0) / (x1 - x0);
        expected = 100e6 + (ramp == "in" ? u : 1 - u) * 300e6;
      }
      EXPECT_NEAR(t.supports[k].ballast.stiffness, expected, 1e-6) << ramp << " sleeper " << k + 1;
      EXPECT_EQ(t.supports[k].ballast.damping, 82e3);  // the zone's value equals the track's: exactly kept
    }
    // The ends of the ramp: the surrounding value and the zone's value, exactly.
    EXPECT_EQ(t.supports[20].ballast.stiffness, ramp == "in" ? 100e6 : 400e6);
    EXPECT_EQ(t.supports[39].ballast.stiffness, ramp == "in" ? 400e6 : 100e6);
  }
}

TEST(TrackLayoutInput, OverlappingZonesNameBothUnlessPriorityOrdersThem) {
  const std::string zones =
      "[[track.zone]]\nfrom = \"10 m\"\nto = \"20 m\"\n[track.zone.pad]\nstiffness = \"200 MN/m\"\n"
      "[[track.zone]]\nfrom = \"sleeper 30\"\nto = \"sleeper 40\"\n[track.zone.pad]\nstiffness = \"300 MN/m\"\n";
  const std::string text = shorthand(zones);
  const int first = line_of(text, "[[track.zone]]");
  const int second = line_of(text, "from = \"sleeper 30\"") - 1;
  const std::string e = error_of(text);
  EXPECT_TRUE(contains(e, fmt::format("case.toml:{}: [track.zone.1]", second))) << e;
  EXPECT_TRUE(contains(e, fmt::format("overlaps [track.zone.0] at case.toml:{}", first))) << e;
  EXPECT_TRUE(contains(e, "priority")) << e;
  // With priorities, the higher one wins where they overlap.
  std::string ordered = zones;
  ordered.insert(ordered.find("[track.zone.pad]\nstiffness = \"300"), "priority = 1\n");
  const TrackSpec t = track_of(shorthand(ordered));
  EXPECT_EQ(t.supports[28].pad.stiffness, 200e6);  // sleeper 29 at 18.525 m: only the first zone
  EXPECT_EQ(t.supports[29].pad.stiffness, 300e6);  // sleeper 30 at 19.175 m: both, the second wins
  EXPECT_EQ(t.supports[39].pad.stiffness, 300e6);
  EXPECT_EQ(t.supports[40].pad.stiffness, 120e6);
}

TEST(TrackLayoutInput, ZonesOutsideTheTrackAreErrors) {
  EXPECT_TRUE(contains(error_of(shorthand("[[track.zone]]\nfrom = \"60 m\"\nto = \"70 m\"\n"
                                          "[track.zone.pad]\nstiffness = \"200 MN/m\"\n")),
                       "(x = 60 … 70 m) lies outside the track: the rail runs from x = 0 to 65 m"));
  const std::string text =
      shorthand("[[track.zone]]\nfrom = \"sleeper 90\"\nto = \"sleeper 101\"\n[track.zone.pad]\nstiffness = 2e8\n");
  EXPECT_TRUE(contains(error_of(text), fmt::format("case.toml:{}: track.zone.0.to = \"sleeper 101\": sleeper 101 does "
                                                   "not exist: the track has 100 sleepers, numbered 1 … 100",
                                                   line_of(text, "to = \"sleeper 101\""))));
  EXPECT_TRUE(contains(error_of(shorthand("[[track.zone]]\nfrom = \"20 m\"\nto = \"10 m\"\n[track.zone.pad]\n"
                                          "stiffness = 2e8\n")),
                       "from (x = 20 m) must lie before to (x = 10 m)"));
  EXPECT_TRUE(
      contains(error_of(shorthand("[[track.zone]]\nfrom = \"10 m\"\nto = \"20 m\"\n")), "the zone overrides nothing"));
}

TEST(TrackLayoutInput, SpacingZoneMovesTheSleepersBetweenItsSleepers) {
  const TrackSpec t =
      track_of(shorthand("[[track.zone]]\nfrom = \"sleeper 41\"\nto = \"sleeper 61\"\n"
                         "spacing = \"0.5 m\"\n"));
  ASSERT_EQ(t.supports.size(), 100u);
  EXPECT_NEAR(t.supports[40].position, 0.325 + 40 * 0.65, 1e-12);
  for (int k = 41; k <= 60; ++k) EXPECT_NEAR(t.supports[k].position - t.supports[k - 1].position, 0.5, 1e-12) << k;
  EXPECT_NEAR(t.supports[61].position - t.supports[60].position, 0.65, 1e-12);
  EXPECT_NEAR(t.length, 65 - 20 * 0.15, 1e-9);
  EXPECT_TRUE(contains(error_of(shorthand("[[track.zone]]\nfrom = \"10 m\"\nto = \"sleeper 61\"\nspacing = 0.5\n")),
                       "a spacing zone must be given by sleepers"));
}

TEST(TrackLayoutInput, RailZoneGivesADifferentSectionOverItsLength) {
  const TrackSpec t =
      track_of(shorthand("[[track.zone]]\nfrom = \"30 m\"\nto = \"sleeper 60\"\n"
                         "[track.zone.rail]\nbending_stiffness = \"4.9 MN m^2\"\n"
                         "mass_per_length = \"54 kg/m\"\nsection_modulus = \"3.3e-4 m^3\"\n"));
  ASSERT_EQ(t.rail_zones.size(), 1u);
  EXPECT_EQ(t.rail_zones[0].from, 30.0);
  EXPECT_DOUBLE_EQ(t.rail_zones[0].to, 59.5 * 0.65);
  EXPECT_EQ(t.rail_zones[0].section.bending_stiffness, 4.9e6);
  EXPECT_EQ(t.rail_zones[0].section.mass_per_length, 54.0);
  EXPECT_EQ(t.rail_zones[0].section.shear_stiffness, 250e6);  // the track's
  EXPECT_EQ(t.rail_zones[0].section.rotary_inertia, 0.24);
  EXPECT_EQ(t.rail_zones[0].section.section_modulus, 3.3e-4);
  EXPECT_EQ(t.section.bending_stiffness, 6.4e6);
  EXPECT_TRUE(contains(error_of(shorthand("[[track.zone]]\nfrom = \"30 m\"\nto = \"40 m\"\nramp = \"in\"\n"
                                          "[track.zone.rail]\nbending_stiffness = 4.9e6\n")),
                       "a rail section cannot ramp"));
}

TEST(TrackLayoutInput, ZoneMayChangeThePadModelButARampMayNot) {
  const std::string zone =
      "[[track.zone]]\nfrom = \"sleeper 11\"\nto = \"sleeper 20\"\n[track.zone.pad]\n"
      "model = \"three_parameter\"\nstiffness_1 = \"240 MN/m\"\nstiffness_2 = \"240 MN/m\"\n";
  const TrackSpec t = track_of(shorthand(zone));
  EXPECT_EQ(t.supports[10].pad_model, PadModel::three_parameter);
  EXPECT_EQ(t.supports[10].pad.damping, 0.0);  // another model: nothing inherited
  EXPECT_EQ(t.supports[9].pad_model, PadModel::kelvin);
  std::string ramped = zone;
  ramped.insert(ramped.find("[track.zone.pad]"), "ramp = \"in\"\n");
  EXPECT_TRUE(contains(error_of(shorthand(ramped)), "a ramp varies the values of one model linearly")) << ramped;
  // A key of another model in a zone's table is named as for the track's.
  EXPECT_TRUE(contains(error_of(shorthand("[[track.zone]]\nfrom = \"10 m\"\nto = \"20 m\"\n[track.zone.pad]\n"
                                          "knee = \"1 mm\"\n")),
                       "track.zone.0.pad.knee = \"1 mm\": not a key of the Kelvin pad (model = \"kelvin\"), whose keys "
                       "are stiffness, damping; for this key use model = \"bilinear\""));
}

// ---------------------------------------------------------------------------
// Joints

TEST(TrackLayoutInput, JointsAreReadIntoTheContract) {
  const TrackSpec t = track_of(shorthand(
      "[[track.joint]]\nx = \"40 m\"\ntype = \"fishplate\"\ngap = \"6 mm\"\nbending_stiffness = \"1.6 MN m^2\"\n"
      "mass_per_length = \"30 kg/m\"\nlength = \"0.8 m\"\nbolt_stiffness = \"500 MN/m\"\nbolts_per_side = 3\n"
      "[[track.joint]]\nx = \"20.15 m\"\ntype = \"hinge\"\nrotational_stiffness = \"inf\"\n"
      "shear_stiffness = \"2 GN/m\"\n"));
  ASSERT_EQ(t.joints.size(), 2u);
  const JointSpec &h = t.joints[0], &f = t.joints[1];  // sorted by position
  EXPECT_EQ(h.type, JointType::hinge);
  EXPECT_EQ(h.position, 20.15);
  EXPECT_TRUE(std::isinf(h.rotational_stiffness));
  EXPECT_EQ(h.shear_stiffness, 2e9);
  EXPECT_EQ(h.gap, 0.0);
  EXPECT_EQ(f.type, JointType::fishplate);
  EXPECT_EQ(f.gap, 6e-3);
  EXPECT_EQ(f.bending_stiffness, 1.6e6);
  EXPECT_EQ(f.mass_per_length, 30.0);
  EXPECT_EQ(f.length, 0.8);
  EXPECT_EQ(f.bolt_stiffness, 500e6);
  EXPECT_EQ(f.bolts_per_side, 3);
  EXPECT_EQ(f.rotational_stiffness, 0.0);  // fishplate: the bar carries the joint
  EXPECT_EQ(f.shear_stiffness, 0.0);
  EXPECT_EQ(t.non_periodic.size(), 2u);
}

TEST(TrackLayoutInput, BadJointsAreErrors) {
  const std::string hinge = "type = \"hinge\"\nrotational_stiffness = 0\nshear_stiffness = \"inf\"\n";
  // On a sleeper (sleeper 31 at 19.825 m).
  std::string text = shorthand("[[track.joint]]\nx = \"19.825 m\"\n" + hinge);
  EXPECT_TRUE(contains(error_of(text), fmt::format("case.toml:{}: track.joint.0.x = \"19.825 m\": the joint is on "
                                                   "sleeper 31 (x = 19.82",
                                                   line_of(text, "x = \"19.825 m\""))));
  // Inside the joint bar of another joint.
  text = shorthand(
      "[[track.joint]]\nx = \"40 m\"\ntype = \"fishplate\"\nbending_stiffness = 1.6e6\n"
      "mass_per_length = 30\nlength = \"0.8 m\"\nbolt_stiffness = 5e8\n"
      "[[track.joint]]\nx = \"40.2 m\"\n" +
      hinge);
  const std::string e = error_of(text);
  EXPECT_TRUE(contains(e,
                       "track.joint.1.x = \"40.2 m\": the joint (x = 40.2 m) is inside the joint bar of "
                       "[[track.joint]] at case.toml:" +
                           std::to_string(line_of(text, "[[track.joint]]"))))
      << e;
  // A hinge needs its springs; fishplate keys on a hinge.
  EXPECT_TRUE(contains(error_of(shorthand("[[track.joint]]\nx = \"40 m\"\ntype = \"hinge\"\n")),
                       "missing required key 'rotational_stiffness'"));
  EXPECT_TRUE(contains(error_of(shorthand("[[track.joint]]\nx = \"40 m\"\n" + hinge + "length = 0.5\n")),
                       "track.joint.0.length = 0.5: only a key of type = \"fishplate\""));
  EXPECT_TRUE(contains(error_of(shorthand("[[track.joint]]\nx = \"64.99 m\"\ngap = \"30 mm\"\n" + hinge)),
                       "must lie inside the rail"));
  // An infinite (welding) spring leaves no gap.
  EXPECT_TRUE(contains(error_of(shorthand("[[track.joint]]\nx = \"40 m\"\ntype = \"hinge\"\nrotational_stiffness = 0\n"
                                          "shear_stiffness = \"inf\"\ngap = \"5 mm\"\n")),
                       "track.joint.0.shear_stiffness = \"inf\": must be finite with a gap > 0"));
}

TEST(TrackLayoutInput, JointGapWiderThanTheHertzPatchIsRefusedSayingWhy) {
  // Flagship contact: R = 0.44 m, rail head 0.3 m, W = 66.2 kN: 2a ≈ 12 mm.
  EXPECT_NO_THROW(load_case_text(
      shorthand("[[track.joint]]\nx = \"40 m\"\ntype = \"hinge\"\nrotational_stiffness = 0\nshear_stiffness = 0\n"
                "gap = \"5 mm\"\n"),
      "case.toml"));
  const std::string text = shorthand(
      "[[track.joint]]\nx = \"40 m\"\ntype = \"hinge\"\nrotational_stiffness = 0\nshear_stiffness = 0\n"
      "gap = \"20 mm\"\n");
  const std::string e = error_of(text);
  EXPECT_TRUE(contains(e, fmt::format("case.toml:{}: track.joint.0.gap = 20 mm: wider than the Hertz contact patch, "
                                      "2a = ",
                                      line_of(text, "gap = \"20 mm\""))))
      << e;
  EXPECT_TRUE(contains(e, "contact.contact_filter = \"wheel\"")) << e;
}

/// The shorthand flagship with `keys` added to its [contact] table.
std::string with_contact(const std::string& keys, const std::string& tail = "") {
  std::string t = shorthand(tail);
  const std::string head = "[contact]                  # C_H from Hertz's solution: ≈ 9.30e10 N/m^1.5\n";
  const auto p = t.find(head);
  EXPECT_NE(p, std::string::npos);
  return t.insert(p + head.size(), keys);
}

TEST(WheelContactInput, FilterAndSpringsAreRead) {
  const CaseSpec a =
      load_case_text(with_contact("contact_filter = \"wheel\"\ncontact_filter_width = \"15 mm\"\n"), "case.toml").spec;
  EXPECT_TRUE(a.contact.wheel_filter);
  EXPECT_DOUBLE_EQ(a.contact.filter_half_width, 0.015);
  EXPECT_DOUBLE_EQ(a.contact.filter_step, 1e-4);
  EXPECT_DOUBLE_EQ(a.contact.wheel_radius, 0.44);
  const CaseSpec b = load_case_text(with_contact("springs = 41\n"), "case.toml").spec;
  EXPECT_FALSE(b.contact.wheel_filter);
  EXPECT_EQ(b.contact.springs, 41);
  EXPECT_EQ(b.contact.spring_span, 0.0);
}

TEST(WheelContactInput, BadValuesNameFileLineAndKey) {
  auto expect = [](const std::string& text, const std::string& needle, const std::string& what) {
    const std::string e = error_of(text);
    EXPECT_TRUE(contains(e, fmt::format("case.toml:{}: {}", line_of(text, needle), what))) << e;
  };
  {  // a filter wider than the wheel
    const std::string t = with_contact("contact_filter = \"wheel\"\ncontact_filter_width = \"0.5 m\"\n");
    expect(t, "contact_filter_width", "contact.contact_filter_width = \"0.5 m\": 500 mm is wider than the wheel");
  }
  {
    const std::string t = with_contact("contact_filter = \"wheel\"\ncontact_filter_step = \"30 mm\"\n");
    expect(t, "contact_filter_step", "contact.contact_filter_step = \"30 mm\": 30 mm must be at most");
  }
  {
    const std::string t = with_contact("contact_filter_width = \"10 mm\"\n");
    expect(t, "contact_filter_width",
           "contact.contact_filter_width = \"10 mm\": only used with contact.contact_filter = \"wheel\"");
  }
  {
    const std::string t = with_contact("contact_filter = \"rail\"\n");
    expect(t, "contact_filter = ", "contact.contact_filter = \"rail\"");
  }
  {
    const std::string t = with_contact("springs = 40\n");
    expect(t, "springs = 40", "contact.springs = 40: 40 springs: give an odd number");
  }
  {
    const std::string t = with_contact("contact_filter = \"wheel\"\nsprings = 41\n");
    expect(t, "springs = 41", "contact.springs = 41: the distributed contact (springs > 1) and contact_filter");
  }
  {
    const std::string t = with_contact("law = \"linear\"\nsprings = 41\n");
    expect(t, "springs = 41", "contact.springs = 41: the distributed contact replaces the Hertz law");
  }
  {
    const std::string t = with_contact("spring_span = \"20 mm\"\n");
    expect(t, "spring_span", "contact.spring_span = \"20 mm\": only used with contact.springs > 1");
  }
}

TEST(WheelContactInput, GapsWiderThanThePatchNeedTheFilterReach) {
  const std::string joint =
      "[[track.joint]]\nx = \"40 m\"\ntype = \"hinge\"\nrotational_stiffness = 0\nshear_stiffness = 0\n"
      "gap = \"20 mm\"\n";
  EXPECT_NO_THROW(load_case_text(with_contact("contact_filter = \"wheel\"\n", joint), "case.toml"));
  EXPECT_NO_THROW(load_case_text(with_contact("springs = 41\nspring_span = \"50 mm\"\n", joint), "case.toml"));
  const std::string t = with_contact("contact_filter = \"wheel\"\ncontact_filter_width = \"8 mm\"\n", joint);
  const std::string e = error_of(t);
  EXPECT_TRUE(contains(e, fmt::format("case.toml:{}: track.joint.0.gap = 20 mm: the wheel filter's search half-width",
                                      line_of(t, "gap = \"20 mm\""))))
      << e;
  const std::string u = with_contact("springs = 41\n", joint);  // span 2·2a ≈ 24 mm < 2g
  EXPECT_TRUE(contains(error_of(u), "give contact.spring_span > 40 mm")) << error_of(u);
}

TEST(WheelContactInput, TheFilterOverAGapNeedsTheDeformedRail) {
  // Across a gap the wheel filter chooses its contact over the deformed rail
  // (docs/theory.md §3.11): the modal scheme and a spread wheel load do not
  // have it; without a gap both stay available.
  const std::string joint =
      "[[track.joint]]\nx = \"40 m\"\ntype = \"hinge\"\nrotational_stiffness = 0\nshear_stiffness = 0\n"
      "gap = \"6 mm\"\n";
  auto with = [](std::string t, const std::string& header, const std::string& line) {
    const auto p = t.find("\n" + header + "\n");
    EXPECT_NE(p, std::string::npos) << header;
    return t.insert(p + header.size() + 2, line);
  };
  const std::string filter = with_contact("contact_filter = \"wheel\"\n", joint);
  EXPECT_NO_THROW(load_case_text(filter, "case.toml"));
  const std::string spread = with(filter, "[track]", "wheel_load = \"element\"\n");
  const std::string e = error_of(spread);
  EXPECT_TRUE(contains(e, fmt::format("case.toml:{}: track.joint.0.gap = 6 mm: with contact.contact_filter = \"wheel\" "
                                      "the contact over the gap is chosen over the deformed rail",
                                      line_of(spread, "gap = \"6 mm\""))))
      << e;
  const std::string modal = with(filter, "[solver]", "scheme = \"modal\"\nmodal_count = 50\n");
  const std::string m = error_of(modal);
  EXPECT_TRUE(contains(m, fmt::format("case.toml:{}: solver.scheme", line_of(modal, "scheme = \"modal\""))) &&
              contains(m, "not modal"))
      << m;
  const std::string no_gap = with_contact("contact_filter = \"wheel\"\n");
  EXPECT_NO_THROW(load_case_text(with(no_gap, "[solver]", "scheme = \"modal\"\nmodal_count = 50\n"), "case.toml"));
  EXPECT_NO_THROW(load_case_text(with(no_gap, "[track]", "wheel_load = \"element\"\n"), "case.toml"));
}

// ---------------------------------------------------------------------------
// Voids, pads, rail damping, bearing area, Rayleigh

TEST(TrackLayoutInput, VoidsSetTheBallastGapOfTheirSleeper) {
  const TrackSpec t =
      track_of(shorthand("[[track.void]]\nsleeper = 45\ngap = \"1.5 mm\"\n"
                         "[[track.void]]\nsleeper = 46\ngap = 0\n"));
  EXPECT_EQ(t.supports[44].ballast_gap, std::optional(1.5e-3));
  EXPECT_EQ(t.supports[45].ballast_gap, std::optional(0.0));
  EXPECT_FALSE(t.supports[43].ballast_gap.has_value());
  EXPECT_EQ(t.non_periodic.size(), 2u);
  const std::string text = shorthand("[[track.void]]\nsleeper = 101\ngap = \"1 mm\"\n");
  EXPECT_TRUE(contains(error_of(text), fmt::format("case.toml:{}: track.void.0.sleeper = 101: sleeper 101 does not "
                                                   "exist: the track has 100 sleepers",
                                                   line_of(text, "sleeper = 101"))));
  EXPECT_TRUE(contains(error_of(shorthand("[[track.void]]\nsleeper = 4\ngap = 1e-3\n[[track.void]]\nsleeper = 4\n"
                                          "gap = 2e-3\n")),
                       "sleeper 4 is already voided by [[track.void]] at case.toml:"));
}

TEST(TrackLayoutInput, TablePadFromACsvAndItsErrorsNameTheCsvLine) {
  const fs::path d = scratch("pad");
  write(d / "pad.csv", "compression_m,force_N\n0,0\n0.0005,50000\n0.001,150000\n");
  std::string text = replaced_pad("[track.pad]\nmodel = \"table\"\nfile = \"pad.csv\"\ndamping = \"25 kN s/m\"\n");
  write(d / "case.toml", text);
  const TrackSpec t = load_case((d / "case.toml").string()).spec.track;
  const SupportSpec& s = t.supports.front();
  EXPECT_EQ(s.pad_model, PadModel::table);
  ASSERT_EQ(s.pad_curve.size(), 3u);
  EXPECT_EQ(s.pad_curve[2][0], 0.001);
  EXPECT_EQ(s.pad_curve[2][1], 150000.0);
  EXPECT_DOUBLE_EQ(s.pad.stiffness, 1e8);  // the first slope
  EXPECT_EQ(s.pad.damping, 25e3);
  auto error = [&](const std::string& csv) {
    write(d / "pad.csv", csv);
    try {
      load_case((d / "case.toml").string());
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_TRUE(contains(error("compression_m,force_N\n0,0\n0.0005,50000\n0.001,40000\n"),
                       "pad.csv:4: force_N = 40000: the force must increase strictly"));
  EXPECT_TRUE(contains(error("compression_m,force_N\n0.0001,0\n0.0005,50000\n"),
                       "pad.csv:2: compression_m = 0.0001, force_N = 0: the pad table must start at compression 0"));
  EXPECT_TRUE(contains(error("compression_m,force_N\n0,0\n0.0005,50000\n0.0005,60000\n"),
                       "pad.csv:4: compression_m = 0.0005: the compression must increase strictly"));
}

TEST(TrackLayoutInput, BilinearPadRailDampingBearingAreaAndRayleighAreRead) {
  std::string text = replaced_pad(
      "[track.pad]\nmodel = \"bilinear\"\nstiffness = \"120 MN/m\"\nknee = \"0.8 mm\"\n"
      "upper_stiffness = \"400 MN/m\"\ndamping = \"25 kN s/m\"\n");
  text.insert(text.find("\n[track.pad]"),
              "loss_factor = 0.02\nloss_factor_frequency = \"500 Hz\"\n"
              "section_modulus = \"3.35e-4 m^3\"\n");
  text.insert(text.find("\n[track.ballast]"), "bearing_area = \"0.28 m^2\"\n");
  text += "\n[track.damping]\nrayleigh = { mass = 2.0, stiffness = \"1e-5 s\" }\n";
  const TrackSpec t = track_of(text);
  const SupportSpec& s = t.supports.front();
  EXPECT_EQ(s.pad_model, PadModel::bilinear);
  EXPECT_EQ(s.pad.stiffness, 120e6);
  EXPECT_EQ(s.pad_knee, 0.8e-3);
  EXPECT_EQ(s.pad_upper_stiffness, 400e6);
  EXPECT_EQ(s.bearing_area, 0.28);
  EXPECT_EQ(t.rail_loss_factor, 0.02);
  EXPECT_EQ(t.loss_factor_frequency, 500.0);
  EXPECT_EQ(t.section.section_modulus, 3.35e-4);
  EXPECT_EQ(t.rayleigh.mass, 2.0);
  EXPECT_EQ(t.rayleigh.stiffness, 1e-5);
  EXPECT_TRUE(t.non_periodic.empty());  // uniform: all of these are the same on every bay
  // Defaults: no loss factor (1000 Hz reference), no Rayleigh damping, no area, no section modulus.
  const TrackSpec u = track_of(shorthand());
  EXPECT_EQ(u.rail_loss_factor, 0.0);
  EXPECT_EQ(u.loss_factor_frequency, 1000.0);
  EXPECT_EQ(u.rayleigh, RayleighDamping{});
  EXPECT_EQ(u.supports.front().bearing_area, 0.0);
  EXPECT_EQ(u.section.section_modulus, 0.0);
}

// ---------------------------------------------------------------------------
// Non-periodic tracks: the infinite track and the moving window refuse them

TEST(TrackLayoutInput, PeriodicCellAndMovingWindowRefuseANonPeriodicTrackNamingTheFirstEntry) {
  const std::string text = shorthand("[[track.void]]\nsleeper = 45\ngap = \"1 mm\"\n");
  TrackSpec t = track_of(text);
  const std::string where = fmt::format("[[track.void]] at case.toml:{} (sleeper 45)", line_of(text, "[[track.void]]"));
  try {
    (void)periodic_cell(t);
    ADD_FAILURE() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_TRUE(contains(e.what(), "the track is not periodic: " + where)) << e.what();
  }
  t.elements_per_bay = 6;
  const Track track(t);
  try {
    const TrackWindow w(track, 1);
    ADD_FAILURE() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_TRUE(contains(e.what(), "the moving window needs a periodic track, but " + where)) << e.what();
  }
  EXPECT_NO_THROW((void)periodic_cell(track_of(shorthand())));
}

// ---------------------------------------------------------------------------
// A ramp k1 → k2 reproduces the two uniform tracks far from the ramp

/// Static rail deflection at support `i` under a unit force on the rail there: K u = f.
double static_deflection(const TrackSpec& spec, int i) {
  const Track track(spec);
  Eigen::SparseLU<Eigen::SparseMatrix<double>> lu(track.stiffness());
  Eigen::VectorXd f = Eigen::VectorXd::Zero(track.dofs());
  f[track.support_rail_dof(i)] = 1.0;
  const Eigen::VectorXd u = lu.solve(f);
  return u[track.support_rail_dof(i)];
}

TEST(TrackLayoutInput, RampZoneReproducesTheTwoUniformTracksFarFromTheRamp) {
  // 200 sleepers: k_b1 = 100 MN/m up to sleeper 80, a ramp over sleepers 81 … 120, k_b2 = 400 MN/m beyond.
  std::string top = "bays = 200\nspacing = \"0.65 m\"\n";
  const TrackSpec ramp = track_of(
      layout_case(top,
                  "[[track.zone]]\nfrom = \"sleeper 81\"\nto = \"sleeper 120\"\nramp = \"in\"\n[track.zone.ballast]\n"
                  "stiffness = \"400 MN/m\"\n[[track.zone]]\nfrom = \"sleeper 121\"\nto = \"sleeper 200\"\n"
                  "[track.zone.ballast]\nstiffness = \"400 MN/m\"\n"));
  const TrackSpec soft = track_of(layout_case(top));
  std::string stiff_text = layout_case(top);
  stiff_text.replace(stiff_text.find("stiffness = \"100 MN/m\""), 22, "stiffness = \"400 MN/m\"");
  const TrackSpec stiff = track_of(stiff_text);
  ASSERT_EQ(stiff.supports[5].ballast.stiffness, 400e6);
  const double w_ramp_soft = static_deflection(ramp, 30), w_soft = static_deflection(soft, 30);
  const double w_ramp_stiff = static_deflection(ramp, 170), w_stiff = static_deflection(stiff, 170);
  // 50 sleepers (32.5 m) from the ramp, e^(-beta x) < 1e-15: the uniform tracks' deflections.
  EXPECT_NEAR(w_ramp_soft / w_soft, 1.0, 1e-9);
  EXPECT_NEAR(w_ramp_stiff / w_stiff, 1.0, 1e-9);
  EXPECT_GT(w_soft / w_stiff, 1.3);  // the two tracks differ (beam on elastic supports: w ∝ k^(-3/4))
  // In the middle of the ramp the deflection lies between the two.
  const double w_mid = static_deflection(ramp, 100);
  EXPECT_LT(w_mid, static_deflection(soft, 100));
  EXPECT_GT(w_mid, static_deflection(stiff, 100));
}

}  // namespace
}  // namespace raildyn
