// Tests of the raildyn command line: exit codes (0 ok, 2 input error,
// 3 numerical failure, 1 internal), messages on stderr, and the output folder
// (written as OUT.partial-<pid>, renamed to OUT on success, never left behind).
//
// Each test works in its own folder under $RAILDYN_TEST_TMP (ctest runs tests
// in parallel) and keeps every simulation short (distance <= 0.5 m).

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "../support/cli.hpp"

namespace {

namespace fs = std::filesystem;

const std::string kFlagship = std::string(RAILDYN_SOURCE_DIR) + "/examples/flagship_diff_dip.toml";
const std::string kShort = "solver.distance=0.2 m";  // 360 steps of 2e-5 s at 100 km/h

using raildyn::testing::partial_folders;
using raildyn::testing::read_text;
using raildyn::testing::replaced;
using raildyn::testing::Result;
using raildyn::testing::write_text;

fs::path scratch() { return raildyn::testing::scratch("cli_"); }

/// Runs the raildyn binary with `args`, stdout and stderr captured via files in `dir`.
Result raildyn(const std::vector<std::string>& args, const fs::path& dir) {
  return raildyn::testing::run_cli(args, dir);
}

std::string first_line(const std::string& text) { return text.substr(0, text.find('\n')); }

std::size_t line_count(const std::string& text) {
  return static_cast<std::size_t>(std::count(text.begin(), text.end(), '\n'));
}

bool starts_with(const std::string& s, const std::string& prefix) { return s.rfind(prefix, 0) == 0; }

// ---------------------------------------------------------------------------
// Bad input

TEST(Cli, BadInputExitsWith2AndLeavesNoOutputFolder) {
  const fs::path dir = scratch();
  const fs::path bad = dir / "bad.toml";
  write_text(bad, replaced(read_text(kFlagship), "stiffness = \"120 MN/m\"", "stiffness = -2e8"));
  const fs::path out = dir / "out";
  const Result r = raildyn({"run", bad.string(), "-o", out.string(), "--set", kShort}, dir);
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_TRUE(starts_with(r.err, "raildyn: error: " + bad.string() + ":20: track.pad.stiffness = ")) << r.err;
  EXPECT_NE(r.err.find("must be > 0 [N/m]"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out));
  EXPECT_TRUE(partial_folders(dir).empty());
  EXPECT_EQ(r.out, "");
}

TEST(Cli, InvalidTomlExitsWith2WithLine) {
  const fs::path dir = scratch();
  const fs::path bad = dir / "bad.toml";
  write_text(bad, replaced(read_text(kFlagship), "spacing = \"0.65 m\"", "spacing = \"0.65 m"));
  const Result r = raildyn({"run", bad.string(), "-o", (dir / "out").string()}, dir);
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_TRUE(starts_with(r.err, "raildyn: error: " + bad.string() + ":8: invalid TOML")) << r.err;
  EXPECT_FALSE(fs::exists(dir / "out"));
}

TEST(Cli, BadOverrideExitsWith2NamingTheOverride) {
  const fs::path dir = scratch();
  const fs::path out = dir / "out";
  const Result r =
      raildyn({"run", kFlagship, "-o", out.string(), "--set", kShort, "--set", "track.pad.stiffness=-5 MN/m"}, dir);
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_TRUE(starts_with(r.err, "raildyn: error: --set track.pad.stiffness: track.pad.stiffness = \"-5 MN/m\": "))
      << r.err;
  EXPECT_FALSE(fs::exists(out));
  EXPECT_TRUE(partial_folders(dir).empty());
}

TEST(Cli, MalformedOverrideExitsWith2) {
  const fs::path dir = scratch();
  const Result r = raildyn({"run", kFlagship, "-o", (dir / "out").string(), "--set", "vehicle.speed"}, dir);
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_TRUE(starts_with(r.err, "raildyn: error: --set vehicle.speed: expected key.path=value")) << r.err;
  EXPECT_FALSE(fs::exists(dir / "out"));
}

TEST(Cli, MissingCaseFileExitsWith2) {
  const fs::path dir = scratch();
  const fs::path missing = dir / "no_such_case.toml";
  const Result r = raildyn({"run", missing.string(), "-o", (dir / "out").string()}, dir);
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_TRUE(starts_with(r.err, "raildyn: error: " + missing.string() + ": cannot open the case file")) << r.err;
  EXPECT_FALSE(fs::exists(dir / "out"));
}

TEST(Cli, DirectoryAsCaseFileExitsWith2SayingItCannotBeRead) {
  const fs::path dir = scratch();
  const fs::path folder = dir / "case_dir";
  fs::create_directories(folder);
  const Result r = raildyn({"run", folder.string(), "-o", (dir / "out").string()}, dir);
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_TRUE(starts_with(r.err, "raildyn: error: " + folder.string() + ": ")) << r.err;
  EXPECT_NE(r.err.find("cannot"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("missing required table"), std::string::npos) << r.err;
}

// ---------------------------------------------------------------------------
// Command-line syntax

TEST(Cli, UnknownSubcommandExitsWith2) {
  const fs::path dir = scratch();
  const Result r = raildyn({"simulate", kFlagship}, dir);
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_FALSE(r.err.empty());
}

TEST(Cli, UnknownFlagExitsWith2) {
  const fs::path dir = scratch();
  const Result r = raildyn({"run", kFlagship, "-o", (dir / "out").string(), "--bogus"}, dir);
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("--bogus"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "out"));
}

TEST(Cli, MissingOutputOptionExitsWith2) {
  const fs::path dir = scratch();
  const Result r = raildyn({"run", kFlagship}, dir);
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("--output"), std::string::npos) << r.err;
}

