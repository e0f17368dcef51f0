// Bad track layouts through the command line (issue 16): exit code 2, the
// message names file:line:key, and nothing is written.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

#include "../support/cli.hpp"

namespace {

namespace fs = std::filesystem;
using raildyn::testing::partial_folders;
using raildyn::testing::read_text;
using raildyn::testing::Result;
using raildyn::testing::run_cli;
using raildyn::testing::write_text;

const std::string kTransition = std::string(RAILDYN_SOURCE_DIR) + "/examples/transition_zone.toml";

bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

/// Runs `raildyn run` on `text` (written to dir/case.toml) and checks exit 2 with nothing written.
Result run_bad(const fs::path& dir, const std::string& text, const std::vector<std::string>& extra = {}) {
  write_text(dir / "case.toml", text);
  std::vector<std::string> args{"run",   (dir / "case.toml").string(), "-o", (dir / "out").string(),
                                "--set", "solver.distance=0.3 m"};
  args.insert(args.end(), extra.begin(), extra.end());
  const Result r = run_cli(args, dir);
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_FALSE(fs::exists(dir / "out"));
  EXPECT_TRUE(partial_folders(dir).empty());
  return r;
}

TEST(TrackLayoutCli, OverlappingZonesExitWith2NamingBothAndWriteNothing) {
  const fs::path dir = raildyn::testing::scratch("layout_overlap_");
  std::string text = read_text(kTransition);
  // The stiff zone starts inside the ramp.
  text.replace(text.find("from = \"sleeper 71\""), 19, "from = \"sleeper 65\"");
  const Result r = run_bad(dir, text);
  EXPECT_TRUE(contains(r.err, (dir / "case.toml").string() + ":58: [track.zone.1]")) << r.err;
  EXPECT_TRUE(contains(r.err, "overlaps [track.zone.0] at " + (dir / "case.toml").string() + ":49")) << r.err;
}

TEST(TrackLayoutCli, NonMonotonicPadTableExitsWith2NamingTheCsvLine) {
  const fs::path dir = raildyn::testing::scratch("layout_pad_");
  write_text(dir / "pad.csv", "compression_m,force_N\n0,0\n0.001,100000\n0.002,90000\n");
  std::string text = read_text(kTransition);
  const std::string pad = "model = \"three_parameter\"\nstiffness_1 = \"240 MN/m\"\nstiffness_2 = \"240 MN/m\"\n";
  text.replace(text.find(pad), pad.size(), "model = \"table\"\nfile = \"pad.csv\"\n");
  const Result r = run_bad(dir, text);
  EXPECT_TRUE(contains(r.err, "pad.csv:4: force_N = 90000: the force must increase strictly")) << r.err;
}

TEST(TrackLayoutCli, VoidOnAMissingSleeperAndAJointOnASleeperExitWith2) {
  const fs::path dir = raildyn::testing::scratch("layout_void_");
  Result r = run_bad(dir, read_text(kTransition) + "\n[[track.void]]\nsleeper = 121\ngap = \"1 mm\"\n");
  EXPECT_TRUE(contains(r.err, "track.void.0.sleeper = 121: sleeper 121 does not exist")) << r.err;
  r = run_bad(dir, read_text(kTransition) +
                       "\n[[track.joint]]\nx = \"32.825 m\"\ntype = \"hinge\"\nrotational_stiffness = 0\n"
                       "shear_stiffness = 0\n");
  EXPECT_TRUE(contains(r.err, "track.joint.0.x = \"32.825 m\": the joint is on sleeper 51")) << r.err;
}

TEST(TrackLayoutCli, MovingWindowRefusesANonPeriodicTrackNamingTheZone) {
  const fs::path dir = raildyn::testing::scratch("layout_window_");
  std::string text = read_text(kTransition);
  text = text.substr(0, text.find("[[output.probe]]"));  // rail probes are refused by the window too
  const Result r = run_bad(dir, text, {"--set", "solver.window=\"moving\""});
  EXPECT_TRUE(contains(r.err, "[[track.zone]] at " + (dir / "case.toml").string() + ":49")) << r.err;
}

}  // namespace
