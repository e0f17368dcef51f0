// Tests of `raildyn study` (docs/input.md §10): the study file schema and its
// messages (exit 2, study file:line), the tables (one row per case, SI values,
// byte-identical for any thread count), the per-case folders (as `raildyn
// run` writes them), failing cases, and seed-001 trends on short runs.
//
// Every study here varies examples/seed001_singular_defect.toml shortened to
// 0.5 m of travel around the defect (180 steps of 1e-4 s per case).

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "../support/cli.hpp"

namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using raildyn::testing::partial_folders;
using raildyn::testing::read_text;
using raildyn::testing::Result;
using raildyn::testing::write_text;

const std::string kSeed = std::string(RAILDYN_SOURCE_DIR) + "/examples/seed001_singular_defect.toml";
const fs::path kExamples = fs::path(RAILDYN_SOURCE_DIR) / "examples";

// Measured on the short run of study_head() (dt = 1e-4 s), asserted to 1 %:
// w1 P_max of the base case and with the railpad stiffness x1/3 and x3 [N].
// 161.07 / 167.28 / 149.11 kN (the paper: 226 / 248 / 183 kN).
constexpr double kBase = 161.07e3, kSoft = 167.28e3, kStiff = 149.11e3;
// Largest relative deviation of (P_max - P_sta)/depth over 0.05 ... 0.2 mm
// from its value at 0.1 mm (measured: -2.5 %, +1.9 %, +3.7 % at 0.05, 0.15,
// 0.2 mm; 388 kN/mm at 0.1 mm).
constexpr double kDepthLinearity = 0.05;

fs::path scratch() { return raildyn::testing::scratch("study_"); }

Result raildyn(const std::vector<std::string>& args, const fs::path& dir) {
  return raildyn::testing::run_cli(args, dir);
}

/// [study] with the seed-001 base (absolute path), `extra` lines in [study],
/// and the shortening overrides in [study.set]; variations follow.
std::string study_head(const std::string& extra = "") {
  return "[study]\n"
         "title = \"test\"\n"
         "base = \"" +
         kSeed + "\"\n" + extra +
         "\n[study.set]\n"
         "vehicle.position = \"45.2 m\"   # the dip starts at 45.48 m\n"
         "solver.distance = \"0.5 m\"\n"
         "postprocess.skip = \"0.1 m\"\n";
}

const std::string kPadScale =
    "\n[[study.scale]]\n"
    "key = \"track.pad.stiffness\"\n"
    "factors = [\"1/3\", 3]\n";

/// 1-based line of the first line of `text` containing `needle`.
int line_of(const std::string& text, const std::string& needle) {
  std::istringstream in(text);
  int n = 0;
  for (std::string line; std::getline(in, line);) {
    ++n;
    if (line.find(needle) != std::string::npos) return n;
  }
  ADD_FAILURE() << "'" << needle << "' not in the study text";
  return 0;
}

bool starts_with(const std::string& s, const std::string& prefix) { return s.rfind(prefix, 0) == 0; }
bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

/// Writes `text` as dir/study.toml, runs `raildyn study` on it; expects exit 2,
/// no output folder, and returns stderr.
std::string input_error(const fs::path& dir, const std::string& text) {
  const fs::path file = dir / "study.toml", out = dir / "not_written";
  write_text(file, text);
  const Result r = raildyn({"study", file.string(), "-o", out.string(), "--threads", "2"}, dir);
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_FALSE(fs::exists(out));
  EXPECT_TRUE(partial_folders(dir).empty());
  return r.err;
}

json read_json(const fs::path& file) { return json::parse(read_text(file)); }

/// Runs the study `text` into dir/<name>; expects exit 0, returns study.json.
json run_study(const fs::path& dir, const std::string& text, const std::string& name = "out",
               const std::vector<std::string>& more = {}) {
  const fs::path file = dir / "study.toml", out = dir / name;
  write_text(file, text);
  std::vector<std::string> args{"study", file.string(), "-o", out.string(), "-q"};
  args.insert(args.end(), more.begin(), more.end());
  const Result r = raildyn(args, dir);
  EXPECT_EQ(r.code, 0) << r.err;
  if (r.code != 0) return json();
  return read_json(out / "study.json");
}

double p_max(const json& c) { return c["wheels"]["w1"]["max_contact_force_N"].get<double>(); }
double p_sta(const json& c) { return c["wheels"]["w1"]["static_contact_force_N"].get<double>(); }

std::vector<std::string> csv_header(const std::string& csv) {
  std::vector<std::string> cols;
  std::istringstream in(csv.substr(0, csv.find('\n')));
  for (std::string c; std::getline(in, c, ',');) cols.push_back(c);
  return cols;
}

// ---------------------------------------------------------------------------
// Schema errors: exit 2, file:line, nothing written