TEST(Cli, NoSubcommandExitsWith2) {
  const fs::path dir = scratch();
  const Result r = raildyn({}, dir);
  EXPECT_EQ(r.code, 2) << r.err;
}

TEST(Cli, HelpExitsWith0) {
  const fs::path dir = scratch();
  const Result r = raildyn({"--help"}, dir);
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("run"), std::string::npos) << r.out;
}

TEST(Cli, RunHelpListsOptionsAndExitsWith0) {
  const fs::path dir = scratch();
  const Result r = raildyn({"run", "--help"}, dir);
  EXPECT_EQ(r.code, 0) << r.err;
  for (const char* opt : {"--output", "--set", "--force", "--quiet"})
    EXPECT_NE(r.out.find(opt), std::string::npos) << opt << " missing in\n" << r.out;
}

TEST(Cli, VersionExitsWith0) {
  const fs::path dir = scratch();
  const Result r = raildyn({"--version"}, dir);
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("raildyn 0.1.0"), std::string::npos) << r.out;
}

// ---------------------------------------------------------------------------
// A good run

TEST(Cli, ShortRunWritesSummaryAndTimeseries) {
  const fs::path dir = scratch();
  const fs::path out = dir / "out";
  const Result r = raildyn({"run", kFlagship, "-o", out.string(), "--set", kShort}, dir);
  ASSERT_EQ(r.code, 0) << r.err;
  ASSERT_TRUE(fs::is_regular_file(out / "summary.json"));
  ASSERT_TRUE(fs::is_regular_file(out / "timeseries.csv"));
  EXPECT_TRUE(partial_folders(dir).empty());
  EXPECT_NE(r.out.find("w1: static 66.2 kN"), std::string::npos) << r.out;

  const auto summary = nlohmann::json::parse(read_text(out / "summary.json"));
  ASSERT_TRUE(summary.contains("wheels"));
  ASSERT_TRUE(summary["wheels"].contains("w1"));
  const auto& w1 = summary["wheels"]["w1"];
  for (const char* key :
       {"static_contact_force_N", "max_contact_force_N", "min_contact_force_N", "impact_factor", "contact_loss_s"})
    EXPECT_TRUE(w1.contains(key)) << key;
  for (const char* key : {"steps", "dt_s", "dofs", "wall_s"}) EXPECT_TRUE(summary.contains(key)) << key;

  const double w = 66.2e3;
  EXPECT_NEAR(w1["static_contact_force_N"].get<double>(), w, 1e-9 * w);
  EXPECT_GE(w1["max_contact_force_N"].get<double>(), w1["static_contact_force_N"].get<double>());
  EXPECT_LE(w1["min_contact_force_N"].get<double>(), w1["max_contact_force_N"].get<double>());
  EXPECT_NEAR(w1["impact_factor"].get<double>(),
              w1["max_contact_force_N"].get<double>() / w1["static_contact_force_N"].get<double>(), 1e-12);
  EXPECT_GE(w1["contact_loss_s"].get<double>(), 0.0);

  const double dt = summary["dt_s"].get<double>();
  const long steps = summary["steps"].get<long>();
  EXPECT_DOUBLE_EQ(dt, 2e-5);
  EXPECT_NEAR(steps * dt, 0.2 / (100 / 3.6), dt);  // 0.2 m at 100 km/h
  EXPECT_GT(summary["dofs"].get<int>(), 0);
  EXPECT_GE(summary["wall_s"].get<double>(), 0.0);
  EXPECT_DOUBLE_EQ(summary["input"]["solver"]["distance"].get<double>(), 0.2);  // the override is echoed
  EXPECT_DOUBLE_EQ(summary["input"]["track"]["pad"]["stiffness"].get<double>(), 120e6);

  const std::string csv = read_text(out / "timeseries.csv");
  EXPECT_TRUE(starts_with(csv, "t_s,x_w1_m,F_w1_N")) << first_line(csv);
  EXPECT_EQ(line_count(csv), static_cast<std::size_t>(steps) + 2);  // header + t = 0 + one row per step
  // The first row: t = 0, the wheel at its start position, the static force.
  std::stringstream row(csv.substr(csv.find('\n') + 1));
  double t = -1, x = -1, f = -1;
  char comma = 0;
  row >> t >> comma >> x >> comma >> f;
  EXPECT_EQ(t, 0.0);
  EXPECT_NEAR(x, 27.0, 1e-9);
  EXPECT_NEAR(f, w, 1e-6 * w);
}

