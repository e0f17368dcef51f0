#pragma once
// Helpers for the tests that run the raildyn binary (tests/cli, tests/examples):
// file text in and out, a per-test scratch folder under $RAILDYN_TEST_TMP,
// shell quoting, and running RAILDYN_CLI with stdout/stderr captured.
//
// RAILDYN_CLI (the path of the raildyn binary) is defined by tests/CMakeLists.txt.

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace raildyn::testing {

inline std::string read_text(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::stringstream buf;
  buf << in.rdbuf();
  return buf.str();
}

inline void write_text(const std::filesystem::path& file, const std::string& text) {
  std::ofstream out(file, std::ios::binary);
  out << text;
  ASSERT_TRUE(out.good()) << "cannot write " << file;
}

/// `text` with the single occurrence of `from` replaced by `to`.
inline std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const auto p = text.find(from);
  if (p == std::string::npos || text.find(from, p + 1) != std::string::npos) {
    ADD_FAILURE() << "'" << from << "' does not occur exactly once";
    return text;
  }
  return text.replace(p, from.size(), to);
}

/// A fresh, empty scratch folder for the current test:
/// $RAILDYN_TEST_TMP/<prefix><suite>_<test> (ctest runs tests in parallel).
inline std::filesystem::path scratch(const std::string& prefix) {
  namespace fs = std::filesystem;
  const char* env = std::getenv("RAILDYN_TEST_TMP");
  const fs::path base = env && *env ? fs::path(env) : fs::temp_directory_path() / "raildyn_test_tmp";
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const fs::path dir = base / (prefix + info->test_suite_name() + "_" + info->name());
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

inline std::string shell_quote(const std::string& s) {
  std::string out = "'";
  for (char c : s) {
    if (c == '\'') {
      out += "'\\''";
    } else {
      out += c;
    }
  }
  out += '\'';
  return out;
}

struct Result {
  int code = -1;  ///< exit code; 128 + signal if the program was killed
  std::string out, err;
};

/// Runs the raildyn binary with `args`, stdout and stderr captured via files in `dir`.
inline Result run_cli(const std::vector<std::string>& args, const std::filesystem::path& dir) {
  std::string cmd = shell_quote(RAILDYN_CLI);
  for (const auto& a : args) cmd += ' ' + shell_quote(a);
  const std::filesystem::path out = dir / "stdout.txt", err = dir / "stderr.txt";
  cmd += " </dev/null >" + shell_quote(out.string()) + " 2>" + shell_quote(err.string());
  const int status = std::system(cmd.c_str());
  Result r;
  if (status != -1 && WIFEXITED(status))
    r.code = WEXITSTATUS(status);
  else if (status != -1 && WIFSIGNALED(status))
    r.code = 128 + WTERMSIG(status);
  r.out = read_text(out);
  r.err = read_text(err);
  return r;
}

/// Entries of `dir` whose name contains ".partial-" (left-over temporary output folders).
inline std::vector<std::string> partial_folders(const std::filesystem::path& dir) {
  std::vector<std::string> found;
  for (const auto& e : std::filesystem::directory_iterator(dir))
    if (e.path().filename().string().find(".partial-") != std::string::npos) found.push_back(e.path().string());
  return found;
}

}  // namespace raildyn::testing