TEST(Study, UnknownKeyInStudyTableNamesItsLine) {
  const fs::path dir = scratch();
  const std::string text = study_head("bse = \"x.toml\"\n") + kPadScale;
  const std::string err = input_error(dir, text);
  EXPECT_TRUE(starts_with(err, "raildyn: error: " + (dir / "study.toml").string() + ":" +
                                   std::to_string(line_of(text, "bse =")) + ": study.bse: unknown key"))
      << err;
  EXPECT_TRUE(contains(err, "did you mean 'base'?")) << err;
}

TEST(Study, MissingBaseIsAnError) {
  const fs::path dir = scratch();
  const std::string err = input_error(dir, "[study]\ntitle = \"no base\"\n" + kPadScale);
  EXPECT_TRUE(contains(err, "missing required key 'base'")) << err;
  const std::string err2 = input_error(dir, "[study]\nbase = \"nothing_here.toml\"\n");
  EXPECT_TRUE(contains(err2, "study.toml:2: study.base = \"nothing_here.toml\": ")) << err2;
  EXPECT_TRUE(contains(err2, "cannot open the base case file")) << err2;
}

TEST(Study, BadFactorsAreRejectedWithTheirLine) {
  const fs::path dir = scratch();
  for (const std::string bad : {"-1", "0", "\"1/0\"", "\"abc\"", "true"}) {
    SCOPED_TRACE(bad);
    const std::string text =
        study_head() + "\n[[study.scale]]\nkey = \"track.pad.stiffness\"\nfactors = [3,\n  " + bad + "]\n";
    const std::string err = input_error(dir, text);
    EXPECT_TRUE(contains(err, "study.toml:" + std::to_string(line_of(text, "  " + bad)) + ": study.scale.0.factors = "))
        << err;
  }
  const std::string text = study_head() + "\n[[study.scale]]\nkey = \"track.pad.stiffness\"\nfactors = [3, 3.0]\n";
  EXPECT_TRUE(contains(input_error(dir, text), "the factor 3.0 is listed twice"));
  const std::string empty = study_head() + "\n[[study.scale]]\nkey = \"track.pad.stiffness\"\nfactors = []\n";
  EXPECT_TRUE(contains(input_error(dir, empty), "study.scale.0.factors: must not be empty"));
  const std::string unknown = study_head() + "\n[[study.scale]]\nkey = \"track.pad.stiffness\"\nfactor = [3]\n";
  EXPECT_TRUE(contains(input_error(dir, unknown), "study.scale.0.factor: unknown key (did you mean 'factors'?"));
}

TEST(Study, ScaledKeyNotInTheCaseNamesTheStudyLine) {
  const fs::path dir = scratch();
  const std::string text = study_head() + "\n[[study.scale]]\nkey = \"track.pad.stifness\"\nfactors = [3]\n";
  const std::string err = input_error(dir, text);
  EXPECT_TRUE(starts_with(err, "raildyn: error: " + (dir / "study.toml").string() + ":" +
                                   std::to_string(line_of(text, "stifness")) +
                                   ": [[study.scale]] track.pad.stifness: unknown key (did you mean 'stiffness'?"))
      << err;
}

TEST(Study, SweptKeyNotInTheCaseNamesTheStudyLineAndTheCase) {
  const fs::path dir = scratch();
  const std::string text = study_head() + "\n[[study.sweep]]\nkey = \"vehicle.sped\"\nvalues = [\n  \"50 km/h\"]\n";
  const std::string err = input_error(dir, text);
  EXPECT_TRUE(starts_with(err, "raildyn: error: " + (dir / "study.toml").string() + ":" +
                                   std::to_string(line_of(text, "\"50 km/h\"")) +
                                   ": case 1 (vehicle.sped = 50 km/h): vehicle.sped: unknown key (did you mean "
                                   "'speed'?"))
      << err;
}

TEST(Study, BadValueOfAVariationNamesTheStudyLineAndTheCase) {
  const fs::path dir = scratch();
  const std::string text =
      study_head() + "\n[[study.sweep]]\nkey = \"vehicle.speed\"\nvalues = [\"50 km/h\",\n  \"-5 km/h\"]\n";
  const std::string err = input_error(dir, text);
  EXPECT_TRUE(contains(err, "study.toml:" + std::to_string(line_of(text, "-5 km/h")) +
                                ": case 2 (vehicle.speed = -5 km/h): vehicle.speed = \"-5 km/h\": must be > 0 "
                                "[m/s]"))
      << err;
  // Scaling a Newmark beta out of its range: the factor's line.
  const std::string beta = study_head() + "\n[[study.scale]]\nkey = \"solver.beta\"\nfactors = [1,\n 3]\n";
  const std::string err2 = input_error(dir, beta);
  EXPECT_TRUE(contains(err2, "study.toml:" + std::to_string(line_of(beta, " 3]")) +
                                 ": case 2 (solver.beta x3): solver.beta = 0.75: must be in (0, 0.5]"))
      << err2;
}

