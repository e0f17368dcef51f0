// The catalogue of docs/errors.md: one CLI run per class of error, asserting
// the exact message (the whole stderr) and the exit code. A message changed in
// the code must be changed in docs/errors.md too (the test names are cited there).
//
// {case} stands for the path of the case file, {dir} for the scratch folder.

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

#include "../support/cli.hpp"

namespace {

namespace fs = std::filesystem;
using raildyn::testing::read_text;
using raildyn::testing::replaced;
using raildyn::testing::Result;
using raildyn::testing::write_text;

const std::string kFlagship = std::string(RAILDYN_SOURCE_DIR) + "/examples/flagship_diff_dip.toml";

std::string substitute(std::string s, const std::string& key, const std::string& value) {
  for (std::size_t p; (p = s.find(key)) != std::string::npos;) s.replace(p, key.size(), value);
  return s;
}

struct Entry {
  std::string from, to;            ///< edit of the flagship case (from = "": none)
  std::vector<std::string> extra;  ///< extra arguments after `run case -o out -q`
  int code;
  std::string message;  ///< the whole stderr, with {case} and {dir}
};

/// Runs the flagship case edited by e (written to {dir}/case.toml) and checks the message and the code.
void check(const Entry& e, const std::vector<std::pair<std::string, std::string>>& files = {}) {
  const fs::path dir = raildyn::testing::scratch("catalog_");
  const fs::path file = dir / "case.toml";
  for (const auto& [name, text] : files) write_text(dir / name, text);
  std::string text = read_text(kFlagship);
  if (!e.from.empty()) text = replaced(text, e.from, e.to);
  write_text(file, text);
  std::vector<std::string> args{"run", file.string(), "-o", (dir / "out").string(), "-q"};
  args.insert(args.end(), e.extra.begin(), e.extra.end());
  const Result r = raildyn::testing::run_cli(args, dir);
  EXPECT_EQ(r.code, e.code) << r.err;
  EXPECT_EQ(r.err, substitute(substitute(e.message, "{case}", file.string()), "{dir}", dir.string()));
  if (e.code != 0) {
    EXPECT_FALSE(fs::exists(dir / "out"));
  }
}

// --- Input errors (exit 2) ---------------------------------------------------

TEST(ErrorCatalog, InvalidToml) {
  check({"spacing = \"0.65 m\"",
         "spacing = 0.65 m",
         {},
         2,
         "raildyn: error: {case}:8: invalid TOML: Error while parsing key-value pair: expected a comment or "
         "whitespace, saw 'm'\n"});
}

// A non-ASCII character where TOML allows only ASCII (here a no-break space,
// U+00A0, before the value; and U+00B7 as in fuzz/known/toml_unreachable.toml)
// is refused before toml++ sees it (Debian's toml++ 3.3 reaches undefined
// behaviour on some such code points), while UTF-8 inside strings and comments
// (the examples' "…", "µ", "×") stays valid.
TEST(ErrorCatalog, NonAsciiOutsideStrings) {
  const std::string msg =
      "raildyn: error: {case}:8: invalid TOML: a non-ASCII character outside a quoted string or a comment (keys, "
      "values and spacing must be ASCII; quote text such as \"µm\")\n";
  check({"spacing = \"0.65 m\"", "spacing =\u00a0\"0.65 m\"", {}, 2, msg});
  check({"spacing = \"0.65 m\"", "spacing = \"0.65 m\" \u00b7", {}, 2, msg});
  // Inside a string and a comment (with a stray ''' in it) the bytes pass to toml++.
  check({"spacing = \"0.65 m\"", "spacing = '0.65 m' # 0.65 m \u00b7 \u2026 '''", {}, 0, ""});
}

TEST(ErrorCatalog, UnknownKey) {
  check({"bays = 100",
         "bay = 100",
         {},
         2,
         "raildyn: error: {case}:7: track.bay: unknown key (did you mean 'bays'? it "
         "is required here)\n"});
}

TEST(ErrorCatalog, MissingRequiredKey) {
  check({"mass_per_length = \"60 kg/m\"\n",
         "",
         {},
         2,
         "raildyn: error: {case}:12: [track.rail]: missing required key 'mass_per_length' (a mass per length "
         "[kg/m], e.g. \"60 kg/m\")\n"});
}

TEST(ErrorCatalog, MissingRequiredTable) {
  check({"[track.sleeper]\nmass = \"125 kg\"            # half sleeper\n",
         "",
         {},
         2,
         "raildyn: error: {case}:6: missing required table [track.sleeper]\n"});
}

TEST(ErrorCatalog, WrongType) {
  check({"bays = 100",
         "bays = \"many\"",
         {},
         2,
         "raildyn: error: {case}:7: track.bays = \"many\": expected an integer, got a string\n"});
}

TEST(ErrorCatalog, WrongDimension) {
  check({"stiffness = \"120 MN/m\"",
         "stiffness = \"120 MN\"",
         {},
         2,
         "raildyn: error: {case}:20: track.pad.stiffness = \"120 MN\": has the dimension of a force [N], expected a "
         "stiffness [N/m]\n"});
}

TEST(ErrorCatalog, UnknownUnit) {
  check({"mass = \"125 kg\"",
         "mass = \"125 kgg\"",
         {},
         2,
         "raildyn: error: {case}:24: track.sleeper.mass = \"125 kgg\": unknown unit 'kgg' (known units: m, g, s, N, "
         "Pa, Hz, J, W, rad, h, min, t; SI prefixes G, M, k, c, m, u or µ, n except on h, min, t; e.g. \"120 MN/m\", "
         "\"25 kN s/m\", \"100 km/h\", \"9.3e10 N/m^1.5\")\n"});
}

TEST(ErrorCatalog, OutOfRange) {
  check({"stiffness = \"120 MN/m\"",
         "stiffness = -2e8",
         {},
         2,
         "raildyn: error: {case}:20: track.pad.stiffness = -200000000: must be > 0 [N/m]\n"});
}

TEST(ErrorCatalog, UnknownChoice) {
  check({"model = \"timoshenko\"",
         "model = \"timoshenco\"",
         {},
         2,
         "raildyn: error: {case}:13: track.rail.model = \"timoshenco\": unknown value (valid: euler, timoshenko)\n"});
}

TEST(ErrorCatalog, InconsistentKeys) {
  check({"distance = \"5 m\"",
         "distance = \"5 m\"\nduration = \"1 s\"",
         {},
         2,
         "raildyn: error: {case}:56: [solver]: give exactly one of 'duration' (simulated time [s]) or 'distance' "
         "(distance travelled [m])\n"});
}

TEST(ErrorCatalog, WheelRunsOffTheRail) {
  check({"",
         "",
         {"--set", "solver.distance=100 m"},
         2,
         "raildyn: error: {case}:33: vehicle.position: wheel 'w1' would run from x = 27 m to x = 127 m, outside "
         "the rail [0, 65] m (track.bays × track.spacing); move the vehicle, shorten the run or lengthen the track\n"});
}

TEST(ErrorCatalog, MalformedOverride) {
  check({"",
         "",
         {"--set", "vehicle.speed"},
         2,
         "raildyn: error: --set vehicle.speed: expected key.path=value, e.g. --set "
         "vehicle.speed=\"160 km/h\"\n"});
}

TEST(ErrorCatalog, OverrideOfAnUnknownKey) {
  check({"",
         "",
         {"--set", "track.pad.stifness=1"},
         2,
         "raildyn: error: --set track.pad.stifness: track.pad.stifness: unknown key (did you mean 'stiffness'? "
         "valid keys here: damping, stiffness)\n"});
}

TEST(ErrorCatalog, MissingDataFile) {
  check({"[solver]",
         "[[irregularity]]\ntype = \"profile\"\nfile = \"missing.csv\"\n\n[solver]",
         {},
         2,
         "raildyn: error: {dir}/missing.csv: cannot open the signal file (the profile of {case}:56: "
         "irregularity.1.file)\n"});
}

TEST(ErrorCatalog, CsvCellNotANumber) {
  check({"[solver]",
         "[[irregularity]]\ntype = \"profile\"\nfile = \"p.csv\"\n\n[solver]",
         {},
         2,
         "raildyn: error: {dir}/p.csv:3: column 'height_m': 'nan' is not a finite number (the profile of "
         "{case}:56: irregularity.1.file)\n"},
        {{"p.csv", "x_m,height_m\n28,0\n28.001,nan\n"}});
}

TEST(ErrorCatalog, CsvWrongCellCount) {
  check({"[solver]",
         "[[irregularity]]\ntype = \"profile\"\nfile = \"p.csv\"\n\n[solver]",
         {},
         2,
         "raildyn: error: {dir}/p.csv:3: 1 cells, expected 2 (one per header column) (the profile of "
         "{case}:56: irregularity.1.file)\n"},
        {{"p.csv", "x_m,height_m\n28,0\n28.001\n"}});
}

TEST(ErrorCatalog, CsvProfileGap) {
  check({"[solver]",
         "[[irregularity]]\ntype = \"profile\"\nfile = \"p.csv\"\n\n[solver]",
         {},
         2,
         "raildyn: error: {dir}/p.csv:4: gap of 0.045 m from x = 28.005 m (line 3) to x = 28.05 m exceeds "
         "irregularity.1.max_gap = 0.01 m; fill the gap or raise max_gap\n"},
        {{"p.csv", "x_m,height_m\n28,0\n28.005,0\n28.05,0\n"}});
}

// A profile in µm read as metres: 50 "m" high.
TEST(ErrorCatalog, ProfileHeightBeyondAnyIrregularity) {
  check({"[solver]",
         "[[irregularity]]\ntype = \"profile\"\nfile = \"p.csv\"\n\n[solver]",
         {},
         2,
         "raildyn: error: {dir}/p.csv:3: column 'height_m': height -50 m at x = 28.005 m exceeds 1 m in magnitude, "
         "which no rail or track irregularity reaches; heights must be in metres (is the column in mm or µm?)\n"},
        {{"p.csv", "x_m,height_m\n28,12\n28.005,-50\n28.01,3\n"}});
}

TEST(ErrorCatalog, OutputFolderExists) {
  const fs::path dir = raildyn::testing::scratch("catalog_");
  fs::create_directories(dir / "out");
  const Result r = raildyn::testing::run_cli({"run", kFlagship, "-o", (dir / "out").string(), "-q"}, dir);
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.err, "raildyn: error: " + (dir / "out").string() +
                       ": the output folder exists; choose another -o or pass --force to replace it\n");
}

