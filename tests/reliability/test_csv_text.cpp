// The CSV readers from text (the entries the fuzz targets use, fuzz/fuzz_csv.cpp)
// and the regressions found by fuzzing and review (docs/errors.md).

#include <gtest/gtest.h>

#include <limits>
#include <string>

#include "raildyn/core/error.hpp"
#include "raildyn/excitation/roughness.hpp"
#include "raildyn/io/csv.hpp"
#include "raildyn/io/signal_csv.hpp"

namespace {

std::string error_of(const std::string& text) {
  try {
    (void)raildyn::parse_signal_csv(text, "s.csv");
  } catch (const raildyn::InputError& e) {
    return e.what();
  }
  return "";
}

TEST(CsvText, ParsesColumnsWithAnySeparatorAndComments) {
  const raildyn::SignalTable t = raildyn::parse_signal_csv("# measured\n\nt_s; a\n0;1.5\n 0.5 ; -2 \n", "s.csv");
  ASSERT_EQ(t.names.size(), 2u);
  EXPECT_EQ(t.names[1], "a");
  EXPECT_EQ(t.column("a"), (std::vector<double>{1.5, -2}));
  EXPECT_EQ(t.file, "s.csv");
}

TEST(CsvText, BadCellsNameFileLineAndColumn) {
  EXPECT_EQ(error_of("t,a\n0,1\n1,nan\n"), "s.csv:3: column 'a': 'nan' is not a finite number");
  EXPECT_EQ(error_of("t,a\n0,1\n1,1e999\n"), "s.csv:3: column 'a': '1e999' is not a finite number");
  EXPECT_EQ(error_of("t,a\n0,1\n1,\n"), "s.csv:3: column 'a': '' is not a finite number");
  EXPECT_EQ(error_of("t,a\n0,1\n1\n"), "s.csv:3: 1 cells, expected 2 (one per header column)");
  EXPECT_EQ(error_of("t,a\n"), "s.csv: no data rows");
  EXPECT_EQ(error_of("# only a comment\n"), "s.csv: no header row (column names) found");
  EXPECT_EQ(error_of(""), "s.csv: no header row (column names) found");
}

TEST(CsvText, ReadSignalCsvRefusesAFolder) {
  try {
    (void)raildyn::read_signal_csv(RAILDYN_SOURCE_DIR);
    FAIL();
  } catch (const raildyn::InputError& e) {
    EXPECT_EQ(std::string(e.what()), std::string(RAILDYN_SOURCE_DIR) + ": is a folder; expected a CSV signal file");
  }
}

// Review of the fuzz target's checks: a time axis from -1e308 to 1e308 has an
// infinite mean step; the spacing test compared NaN (inf - inf) and passed,
// and the sample rate came out as 0 Hz. Now an InputError.
TEST(CsvText, RegressionTimeAxisWithOverflowingSpacingIsRefused) {
  EXPECT_THROW((void)raildyn::sample_rate_from_time({-1e308, 1e308}, "t"), raildyn::InputError);
  EXPECT_THROW((void)raildyn::sample_rate_from_time({0, 1, std::numeric_limits<double>::max()}, "t"),
               raildyn::InputError);
  EXPECT_DOUBLE_EQ(raildyn::sample_rate_from_time({0, 0.5, 1.0}, "t"), 2.0);
}

TEST(CsvText, ModalWheelsetFromText) {
  const auto m = raildyn::parse_modal_wheelset(
      "rigid_mass_kg, 500\nfrequency_Hz, damping_ratio, shape_per_sqrt_kg\n100, 0.01, 0.02\n", "m.csv");
  ASSERT_EQ(m.modes.size(), 1u);
  EXPECT_EQ(m.rigid_mass, 500);
  try {
    (void)raildyn::parse_modal_wheelset("rigid_mass_kg, 500\nfrequency_Hz\n", "m.csv");
    FAIL();
  } catch (const raildyn::InputError& e) {
    EXPECT_EQ(std::string(e.what()), "m.csv:2: missing column 'damping_ratio' in the header");
  }
}

}  // namespace

// Found by fuzz_csv (UBSan: -inf cast to int in roughness_band_index): a
// wavelength near 1e308 overflows 1000·λ, 1/(1000·λ) = 0 and the band index is
// −inf. A spectrum file with wavelength_m = 4e307 reached it. Now "not a band centre".
TEST(CsvText, RegressionHugeWavelengthIsNotABandCentre) {
  EXPECT_FALSE(raildyn::roughness_band_index(4e307).has_value());
  EXPECT_FALSE(raildyn::roughness_band_index(1e-310).has_value());  // subnormal
  EXPECT_TRUE(raildyn::roughness_band_index(0.1).has_value());
}