TEST(Study, ErrorOfAFixedOverrideNamesItsLine) {
  const fs::path dir = scratch();
  const std::string text = study_head() + "track.pad.dampng = 1\n" + kPadScale;
  const std::string err = input_error(dir, text);
  EXPECT_TRUE(contains(err, "study.toml:" + std::to_string(line_of(text, "dampng")) +
                                ": [study.set] track.pad.dampng: unknown key (did you mean 'damping'?"))
      << err;
}

TEST(Study, AKeyIsEitherFixedOrVariedOnce) {
  const fs::path dir = scratch();
  const std::string both = study_head() + "track.pad.stiffness = \"100 MN/m\"\n" + kPadScale;
  EXPECT_TRUE(contains(input_error(dir, both), "also fixed by [study.set] track.pad.stiffness"));
  const std::string twice = study_head() + kPadScale +
                            "\n[[study.sweep]]\nkey = \"track.pad\"\nvalues = [{stiffness = 1e8, damping = 1e4}]\n";
  const std::string err = input_error(dir, twice);
  EXPECT_TRUE(contains(err, "study.toml:" + std::to_string(line_of(twice, "key = \"track.pad\"")) +
                                ": key = \"track.pad\": overlaps the variation of \"track.pad.stiffness\""))
      << err;
}

TEST(Study, ACaseFileIsNotAStudy) {
  const fs::path dir = scratch();
  const Result r = raildyn({"study", kSeed, "-o", (dir / "out").string()}, dir);
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(contains(r.err, "this is a case file")) << r.err;
  EXPECT_FALSE(fs::exists(dir / "out"));
}

TEST(Study, ExistingOutputNeedsForce) {
  const fs::path dir = scratch();
  const std::string text = study_head("write_timeseries = false\n");
  run_study(dir, text);
  const Result again = raildyn({"study", (dir / "study.toml").string(), "-o", (dir / "out").string(), "-q"}, dir);
  EXPECT_EQ(again.code, 2);
  EXPECT_TRUE(contains(again.err, "pass --force")) << again.err;
  const json doc = run_study(dir, text, "out", {"--force"});
  EXPECT_EQ(doc["counts"]["cases"], 1);  // no variations: the base case alone
}

// ---------------------------------------------------------------------------
// Cases and tables

TEST(Study, GridGivesTheProductOfTheLevels) {
  const fs::path dir = scratch();
  const std::string vars = kPadScale +
                           "\n[[study.sweep]]\nkey = \"vehicle.speed\"\n"
                           "values = [\"50 km/h\", \"80 km/h\", \"120 km/h\", \"150 km/h\"]\n";
  for (const auto& [mode, count] : {std::pair<std::string, int>{"grid", 8}, {"one_at_a_time", 7}}) {
    SCOPED_TRACE(mode);
    write_text(dir / "study.toml", study_head("mode = \"" + mode + "\"\n") + vars);
    const Result r = raildyn({"study", (dir / "study.toml").string(), "--dry-run"}, dir);
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_TRUE(contains(r.out, std::to_string(count) + " cases of ")) << r.out;
    EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), count + 1) << r.out;
    if (mode == "grid") {  // the last variation varies fastest
      EXPECT_TRUE(contains(r.out, "case 0: track.pad.stiffness x1/3; vehicle.speed = 50 km/h\n")) << r.out;
      EXPECT_TRUE(contains(r.out, "case 7: track.pad.stiffness x3; vehicle.speed = 150 km/h\n")) << r.out;
    } else {
      EXPECT_TRUE(contains(r.out, "case 0: base\ncase 1: track.pad.stiffness x1/3\n")) << r.out;
    }
  }
  EXPECT_FALSE(fs::exists(dir / "out"));
}