TEST(ErrorCatalog, UnknownOption) {
  const fs::path dir = raildyn::testing::scratch("catalog_");
  const Result r = raildyn::testing::run_cli({"run", kFlagship, "-o", (dir / "out").string(), "--frce"}, dir);
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.err, "The following argument was not expected: --frce\nRun with --help for more information.\n");
}

// --- Resource guard (exit 2) ---------------------------------------------

TEST(ErrorCatalog, ResourceWallTime) {
  check({"",
         "",
         {"--set", "solver.time_step=1 ns", "--set", "output.every=100"},
         2,
         "raildyn: error: {case}: the run would take about 64.8 min (1.8e+08 steps of 1e-09 s, about 1.31e+03 DOFs; "
         "estimate 15 ns per DOF and step), above the limit 60 min; use a larger solver.time_step, a shorter duration "
         "or a shorter track, or pass --allow-large to run it anyway\n"});
}

TEST(ErrorCatalog, ResourceSteps) {
  // The reader's own limit (read before the resource guard).
  check({"",
         "",
         {"--set", "solver.time_step=1e-12 s"},
         2,
         "raildyn: error: --set solver.time_step: solver.time_step = \"1e-12 s\": 1.8e+11 steps: too many for one "
         "run (limit 1e9)\n"});
}

