// `--force` never deletes what raildyn did not write (issue 21 §1,
// docs/errors.md "--force"): every result folder holds a .raildyn-output
// marker listing its files; --force replaces only a folder whose marker covers
// everything in it, never a file, a link, the working directory or a parent,
// nor a folder holding the case file. A property test over random folder trees
// checks that no foreign file is ever deleted (and that a clean raildyn folder
// is replaced).

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <map>
#include <random>
#include <set>
#include <string>
#include <vector>

#include "../support/cli.hpp"
#include "raildyn/core/error.hpp"
#include "raildyn/io/result_writer.hpp"

namespace {

namespace fs = std::filesystem;
using raildyn::testing::partial_folders;
using raildyn::testing::read_text;
using raildyn::testing::Result;
using raildyn::testing::write_text;

const std::string kFlagship = std::string(RAILDYN_SOURCE_DIR) + "/examples/flagship_diff_dip.toml";
const std::vector<std::string> kShort = {"--set", "solver.distance=0.1 m", "-q"};

fs::path scratch() { return raildyn::testing::scratch("force_"); }

bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

/// Runs raildyn with `args` in the working directory `cwd`; stdout and stderr
/// go through files in `io` (not in cwd, which may be the folder under test).
Result run_in(const std::vector<std::string>& args, const fs::path& cwd, const fs::path& io) {
  using raildyn::testing::shell_quote;
  std::string cmd = "cd " + shell_quote(cwd.string()) + " && " + shell_quote(RAILDYN_CLI);
  for (const auto& a : args) cmd += ' ' + shell_quote(a);
  cmd +=
      " </dev/null >" + shell_quote((io / "stdout.txt").string()) + " 2>" + shell_quote((io / "stderr.txt").string());
  const int status = std::system(cmd.c_str());
  Result r;
  if (status != -1 && WIFEXITED(status)) r.code = WEXITSTATUS(status);
  r.out = read_text(io / "stdout.txt");
  r.err = read_text(io / "stderr.txt");
  return r;
}

/// The flagship, shortened, written to `out`, run in `cwd` (default: the scratch folder `io`).
Result run_flagship(const fs::path& out, const fs::path& io, std::vector<std::string> extra = {},
                    const std::string& case_file = kFlagship, const fs::path& cwd = {}) {
  std::vector<std::string> args = {"run", case_file, "-o", out.string()};
  args.insert(args.end(), kShort.begin(), kShort.end());
  args.insert(args.end(), extra.begin(), extra.end());
  return run_in(args, cwd.empty() ? io : cwd, io);
}

/// Restores the working directory at the end of a test.
struct CwdGuard {
  fs::path saved = fs::current_path();
  ~CwdGuard() { fs::current_path(saved); }
};

// --- Markers -----------------------------------------------------------------

TEST(ForceSafety, EveryRunFolderHoldsTheMarkerListingItsFiles) {
  const fs::path dir = scratch();
  ASSERT_EQ(run_flagship(dir / "out", dir).code, 0);
  const std::string marker = read_text(dir / "out" / raildyn::kOutputMarker);
  EXPECT_TRUE(contains(marker, "\nsummary.json\n")) << marker;
  EXPECT_TRUE(contains(marker, "\ntimeseries.csv\n")) << marker;
  EXPECT_EQ(raildyn::raildyn_output_folder_problem(dir / "out"), "");
}

TEST(ForceSafety, StudyCaseFoldersAndAnalyzeFoldersHoldTheMarker) {
  const fs::path dir = scratch();
  write_text(dir / "s.toml", "[study]\nbase = \"" + std::string(RAILDYN_SOURCE_DIR) +
                                 "/examples/seed001_singular_defect.toml\"\n[study.set]\nvehicle.position = \"45.2 "
                                 "m\"\nsolver.distance = \"0.5 m\"\npostprocess.skip = \"0.1 m\"\n[[study.scale]]\nkey "
                                 "= \"track.pad.stiffness\"\n"
                                 "factors = [0.5, 2]\n");
  const Result st = raildyn::testing::run_cli(
      {"study", (dir / "s.toml").string(), "-o", (dir / "st").string(), "-q", "--threads", "1"}, dir);
  ASSERT_EQ(st.code, 0) << st.err;
  EXPECT_TRUE(fs::is_regular_file(dir / "st" / raildyn::kOutputMarker));
  for (const char* c : {"cases/000", "cases/001"})
    EXPECT_TRUE(contains(read_text(dir / "st" / c / raildyn::kOutputMarker), "\nsummary.json\n")) << c;
  EXPECT_EQ(raildyn::raildyn_output_folder_problem(dir / "st"), "");

  ASSERT_EQ(run_flagship(dir / "run", dir).code, 0);
  const Result a = raildyn::testing::run_cli({"analyze", (dir / "run/timeseries.csv").string(), "--column", "F_w1_N",
                                              "--psd", "-o", (dir / "an").string(), "-q"},
                                             dir);
  ASSERT_EQ(a.code, 0) << a.err;
  EXPECT_TRUE(contains(read_text(dir / "an" / raildyn::kOutputMarker), "\npsd.csv\n"));
}

// --- Each refused case (CLI) -----------------------------------------------------

TEST(ForceSafety, NeverReplacesARegularFile) {
  const fs::path dir = scratch();
  write_text(dir / "afile", "precious");
  const Result r = run_flagship(dir / "afile", dir, {"--force"});
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_TRUE(contains(r.err, "afile: is a file, not a result folder; --force never replaces a file")) << r.err;
  EXPECT_EQ(read_text(dir / "afile"), "precious");
  EXPECT_TRUE(partial_folders(dir).empty());
}

TEST(ForceSafety, NeverReplacesTheWorkingDirectoryOrAParent) {
  const fs::path dir = scratch();
  fs::create_directories(dir / "work");
  write_text(dir / "work/thesis.tex", "chapter 1");
  for (const std::string& out : std::vector<std::string>{".", "..", "./", dir.string()}) {
    const Result r = run_flagship(out, dir, {"--force"}, kFlagship, dir / "work");
    EXPECT_EQ(r.code, 2) << out << ": " << r.err;
    EXPECT_TRUE(contains(r.err, "is the working directory or one of its parents; --force never replaces it")) << r.err;
  }
  EXPECT_EQ(read_text(dir / "work/thesis.tex"), "chapter 1");
  // Even a raildyn folder: not while it is the working directory.
  ASSERT_EQ(run_flagship(dir / "out", dir).code, 0);
  const Result r = run_flagship(".", dir, {"--force"}, kFlagship, dir / "out");
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_TRUE(contains(r.err, "is the working directory or one of its parents")) << r.err;
  EXPECT_TRUE(fs::exists(dir / "out/summary.json"));
}

TEST(ForceSafety, IssueScenarioKeepsTheThesisAndTheCaseFile) {
  // cd sandbox; raildyn run inner/base.toml -o inner --force
  const fs::path dir = scratch();
  fs::create_directories(dir / "inner");
  fs::copy_file(kFlagship, dir / "inner/base.toml");
  write_text(dir / "inner/thesis.tex", "chapter 1");
  const Result r =
      run_in({"run", "inner/base.toml", "-o", "inner", "--force", "--set", "solver.distance=0.1 m", "-q"}, dir, dir);
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_TRUE(contains(r.err, "raildyn: error: inner: holds the case file inner/base.toml")) << r.err;
  EXPECT_EQ(read_text(dir / "inner/thesis.tex"), "chapter 1");
  EXPECT_TRUE(fs::exists(dir / "inner/base.toml"));
}

TEST(ForceSafety, NeverReplacesAFolderHoldingTheCaseFileEvenIfRaildynWroteIt) {
  const fs::path dir = scratch();
  ASSERT_EQ(run_flagship(dir / "out", dir).code, 0);
  fs::copy_file(kFlagship, dir / "out/case.toml");
  const Result r = run_flagship(dir / "out", dir, {"--force"}, (dir / "out/case.toml").string());
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_TRUE(contains(r.err, "holds the case file")) << r.err;
  EXPECT_TRUE(fs::exists(dir / "out/case.toml"));
  // Not with --force-delete-foreign either.
  const Result f = run_flagship(dir / "out", dir, {"--force-delete-foreign"}, (dir / "out/case.toml").string());
  EXPECT_EQ(f.code, 2) << f.err;
  EXPECT_TRUE(fs::exists(dir / "out/case.toml"));
}

TEST(ForceSafety, RefusesAFolderWithoutMarkerUnlessForceDeleteForeign) {
  const fs::path dir = scratch();
  fs::create_directories(dir / "mine/sub");
  write_text(dir / "mine/summary.json", "{}");  // looks like raildyn's, but no marker
  write_text(dir / "mine/sub/data.csv", "1,2");
  Result r = run_flagship(dir / "mine", dir, {"--force"});
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_TRUE(contains(r.err,
                       "mine: --force replaces only a result folder written by raildyn, and this folder has "
                       "no .raildyn-output marker: move it away or choose another -o "
                       "(--force-delete-foreign would delete it)"))
      << r.err;
  EXPECT_EQ(read_text(dir / "mine/summary.json"), "{}");
  // --force-delete-foreign with bad input: nothing written, the folder is put back.
  r = run_flagship(dir / "mine", dir, {"--force-delete-foreign", "--set", "track.pad.stiffness=0"});
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_EQ(read_text(dir / "mine/sub/data.csv"), "1,2");
  // --force-delete-foreign: replaced.
  r = run_flagship(dir / "mine", dir, {"--force-delete-foreign"});
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_FALSE(fs::exists(dir / "mine/sub"));
  EXPECT_NE(read_text(dir / "mine/summary.json"), "{}");
  for (const auto& e : fs::directory_iterator(dir))
    EXPECT_FALSE(contains(e.path().filename().string(), ".foreign-")) << e.path();
}

TEST(ForceSafety, RefusesARaildynFolderWithAForeignFileAndReplacesAClean) {
  const fs::path dir = scratch();
  ASSERT_EQ(run_flagship(dir / "out", dir).code, 0);
  write_text(dir / "out/notes.txt", "my notes");
  fs::create_directories(dir / "out/extra");
  Result r = run_flagship(dir / "out", dir, {"--force"});
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_TRUE(contains(r.err, "this folder holds ")) << r.err;
  EXPECT_TRUE(contains(r.err, "notes.txt")) << r.err;
  EXPECT_TRUE(contains(r.err, "extra/ (a subfolder without .raildyn-output)")) << r.err;
  EXPECT_TRUE(contains(r.err, "which raildyn did not write")) << r.err;
  EXPECT_EQ(read_text(dir / "out/notes.txt"), "my notes");
  fs::remove(dir / "out/notes.txt");
  fs::remove(dir / "out/extra");
  r = run_flagship(dir / "out", dir, {"--force"});
  EXPECT_EQ(r.code, 0) << r.err;
}

TEST(ForceSafety, NeverReplacesASymbolicLink) {
  const fs::path dir = scratch();
  ASSERT_EQ(run_flagship(dir / "real", dir).code, 0);
  fs::create_directory_symlink(dir / "real", dir / "link");
  const Result r = run_flagship(dir / "link", dir, {"--force"});
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_TRUE(contains(r.err, "link: is a symbolic link; --force never replaces one")) << r.err;
  EXPECT_TRUE(fs::is_symlink(dir / "link"));
}

TEST(ForceSafety, EmptyOutputNameIsAnInputError) {
  const fs::path dir = scratch();
  const Result r = run_flagship("", dir);
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_EQ(r.err, "raildyn: error: -o \"\": the output folder name is empty; give a folder, e.g. -o out\n");
  EXPECT_TRUE(partial_folders(dir).empty());
}

// --- Library: the commit re-checks what appeared during the run ----------------

TEST(ForceSafety, ForeignFileAddedDuringTheRunIsKeptAndTheResultsToo) {
  const fs::path dir = scratch();
  const fs::path out = dir / "out";
  {
    raildyn::OutputFolder f(out, false);
    write_text(f.file("summary.json"), "old");
    f.commit();
  }
  fs::path tmp;
  {
    raildyn::OutputFolder f(out, true);
    write_text(f.file("summary.json"), "new");
    tmp = f.file("summary.json").parent_path();
    write_text(out / "late.txt", "added while running");
    EXPECT_THROW(f.commit(), raildyn::InputError);
  }
  EXPECT_EQ(read_text(out / "late.txt"), "added while running");
  EXPECT_EQ(read_text(out / "summary.json"), "old");
  EXPECT_EQ(read_text(tmp / "summary.json"), "new");  // the new results are kept where the message says
}

// --- Property: nothing foreign is ever deleted ------------------------------

/// A random name: letters, digits, spaces, dots, unicode, sometimes one of
/// raildyn's own file names.
std::string random_name(std::mt19937& rng) {
  static const std::vector<std::string> special = {
      "summary.json", "timeseries.csv", "figures", "cases", "case.toml", ".hidden", "a b", "ü€.txt", "-o"};
  if (rng() % 4 == 0) return special[rng() % special.size()];
  static const std::string chars = "abcdefghijklmnopqrstuvwxyzABC0123456789 ._-";
  std::string s;
  const std::size_t n = 1 + rng() % 10;
  for (std::size_t i = 0; i < n; ++i) s += chars[rng() % chars.size()];
  if (s == "." || s == "..") s = "x" + s;
  return s;
}

/// Fills `dir` with random files and folders (depth <= `depth`); returns the
/// files created (absolute paths).
void random_tree(std::mt19937& rng, const fs::path& dir, int depth, std::vector<fs::path>& created) {
  fs::create_directories(dir);
  const int entries = static_cast<int>(rng() % 5);
  for (int i = 0; i < entries; ++i) {
    const fs::path p = dir / random_name(rng);
    if (fs::exists(fs::symlink_status(p))) continue;
    if (depth > 0 && rng() % 3 == 0) {
      random_tree(rng, p, depth - 1, created);
    } else {
      write_text(p, "content of " + p.string());
      created.push_back(p);
    }
  }
}

TEST(ForceSafety, PropertyNothingForeignIsEverDeleted) {
  const fs::path base = scratch();
  CwdGuard cwd_guard;
  int replaced = 0, refused = 0;
  for (unsigned seed = 0; seed < 300; ++seed) {
    std::mt19937 rng(seed);
    const fs::path root = base / std::to_string(seed);
    const fs::path out = root / "out";
    fs::create_directories(root);
    write_text(root / "outside.txt", "outside");
    std::vector<fs::path> raildyn_files, foreign;
    const int kind = static_cast<int>(rng() % 6);
    if (kind == 0) {  // a regular file at -o
      write_text(out, "a file");
      foreign.push_back(out);
    } else if (kind >= 1) {
      // Files raildyn "wrote" (before marking), maybe marked, then maybe foreign additions.
      random_tree(rng, out, 2, raildyn_files);
      const bool marked = kind != 1;
      if (marked) raildyn::mark_output_folder(out);
      if (!marked) foreign.insert(foreign.end(), raildyn_files.begin(), raildyn_files.end());
      if (kind == 3 || kind == 5) {  // foreign files and folders added later
        std::vector<fs::path> added;
        std::vector<fs::path> dirs = {out};
        for (auto it = fs::recursive_directory_iterator(out); it != fs::recursive_directory_iterator(); ++it)
          if (it->is_directory()) dirs.push_back(it->path());
        const fs::path where = dirs[rng() % dirs.size()];
        const fs::path p = where / ("foreign " + random_name(rng));
        if (rng() % 2)
          random_tree(rng, p, 1, added);
        else if (!fs::exists(p))
          write_text(p, "foreign"), added.push_back(p);
        if (rng() % 3 == 0) {  // and a link to a file outside
          std::error_code ec;
          fs::create_symlink(root / "outside.txt", where / "link to outside", ec);
        }
        if (rng() % 3 == 0) fs::create_directories(where / "empty foreign folder");
        foreign.insert(foreign.end(), added.begin(), added.end());
      }
      if (kind == 4 && marked) write_text(out / "case file.toml", "[case]"), foreign.push_back(out / "case file.toml");
    }
    // The working directory: the scratch root, or inside out (raildyn's own folder included).
    bool cwd_inside = false;
    if (fs::is_directory(out) && rng() % 5 == 0) {
      fs::current_path(out);
      cwd_inside = true;
    } else {
      fs::current_path(root);
    }
    const std::string case_file = kind == 4 ? (out / "case file.toml").string() : (root / "case.toml").string();

    std::map<fs::path, std::string> before;
    for (const fs::path& f : foreign) before[f] = read_text(f);
    const auto outside_before = read_text(root / "outside.txt");
    bool ok = false;
    try {
      raildyn::check_not_holding(out, case_file, "case file");  // as main() does
      raildyn::OutputFolder folder(out, /*overwrite=*/true);
      write_text(folder.file("summary.json"), "new");
      folder.commit();
      ok = true;
    } catch (const raildyn::InputError&) {
    }
    fs::current_path(root);
    for (const auto& [f, text] : before) {
      ASSERT_TRUE(fs::exists(f)) << "seed " << seed << ": foreign " << f << " deleted";
      EXPECT_EQ(read_text(f), text) << "seed " << seed << ": " << f;
    }
    EXPECT_EQ(read_text(root / "outside.txt"), outside_before) << seed;
    // Replaced exactly when the folder is raildyn's, unchanged, and not the
    // working directory: the check is not "refuse everything".
    const bool clean = kind == 2 && !cwd_inside;
    EXPECT_EQ(ok, clean) << "seed " << seed << " kind " << kind << " cwd inside " << cwd_inside;
    if (ok) {
      EXPECT_EQ(read_text(out / "summary.json"), "new") << seed;
      ++replaced;
    } else {
      ++refused;
    }
  }
  EXPECT_GT(replaced, 30);
  EXPECT_GT(refused, 30);
}

}  // namespace