TEST(Study, ScaleOfAUnitStringGivesTheSIValue) {
  const fs::path dir = scratch();
  // Base: track.pad.stiffness = "1.2e8 N/m"; default (SI number) scaled: solver.gamma = 0.5.
  const json doc = run_study(dir, study_head("write_timeseries = false\n") + kPadScale, "out");
  ASSERT_FALSE(doc.is_null());
  ASSERT_EQ(doc["cases"].size(), 3u);
  const json& v = doc["cases"][1]["variation"]["track.pad.stiffness"];
  EXPECT_EQ(v["input"], "1/3");
  EXPECT_DOUBLE_EQ(v["factor"].get<double>(), 1.0 / 3.0);
  EXPECT_DOUBLE_EQ(v["value"].get<double>(), 1.2e8 / 3);
  EXPECT_DOUBLE_EQ(doc["cases"][2]["variation"]["track.pad.stiffness"]["value"].get<double>(), 3.6e8);
  EXPECT_DOUBLE_EQ(doc["cases"][0]["variation"]["track.pad.stiffness"]["value"].get<double>(), 1.2e8);
  EXPECT_DOUBLE_EQ(doc["variations"][0]["base_value"].get<double>(), 1.2e8);
  // The case really ran with it: its summary.json echoes the input.
  const json s = read_json(dir / "out" / "cases" / "001" / "summary.json");
  EXPECT_DOUBLE_EQ(s["input"]["track"]["pad"]["stiffness"].get<double>(), 1.2e8 / 3);
  EXPECT_EQ(s["study"]["case"], 1);
  EXPECT_FALSE(fs::exists(dir / "out" / "cases" / "001" / "timeseries.csv"));  // write_timeseries = false
  // The table names the unit.
  const std::string csv = read_text(dir / "out" / "study.csv");
  const auto cols = csv_header(csv);
  ASSERT_GE(cols.size(), 6u);
  EXPECT_EQ(cols[0], "case");
  EXPECT_EQ(cols[1], "status");
  EXPECT_EQ(cols[2], "label");
  EXPECT_EQ(cols[3], "track.pad.stiffness_factor");
  EXPECT_EQ(cols[4], "track.pad.stiffness_N_per_m");
  EXPECT_EQ(cols[5], "w1_static_contact_force_N");
  EXPECT_TRUE(std::find(cols.begin(), cols.end(), "w1_ind_P2_N") != cols.end()) << csv;  // [postprocess] indicators
  ASSERT_GE(cols.size(), 3u);
  EXPECT_EQ(cols[cols.size() - 3], "steps");
  EXPECT_EQ(cols[cols.size() - 2], "dofs");
  EXPECT_EQ(cols.back(), "warnings");
  EXPECT_TRUE(contains(csv, "\n1,ok,track.pad.stiffness x1/3,0.3333333333,40000000,")) << csv;
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 4);

  // A default value (not in the file) is scaled in SI; an integer stays one.
  const json g = run_study(dir,
                           study_head("write_timeseries = false\n") +
                               "\n[[study.scale]]\nkey = \"postprocess.psd_overlap\"\nfactors = [1.2]\n"
                               "\n[[study.scale]]\nkey = \"postprocess.lowpass_order\"\nfactors = [2]\n",
                           "out2");
  ASSERT_FALSE(g.is_null());
  EXPECT_DOUBLE_EQ(g["cases"][1]["variation"]["postprocess.psd_overlap"]["value"].get<double>(), 0.6);
  EXPECT_EQ(g["variations"][0]["column"], "postprocess.psd_overlap_SI");
  EXPECT_EQ(g["cases"][2]["variation"]["postprocess.lowpass_order"]["value"], 8);
  EXPECT_EQ(g["variations"][1]["column"], "postprocess.lowpass_order");
  const std::string third =
      study_head() + "\n[[study.scale]]\nkey = \"postprocess.lowpass_order\"\nfactors = [\"1/3\"]\n";
  EXPECT_TRUE(contains(input_error(dir, third),
                       "postprocess.lowpass_order = 4 is an integer, 4 x 1/3 = 1.3333333333333333 is not"));
}

TEST(Study, TablesAreByteIdenticalForOneAndTwoThreads) {
  const fs::path dir = scratch();
  const std::string text =
      study_head() + kPadScale + "\n[[study.sweep]]\nkey = \"vehicle.speed\"\nvalues = [\"60 km/h\", \"140 km/h\"]\n";
  run_study(dir, text, "t1", {"--threads", "1"});
  run_study(dir, text, "t2", {"--threads", "2"});
  for (const char* f : {"study.csv", "study.json", "cases/003/timeseries.csv"}) {
    SCOPED_TRACE(f);
    const std::string a = read_text(dir / "t1" / f), b = read_text(dir / "t2" / f);
    EXPECT_FALSE(a.empty());
    EXPECT_TRUE(a == b) << "differs between --threads 1 and 2";
  }
  const json doc = read_json(dir / "t2" / "study.json");
  EXPECT_EQ(doc["counts"]["cases"], 5);
  EXPECT_EQ(doc["counts"]["ok"], 5);
  EXPECT_FALSE(contains(read_text(dir / "t2" / "study.json"), "wall"));
  for (int i = 0; i < 5; ++i)
    EXPECT_TRUE(fs::is_regular_file(dir / "t2" / "cases" / fmt::format("{:03}", i) / "summary.json"));
}