TEST(ErrorCatalog, ResourceDisk) {
  check({"",
         "",
         {"--set", "solver.time_step=1.5e-9 s", "--set", "solver.distance=30 m"},
         2,
         "raildyn: error: {case}: the time series would take about 109 GiB of disk (7.2e+08 rows), above the limit "
         "20 GiB; record fewer rows with output.every = 6 or more, or pass --allow-large to run it anyway\n"});
}

// --- Numerical failure (exit 3) ------------------------------------------

TEST(ErrorCatalog, NumericalNotFinite) {
  // The absurd value is named before the run (simulation/plausibility.hpp), then the run fails.
  check({"",
         "",
         {"--set", "solver.distance=0.5 m", "--set", "track.pad.stiffness=1e300"},
         3,
         "raildyn: warning: --set track.pad.stiffness: track.pad.stiffness = 1e+294 MN/m: outside the plausible "
         "1–10000 MN/m of a rail pad stiffness; no power of 1000 brings it into the range\n"
         "raildyn: numerical failure: Newmark: the track effective stiffness K + a1 C + a0 M is not positive "
         "definite or numerically singular (check for non-physical or extremely disparate stiffness values)\n"});
}

// --- Warning (exit 0) ----------------------------------------------------

TEST(ErrorCatalog, ContactLossWarning) {
  check({"",
         "",
         {"--set", "solver.distance=4 m", "--set", "irregularity.0.depth=2 mm"},
         0,
         "raildyn: warning: wheel 'w1' lost contact with the rail for 1.06 ms in total (more than 1 ms): the contact "
         "force was 0 then and the wheel flew; the results remain valid (the model allows contact loss), but check "
         "the irregularity depth, the speed and the static load if this is not expected\n"});
}

// Newmark is unconditionally stable, so a time step far too coarse for the dip
// gives a peak force 15 % low without any other sign: a warning (also in
// summary.json) says so before the run.
TEST(ErrorCatalog, TimeStepTooCoarseForAnIrregularity) {
  check({"",
         "",
         {"--set", "solver.time_step=1e-3 s"},
         0,
         "raildyn: warning: solver.time_step = 0.001 s: the wheels cross irregularity.0 (cosine_dip, length 40 mm) in "
         "1.44 steps at 27.78 m/s; at least 10 are needed to resolve the force it causes (about 2 % error there, 1 % "
         "at 15; at 1.4 steps the flagship dip's peak force is 15 % low): use solver.time_step <= 0.00014 s\n"});
}

