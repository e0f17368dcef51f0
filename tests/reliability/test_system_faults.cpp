// Faults of the operating system or the environment are not internal errors
// (issue 21 §3, docs/errors.md §7): a full disk, a folder that cannot be
// created, a missing or broken Python for `raildyn plot` each give their own
// message "raildyn: system error: …" and exit code 4, and leave nothing
// half-written.

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "../support/cli.hpp"

namespace {

namespace fs = std::filesystem;
using raildyn::testing::partial_folders;
using raildyn::testing::read_text;
using raildyn::testing::Result;
using raildyn::testing::shell_quote;
using raildyn::testing::write_text;

const std::string kFlagship = std::string(RAILDYN_SOURCE_DIR) + "/examples/flagship_diff_dip.toml";

fs::path scratch() { return raildyn::testing::scratch("sys_"); }

bool starts_with(const std::string& s, const std::string& prefix) { return s.rfind(prefix, 0) == 0; }
bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

/// Runs `raildyn args` in a child shell with the file size limited to `kib`
/// KiB (ulimit -f) and SIGXFSZ ignored, so that a write beyond it fails with
/// EFBIG as on a full disk (ENOSPC) instead of killing the process.
Result run_with_file_limit(const std::vector<std::string>& args, const fs::path& dir, int kib) {
  std::string inner = "ulimit -f " + std::to_string(kib) + "; trap '' XFSZ; exec " + shell_quote(RAILDYN_CLI);
  for (const auto& a : args) inner += ' ' + shell_quote(a);
  const fs::path out = dir / "stdout.txt", err = dir / "stderr.txt";
  const std::string cmd =
      "sh -c " + shell_quote(inner) + " </dev/null >" + shell_quote(out.string()) + " 2>" + shell_quote(err.string());
  const int status = std::system(cmd.c_str());
  Result r;
  if (status != -1 && WIFEXITED(status)) r.code = WEXITSTATUS(status);
  r.out = read_text(out);
  r.err = read_text(err);
  return r;
}

TEST(SystemFaults, FullDiskIsASystemErrorAndLeavesNothing) {
  const fs::path dir = scratch();
  // 1 m at 100 km/h: the time series is a few MB, far above 64 KiB.
  const Result r = run_with_file_limit(
      {"run", kFlagship, "-o", (dir / "out").string(), "-q", "--set", "solver.distance=1 m"}, dir, 64);
  EXPECT_EQ(r.code, 4) << r.err;
  EXPECT_EQ(r.err, "raildyn: system error: writing timeseries.csv failed: File too large\n");
  EXPECT_FALSE(fs::exists(dir / "out"));
  EXPECT_TRUE(partial_folders(dir).empty());
}

TEST(SystemFaults, FullDiskDuringForceKeepsThePreviousResults) {
  const fs::path dir = scratch();
  ASSERT_EQ(raildyn::testing::run_cli(
                {"run", kFlagship, "-o", (dir / "out").string(), "-q", "--set", "solver.distance=0.05 m"}, dir)
                .code,
            0);
  const std::string before = read_text(dir / "out/summary.json");
  const Result r = run_with_file_limit(
      {"run", kFlagship, "-o", (dir / "out").string(), "-q", "--force", "--set", "solver.distance=1 m"}, dir, 64);
  EXPECT_EQ(r.code, 4) << r.err;
  EXPECT_TRUE(starts_with(r.err, "raildyn: system error: writing ")) << r.err;
  EXPECT_EQ(read_text(dir / "out/summary.json"), before);
  EXPECT_TRUE(partial_folders(dir).empty());
}

TEST(SystemFaults, UncreatableOutputFolderIsASystemError) {
  const fs::path dir = scratch();
  write_text(dir / "afile", "x");
  const Result r = raildyn::testing::run_cli(
      {"run", kFlagship, "-o", (dir / "afile/out").string(), "-q", "--set", "solver.distance=0.05 m"}, dir);
  EXPECT_EQ(r.code, 4) << r.err;
  EXPECT_EQ(r.err, "raildyn: system error: " + (dir / "afile/out").string() +
                       ": cannot create the output folder: Not a directory\n");
  // A read-only place (/proc is not writable, even for root).
  const Result p = raildyn::testing::run_cli(
      {"run", kFlagship, "-o", "/proc/raildyn-out", "-q", "--set", "solver.distance=0.05 m"}, dir);
  EXPECT_EQ(p.code, 4) << p.err;
  EXPECT_TRUE(starts_with(p.err, "raildyn: system error: /proc/raildyn-out: cannot create the output folder: "))
      << p.err;
  EXPECT_FALSE(contains(p.err, "internal error"));
}

TEST(SystemFaults, BrokenPythonForPlotIsNamed) {
  const fs::path dir = scratch();
  ASSERT_EQ(raildyn::testing::run_cli(
                {"run", kFlagship, "-o", (dir / "out").string(), "-q", "--set", "solver.distance=0.05 m"}, dir)
                .code,
            0);
  ::setenv("RAILDYN_PYTHON", "/bin/false", 1);
  Result r = raildyn::testing::run_cli({"plot", (dir / "out").string()}, dir);
  EXPECT_EQ(r.code, 4) << r.err;
  EXPECT_TRUE(starts_with(r.err, "raildyn: system error: raildyn plot: /bin/false ")) << r.err;
  EXPECT_TRUE(contains(r.err,
                       "failed with exit code 1 and wrote no figures: is /bin/false a working Python 3 "
                       "interpreter? (set RAILDYN_PYTHON)\n"))
      << r.err;
  ::setenv("RAILDYN_PYTHON", "/bin/true", 1);
  r = raildyn::testing::run_cli({"plot", (dir / "out").string()}, dir);
  ::unsetenv("RAILDYN_PYTHON");
  EXPECT_EQ(r.code, 4) << r.err;
  EXPECT_TRUE(starts_with(r.err, "raildyn: system error: raildyn plot: /bin/true ")) << r.err;
  EXPECT_TRUE(contains(r.err, "exited with code 0 but wrote no figures")) << r.err;
  EXPECT_FALSE(fs::exists(dir / "out/figures"));
}

}  // namespace
