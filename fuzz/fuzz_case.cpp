/// libFuzzer target over the case loader (docs/errors.md, scripts/fuzz.sh):
/// TOML text → load_case_text (`raildyn run`) and load_track_case_text
/// (`raildyn receptance` / `modes`), as in harness.hpp. A bug (an exception
/// other than InputError, a crash, a hang, an ASan/UBSan report) aborts.

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "harness.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size > raildyn::fuzz::kMaxInput) return -1;
  const std::string text(reinterpret_cast<const char*>(data), size);
  const std::string bug = raildyn::fuzz::case_input(text, RAILDYN_SOURCE_DIR "/examples/fuzz.toml");
  if (!bug.empty()) {
    std::fprintf(stderr, "fuzz_case: %s\n", bug.c_str());
    std::abort();
  }
  return 0;
}
