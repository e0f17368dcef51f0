// Interrupted studies (issue 21 §4, docs/input.md §10, docs/errors.md):
// interrupted is a status of its own (rows, counts, case folders, stdout),
// `raildyn study --resume OUT` runs only the interrupted and missing cases and
// gives study.csv / study.json byte-identical to an uninterrupted run, and a
// second SIGINT/SIGTERM still removes the temporary output folder.

#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <vector>

#include "../support/cli.hpp"
#include "raildyn/commands/study.hpp"
#include "raildyn/core/interrupt.hpp"
#include "raildyn/io/result_writer.hpp"

extern char** environ;

namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using raildyn::testing::partial_folders;
using raildyn::testing::read_text;
using raildyn::testing::Result;
using raildyn::testing::write_text;

const std::string kFlagship = std::string(RAILDYN_SOURCE_DIR) + "/examples/flagship_diff_dip.toml";

fs::path scratch() { return raildyn::testing::scratch("resume_"); }

Result raildyn(const std::vector<std::string>& args, const fs::path& dir) {
  return raildyn::testing::run_cli(args, dir);
}

bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

/// A study of `levels` + 1 short cases of the flagship (the base, then a sweep of the pad stiffness).
std::string short_study(int levels, const std::string& distance = "0.3 m") {
  std::string values;
  for (int k = 0; k < levels; ++k)
    values += (k ? ", " : "") + std::string("\"") + std::to_string(100 + 20 * k) + " MN/m\"";
  return "[study]\nbase = \"" + kFlagship + "\"\nwrite_timeseries = false\n[study.set]\nsolver.distance = \"" +
         distance + "\"\n[[study.sweep]]\nkey = \"track.pad.stiffness\"\nvalues = [" + values + "]\n";
}

/// Runs the study `file` into `out` with the library, stopping it (request_stop) after `stop_after` cases.
raildyn::StudyResult run_library(const fs::path& file, const fs::path& out, std::size_t stop_after) {
  raildyn::StudyRequest request;
  request.study_file = file.string();
  request.output = out.string();
  request.threads = 1;
  request.progress = [stop_after](std::size_t done, std::size_t) {
    if (done == stop_after) raildyn::request_stop();
  };
  const raildyn::StudySpec spec = raildyn::prepare_study(request);
  raildyn::StudyResult r = raildyn::execute_study(spec, request);
  raildyn::clear_stop();
  return r;
}

TEST(StudyResume, InterruptedCasesHaveTheirOwnStatusAndResumeGivesByteIdenticalTables) {
  const fs::path dir = scratch();
  const fs::path file = dir / "study.toml", full = dir / "full", part = dir / "part";
  write_text(file, short_study(4));
  const raildyn::StudyResult all = run_library(file, full, 0);
  ASSERT_FALSE(all.interrupted());
  ASSERT_EQ(all.count(raildyn::CaseStatus::ok), 5u);

  const raildyn::StudyResult stopped = run_library(file, part, 2);
  ASSERT_TRUE(stopped.interrupted());
  EXPECT_EQ(stopped.count(raildyn::CaseStatus::ok), 2u);
  EXPECT_EQ(stopped.count(raildyn::CaseStatus::interrupted), 3u);
  EXPECT_EQ(stopped.failed(), 0u);  // interrupted is not failed
  const json doc = json::parse(read_text(part / "study.json"));
  EXPECT_EQ(doc["status"], "interrupted");
  EXPECT_EQ(doc["counts"]["interrupted"], 3);
  EXPECT_EQ(doc["cases"][2]["status"], "interrupted");
  EXPECT_TRUE(contains(read_text(part / "study.csv"), "\n2,interrupted,")) << read_text(part / "study.csv");
  EXPECT_TRUE(fs::exists(part / "cases" / "002" / "interrupted.json"));
  EXPECT_FALSE(fs::exists(part / "cases" / "002" / "failed.json"));
  EXPECT_TRUE(fs::exists(part / "cases" / "001" / "summary.json"));
  const std::string kept = read_text(part / "cases" / "001" / "summary.json");

  // The study file is the one recorded in study.json.
  const Result r = raildyn({"study", "--resume", part.string(), "--threads", "2"}, dir);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(contains(r.out, "5 cases (0 failed) on 2 threads")) << r.out;
  EXPECT_EQ(read_text(part / "study.csv"), read_text(full / "study.csv"));
  EXPECT_EQ(read_text(part / "study.json"), read_text(full / "study.json"));
  EXPECT_EQ(read_text(part / "cases" / "001" / "summary.json"), kept);  // not run again
  EXPECT_TRUE(fs::exists(part / "cases" / "002" / "summary.json"));
  EXPECT_FALSE(fs::exists(part / "cases" / "002" / "interrupted.json"));
  for (const auto& e : fs::directory_iterator(part))  // no temporary left
    EXPECT_EQ(e.path().filename().string().find(".resume-"), std::string::npos) << e.path();
  // The resumed folder is raildyn's again: --force may replace it.
  EXPECT_EQ(raildyn::raildyn_output_folder_problem(part), "");
}