TEST(Study, CaseFolderIsWhatRaildynRunWrites) {
  const fs::path dir = scratch();
  run_study(dir, study_head() + kPadScale);
  const Result r =
      raildyn({"run", kSeed, "-o", (dir / "run").string(), "-q", "--set", "vehicle.position=45.2 m", "--set",
               "solver.distance=0.5 m", "--set", "postprocess.skip=0.1 m", "--set", "track.pad.stiffness=3.6e8"},
              dir);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(read_text(dir / "run" / "timeseries.csv") == read_text(dir / "out" / "cases" / "002" / "timeseries.csv"));
  json a = read_json(dir / "run" / "summary.json"), b = read_json(dir / "out" / "cases" / "002" / "summary.json");
  EXPECT_EQ(a["wheels"], b["wheels"]);
  EXPECT_EQ(a["postprocess"], b["postprocess"]);
  EXPECT_EQ(a["input"], b["input"]);
  EXPECT_EQ(b["case_file"], kSeed);
  EXPECT_EQ(b["study"]["label"], "track.pad.stiffness x3");
}

TEST(Study, FailingCaseIsReportedInItsRowAndTheOthersRun) {
  const fs::path dir = scratch();
  // A railpad stiffness of 1e300 N/m: the Newmark step fails numerically
  // (exit 3 of `raildyn run`) in case 1 only.
  std::string text = study_head();
  text += "\n[[study.sweep]]\nkey = \"track.pad.stiffness\"\nvalues = [1e300]\n";
  text += "\n[[study.sweep]]\nkey = \"vehicle.speed\"\nvalues = [\"50 km/h\"]\n";
  write_text(dir / "study.toml", text);
  const Result r = raildyn({"study", (dir / "study.toml").string(), "-o", (dir / "out").string(), "-q"}, dir);
  EXPECT_EQ(r.code, 3) << r.err;
  EXPECT_TRUE(contains(r.err, "raildyn: case 1 (track.pad.stiffness = 1e+300) failed: numerical_error: ")) << r.err;
  const json doc = read_json(dir / "out" / "study.json");
  ASSERT_EQ(doc["cases"].size(), 3u);
  EXPECT_EQ(doc["counts"]["numerical_error"], 1);
  EXPECT_EQ(doc["cases"][0]["status"], "ok");
  EXPECT_EQ(doc["cases"][2]["status"], "ok");
  EXPECT_GT(p_max(doc["cases"][2]), p_sta(doc["cases"][2]));
  EXPECT_EQ(doc["cases"][1]["status"], "numerical_error");
  EXPECT_TRUE(fs::is_regular_file(dir / "out" / "cases" / "001" / "failed.json"));
  EXPECT_FALSE(fs::exists(dir / "out" / "cases" / "001" / "timeseries.csv"));
  const std::string csv = read_text(dir / "out" / "study.csv");
  EXPECT_TRUE(contains(csv, "\n1,numerical_error,track.pad.stiffness = 1e+300,1e+300,27.77777778,,")) << csv;
  EXPECT_TRUE(contains(csv, "\n2,ok,vehicle.speed = 50 km/h,120000000,13.88888889,")) << csv;
}

// Too few force samples after postprocess.skip used to fail each case at the
// end of its run (exit 3, status input_error): the validation finds it now,
// before anything runs, at the line of the override that causes it.
TEST(Study, TooShortPostprocessRecordIsAnInputErrorBeforeAnythingRuns) {
  const fs::path dir = scratch();
  // postprocess.skip = 17 ms leaves 11 samples of the 18 ms run at 100 km/h.
  std::string text = study_head() + kPadScale;
  text = raildyn::testing::replaced(text, "postprocess.skip = \"0.1 m\"", "postprocess.skip = \"17 ms\"");
  text += "\n[[study.sweep]]\nkey = \"vehicle.speed\"\nvalues = [\"50 km/h\"]\n";
  const std::string err = input_error(dir, text);
  EXPECT_TRUE(contains(err, "study.toml:" + std::to_string(line_of(text, "17 ms")) +
                                ": [study.set] postprocess.skip = \"17 ms\": leaves only 11 force samples for "
                                "[postprocess]"))
      << err;
}

// A table or array value in [study.set] (here an [[irregularity]] array) with
// an unknown key: the message names the [study.set] line and the key path,
// not line 1 of the base file.
TEST(Study, ErrorInsideATableValueOfAFixedOverrideNamesItsLineAndKey) {
  const fs::path dir = scratch();
  const std::string text = study_head() +
                           "irregularity = [{type = \"cosine_dip\", depht = \"0.1 mm\", length = \"40 mm\", "
                           "start = \"45.48 m\"}]\n" +
                           kPadScale;
  const std::string err = input_error(dir, text);
  EXPECT_TRUE(contains(
      err, "study.toml:" + std::to_string(line_of(text, "depht")) + ": [study.set] irregularity.0.depht: unknown key"))
      << err;
  EXPECT_FALSE(contains(err, kSeed + ":1:")) << err;
}

