// Tests of `mpirun -np N raildyn study` (commands/study_mpi.hpp, docs/input.md §10.5):
// with 2 ranks (--oversubscribe) study.csv, study.json and every case's
// timeseries.csv are byte-identical to `raildyn study --threads 1`, the
// cases are dealt round-robin over the ranks (each case's summary.json names
// its rank), an input error stops every rank with exit 2 and nothing
// written, and an existing OUT without --force is refused.
// Skipped if raildyn was built without MPI or mpirun is not installed.

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "../support/cli.hpp"
#include "raildyn/commands/study_mpi.hpp"

namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using raildyn::testing::read_text;
using raildyn::testing::shell_quote;
using raildyn::testing::write_text;

const std::string kSeed = std::string(RAILDYN_SOURCE_DIR) + "/examples/seed001_singular_defect.toml";

struct MpiRun {
  int code = -1;
  std::string out, err;
};

/// `mpirun --oversubscribe -np N raildyn args...` (as root with --allow-run-as-root).
MpiRun mpirun(int ranks, const std::vector<std::string>& args, const fs::path& dir) {
  std::string cmd =
      "OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1 "
      "mpirun --oversubscribe";
  if (::geteuid() == 0) cmd += " --allow-run-as-root";
  cmd += " -np " + std::to_string(ranks) + " " + shell_quote(RAILDYN_CLI);
  for (const auto& a : args) cmd += ' ' + shell_quote(a);
  cmd += " </dev/null >" + shell_quote((dir / "mpi_stdout.txt").string()) + " 2>" +
         shell_quote((dir / "mpi_stderr.txt").string());
  const int status = std::system(cmd.c_str());
  MpiRun r;
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : 128;
  r.out = read_text(dir / "mpi_stdout.txt");
  r.err = read_text(dir / "mpi_stderr.txt");
  return r;
}

bool have_mpirun() { return std::system("command -v mpirun >/dev/null 2>&1") == 0; }

/// Five short seed-001 cases (0.5 m of travel, 180 steps each), with the
/// indicators (NaN-free doubles of every kind end up in the tables).
std::string study_text() {
  return "[study]\n"
         "title = \"mpi\"\n"
         "base = \"" +
         kSeed +
         "\"\n"
         "[study.set]\n"
         "vehicle.position = \"45.2 m\"\n"
         "solver.distance = \"0.5 m\"\n"
         "postprocess.skip = \"0.1 m\"\n"
         "[[study.sweep]]\n"
         "key = \"vehicle.speed\"\n"
         "values = [\"60 km/h\", \"140 km/h\"]\n"
         "[[study.scale]]\n"
         "key = \"track.pad.stiffness\"\n"
         "factors = [\"1/3\", 3]\n";
}

class StudyMpi : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!raildyn::mpi_built()) GTEST_SKIP() << "raildyn built without MPI (RAILDYN_MPI)";
    if (!have_mpirun()) GTEST_SKIP() << "mpirun not installed";
    dir_ = raildyn::testing::scratch("study_mpi_");
    write_text(dir_ / "study.toml", study_text());
  }
  fs::path dir_;
};

TEST_F(StudyMpi, TwoRanksByteIdenticalToOneThread) {
  const auto threaded = raildyn::testing::run_cli(
      {"study", (dir_ / "study.toml").string(), "-o", (dir_ / "threads").string(), "--threads", "1", "-q"}, dir_);
  ASSERT_EQ(threaded.code, 0) << threaded.err;
  const MpiRun mpi = mpirun(2, {"study", (dir_ / "study.toml").string(), "-o", (dir_ / "mpi").string()}, dir_);
  ASSERT_EQ(mpi.code, 0) << mpi.err;
  // Rank 0 alone reports: one line per case, then the total.
  EXPECT_NE(mpi.out.find("5 cases (0 failed) on 2 MPI ranks x 1 thread"), std::string::npos) << mpi.out;
  EXPECT_EQ(mpi.out.find("case 4 ("), mpi.out.rfind("case 4 (")) << "printed by more than one rank:\n" << mpi.out;

  for (const char* f : {"study.csv", "study.json"}) {
    const std::string a = read_text(dir_ / "threads" / f), b = read_text(dir_ / "mpi" / f);
    ASSERT_FALSE(a.empty());
    EXPECT_EQ(a, b) << f << " differs between --threads 1 and mpirun -np 2";
  }
  const json doc = json::parse(read_text(dir_ / "mpi/study.json"));
  ASSERT_EQ(doc["cases"].size(), 5u);
  for (std::size_t i = 0; i < 5; ++i) {
    const fs::path c = fs::path("cases") / ("00" + std::to_string(i));
    EXPECT_EQ(read_text(dir_ / "threads" / c / "timeseries.csv"), read_text(dir_ / "mpi" / c / "timeseries.csv")) << c;
    const json s = json::parse(read_text(dir_ / "mpi" / c / "summary.json"));
    EXPECT_EQ(s["study"]["mpi_rank"].get<int>(), static_cast<int>(i % 2)) << c << ": round-robin over 2 ranks";
    EXPECT_EQ(s["study"]["mpi_ranks"].get<int>(), 2);
  }
  // Nothing but OUT: no temporary folder left behind.
  for (const auto& e : fs::directory_iterator(dir_))
    EXPECT_EQ(e.path().filename().string().find(".tmp"), std::string::npos) << e.path();
}

TEST_F(StudyMpi, InputErrorStopsEveryRankAndWritesNothing) {
  write_text(dir_ / "bad.toml", study_text() + "[[study.sweep]]\nkey = \"vehicle.speed\"\nvalues = [\"-5 km/h\"]\n");
  const MpiRun mpi = mpirun(2, {"study", (dir_ / "bad.toml").string(), "-o", (dir_ / "out").string()}, dir_);
  EXPECT_EQ(mpi.code, 2) << mpi.err;
  EXPECT_NE(mpi.err.find("bad.toml:"), std::string::npos) << mpi.err;
  EXPECT_EQ(mpi.err.find("raildyn: error"), mpi.err.rfind("raildyn: error")) << "printed by more than one rank:\n"
                                                                             << mpi.err;
  EXPECT_FALSE(fs::exists(dir_ / "out"));

  fs::create_directories(dir_ / "exists");
  const MpiRun again = mpirun(2, {"study", (dir_ / "study.toml").string(), "-o", (dir_ / "exists").string()}, dir_);
  EXPECT_EQ(again.code, 2) << again.err;
  EXPECT_TRUE(fs::is_empty(dir_ / "exists"));
}

}  // namespace
