/// libFuzzer target over the CSV readers (docs/errors.md, scripts/fuzz.sh):
/// the signal reader and what its callers do with the columns, and the modal
/// wheelset reader, as in harness.hpp. A bug aborts.

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "harness.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size > raildyn::fuzz::kMaxInput) return -1;
  const std::string bug = raildyn::fuzz::csv_input(std::string(reinterpret_cast<const char*>(data), size));
  if (!bug.empty()) {
    std::fprintf(stderr, "fuzz_csv: %s\n", bug.c_str());
    std::abort();
  }
  return 0;
}