// A case that runs but deserves doubt (here a time step far too coarse for the
// 40 mm dip) must not hide in a table: its warnings are in study.json, counted
// in study.csv and printed.
TEST(Study, WarningsOfACaseReachTheTablesAndStderr) {
  const fs::path dir = scratch();
  const std::string text = study_head() + "\n[[study.sweep]]\nkey = \"solver.time_step\"\nvalues = [\"5e-4 s\"]\n";
  write_text(dir / "study.toml", text);
  const Result r = raildyn({"study", (dir / "study.toml").string(), "-o", (dir / "out").string(), "-q"}, dir);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(contains(r.err,
                       "raildyn: warning: case 1 (solver.time_step = 5e-4 s): solver.time_step = 0.0005 s: "
                       "the wheels cross irregularity.0 (cosine_dip, length 40 mm) in 2.88 steps"))
      << r.err;
  EXPECT_FALSE(contains(r.err, "case 0 (base)")) << r.err;
  const json doc = read_json(dir / "out" / "study.json");
  ASSERT_EQ(doc["cases"].size(), 2u);
  EXPECT_EQ(doc["cases"][0]["warnings"].size(), 0u);
  ASSERT_EQ(doc["cases"][1]["warnings"].size(), 1u);
  EXPECT_EQ(doc["cases"][1]["warnings"], read_json(dir / "out" / "cases" / "001" / "summary.json")["warnings"]);
  const std::string csv = read_text(dir / "out" / "study.csv");
  EXPECT_TRUE(contains(csv.substr(0, csv.find('\n')), ",dofs,warnings")) << csv;
  std::istringstream rows(csv);
  std::string header, row0, row1;
  std::getline(rows, header);
  std::getline(rows, row0);
  std::getline(rows, row1);
  EXPECT_EQ(row0.substr(row0.rfind(',')), ",0") << row0;
  EXPECT_EQ(row1.substr(row1.rfind(',')), ",1") << row1;
}

TEST(Study, ExampleStudiesAreValid) {
  // The shipped studies (examples/*.toml with a [study] table; tests/examples
  // runs only the case files, which have a [vehicle] table).
  std::vector<fs::path> studies;
  auto has_line = [](const fs::path& file, const std::string& start) {
    std::istringstream in(read_text(file));
    for (std::string line; std::getline(in, line);)
      if (line.rfind(start, 0) == 0) return true;
    return false;
  };
  for (const auto& e : fs::directory_iterator(kExamples))
    if (e.path().extension() == ".toml" && has_line(e.path(), "[study]")) studies.push_back(e.path());
  std::sort(studies.begin(), studies.end());
  // seed001_{sensitivity,speed_depth,width}, seed002_{wheelflat_speed,vehicle_models,track_models},
  // diff_monte_carlo, seed000_irj_impact_study, seed003_v1_v9
  ASSERT_EQ(studies.size(), 9u);
  const fs::path dir = scratch();
  for (const fs::path& s : studies) {
    SCOPED_TRACE(s.string());
    EXPECT_FALSE(has_line(s, "[vehicle]")) << "tests/examples would run it as a case";
    const Result r = raildyn({"study", s.string(), "--dry-run"}, dir);
    EXPECT_EQ(r.code, 0) << r.err;
    if (s.filename() == "seed001_sensitivity.toml") {
      EXPECT_TRUE(contains(r.out, "21 cases of ")) << r.out;
    }
  }
}

// ---------------------------------------------------------------------------
// Seed 001 trends (Tao & Zhang 2022 §3.1 and §4.1) on short runs

TEST(Seed001Study, StifferRailpadLowersTheImpactForce) {
  // Paper: 226 kN; railpad stiffness x3 -> 183 kN, x1/3 -> 248 kN.
  const fs::path dir = scratch();
  const json doc = run_study(dir, study_head("write_timeseries = false\n") + kPadScale);
  ASSERT_EQ(doc["cases"].size(), 3u);
  const double base = p_max(doc["cases"][0]), soft = p_max(doc["cases"][1]), stiff = p_max(doc["cases"][2]);
  EXPECT_GT(soft, base);
  EXPECT_LT(stiff, base);
  // raildyn's values (regression, 1 %): smaller changes than the paper's.
  EXPECT_NEAR(base, kBase, 0.01 * kBase);
  EXPECT_NEAR(soft, kSoft, 0.01 * kSoft);
  EXPECT_NEAR(stiff, kStiff, 0.01 * kStiff);
}