// A 10 mm spike on a 5 mm grid (a mm column read as metres): the model computes
// a 9 MN blow; the run completes with warnings, not silently.
TEST(ErrorCatalog, ImpactFactorWarning) {
  check({"[solver]",
         "[[irregularity]]\ntype = \"profile\"\nfile = \"p.csv\"\n\n[solver]",
         {"--set", "solver.distance=4 m"},
         0,
         "raildyn: note: irregularity.1 (profile): measured profile p.csv: 5 rows, x = 29.99 … 30.01 m, depth r = "
         "−height_m linearly interpolated, 0 outside\n"
         "raildyn: warning: wheel 'w1' lost contact with the rail for 36 ms in total (more than 1 ms): the contact "
         "force was 0 then and the wheel flew; the results remain valid (the model allows contact loss), but check "
         "the irregularity depth, the speed and the static load if this is not expected\n"
         "raildyn: warning: wheel 'w1': the peak contact force 9103 kN at t = 0.10798 s (x = 29.9994 m) is 138 times "
         "the static load 66.2 kN (more than 10): far outside the range of elastic Hertzian contact, where the model "
         "holds; check the irregularity (depth, units) and the speed\n"},
        {{"p.csv", "x_m,height_m\n29.99,0\n29.995,0\n30,0.01\n30.005,0\n30.01,0\n"}});
}

// --- Encoding (issue 21 §5) ----------------------------------------------------

// Windows editors may start a UTF-8 file with a byte-order mark: accepted.
TEST(ErrorCatalog, Utf8ByteOrderMarkIsAccepted) {
  check({"# Flagship:", "\xEF\xBB\xBF# Flagship:", {"--set", "solver.distance=0.1 m"}, 0, ""});
  // And an error in such a file still names the right line (as ErrorCatalog.InvalidToml).
  const fs::path dir = raildyn::testing::scratch("catalog_");
  write_text(dir / "bom.toml",
             "\xEF\xBB\xBF" + replaced(read_text(kFlagship), "spacing = \"0.65 m\"", "spacing = 0.65 m"));
  const Result r = raildyn::testing::run_cli({"run", (dir / "bom.toml").string(), "-o", (dir / "out").string()}, dir);
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.err, "raildyn: error: " + (dir / "bom.toml").string() +
                       ":8: invalid TOML: Error while parsing key-value pair: expected a comment or whitespace, saw "
                       "'m'\n");
}

// A UTF-16 file (another choice of those editors) is named, not "non-ASCII character".
TEST(ErrorCatalog, Utf16FileIsNamed) {
  check({"# Flagship:",
         "\xFF\xFE# Flagship:",
         {},
         2,
         "raildyn: error: {case}:1: invalid TOML: the file is UTF-16 (it starts with a UTF-16 byte-order mark); "
         "save it as UTF-8\n"});
}

// --- Plausibility (issue 21 §2, simulation/plausibility.hpp) --------------------

TEST(ErrorCatalog, TooFewSteps) {
  check({"time_step = \"2e-5 s\"",
         "time_step = \"0.01 s\"",
         {},
         2,
         "raildyn: error: {case}:55: solver.time_step = 0.01 s gives only 18 steps over the run (0.18 s); at least 30 "
         "are needed for a time-domain result: use solver.time_step <= 0.006 s (1e-5 to 1e-4 s is usual) or a "
         "longer run\n"});
}

TEST(ErrorCatalog, WheelLoadUnitSlip) {
  check({"static_load = \"66.2 kN\"",
         "static_load = \"66.2 MN\"",
         {"--set", "solver.distance=0.1 m"},
         0,
         "raildyn: warning: {case}:37: vehicle.wheel.static_load = 6.62e+04 kN: outside the plausible 1–500 kN of a "
         "static wheel load; a factor 1000 too large — a unit slip by 1 SI prefix (e.g. \"MN\" for \"kN\")?\n"
         "raildyn: warning: the static rail deflection under wheel 'w1' would be about 531 mm (beam on elastic "
         "foundation: load 6.62e+04 kN, rail EI 6.4 MN m^2, support stiffness 83.92 MN/m per metre of track), "
         "outside the plausible 0.01–10 mm of a railway track; a factor 1000 too large — a unit slip by 1 SI "
         "prefix (e.g. \"MN\" for \"kN\")?; check the units of vehicle.wheel.static_load, track.rail.bending_stiffness "
         "and "
         "the support stiffnesses (track.pad, track.ballast, track.subgrade)\n"});
}

}  // namespace
