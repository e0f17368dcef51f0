#pragma once
/// @file
/// What the fuzz targets (fuzz_case.cpp, fuzz_csv.cpp) do with one input,
/// shared with the corpus replay test (tests/reliability/test_fuzz_corpus.cpp)
/// that runs every stored input in the ordinary test suite.
///
/// Only InputError (bad input) may escape the readers; it is also the
/// documented answer of the library constructors to values their reader
/// already rejects. Anything else is a bug: the functions return its
/// description (empty: none).

#include <algorithm>
#include <exception>
#include <stdexcept>
#include <string>
#include <vector>

#include "raildyn/core/error.hpp"
#include "raildyn/excitation/profile.hpp"
#include "raildyn/excitation/roughness.hpp"
#include "raildyn/io/case_reader.hpp"
#include "raildyn/io/csv.hpp"
#include "raildyn/io/signal_csv.hpp"

namespace raildyn::fuzz {

/// Inputs above this size are skipped: cases and CSVs are small, and it keeps
/// the fuzzer on structure.
inline constexpr std::size_t kMaxInput = 64 * 1024;

namespace detail {

template <class F>
void expect_input_error_only(F&& f, const char* what, std::string& bug) {
  if (!bug.empty()) return;
  try {
    f();
  } catch (const InputError&) {
    // the expected answer to bad input
  } catch (const std::exception& e) {
    bug = std::string(what) + ": non-InputError exception escaped: " + e.what();
  }
}

}  // namespace detail

/// TOML text → load_case_text (`raildyn run`) and load_track_case_text
/// (`raildyn receptance` / `modes`). Data files named in the case resolve
/// relative to `case_name`'s folder (the fuzzers use examples/fuzz.toml, so the
/// seed cases of examples/ find examples/data/*.csv).
inline std::string case_input(const std::string& text, const std::string& case_name) {
  std::string bug;
  detail::expect_input_error_only([&] { (void)load_case_text(text, case_name); }, "load_case_text", bug);
  detail::expect_input_error_only([&] { (void)load_track_case_text(text, case_name, {}, false); },
                                  "load_track_case_text", bug);
  return bug;
}

/// CSV text → the signal reader (`raildyn analyze`, measured profiles,
/// roughness spectra) followed by what its callers do with the columns
/// (uniform time axis, measured profile, one-third-octave bands), and the
/// modal wheelset reader.
inline std::string csv_input(const std::string& text) {
  std::string bug;
  detail::expect_input_error_only(
      [&] {
        const SignalTable t = parse_signal_csv(text, "fuzz.csv");
        if (t.columns.empty()) return;
        (void)sample_rate_from_time(t.columns[0], "fuzz.csv: column 1");
        if (t.columns.size() < 2) return;
        // As the profile reader: x strictly increasing, then the profile object.
        const auto& x = t.columns[0];
        const auto& h = t.columns[1];
        bool increasing = x.size() >= 2;
        for (std::size_t i = 1; i < x.size() && increasing; ++i) increasing = x[i] > x[i - 1];
        if (increasing) {
          try {
            const MeasuredProfile p(x, h, "fuzz.csv");
            (void)p.depth(0.5 * (x.front() + x.back()));
            (void)p.integral(x.front(), x.back());
          } catch (const InputError&) {
          }
        }
        // As the roughness spectrum reader: one-third-octave centre wavelengths.
        std::vector<RoughnessBand> bands;
        for (std::size_t i = 0; i < x.size(); ++i)
          if (roughness_band_index(x[i])) bands.push_back({x[i], h[i]});
        if (!bands.empty()) {
          double lo = bands[0].wavelength, hi = lo;
          for (const auto& b : bands) lo = std::min(lo, b.wavelength), hi = std::max(hi, b.wavelength);
          try {
            const auto levels = roughness_band_levels(bands, 0.0, lo, hi);
            (void)roughness_components(levels, 2, 1);
          } catch (const InputError&) {
          }
        }
      },
      "parse_signal_csv", bug);
  detail::expect_input_error_only([&] { (void)parse_modal_wheelset(text, "fuzz.csv"); }, "parse_modal_wheelset", bug);
  return bug;
}

}  // namespace raildyn::fuzz
