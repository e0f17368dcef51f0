/// libFuzzer target over the CSV readers (docs/errors.md, scripts/fuzz.sh):
/// the signal reader (`raildyn analyze`, measured profiles, roughness spectra)
/// followed by what its callers do with the columns (uniform time axis,
/// measured profile, one-third-octave bands), and the modal wheelset reader.
/// Only InputError (bad input) may escape the readers; std::invalid_argument
/// from the library constructors is the documented answer of an object to
/// values its reader already rejects, so it is accepted only there.

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <stdexcept>
#include <string>

#include "raildyn/core/error.hpp"
#include "raildyn/excitation/profile.hpp"
#include "raildyn/excitation/roughness.hpp"
#include "raildyn/io/signal_csv.hpp"
#include "raildyn/vehicle/modal_wheelset.hpp"

namespace {

[[noreturn]] void bug(const char* what, const char* message) {
  std::fprintf(stderr, "fuzz_csv: %s: non-InputError exception escaped: %s\n", what, message);
  std::abort();
}

template <class F>
void expect_input_error_only(F&& f, const char* what) {
  try {
    f();
  } catch (const raildyn::InputError&) {
  } catch (const std::exception& e) {
    bug(what, e.what());
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size > 64 * 1024) return -1;
  const std::string text(reinterpret_cast<const char*>(data), size);

  expect_input_error_only(
      [&] {
        const raildyn::SignalTable t = raildyn::parse_signal_csv(text, "fuzz.csv");
        if (t.columns.empty()) return;
        (void)raildyn::sample_rate_from_time(t.columns[0], "fuzz.csv: column 1");
        if (t.columns.size() < 2) return;
        // As the profile reader: x strictly increasing, then the profile object.
        const auto& x = t.columns[0];
        const auto& h = t.columns[1];
        bool increasing = x.size() >= 2;
        for (std::size_t i = 1; i < x.size() && increasing; ++i) increasing = x[i] > x[i - 1];
        if (increasing) {
          try {
            const raildyn::MeasuredProfile p(x, h, "fuzz.csv");
            (void)p.depth(0.5 * (x.front() + x.back()));
            (void)p.integral(x.front(), x.back());
          } catch (const std::invalid_argument&) {
          }
        }
        // As the roughness spectrum reader: one-third-octave centre wavelengths.
        std::vector<raildyn::RoughnessBand> bands;
        for (std::size_t i = 0; i < x.size(); ++i)
          if (raildyn::roughness_band_index(x[i])) bands.push_back({x[i], h[i]});
        if (!bands.empty()) {
          double lo = bands[0].wavelength, hi = lo;
          for (const auto& b : bands) lo = std::min(lo, b.wavelength), hi = std::max(hi, b.wavelength);
          try {
            const auto levels = raildyn::roughness_band_levels(bands, 0.0, lo, hi);
            (void)raildyn::roughness_components(levels, 2, 1);
          } catch (const std::invalid_argument&) {
          }
        }
      },
      "parse_signal_csv");
  expect_input_error_only([&] { (void)raildyn::parse_modal_wheelset(text, "fuzz.csv"); }, "parse_modal_wheelset");
  return 0;
}
