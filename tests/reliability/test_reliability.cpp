// Reliability of the CLI (issue 8, docs/errors.md): interruption by SIGINT /
// SIGTERM leaves a complete, loadable folder that says so; the resource guard
// refuses runaway cases with the estimate and the limit; numerical failures
// name the step, time, quantity and what to change; long contact loss is a
// warning; the same input gives bit-identical outputs.

#include <fcntl.h>
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "../support/cli.hpp"
#include "raildyn/core/error.hpp"
#include "raildyn/io/case_reader.hpp"
#include "raildyn/simulation/case.hpp"
#include "raildyn/simulation/resources.hpp"

extern char** environ;

namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using raildyn::testing::partial_folders;
using raildyn::testing::read_text;
using raildyn::testing::Result;
using raildyn::testing::write_text;

const std::string kFlagship = std::string(RAILDYN_SOURCE_DIR) + "/examples/flagship_diff_dip.toml";
const std::string kSmooth = std::string(RAILDYN_SOURCE_DIR) + "/examples/smooth_track.toml";

fs::path scratch() { return raildyn::testing::scratch("rel_"); }

Result raildyn(const std::vector<std::string>& args, const fs::path& dir) {
  return raildyn::testing::run_cli(args, dir);
}

bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

/// Starts the CLI with stdout/stderr to files in `dir`; returns its pid.
pid_t spawn_cli(const std::vector<std::string>& args, const fs::path& dir) {
  std::vector<std::string> all{RAILDYN_CLI};
  all.insert(all.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& a : all) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 0, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&fa, 1, (dir / "stdout.txt").c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_addopen(&fa, 2, (dir / "stderr.txt").c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  pid_t pid = -1;
  const int rc = posix_spawn(&pid, argv[0], &fa, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  return rc == 0 ? pid : -1;
}

/// Exit code of `pid` (128 + signal if killed).
int wait_exit(pid_t pid) {
  int status = 0;
  if (waitpid(pid, &status, 0) != pid) return -1;
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  if (WIFSIGNALED(status)) return 128 + WTERMSIG(status);
  return -1;
}

/// Waits (≤ 60 s) until `file` exists with at least `bytes` bytes: the time
/// loop is running (the signal handlers are installed before it).
bool wait_for_file(const fs::path& file, std::uintmax_t bytes) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (std::chrono::steady_clock::now() < until) {
    std::error_code ec;
    if (fs::exists(file, ec) && fs::file_size(file, ec) >= bytes) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return false;
}

/// Rows of a CSV text: header cells and the data rows as numbers; fails the
/// test on a row with a different number of cells or a non-number (a torn row).
std::vector<std::vector<double>> csv_rows(const std::string& text, std::vector<std::string>& header) {
  std::istringstream in(text);
  std::string line;
  std::getline(in, line);
  header.clear();
  std::stringstream hs(line);
  for (std::string c; std::getline(hs, c, ',');) header.push_back(c);
  std::vector<std::vector<double>> rows;
  while (std::getline(in, line)) {
    std::vector<double> row;
    std::stringstream ls(line);
    for (std::string c; std::getline(ls, c, ',');) {
      std::size_t used = 0;
      row.push_back(std::stod(c, &used));
      EXPECT_EQ(used, c.size()) << "cell '" << c << "'";
    }
    EXPECT_EQ(row.size(), header.size()) << "row " << rows.size() + 1 << ": '" << line << "'";
    rows.push_back(row);
  }
  return rows;
}

// --- Interruption ----------------------------------------------------------

/// A long run (35 m of travel, 63 000 steps, several seconds of wall time),
/// interrupted by `sig` once its time series is being written.
void check_interrupted_run(int sig, int expected_code) {
  const fs::path dir = scratch();
  const fs::path out = dir / "out";
  const pid_t pid = spawn_cli({"run", kFlagship, "-o", out.string(), "--set", "solver.distance=35 m", "-q"}, dir);
  ASSERT_GT(pid, 0);
  fs::path partial = out;
  partial += fmt::format(".partial-{}", pid);
  const bool running = wait_for_file(partial / "timeseries.csv", 200000);
  kill(pid, sig);
  const int code = wait_exit(pid);
  ASSERT_TRUE(running) << "the run did not start writing its time series";
  const std::string err = read_text(dir / "stderr.txt");
  EXPECT_EQ(code, expected_code) << err;
  EXPECT_TRUE(contains(err, "raildyn: interrupted at t = ")) << err;
  EXPECT_TRUE(partial_folders(dir).empty()) << "the folder was not committed";
  ASSERT_TRUE(fs::exists(out / "summary.json"));
  const json s = json::parse(read_text(out / "summary.json"));
  EXPECT_EQ(s["status"], "interrupted");
  const double t_stop = s["interrupted_at_s"].get<double>();
  const double dt = s["dt_s"].get<double>();
  const long steps = s["steps"].get<long>();
  EXPECT_GT(t_stop, 0);
  EXPECT_LT(t_stop, 35.0 / (100 / 3.6));  // before the end of the 35 m
  EXPECT_NEAR(t_stop, steps * dt, 1e-9);
  // The time series: complete rows up to the stop, every step (output.every = 1).
  std::vector<std::string> header;
  const auto rows = csv_rows(read_text(out / "timeseries.csv"), header);
  ASSERT_EQ(header.front(), "t_s");
  ASSERT_EQ(static_cast<long>(rows.size()), steps + 1);  // t = 0 and every step
  EXPECT_NEAR(rows.back()[0], t_stop, 1e-9);
  EXPECT_GT(s["wheels"]["w1"]["max_contact_force_N"].get<double>(), 0);
}

TEST(Interrupt, SigintStopsTheRunAndLeavesALoadableFolderExit130) { check_interrupted_run(SIGINT, 130); }

TEST(Interrupt, SigtermStopsTheRunAndLeavesALoadableFolderExit143) { check_interrupted_run(SIGTERM, 143); }

TEST(Interrupt, SigintStopsAStudyKeepingTheFinishedCasesExit130) {
  const fs::path dir = scratch();
  const fs::path out = dir / "out";
  const fs::path file = dir / "study.toml";
  // 41 short cases (base + 40 levels) in one thread: the first finish, the interrupt stops the rest.
  std::string levels;
  for (int k = 0; k < 40; ++k) levels += fmt::format("{}\"{} MN/m\"", k ? ", " : "", 100 + k);
  write_text(file, "[study]\nbase = \"" + kFlagship +
                       "\"\n[study.set]\nsolver.distance = \"0.6 m\"\n"
                       "[[study.sweep]]\nkey = \"track.pad.stiffness\"\nvalues = [" +
                       levels + "]\n");
  const pid_t pid = spawn_cli({"study", file.string(), "-o", out.string(), "--threads", "1", "-q"}, dir);
  ASSERT_GT(pid, 0);
  fs::path partial = out;
  partial += fmt::format(".partial-{}", pid);
  const bool started = wait_for_file(partial / "cases" / "001" / "summary.json", 1);
  kill(pid, SIGINT);
  const int code = wait_exit(pid);
  const std::string err = read_text(dir / "stderr.txt");
  ASSERT_TRUE(started) << err;
  EXPECT_EQ(code, 130) << err;
  EXPECT_TRUE(contains(err, "raildyn: interrupted: ")) << err;
  EXPECT_TRUE(partial_folders(dir).empty());
  const json doc = json::parse(read_text(out / "study.json"));
  EXPECT_EQ(doc["status"], "interrupted");
  const int ok = doc["counts"]["ok"].get<int>(), stopped = doc["counts"]["interrupted"].get<int>();
  EXPECT_GE(ok, 2);
  EXPECT_GE(stopped, 1);
  EXPECT_EQ(ok + stopped, 41);  // the base case and the 40 levels
  for (const auto& c : doc["cases"]) {
    const fs::path folder = out / c["folder"].get<std::string>();
    if (c["status"] == "ok") {
      EXPECT_TRUE(fs::exists(folder / "summary.json")) << folder;
    } else {
      EXPECT_EQ(c["status"], "interrupted");
      EXPECT_FALSE(fs::exists(folder / "summary.json")) << folder;
    }
  }
}

// --- Output folder ---------------------------------------------------------

TEST(OutputFolder, ExistingFolderIsKeptWithoutForceAndReplacedWithIt) {
  const fs::path dir = scratch();
  const fs::path out = dir / "out";
  fs::create_directories(out);
  write_text(out / "mine.txt", "keep");
  Result r = raildyn({"run", kFlagship, "-o", out.string(), "--set", "solver.distance=0.1 m", "-q"}, dir);
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(contains(r.err, "the output folder exists; choose another -o or pass --force to replace it")) << r.err;
  EXPECT_EQ(read_text(out / "mine.txt"), "keep");
  // --force replaces only a folder raildyn wrote (test_force_safety.cpp); this one needs the loud flag.
  r = raildyn({"run", kFlagship, "-o", out.string(), "--set", "solver.distance=0.1 m", "-q", "--force"}, dir);
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_EQ(read_text(out / "mine.txt"), "keep");
  r = raildyn({"run", kFlagship, "-o", out.string(), "--set", "solver.distance=0.1 m", "-q", "--force-delete-foreign"},
              dir);
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_FALSE(fs::exists(out / "mine.txt"));
  EXPECT_TRUE(fs::exists(out / "summary.json"));
  for (const auto& e : fs::directory_iterator(dir))  // neither .partial- nor .old- left behind
    EXPECT_EQ(e.path().filename().string().find(".old-"), std::string::npos) << e.path();
  EXPECT_TRUE(partial_folders(dir).empty());
}

// --- Resource guard --------------------------------------------------------

TEST(ResourceGuard, RefusesARunOfHoursWithTheEstimateAndTheLimit) {
  const fs::path dir = scratch();
  const fs::path out = dir / "out";
  // 1 ns steps over 5 m: 1.8e8 steps of ~1300 DOFs ≈ 65 min estimated (every 100th row: no disk limit).
  const Result r = raildyn(
      {"run", kFlagship, "-o", out.string(), "--set", "solver.time_step=1 ns", "--set", "output.every=100", "-q"}, dir);
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_TRUE(contains(r.err, "the run would take about ")) << r.err;
  EXPECT_TRUE(contains(r.err, "above the limit 60 min")) << r.err;
  EXPECT_TRUE(contains(r.err, "--allow-large")) << r.err;
  EXPECT_FALSE(fs::exists(out));
  EXPECT_TRUE(partial_folders(dir).empty());
}

TEST(ResourceGuard, RefusesATrackThatDoesNotFitInMemory) {
  // The reader caps track.bays at 1e5 (~1.4e6 DOFs, ~1.3 GiB): the memory limit is checked with a lower limit.
  const raildyn::LoadedCase c = raildyn::load_case(kFlagship, {"track.bays=100000"});
  raildyn::ResourceLimits limits;
  limits.memory_bytes = 1.0 * (1ull << 30);
  try {
    raildyn::check_resources(c.spec, "big", limits);
    FAIL() << "no InputError";
  } catch (const raildyn::InputError& e) {
    EXPECT_TRUE(contains(e.what(), "big: the run would need about 1.2")) << e.what();
    EXPECT_TRUE(contains(e.what(), "above the limit 1 GiB")) << e.what();
  }
}

TEST(ResourceGuard, AllowLargeRunsTheCaseAnyway) {
  // The refused case of RefusesARunOfHours... starts with --allow-large (and is interrupted).
  const fs::path dir = scratch();
  const fs::path out = dir / "out";
  const pid_t pid = spawn_cli({"run", kFlagship, "-o", out.string(), "--set", "solver.time_step=1 ns", "--set",
                               "output.every=100", "-q", "--allow-large"},
                              dir);
  ASSERT_GT(pid, 0);
  fs::path partial = out;
  partial += fmt::format(".partial-{}", pid);
  const bool running = wait_for_file(partial / "timeseries.csv", 70000);
  kill(pid, SIGINT);
  EXPECT_EQ(wait_exit(pid), 130) << read_text(dir / "stderr.txt");
  EXPECT_TRUE(running);
  EXPECT_EQ(json::parse(read_text(out / "summary.json"))["status"], "interrupted");
}

TEST(ResourceGuard, EstimatedDofsMatchTheAssembledModel) {
  // The estimate is made from the spec alone; the run reports the real count.
  const fs::path dir = scratch();
  for (const std::string& file : {kFlagship, kSmooth}) {
    const raildyn::LoadedCase c = raildyn::load_case(file);
    const raildyn::ResourceEstimate e = raildyn::estimate_resources(c.spec);
    const fs::path out = dir / fs::path(file).stem();
    ASSERT_EQ(raildyn({"run", file, "-o", out.string(), "--set", "solver.distance=0.05 m", "-q"}, dir).code, 0);
    const json s = json::parse(read_text(out / "summary.json"));
    EXPECT_NEAR(e.dofs, s["dofs"].get<double>(), 0.02 * s["dofs"].get<double>()) << file;
    EXPECT_EQ(e.steps, static_cast<double>(raildyn::step_count(c.spec))) << file;
  }
}

TEST(ResourceGuard, LimitsAreParameters) {
  const raildyn::LoadedCase c = raildyn::load_case(kFlagship);
  raildyn::ResourceLimits tight;
  tight.steps = 1000;  // the flagship has 9000
  try {
    raildyn::check_resources(c.spec, "flagship", tight);
    FAIL() << "no InputError";
  } catch (const raildyn::InputError& e) {
    EXPECT_TRUE(contains(e.what(), "flagship: 9000 steps")) << e.what();
  }
  EXPECT_NO_THROW(raildyn::check_resources(c.spec, "flagship"));
}

// --- Numerical guards ------------------------------------------------------

TEST(NumericalGuard, FailureNamesStepTimeQuantityAndASuggestion) {
  const fs::path dir = scratch();
  const fs::path out = dir / "out";
  const Result r = raildyn({"run", kFlagship, "-o", out.string(), "-q", "--set", "solver.distance=0.5 m", "--set",
                            "track.pad.stiffness=1e300"},
                           dir);
  EXPECT_EQ(r.code, 3) << r.err;
  EXPECT_TRUE(contains(r.err, "raildyn: numerical failure: Newmark: the track effective stiffness")) << r.err;
  EXPECT_TRUE(contains(r.err, "check for non-physical or extremely disparate stiffness values")) << r.err;
  EXPECT_FALSE(fs::exists(out));
}

// The contact Newton iteration converges in a few iterations on every valid
// case we know (its potential is convex, with a line search); with the limit
// (a library setting) one below what the landing after a deep dip needs, the
// failure path is reached in the middle of the run, and the message must name
// that step.
TEST(NumericalGuard, ContactNewtonFailureMidRunNamesTheStepTimeAndASuggestion) {
  // A 3 mm dip: the wheel flies and lands again, which needs the most iterations.
  raildyn::CaseSpec spec = raildyn::load_case(kFlagship, {"solver.distance=4 m", "irregularity.0.depth=3 mm"}).spec;
  const int needed = raildyn::run(spec, nullptr).max_contact_iterations;
  ASSERT_GE(needed, 2);
  spec.time.contact_iterations = needed - 1;
  const long steps = raildyn::step_count(spec);
  try {
    (void)raildyn::run(spec, nullptr);
    FAIL() << "expected a NumericalError";
  } catch (const raildyn::NumericalError& e) {
    const std::string m = e.what();
    long n = 0;
    double t = 0;
    char what[64] = {};
    ASSERT_EQ(std::sscanf(m.c_str(), "step %ld of %*d (t = %lf s): %63[^;]", &n, &t, what), 3) << m;
    EXPECT_GT(n, 1) << m;
    EXPECT_LT(n, steps) << m;
    EXPECT_NEAR(t, static_cast<double>(n) * spec.time.time_step, 1e-12) << m;
    EXPECT_TRUE(contains(m, fmt::format("step {} of {} (t = ", n, steps))) << m;
    EXPECT_TRUE(contains(m, "contact Newton iteration did not converge at t = ")) << m;
    EXPECT_TRUE(contains(m, "halve solver.time_step (now 2e-05 s)")) << m;
  }
}

TEST(NumericalGuard, WheelRunningOffTheRailIsRefusedBeforeTheRun) {
  const fs::path dir = scratch();
  const Result r =
      raildyn({"run", kFlagship, "-o", (dir / "out").string(), "-q", "--set", "solver.distance=100 m"}, dir);
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_TRUE(contains(r.err, "outside the rail [0, ")) << r.err;
}

TEST(NumericalGuard, LongContactLossIsAWarningNotAFailure) {
  const fs::path dir = scratch();
  const fs::path out = dir / "out";
  // A 2 mm deep dip at 100 km/h lifts the wheel off the rail.
  const Result r = raildyn({"run", kFlagship, "-o", out.string(), "-q", "--set", "solver.distance=4 m", "--set",
                            "irregularity.0.depth=3 mm"},
                           dir);
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(contains(r.err, "raildyn: warning: wheel 'w1' lost contact with the rail for ")) << r.err;
  const json s = json::parse(read_text(out / "summary.json"));
  EXPECT_GT(s["wheels"]["w1"]["contact_loss_s"].get<double>(), 1e-3);
  ASSERT_EQ(s["warnings"].size(), 1u);
  EXPECT_EQ(s["status"], "ok");
}

TEST(NumericalGuard, TimeStepTooCoarseForTheDipIsAWarningInTheSummary) {
  const fs::path dir = scratch();
  for (const char* dt : {"1e-3 s", "1e-4 s"}) {  // 1.4 and 14 steps across the 40 mm dip at 100 km/h
    const fs::path out = dir / (std::string("out") + dt[3]);
    const Result r =
        raildyn({"run", kFlagship, "-o", out.string(), "-q", "--set", std::string("solver.time_step=") + dt}, dir);
    ASSERT_EQ(r.code, 0) << r.err;
    const json s = json::parse(read_text(out / "summary.json"));
    if (std::string(dt) == "1e-3 s") {
      ASSERT_EQ(s["warnings"].size(), 1u) << s["warnings"];
      EXPECT_TRUE(contains(s["warnings"][0].get<std::string>(), "in 1.44 steps at 27.78 m/s")) << s["warnings"];
      EXPECT_TRUE(contains(r.err, "raildyn: warning: solver.time_step = 0.001 s")) << r.err;
    } else {
      EXPECT_EQ(s["warnings"].size(), 0u) << s["warnings"];
      EXPECT_FALSE(contains(r.err, "warning")) << r.err;
    }
  }
}

// --- Determinism -----------------------------------------------------------

TEST(Determinism, SameInputGivesBitIdenticalOutputs) {
  const fs::path dir = scratch();
  std::string ts[2];
  json sum[2];
  for (int k = 0; k < 2; ++k) {
    const fs::path out = dir / fmt::format("out{}", k);
    const Result r = raildyn({"run", kFlagship, "-o", out.string(), "--set", "solver.distance=0.5 m", "-q"}, dir);
    ASSERT_EQ(r.code, 0) << r.err;
    ts[k] = read_text(out / "timeseries.csv");
    sum[k] = json::parse(read_text(out / "summary.json"));
    sum[k].erase("wall_s");
  }
  EXPECT_GT(ts[0].size(), 10000u);
  EXPECT_TRUE(ts[0] == ts[1]) << "timeseries.csv differs between two runs";
  EXPECT_EQ(sum[0].dump(), sum[1].dump());
}

TEST(Determinism, RoughnessSeedIsInTheSummaryAndFixesTheProfile) {
  const fs::path dir = scratch();
  const fs::path file = dir / "rough.toml";
  write_text(file, read_text(kFlagship) +
                       "\n[[irregularity]]\ntype = \"roughness\"\nspectrum = \"iso3095\"\n"
                       "seed = 42\nstart = \"27 m\"\nend = \"28 m\"\n");
  std::string ts[3];
  for (int k = 0; k < 3; ++k) {
    const fs::path out = dir / fmt::format("out{}", k);
    std::vector<std::string> args{"run", file.string(), "-o", out.string(), "--set", "solver.distance=0.3 m", "-q"};
    if (k == 2) args.insert(args.end(), {"--set", "irregularity.1.seed=43"});
    const Result r = raildyn(args, dir);
    ASSERT_EQ(r.code, 0) << r.err;
    ts[k] = read_text(out / "timeseries.csv");
    const json s = json::parse(read_text(out / "summary.json"));
    EXPECT_EQ(s["input"]["irregularity"][1]["seed"], k == 2 ? 43 : 42) << s["input"]["irregularity"].dump();
  }
  EXPECT_TRUE(ts[0] == ts[1]) << "same seed, different time series";
  EXPECT_FALSE(ts[0] == ts[2]) << "another seed, the same time series";
}

}  // namespace
