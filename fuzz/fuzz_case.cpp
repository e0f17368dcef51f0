/// libFuzzer target over the case loader (docs/errors.md, scripts/fuzz.sh):
/// TOML text → load_case_text (`raildyn run`) and load_track_case_text
/// (`raildyn receptance` / `modes`). The only exception allowed to escape the
/// loader is InputError (bad input); anything else — another exception, a
/// crash, a hang, an ASan/UBSan report — is a bug.

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>

#include "raildyn/core/error.hpp"
#include "raildyn/io/case_reader.hpp"

namespace {

template <class F>
void expect_input_error_only(F&& f, const char* what) {
  try {
    f();
  } catch (const raildyn::InputError&) {
    // the expected answer to bad input
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fuzz_case: %s: non-InputError exception escaped: %s\n", what, e.what());
    std::abort();
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size > 64 * 1024) return -1;  // cases are small; keep the fuzzer on structure
  const std::string text(reinterpret_cast<const char*>(data), size);
  // Data files named in the case resolve relative to this name's folder: the
  // seed cases of examples/ find examples/data/*.csv.
  const std::string name = RAILDYN_SOURCE_DIR "/examples/fuzz.toml";
  expect_input_error_only([&] { (void)raildyn::load_case_text(text, name); }, "load_case_text");
  expect_input_error_only([&] { (void)raildyn::load_track_case_text(text, name, {}, false); }, "load_track_case_text");
  return 0;
}