TEST(Seed001Study, ImpactForceGrowsNearlyLinearlyWithDefectDepth) {
  // Paper Fig. 3b: P_max almost linear in the depth. Here the dynamic
  // increment P_max - P_sta per mm of depth stays within a stated band.
  const fs::path dir = scratch();
  const json doc = run_study(dir, study_head("write_timeseries = false\n") +
                                      "\n[[study.sweep]]\nkey = \"irregularity.0.depth\"\n"
                                      "values = [\"0.05 mm\", \"0.15 mm\", \"0.2 mm\"]\n");
  ASSERT_EQ(doc["cases"].size(), 4u);
  std::vector<std::pair<double, double>> points;  // depth [m], increment [N]
  for (const json& c : doc["cases"])
    points.emplace_back(c["variation"]["irregularity.0.depth"]["value"].get<double>(), p_max(c) - p_sta(c));
  std::sort(points.begin(), points.end());
  const double ref = points[1].second / points[1].first;  // 0.1 mm
  for (const auto& [d, dp] : points) {
    SCOPED_TRACE(d);
    EXPECT_NEAR(dp / d / ref, 1.0, kDepthLinearity);
  }
  for (std::size_t i = 1; i < points.size(); ++i) EXPECT_GT(points[i].second, points[i - 1].second);
}

TEST(Seed001Study, ImpactForceGrowsNearlyLinearlyWithSpeed) {
  // Paper Fig. 3a: P_max almost linear in the speed. At dt = 2e-5 s (1e-4 s
  // resolves the 0.5 ms dip passage at 300 km/h with 5 steps only), the dynamic
  // increment per speed (P_max - P_sta)/v relative to its 100 km/h value is
  // 0.92, 1.11, 1.16, 1.06, 0.91 at 50, 150, 200, 250, 300 km/h (P_max 140.1 …
  // 227.5 kN): asserted within ±20 %, and P_max rising with the speed.
  const fs::path dir = scratch();
  const json doc =
      run_study(dir, study_head("write_timeseries = false\n") + "solver.time_step = \"2e-5 s\"\n" +
                         "\n[[study.sweep]]\nkey = \"vehicle.speed\"\n"
                         "values = [\"50 km/h\", \"150 km/h\", \"200 km/h\", \"250 km/h\", \"300 km/h\"]\n");
  ASSERT_EQ(doc["cases"].size(), 6u);
  std::vector<std::pair<double, double>> points;  // speed [m/s], P_max [N]
  for (const json& c : doc["cases"])
    points.emplace_back(c["variation"]["vehicle.speed"]["value"].get<double>(), p_max(c));
  std::sort(points.begin(), points.end());
  const double sta = p_sta(doc["cases"][0]);
  const double ref = (p_max(doc["cases"][0]) - sta) / (100 / 3.6);
  for (std::size_t i = 0; i < points.size(); ++i) {
    SCOPED_TRACE(points[i].first * 3.6);
    EXPECT_NEAR((points[i].second - sta) / points[i].first / ref, 1.0, 0.20);
    if (i > 0) {
      EXPECT_GT(points[i].second, points[i - 1].second);
    }
  }
}

TEST(Seed002Study, WheelFlatImpactHasALocalMaximumNear35KmPerHour) {
  // Seed 002 §4 (Fig. 8): the wheel-flat impact load against speed has a
  // local maximum near 40 km/h. raildyn (docs/validation.md, "Seed 002: wheel
  // flat"): 203.3 / 204.0 / 202.0 / 201.0 kN at 30 / 35 / 40 / 45 km/h, a
  // shallow maximum at 35 km/h (the force rises again above 50 km/h). One
  // revolution (the first impact at x = 21.08 m) is enough here.
  const fs::path dir = scratch();
  const std::string study =
      "[study]\ntitle = \"wheel flat\"\nbase = \"" + (kExamples / "seed002_wheelflat.toml").string() +
      "\"\nwrite_timeseries = false\n[study.set]\nsolver.distance = \"1.5 m\"\n"
      "[[study.sweep]]\nkey = \"vehicle.speed\"\nvalues = [\"30 km/h\", \"35 km/h\", \"45 km/h\"]\n";
  const json doc = run_study(dir, study);
  ASSERT_EQ(doc["cases"].size(), 4u);
  const double p40 = p_max(doc["cases"][0]), p30 = p_max(doc["cases"][1]), p35 = p_max(doc["cases"][2]),
               p45 = p_max(doc["cases"][3]);
  EXPECT_GT(p35, p30);
  EXPECT_GT(p35, p40);
  EXPECT_GT(p40, p45);
  // Regression, 0.2 % (the differences are 0.3-1.5 %).
  EXPECT_NEAR(p30, 203.3e3, 0.002 * 203.3e3);
  EXPECT_NEAR(p35, 204.0e3, 0.002 * 204.0e3);
  EXPECT_NEAR(p40, 202.0e3, 0.002 * 202.0e3);
  EXPECT_NEAR(p45, 201.0e3, 0.002 * 201.0e3);
}

}  // namespace