TEST(StudyResume, RefusesAFolderWithForeignFiles) {
  const fs::path dir = scratch();
  const fs::path file = dir / "study.toml", part = dir / "part";
  write_text(file, short_study(4));
  ASSERT_TRUE(run_library(file, part, 2).interrupted());
  write_text(part / "notes.txt", "mine");
  const Result r = raildyn({"study", "--resume", part.string()}, dir);
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_TRUE(contains(r.err, "notes.txt")) << r.err;
  EXPECT_TRUE(contains(r.err, "cannot resume into it")) << r.err;
  EXPECT_EQ(read_text(part / "notes.txt"), "mine");
}

TEST(StudyResume, KeepsTheOverridesOfTheFirstRun) {
  const fs::path dir = scratch();
  const fs::path file = dir / "study.toml", full = dir / "full", part = dir / "part";
  write_text(file, short_study(2));
  const std::vector<std::string> set{"--set", "vehicle.speed=80 km/h"};
  std::vector<std::string> args{"study", file.string(), "-o", full.string(), "-q"};
  args.insert(args.end(), set.begin(), set.end());
  ASSERT_EQ(raildyn(args, dir).code, 0);
  raildyn::StudyRequest request;
  request.study_file = file.string();
  request.sets = {"vehicle.speed=80 km/h"};
  request.output = part.string();
  request.progress = [](std::size_t done, std::size_t) {
    if (done == 1) raildyn::request_stop();
  };
  (void)raildyn::execute_study(raildyn::prepare_study(request), request);
  raildyn::clear_stop();
  const Result r = raildyn({"study", file.string(), "--resume", part.string(), "-q"}, dir);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(read_text(part / "study.json"), read_text(full / "study.json"));
  EXPECT_EQ(read_text(part / "study.csv"), read_text(full / "study.csv"));
  const Result again = raildyn({"study", "--resume", part.string(), "--set", "vehicle.speed=90 km/h"}, dir);
  EXPECT_EQ(again.code, 2);
  EXPECT_TRUE(contains(again.err, "--set is not allowed")) << again.err;
}

TEST(StudyResume, RefusesAFolderOfAnotherStudyOrWithoutStudyJson) {
  const fs::path dir = scratch();
  const fs::path file = dir / "study.toml", part = dir / "part";
  write_text(file, short_study(2));
  (void)run_library(file, part, 1);
  write_text(file, raildyn::testing::replaced(short_study(2), "120 MN/m", "130 MN/m"));
  const std::string before = read_text(part / "study.json");
  Result r = raildyn({"study", "--resume", part.string()}, dir);
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_TRUE(contains(r.err, "was not written for the study")) << r.err;
  EXPECT_EQ(read_text(part / "study.json"), before);  // untouched
  fs::create_directories(dir / "empty");
  r = raildyn({"study", "--resume", (dir / "empty").string()}, dir);
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_TRUE(contains(r.err, "study.json: not found")) << r.err;
}

/// The figure entry `file` of OUT/figures/index.json after `raildyn plot OUT`
/// (null if matplotlib is missing: the test is skipped).
json plotted(const fs::path& out, const fs::path& dir, const std::string& file) {
  const Result r = raildyn({"plot", out.string(), "--dpi", "60", "-q"}, dir);
  if (r.code == 2 && contains(r.err, "matplotlib")) return json();
  EXPECT_EQ(r.code, 0) << r.err;
  const json index = json::parse(read_text(out / "figures" / "index.json"));
  for (const json& f : index["figures"])
    if (f["file"] == file) return f;
  ADD_FAILURE() << file << " not in index.json";
  return json();
}