TEST(Cli, QuietRunPrintsNothingOnStdout) {
  const fs::path dir = scratch();
  const fs::path out = dir / "out";
  const Result r = raildyn({"run", kFlagship, "-o", out.string(), "--set", kShort, "-q"}, dir);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.out, "");
  EXPECT_TRUE(fs::is_regular_file(out / "summary.json"));
}

TEST(Cli, OutputWithTrailingSlashIsTheFolder) {
  const fs::path dir = scratch();
  const Result r = raildyn({"run", kFlagship, "-o", (dir / "out").string() + "/", "--set", kShort, "-q"}, dir);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(fs::is_regular_file(dir / "out" / "summary.json"));
  EXPECT_TRUE(partial_folders(dir).empty());
  EXPECT_TRUE(partial_folders(dir / "out").empty());
}

TEST(Cli, CreatesMissingParentFoldersOfTheOutput) {
  const fs::path dir = scratch();
  const fs::path out = dir / "a" / "b" / "out";
  const Result r = raildyn({"run", kFlagship, "-o", out.string(), "--set", kShort, "-q"}, dir);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(fs::is_regular_file(out / "summary.json"));
  EXPECT_TRUE(partial_folders(dir / "a" / "b").empty());
}

TEST(Cli, UnwritableOutputIsASystemErrorExit4) {  // an OS fault, not bad input (docs/errors.md §7)
  const fs::path dir = scratch();
  const Result r = raildyn({"run", kFlagship, "-o", "/proc/raildyn_cannot_write_here", "--set", kShort}, dir);
  EXPECT_EQ(r.code, 4) << r.err;
  EXPECT_TRUE(starts_with(r.err, "raildyn: system error: /proc/raildyn_cannot_write_here: ")) << r.err;
}

TEST(Cli, PrintsNoteForIgnoredInputAndSucceeds) {
  const fs::path dir = scratch();
  const fs::path euler = dir / "euler.toml";
  write_text(euler, replaced(read_text(kFlagship), "model = \"timoshenko\"", "model = \"euler\""));
  const Result r = raildyn({"run", euler.string(), "-o", (dir / "out").string(), "--set", kShort, "-q"}, dir);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("raildyn: note: track.rail.shear_stiffness is ignored"), std::string::npos) << r.err;
  const auto summary = nlohmann::json::parse(read_text(dir / "out" / "summary.json"));
  ASSERT_EQ(summary["notes"].size(), 1u);
}

TEST(Cli, TwoWheelsetCaseRunsAndReportsBothWheels) {
  const fs::path dir = scratch();
  const fs::path two = dir / "two.toml";
  write_text(two,
             replaced(read_text(kFlagship), "model = \"B\"", "model = \"D\"\nwheelset = \"B\"\nwheelbase = \"2.5 m\""));
  const fs::path out = dir / "out";
  const Result r = raildyn({"run", two.string(), "-o", out.string(), "--set", kShort, "-q"}, dir);
  ASSERT_EQ(r.code, 0) << r.err;
  const auto summary = nlohmann::json::parse(read_text(out / "summary.json"));
  EXPECT_TRUE(summary["wheels"].contains("w1"));
  EXPECT_TRUE(summary["wheels"].contains("w2"));
  EXPECT_TRUE(starts_with(read_text(out / "timeseries.csv"), "t_s,x_w1_m,F_w1_N"));
}