namespace {

// ---------------------------------------------------------------------------
// mode = "list": named cases, each with its own overrides (docs/input.md §10.1)

const std::string kListCases =
    "\n[[study.case]]\n"
    "label = \"reference\"\n"
    "\n[[study.case]]\n"
    "label = \"soft pad\"\n"
    "[study.case.set]\n"
    "track.pad.stiffness = \"2e7 N/m\"\n"
    "\n[[study.case]]\n"
    "label = \"soft pad, slow\"\n"
    "[study.case.set]\n"
    "track.pad.stiffness = \"2e7 N/m\"\n"
    "vehicle.speed = \"80 km/h\"\n";

TEST(StudyList, NamedCasesRunWithTheirOwnOverridesAsRaildynRunWould) {
  const fs::path dir = scratch();
  const json doc = run_study(dir, study_head("mode = \"list\"\nwrite_timeseries = false\n") + kListCases);
  ASSERT_TRUE(doc.contains("cases"));
  ASSERT_EQ(doc["cases"].size(), 3u);
  EXPECT_EQ(doc["mode"], "list");
  EXPECT_EQ(doc["cases"][0]["label"], "reference");
  EXPECT_EQ(doc["cases"][2]["label"], "soft pad, slow");
  // Each case is the base case with [study.set] and its own set, as raildyn run
  // with the same --set gives it.
  for (int c : {0, 2}) {
    SCOPED_TRACE(c);
    std::vector<std::string> args{"run", kSeed, "-o", (dir / fmt::format("run{}", c)).string(), "-q"};
    for (const auto& o : doc["cases"][c]["overrides"]) {
      args.push_back("--set");
      args.push_back(o.get<std::string>());
    }
    const Result r = raildyn(args, dir);
    ASSERT_EQ(r.code, 0) << r.err;
    const json s = read_json(dir / fmt::format("run{}", c) / "summary.json");
    EXPECT_EQ(s["wheels"]["w1"]["max_contact_force_N"], doc["cases"][c]["wheels"]["w1"]["max_contact_force_N"]);
  }
  // The soft pad raises P_max (seed 001 §4, as the scale study above).
  EXPECT_GT(p_max(doc["cases"][1]), 1.02 * p_max(doc["cases"][0]));
  EXPECT_NE(p_max(doc["cases"][2]), p_max(doc["cases"][1]));
  const std::string csv = read_text(dir / "out" / "study.csv");
  EXPECT_TRUE(contains(csv, "\n2,ok,\"soft pad, slow\",")) << csv;
}

TEST(StudyList, BadListsAreRefusedWithTheirLine) {
  const fs::path dir = scratch();
  {  // a label twice
    const std::string t = study_head("mode = \"list\"\n") + kListCases + "\n[[study.case]]\nlabel = \"soft pad\"\n";
    const std::string err = input_error(dir, t);
    EXPECT_TRUE(contains(err, "study.case.3.label = \"soft pad\": already the label")) << err;
  }
  {  // [[study.case]] without mode = "list"
    const std::string t = study_head() + kListCases;
    const std::string err = input_error(dir, t);
    EXPECT_TRUE(contains(err, fmt::format("study.toml:{}: [[study.case]] lists the cases of mode = \"list\"",
                                          line_of(t, "[[study.case]]"))))
        << err;
  }
  {  // list mode with a scale
    const std::string err = input_error(dir, study_head("mode = \"list\"\n") + kListCases + kPadScale);
    EXPECT_TRUE(contains(err, "[[study.scale]] / [[study.sweep]] are for the other modes")) << err;
  }
  {  // no cases
    const std::string err = input_error(dir, study_head("mode = \"list\"\n"));
    EXPECT_TRUE(contains(err, "needs [[study.case]] tables")) << err;
  }
  {  // no label
    const std::string err = input_error(dir, study_head("mode = \"list\"\n") +
                                                 "\n[[study.case]]\n[study.case.set]\n"
                                                 "vehicle.speed = \"80 km/h\"\n");
    EXPECT_TRUE(contains(err, "missing required key 'label'")) << err;
  }
  {  // a key fixed by [study.set] and set by a case
    const std::string t = study_head("mode = \"list\"\n") +
                          "\n[[study.case]]\nlabel = \"a\"\n[study.case.set]\nsolver.distance = \"0.4 m\"\n";
    const std::string err = input_error(dir, t);
    EXPECT_TRUE(contains(err, fmt::format("study.toml:{}: study.case.0.set.solver.distance: also fixed by [study.set]",
                                          line_of(t, "solver.distance = \"0.4 m\""))))
        << err;
  }
  {  // a bad value in a case's set names its line and the case
    const std::string t = study_head("mode = \"list\"\n") +
                          "\n[[study.case]]\nlabel = \"fast\"\n[study.case.set]\nvehicle.speed = \"-5 km/h\"\n";
    const std::string err = input_error(dir, t);
    EXPECT_TRUE(contains(err, fmt::format("study.toml:{}: case 0 (fast)", line_of(t, "-5 km/h")))) << err;
  }
}

}  // namespace