TEST(StudyResume, FiguresOfInterruptedResultsSaySo) {
  const fs::path dir = scratch();
  const fs::path file = dir / "study.toml", part = dir / "part";
  write_text(file, short_study(3));
  (void)run_library(file, part, 2);
  const json study = plotted(part, dir, "study_pmax.png");
  if (study.is_null()) GTEST_SKIP() << "no Python with matplotlib";
  EXPECT_EQ(study["values"]["cases_interrupted"], 2);
  EXPECT_EQ(study["values"]["cases_ok"], 2);
  EXPECT_TRUE(contains(study["notes"].get<std::string>(), "interrupted study: 2 cases not run")) << study;
  EXPECT_EQ(study["values"]["mark"], "interrupted: 2 of 4 cases not run");  // red, at the foot of the figure
  // A run folder of an interrupted run (its summary.json as `raildyn run` writes it on SIGINT).
  const fs::path run = dir / "run";
  ASSERT_EQ(raildyn({"run", kFlagship, "-o", run.string(), "-q", "--set", "solver.distance=0.3 m"}, dir).code, 0);
  json summary = json::parse(read_text(run / "summary.json"));
  summary["status"] = "interrupted";
  summary["interrupted_at_s"] = 0.0105;
  write_text(run / "summary.json", summary.dump(2));
  const json cf = plotted(run, dir, "contact_force.png");
  EXPECT_EQ(cf["values"]["interrupted_at_s"], 0.0105);
  EXPECT_TRUE(contains(cf["notes"].get<std::string>(), "interrupted at t = 0.0105 s")) << cf;
  EXPECT_EQ(cf["values"]["mark"], "interrupted at t = 0.0105 s");
}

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

int wait_exit(pid_t pid) {
  int status = 0;
  if (waitpid(pid, &status, 0) != pid) return -1;
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  if (WIFSIGNALED(status)) return 128 + WTERMSIG(status);
  return -1;
}

bool wait_for(const fs::path& file) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (std::chrono::steady_clock::now() < until) {
    std::error_code ec;
    if (fs::exists(file, ec)) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return false;
}

TEST(StudyResume, SigintCountsTheInterruptedCasesAndResumeCompletesTheStudy) {
  const fs::path dir = scratch();
  const fs::path file = dir / "study.toml", out = dir / "out";
  write_text(file, short_study(29));
  const pid_t pid = spawn_cli({"study", file.string(), "-o", out.string(), "--threads", "1"}, dir);
  ASSERT_GT(pid, 0);
  fs::path partial = out;
  partial += ".partial-" + std::to_string(pid);
  const bool started = wait_for(partial / "cases" / "001" / "summary.json");
  kill(pid, SIGINT);
  const int code = wait_exit(pid);
  const std::string stdout_text = read_text(dir / "stdout.txt"), err = read_text(dir / "stderr.txt");
  ASSERT_TRUE(started) << err;
  ASSERT_EQ(code, 130) << err;
  const json doc = json::parse(read_text(out / "study.json"));
  const int stopped = doc["counts"]["interrupted"].get<int>();
  ASSERT_GE(stopped, 1);
  EXPECT_TRUE(contains(stdout_text, "30 cases (0 failed, " + std::to_string(stopped) + " interrupted)")) << stdout_text;
  EXPECT_TRUE(contains(err, "`raildyn study --resume " + out.string() + "` runs the rest")) << err;
  const Result r = raildyn({"study", "--resume", out.string(), "-q"}, dir);
  ASSERT_EQ(r.code, 0) << r.err;
  const json done = json::parse(read_text(out / "study.json"));
  EXPECT_FALSE(done.contains("status"));
  EXPECT_EQ(done["counts"]["ok"], 30);
  EXPECT_TRUE(partial_folders(dir).empty());
}

TEST(ForcedExit, ASecondSignalRemovesTheRegisteredFolderAndEndsTheProcess) {
  const fs::path dir = scratch();
  const fs::path folder = dir / "OUT.partial-test";
  fs::create_directories(folder / "cases" / "000");
  write_text(folder / "cases" / "000" / "timeseries.csv", "t_s\n0\n");
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {  // the child: a run that gets two Ctrl-C
    raildyn::install_stop_handlers();
    const raildyn::RemoveOnForcedExit cleanup(folder.string());
    raise(SIGINT);  // the first asks to stop
    if (!raildyn::stop_requested()) _exit(10);
    raise(SIGINT);  // the second ends the process
    _exit(11);
  }
  EXPECT_EQ(wait_exit(pid), 128 + SIGINT);
  EXPECT_FALSE(fs::exists(folder));
}

TEST(ForcedExit, AnUnregisteredFolderIsKept) {
  const fs::path dir = scratch();
  const fs::path folder = dir / "keep";
  fs::create_directories(folder);
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    raildyn::install_stop_handlers();
    { const raildyn::RemoveOnForcedExit cleanup(folder.string()); }  // committed: no longer registered
    raise(SIGTERM);
    raise(SIGTERM);
    _exit(11);
  }
  EXPECT_EQ(wait_exit(pid), 128 + SIGTERM);
  EXPECT_TRUE(fs::exists(folder));
}

}  // namespace