// ---------------------------------------------------------------------------
// Existing output folder, --force, failures after the folder was created

TEST(Cli, RefusesExistingOutputWithoutForceAndKeepsPreviousResults) {
  const fs::path dir = scratch();
  const fs::path out = dir / "out";
  ASSERT_EQ(raildyn({"run", kFlagship, "-o", out.string(), "--set", kShort, "-q"}, dir).code, 0);
  const std::string before = read_text(out / "summary.json");
  const std::string csv_before = read_text(out / "timeseries.csv");
  write_text(out / "marker.txt", "previous run");

  const Result again = raildyn({"run", kFlagship, "-o", out.string(), "--set", "solver.distance=0.1 m", "-q"}, dir);
  EXPECT_EQ(again.code, 2) << again.err;
  EXPECT_TRUE(starts_with(again.err, "raildyn: error: " + out.string() + ": ")) << again.err;
  EXPECT_NE(again.err.find("--force"), std::string::npos) << again.err;
  EXPECT_EQ(read_text(out / "summary.json"), before);
  EXPECT_EQ(read_text(out / "timeseries.csv"), csv_before);
  EXPECT_TRUE(fs::exists(out / "marker.txt"));
  EXPECT_TRUE(partial_folders(dir).empty());
}

TEST(Cli, ForceReplacesExistingOutput) {
  const fs::path dir = scratch();
  const fs::path out = dir / "out";
  ASSERT_EQ(raildyn({"run", kFlagship, "-o", out.string(), "--set", kShort, "-q"}, dir).code, 0);
  const long steps_before = nlohmann::json::parse(read_text(out / "summary.json"))["steps"].get<long>();

  const Result r =
      raildyn({"run", kFlagship, "-o", out.string(), "--set", "solver.distance=0.1 m", "--force", "-q"}, dir);
  ASSERT_EQ(r.code, 0) << r.err;
  const long steps_after = nlohmann::json::parse(read_text(out / "summary.json"))["steps"].get<long>();
  EXPECT_LT(steps_after, steps_before);  // the new, shorter run
  EXPECT_TRUE(partial_folders(dir).empty());
}

TEST(Cli, ForcedRunWithBadInputKeepsPreviousResults) {
  const fs::path dir = scratch();
  const fs::path out = dir / "out";
  ASSERT_EQ(raildyn({"run", kFlagship, "-o", out.string(), "--set", kShort, "-q"}, dir).code, 0);
  const std::string before = read_text(out / "summary.json");
  const Result r = raildyn(
      {"run", kFlagship, "-o", out.string(), "--set", kShort, "--set", "track.pad.stiffness=0", "--force"}, dir);
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_EQ(read_text(out / "summary.json"), before);
  EXPECT_TRUE(partial_folders(dir).empty());
}

/// Newmark with beta = 0.01 is only conditionally stable: the run fails numerically.
const std::vector<std::string> kUnstable = {"--set", "solver.distance=0.5 m", "--set", "track.pad.stiffness=1e300"};

TEST(Cli, NumericalFailureExitsWith3AndLeavesNoOutputFolder) {
  const fs::path dir = scratch();
  const fs::path out = dir / "out";
  std::vector<std::string> args = {"run", kFlagship, "-o", out.string(), "-q"};
  args.insert(args.end(), kUnstable.begin(), kUnstable.end());
  const Result r = raildyn(args, dir);
  EXPECT_EQ(r.code, 3) << r.err;
  EXPECT_NE(r.err.find("\nraildyn: numerical failure: "), std::string::npos)
      << r.err;  // after the warning on 1e300 N/m
  EXPECT_FALSE(fs::exists(out));
  EXPECT_TRUE(partial_folders(dir).empty());
}

TEST(Cli, ForcedRunWithNumericalFailureKeepsPreviousResults) {
  const fs::path dir = scratch();
  const fs::path out = dir / "out";
  ASSERT_EQ(raildyn({"run", kFlagship, "-o", out.string(), "--set", kShort, "-q"}, dir).code, 0);
  const std::string before = read_text(out / "summary.json");
  std::vector<std::string> args = {"run", kFlagship, "-o", out.string(), "-q", "--force"};
  args.insert(args.end(), kUnstable.begin(), kUnstable.end());
  const Result r = raildyn(args, dir);
  EXPECT_EQ(r.code, 3) << r.err;
  EXPECT_EQ(read_text(out / "summary.json"), before);
  EXPECT_TRUE(partial_folders(dir).empty());
}

}  // namespace
