// Reading the pad and ballast models from TOML (docs/input.md §4.2):
// model = "three_parameter" / "four_parameter", their keys, defaults, and the
// rejection of keys that belong to the other model (with the model named).
#include <gtest/gtest.h>

#include <algorithm>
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
  EXPECT_FALSE(buf.str().empty()) << name;
  return buf.str();
}

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const auto p = text.find(from);
  if (p == std::string::npos || text.find(from, p + 1) != std::string::npos) {
    ADD_FAILURE() << "'" << from << "' does not occur exactly once";
    return text;
  }
  return text.replace(p, from.size(), to);
}

std::string error_of(const std::string& text) {
  try {
    load_case_text(text, "case.toml");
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

TEST(SupportModelInput, TrackBExampleReadsBothModels) {
  const LoadedCase c = load_case_text(example("seed002_track_b_dip.toml"), "case.toml");
  ASSERT_FALSE(c.spec.track.supports.empty());
  for (const SupportSpec& s : c.spec.track.supports) {
    EXPECT_EQ(s.pad_model, PadModel::three_parameter);
    EXPECT_DOUBLE_EQ(s.pad_series_stiffness, 240e6);
    EXPECT_DOUBLE_EQ(s.pad.stiffness, 240e6);
    EXPECT_DOUBLE_EQ(s.pad.damping, 80e3);
    EXPECT_EQ(s.ballast_model, BallastModel::four_parameter);
    EXPECT_DOUBLE_EQ(s.ballast.stiffness, 300e6);
    EXPECT_DOUBLE_EQ(s.ballast.damping, 6e3);
    EXPECT_DOUBLE_EQ(s.ballast_lower.stiffness, 150e6);
    EXPECT_DOUBLE_EQ(s.ballast_lower.damping, 190e3);
  }
  EXPECT_EQ(c.effective["track"]["pad"]["model"], "three_parameter");
  EXPECT_EQ(c.effective["track"]["ballast"]["model"], "four_parameter");
}

TEST(SupportModelInput, KelvinIsTheDefaultAndIsEchoed) {
  const LoadedCase c = load_case_text(example("flagship_diff_dip.toml"), "case.toml");
  EXPECT_EQ(c.spec.track.supports.front().pad_model, PadModel::kelvin);
  EXPECT_EQ(c.spec.track.supports.front().ballast_model, BallastModel::kelvin);
  EXPECT_EQ(c.spec.track.supports.front().pad_series_stiffness, 0.0);
  EXPECT_EQ(c.effective["track"]["pad"]["model"], "kelvin");
  EXPECT_EQ(c.effective["track"]["ballast"]["model"], "kelvin");
}

TEST(SupportModelInput, DampingDefaultsToZero) {
  std::string t = replaced(example("seed002_track_b_dip.toml"), "damping = \"80 kN s/m\"      # cp\n", "");
  t = replaced(t, "damping_2 = \"190 kN s/m\"\n", "");
  const LoadedCase c = load_case_text(t, "case.toml");
  EXPECT_EQ(c.spec.track.supports.front().pad.damping, 0.0);
  EXPECT_EQ(c.spec.track.supports.front().ballast_lower.damping, 0.0);
  EXPECT_EQ(c.spec.track.supports.front().ballast.damping, 6e3);
}

TEST(SupportModelInput, KeysOfTheOtherPadModelAreRejectedNamingTheModel) {
  // A three-parameter key in a Kelvin pad …
  const std::string a = replaced(example("flagship_diff_dip.toml"), "damping = \"25 kN s/m\"",
                                 "damping = \"25 kN s/m\"\nstiffness_2 = \"240 MN/m\"");
  std::string msg = error_of(a);
  EXPECT_EQ(msg.rfind("case.toml:" + std::to_string(line_of(a, "stiffness_2")) + ": track.pad.stiffness_2 = ", 0), 0u)
      << msg;
  EXPECT_TRUE(contains(msg, "not a key of the Kelvin pad (model = \"kelvin\")")) << msg;
  EXPECT_TRUE(contains(msg, "model = \"three_parameter\"")) << msg;
  // … and the Kelvin key in a three-parameter pad.
  const std::string b = replaced(example("seed002_track_b_dip.toml"), "damping = \"80 kN s/m\"      # cp",
                                 "damping = \"80 kN s/m\"\nstiffness = \"120 MN/m\"");
  msg = error_of(b);
  EXPECT_EQ(msg.rfind("case.toml:" + std::to_string(line_of(b, "stiffness = \"120")) + ": track.pad.stiffness = ", 0),
            0u)
      << msg;
  EXPECT_TRUE(contains(msg, "three-parameter pad (model = \"three_parameter\")")) << msg;
  // A missing key of the chosen model.
  const std::string c =
      replaced(example("seed002_track_b_dip.toml"), "stiffness_1 = \"240 MN/m\"   # kp1, series spring\n", "");
  msg = error_of(c);
  EXPECT_TRUE(contains(msg, "[track.pad]: missing required key 'stiffness_1'")) << msg;
  // An unknown model.
  const std::string d =
      replaced(example("seed002_track_b_dip.toml"), "model = \"three_parameter\"", "model = \"zener\"");
  msg = error_of(d);
  EXPECT_TRUE(
      contains(msg, "track.pad.model = \"zener\": unknown value (valid: kelvin, three_parameter, table, bilinear)"))
      << msg;
}

TEST(SupportModelInput, KeysOfTheOtherBallastModelAreRejectedNamingTheModel) {
  const std::string a = replaced(example("flagship_diff_dip.toml"), "damping = \"82 kN s/m\"",
                                 "damping = \"82 kN s/m\"\ndamping_2 = \"190 kN s/m\"");
  std::string msg = error_of(a);
  EXPECT_TRUE(contains(msg, "track.ballast.damping_2 = \"190 kN s/m\": not a key of the Kelvin ballast")) << msg;
  EXPECT_TRUE(contains(msg, "model = \"four_parameter\"")) << msg;
  const std::string b = replaced(example("seed002_track_b_dip.toml"), "damping_1 = \"6 kN s/m\"",
                                 "damping_1 = \"6 kN s/m\"\ndamping = \"82 kN s/m\"");
  msg = error_of(b);
  EXPECT_TRUE(contains(msg, "track.ballast.damping = \"82 kN s/m\": not a key of the four-parameter ballast")) << msg;
  // Negative values are checked as for any quantity.
  const std::string c =
      replaced(example("seed002_track_b_dip.toml"), "stiffness_2 = \"150 MN/m\"", "stiffness_2 = \"-150 MN/m\"");
  msg = error_of(c);
  EXPECT_TRUE(contains(msg, "track.ballast.stiffness_2 = \"-150 MN/m\": must be > 0 [N/m]")) << msg;
  // A misspelled key lists the valid keys of the chosen model.
  const std::string d =
      replaced(example("seed002_track_b_dip.toml"), "damping_1 = \"6 kN s/m\"", "dampin_1 = \"6 kN s/m\"");
  msg = error_of(d);
  EXPECT_TRUE(contains(msg, "track.ballast.dampin_1: unknown key (did you mean 'damping_1'?")) << msg;
}

TEST(SupportModelInput, FourParameterBallastCombinesWithABallastMass) {
  std::string t =
      replaced(example("seed002_track_b_dip.toml"), "damping_2 = \"190 kN s/m\"",
               "damping_2 = \"190 kN s/m\"\nmass = \"300 kg\"\n\n[track.subgrade]\nstiffness = \"80 MN/m\"\n"
               "damping = \"60 kN s/m\"");
  const LoadedCase c = load_case_text(t, "case.toml");
  EXPECT_EQ(c.spec.track.supports.front().ballast_mass, 300.0);
  EXPECT_EQ(c.spec.track.supports.front().ballast_model, BallastModel::four_parameter);
}

}  // namespace
}  // namespace raildyn
