// Reading non-reflecting rail ends (docs/input.md §4.2.9): ends =
// "nonreflecting" gives free rail ends with the continuation asked for; the
// commands without a use of them and the tracks on which they are not
// defined are refused naming file:line and track.ends.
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

/// The seed-002 receptance example with ends = "nonreflecting" in the file (line 13).
std::string receptance_case() {
  std::string t = example("seed002_track_receptance.toml");
  const std::string old = "ends = \"clamped\"";
  const auto p = t.find(old);
  EXPECT_NE(p, std::string::npos);
  t.replace(p, old.size(), "ends = \"nonreflecting\"");
  return t;
}

std::string track_case_error(const std::string& text, const std::vector<std::string>& overrides) {
  try {
    load_track_case_text(text, "case.toml", overrides);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(NonreflectingInput, EndsNonreflectingAreFreeEndsWithTheContinuation) {
  const LoadedTrackCase c = load_track_case_text(receptance_case(), "case.toml");
  EXPECT_EQ(c.track.left_end, RailEnd::free);
  EXPECT_EQ(c.track.right_end, RailEnd::free);
  EXPECT_EQ(c.track.nonreflecting_ends.rfind("case.toml:", 0), 0u) << c.track.nonreflecting_ends;
  EXPECT_NE(c.track.nonreflecting_ends.find("track.ends"), std::string::npos);
  bool noted = false;
  for (const std::string& n : c.notes) noted = noted || n.find("non-reflecting rail ends") != std::string::npos;
  EXPECT_TRUE(noted);
  EXPECT_TRUE(
      load_track_case_text(example("seed002_track_receptance.toml"), "case.toml").track.nonreflecting_ends.empty());
  // A point at the rail end is allowed (the rail end is free).
  EXPECT_EQ(track_case_error(receptance_case(), {"receptance.point.0.at=\"rail end right\""}), "");
}

TEST(NonreflectingInput, RefusesWhatIsNotDefinedNamingTheKey) {
  const std::string text = receptance_case();
  const std::string one = track_case_error(
      text, {"track.bays=1", "receptance.point.0.at=\"sleeper 1\"", "receptance.point.1.at=\"midspan 1\""});
  EXPECT_EQ(
      one.rfind("case.toml:13: track.ends = \"nonreflecting\": non-reflecting rail ends need at least two supports", 0),
      0u)
      << one;
  const std::string coarse = track_case_error(text, {"track.elements_per_bay=1"});
  EXPECT_NE(coarse.find("track.ends = \"nonreflecting\": non-reflecting rail ends need track.elements_per_bay >= 2"),
            std::string::npos)
      << coarse;
  const std::string roving = track_case_error(
      text, {"receptance.decay_rate=true", "receptance.decay_track=\"roving\"", "receptance.decay_f_max=\"2 kHz\""});
  EXPECT_NE(roving.find("receptance.decay_track = \"roving\": the simulated roving-hammer test is a time-domain "
                        "simulation"),
            std::string::npos)
      << roving;
  EXPECT_EQ(roving.rfind("--set receptance.decay_track: ", 0), 0u) << roving;  // given as an override
}

// raildyn run takes them on a fixed track with Newmark's average acceleration
// (docs/theory.md §7.4) and refuses them, naming track.ends, in a moving window.
TEST(NonreflectingInput, RunTakesThemOnAFixedTrackAndRefusesTheMovingWindow) {
  std::string t = example("flagship_diff_dip.toml");
  const std::string old = "ends = \"clamped\"";
  const auto p = t.find(old);
  ASSERT_NE(p, std::string::npos);
  t.replace(p, old.size(), "ends = \"nonreflecting\"");
  EXPECT_NO_THROW(load_case_text(t, "case.toml"));
  std::string e;
  try {
    load_case_text(t, "case.toml", {"solver.window=\"moving\""});
  } catch (const InputError& ex) {
    e = ex.what();
  }
  EXPECT_EQ(e.rfind("case.toml:", 0), 0u) << e;
  EXPECT_NE(e.find("track.ends = \"nonreflecting\": not with solver.window = \"moving\""), std::string::npos) << e;
}

}  // namespace
}  // namespace raildyn
