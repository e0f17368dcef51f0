// Replays every stored fuzz input (fuzz/corpus/<case|csv>, fuzz/known) through
// the fuzz targets' harness (fuzz/harness.hpp) in the ordinary test suite, so
// an input that once found a bug, or that reaches a corner of the readers,
// keeps being checked on every build (and under ASan/UBSan by
// scripts/sanitize.sh) without clang or libFuzzer.

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "../../fuzz/harness.hpp"

namespace {

namespace fs = std::filesystem;
const fs::path kFuzz = fs::path(RAILDYN_SOURCE_DIR) / "fuzz";
const std::string kCaseName = std::string(RAILDYN_SOURCE_DIR) + "/examples/fuzz.toml";

std::vector<fs::path> inputs(const fs::path& dir, const std::string& extension = "") {
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.is_regular_file() && (extension.empty() || e.path().extension() == extension)) files.push_back(e.path());
  std::sort(files.begin(), files.end());
  return files;
}

std::string bytes(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(FuzzCorpus, EveryCaseInputIsLoadedOrRefusedWithAnInputError) {
  const auto files = inputs(kFuzz / "corpus" / "case");
  ASSERT_GE(files.size(), 10u);
  for (const auto& f : files) {
    const std::string text = bytes(f);
    if (text.size() > raildyn::fuzz::kMaxInput) continue;
    EXPECT_EQ(raildyn::fuzz::case_input(text, kCaseName), "") << f;
  }
}

TEST(FuzzCorpus, EveryCsvInputIsReadOrRefusedWithAnInputError) {
  const auto files = inputs(kFuzz / "corpus" / "csv");
  ASSERT_GE(files.size(), 3u);
  for (const auto& f : files) {
    const std::string text = bytes(f);
    if (text.size() > raildyn::fuzz::kMaxInput) continue;
    EXPECT_EQ(raildyn::fuzz::csv_input(text), "") << f;
  }
}

// The inputs that found bugs (fuzz/known/README.md), now fixed.
TEST(FuzzCorpus, KnownBugReproducersAreAnsweredWithInputErrors) {
  const auto files = inputs(kFuzz / "known", ".toml");
  ASSERT_GE(files.size(), 2u);
  for (const auto& f : files) EXPECT_EQ(raildyn::fuzz::case_input(bytes(f), kCaseName), "") << f;
  for (const auto& f : inputs(kFuzz / "known", ".csv")) EXPECT_EQ(raildyn::fuzz::csv_input(bytes(f)), "") << f;
}

}  // namespace
