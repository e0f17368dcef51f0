// Tests of the [[irregularity]] reader (src/raildyn/io/read_irregularity.cpp):
// every type with its keys, and each class of bad input with file:line.
//
// The cases are the flagship example with its [[irregularity]] block replaced.

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <variant>
#include <vector>

#include "raildyn/contact/hertz.hpp"
#include "raildyn/core/error.hpp"
#include "raildyn/io/case_reader.hpp"

namespace raildyn {
namespace {

namespace fs = std::filesystem;
const char* const kName = "case.toml";

const char* const kFlagshipBlock =
    "[[irregularity]]\ntype = \"cosine_dip\"\ndepth = \"0.1 mm\"\nlength = \"40 mm\"\nstart = \"29.88 m\"\n";

std::string read_text(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream buf;
  buf << in.rdbuf();
  return buf.str();
}

/// The flagship case with its irregularity block replaced by `block` (TOML text).
std::string with_irregularity(const std::string& block) {
  std::string text = read_text(fs::path(RAILDYN_SOURCE_DIR) / "examples/flagship_diff_dip.toml");
  const auto p = text.find(kFlagshipBlock);
  if (p == std::string::npos) {
    ADD_FAILURE() << "the flagship example's [[irregularity]] block changed";
    return text;
  }
  text.replace(p, std::string(kFlagshipBlock).size(), block);
  return text;
}

int line_of(const std::string& text, const std::string& needle) {
  const auto p = text.find(needle);
  if (p == std::string::npos || text.find(needle, p + 1) != std::string::npos) {
    ADD_FAILURE() << "'" << needle << "' does not occur exactly once";
    return -1;
  }
  return 1 + static_cast<int>(std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(p), '\n'));
}

std::string at(int line) { return std::string(kName) + ":" + std::to_string(line) + ": "; }

std::string error_of(const std::string& text) {
  try {
    load_case_text(text, kName);
  } catch (const InputError& e) {
    return e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << "expected InputError, got: " << e.what();
    return {};
  }
  ADD_FAILURE() << "expected InputError, the case was accepted";
  return {};
}

::testing::AssertionResult Contains(const std::string& message, const std::string& part) {
  if (message.find(part) != std::string::npos) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "message\n  " << message << "\ndoes not contain\n  " << part;
}

bool any_note_contains(const std::vector<std::string>& notes, const std::string& part) {
  for (const auto& n : notes)
    if (n.find(part) != std::string::npos) return true;
  return false;
}

/// A scratch folder of this test.
fs::path scratch() {
  const char* env = std::getenv("RAILDYN_TEST_TMP");
  const fs::path dir = (env && *env ? fs::path(env) : fs::temp_directory_path() / "raildyn_test_tmp") / "irregularity";
  fs::create_directories(dir);
  return dir;
}

fs::path write_file(const std::string& name, const std::string& text) {
  const fs::path p = scratch() / name;
  std::ofstream(p, std::ios::binary) << text;
  return p;
}

// ---------------------------------------------------------------------------
// Wheel flats

TEST(IrregularityReader, RoundedWheelFlat) {
  const auto c = load_case_text(with_irregularity("[[irregularity]]\ntype = \"wheel_flat\"\nshape = \"rounded\"\n"
                                                  "length = \"100 mm\"\ndepth = \"0.9 mm\"\nstart = \"29 m\"\n"),
                                kName);
  ASSERT_EQ(c.spec.irregularities.size(), 1u);
  const auto& f = std::get<WheelFlatSpec>(c.spec.irregularities[0]);
  EXPECT_EQ(f.shape, WheelFlatShape::rounded);
  EXPECT_DOUBLE_EQ(f.length, 0.1);
  EXPECT_DOUBLE_EQ(f.depth, 0.9e-3);
  EXPECT_DOUBLE_EQ(f.radius, 0.44);  // [vehicle.wheel] radius
  EXPECT_EQ(f.wheel, 0);             // the only wheel, w1
  EXPECT_DOUBLE_EQ(f.start, 29.0);
  EXPECT_EQ(c.effective["irregularity"][0]["wheel"], "w1");
  // The convention and the recurrence are stated in the notes.
  EXPECT_TRUE(any_note_contains(c.spec.notes, "raw radial depth at the contact point"));
  EXPECT_TRUE(any_note_contains(c.spec.notes, "29 m + n·2.7646 m"));
}

TEST(IrregularityReader, ChordalWheelFlatDepthFollowsFromTheGeometry) {
  const auto c = load_case_text(
      with_irregularity("[[irregularity]]\ntype = \"wheel_flat\"\nshape = \"chordal\"\nlength = \"60 mm\"\nstart = "
                        "\"28 m\"\n"),
      kName);
  const auto& f = std::get<WheelFlatSpec>(c.spec.irregularities[0]);
  EXPECT_NEAR(f.depth, chordal_flat_depth(0.06, 0.44), 1e-18);
  EXPECT_NEAR(c.effective["irregularity"][0]["depth"].get<double>(), f.depth, 1e-18);
  const std::string text = with_irregularity(
      "[[irregularity]]\ntype = \"wheel_flat\"\nshape = \"chordal\"\nlength = \"60 mm\"\ndepth = \"1 mm\"\nstart = "
      "\"28 m\"\n");
  const std::string msg = error_of(text);
  EXPECT_TRUE(Contains(msg, at(line_of(text, "depth = \"1 mm\"")) + "irregularity.0.depth = \"1 mm\": not used"));
  EXPECT_TRUE(Contains(msg, "R − √(R² − l²/4)"));
}

TEST(IrregularityReader, WheelFlatNeedsTheWheelRadius) {
  std::string text = with_irregularity(
      "[[irregularity]]\ntype = \"wheel_flat\"\nshape = \"rounded\"\nlength = "
      "\"100 mm\"\ndepth = \"0.9 mm\"\nstart = \"29 m\"\n");
  text.replace(text.find("radius = \"0.44 m\""), std::string("radius = \"0.44 m\"").size(), "");
  text.replace(text.find("[contact]"), std::string("[contact]").size(), "[contact]\ncoefficient = \"9.3e10 N/m^1.5\"");
  for (const char* k : {"rail_transverse_radius = \"0.3 m\"", "youngs_modulus = \"210 GPa\"", "poisson_ratio = 0.3"})
    text.replace(text.find(k), std::string(k).size(), "");
  const std::string msg = error_of(text);
  EXPECT_TRUE(Contains(msg, at(line_of(text, "[vehicle.wheel]")) + "[vehicle.wheel]: missing key 'radius'"));
  EXPECT_TRUE(Contains(msg, "irregularity.0"));
}

TEST(IrregularityReader, WheelFlatRejectsBadValues) {
  auto flat = [](const std::string& extra) {
    return with_irregularity("[[irregularity]]\ntype = \"wheel_flat\"\nshape = \"rounded\"\ndepth = \"0.9 mm\"\n" +
                             extra);
  };
  std::string text = flat("length = \"3 m\"\nstart = \"29 m\"\n");
  EXPECT_TRUE(Contains(error_of(text), at(line_of(text, "\"3 m\"")) +
                                           "irregularity.0.length = \"3 m\": must be shorter "
                                           "than the wheel circumference"));
  text = flat("length = \"0.1 m\"\nstart = \"70 m\"\n");
  EXPECT_TRUE(Contains(error_of(text), at(line_of(text, "\"70 m\"")) + "irregularity.0.start = \"70 m\": must lie on "
                                                                       "the rail"));
  text = flat("length = \"0.1 m\"\nstart = \"29 m\"\nwheel = \"w2\"\n");
  EXPECT_TRUE(Contains(error_of(text), "irregularity.0.wheel = \"w2\": unknown value (valid: w1)"));
  text = with_irregularity("[[irregularity]]\ntype = \"wheel_flat\"\nshape = \"square\"\n");
  EXPECT_TRUE(Contains(error_of(text), "irregularity.0.shape = \"square\": unknown value (valid: chordal, rounded)"));
  text = flat("length = \"0.1 m\"\nstart = \"29 m\"\ncontact_filter = \"hertz\"\n");
  EXPECT_TRUE(Contains(error_of(text), "irregularity.0.contact_filter: unknown key"));
}

// ---------------------------------------------------------------------------
// Corrugation

TEST(IrregularityReader, CorrugationAmplitudeIsPeakOrPeakToPeak) {
  auto corr = [](const std::string& amp) {
    return with_irregularity("[[irregularity]]\ntype = \"corrugation\"\nwavelength = \"50 mm\"\n" + amp +
                             "start = \"28 m\"\nend = \"31 m\"\n");
  };
  auto c = load_case_text(corr("amplitude = \"10 um\"\n"), kName);
  auto s = std::get<CorrugationSpec>(c.spec.irregularities[0]);
  EXPECT_DOUBLE_EQ(s.amplitude, 10e-6);
  EXPECT_DOUBLE_EQ(s.wavelength, 0.05);
  EXPECT_EQ(s.taper, 0.0);
  EXPECT_EQ(s.filter.kind, ContactFilterSpec::Kind::none);
  c = load_case_text(corr("peak_to_peak = \"20 um\"\n"), kName);
  EXPECT_DOUBLE_EQ(std::get<CorrugationSpec>(c.spec.irregularities[0]).amplitude, 10e-6);
  const std::string both = corr("amplitude = \"10 um\"\npeak_to_peak = \"20 um\"\n");
  EXPECT_TRUE(Contains(error_of(both), "give exactly one of 'amplitude' (peak value a"));
  EXPECT_TRUE(Contains(error_of(corr("")), "give exactly one of 'amplitude'"));
}

TEST(IrregularityReader, CorrugationExtentAndTaper) {
  std::string text = with_irregularity(
      "[[irregularity]]\ntype = \"corrugation\"\nwavelength = \"50 mm\"\namplitude = "
      "\"10 um\"\nstart = \"28 m\"\nend = \"27 m\"\n");
  EXPECT_TRUE(Contains(error_of(text), at(line_of(text, "end = ")) + "irregularity.0.end = \"27 m\": must be after"));
  text = with_irregularity(
      "[[irregularity]]\ntype = \"corrugation\"\nwavelength = \"50 mm\"\namplitude = \"10 um\"\n"
      "start = \"28 m\"\nend = \"29 m\"\ntaper = \"0.6 m\"\n");
  EXPECT_TRUE(Contains(error_of(text), "irregularity.0.taper = \"0.6 m\": at most half the corrugated length"));
  // A stretch that is not a whole number of wavelengths, without taper: a note about the step.
  const auto c = load_case_text(with_irregularity("[[irregularity]]\ntype = \"corrugation\"\nwavelength = \"60 mm\"\n"
                                                  "amplitude = \"10 um\"\nstart = \"28 m\"\nend = \"29 m\"\n"),
                                kName);
  EXPECT_TRUE(any_note_contains(c.spec.notes, "not a whole number"));
}

// ---------------------------------------------------------------------------
// Contact filter

TEST(IrregularityReader, ContactFilterOptions) {
  auto corr = [](const std::string& filter) {
    return with_irregularity(
        "[[irregularity]]\ntype = \"corrugation\"\nwavelength = \"50 mm\"\namplitude = \"10 um\"\n"
        "start = \"28 m\"\nend = \"31 m\"\n" +
        filter);
  };
  auto c = load_case_text(corr("contact_filter = \"12 mm\"\n"), kName);
  auto f = std::get<CorrugationSpec>(c.spec.irregularities[0]).filter;
  EXPECT_EQ(f.kind, ContactFilterSpec::Kind::length);
  EXPECT_DOUBLE_EQ(f.length, 0.012);
  c = load_case_text(corr("contact_filter = 0.01\n"), kName);  // a plain number: metres
  EXPECT_DOUBLE_EQ(std::get<CorrugationSpec>(c.spec.irregularities[0]).filter.length, 0.01);
  EXPECT_TRUE(
      Contains(error_of(corr("contact_filter = -0.01\n")), "irregularity.0.contact_filter = -0.01: must be > 0"));
  c = load_case_text(corr("contact_filter = \"hertz\"\n"), kName);
  f = std::get<CorrugationSpec>(c.spec.irregularities[0]).filter;
  EXPECT_EQ(f.kind, ContactFilterSpec::Kind::hertz);
  // The note gives the Hertz length under W = 66.2 kN.
  const double b = hertz_contact_length(c.spec.contact.geometry, c.spec.contact.wheel_material,
                                        c.spec.contact.rail_material, 66.2e3);
  EXPECT_TRUE(any_note_contains(c.spec.notes, fmt::format("{:.4g} mm for w1 (W = 66.2 kN)", b * 1e3)));
  std::string text = corr("contact_filter = \"wide\"\n");
  EXPECT_TRUE(Contains(error_of(text), at(line_of(text, "\"wide\"")) + "irregularity.0.contact_filter = \"wide\": "
                                                                       "expected \"none\", \"hertz\""));
  text = corr("contact_filter = \"12 kg\"\n");
  EXPECT_TRUE(Contains(error_of(text), "irregularity.0.contact_filter = \"12 kg\""));
  // hertz needs C_H from the curvatures.
  text = corr("contact_filter = \"hertz\"\n");
  text.replace(text.find("[contact]"), std::string("[contact]").size(), "[contact]\ncoefficient = \"9.3e10 N/m^1.5\"");
  for (const char* k : {"rail_transverse_radius = \"0.3 m\"", "youngs_modulus = \"210 GPa\"", "poisson_ratio = 0.3"})
    text.replace(text.find(k), std::string(k).size(), "");
  EXPECT_TRUE(Contains(error_of(text), "irregularity.0.contact_filter = \"hertz\": the Hertz contact length needs"));
}

// ---------------------------------------------------------------------------
// Roughness

TEST(IrregularityReader, RoughnessFromTheIso3095LimitNamesItsSeed) {
  const auto c = load_case_text(
      with_irregularity("[[irregularity]]\ntype = \"roughness\"\nspectrum = \"iso3095\"\nwavelength_min = \"5 mm\"\n"
                        "wavelength_max = \"0.2 m\"\nseed = 42\noffset = 3\n"),
      kName);
  const auto& r = std::get<RoughnessSpec>(c.spec.irregularities[0]);
  EXPECT_EQ(r.seed, 42u);
  EXPECT_EQ(r.per_band, 20);
  EXPECT_DOUBLE_EQ(r.offset, 3.0);
  EXPECT_EQ(r.spectrum.size(), 22u);
  EXPECT_DOUBLE_EQ(r.start, 0.0);
  EXPECT_DOUBLE_EQ(r.end, 65.0);
  EXPECT_TRUE(any_note_contains(c.spec.notes, "seed = 42"));
  EXPECT_TRUE(any_note_contains(c.spec.notes, "17 one-third-octave bands"));
  EXPECT_EQ(c.effective["irregularity"][0]["seed"], 42);
}

TEST(IrregularityReader, RoughnessOriginIsALengthOfEitherSign) {
  const auto c = load_case_text(
      with_irregularity("[[irregularity]]\ntype = \"roughness\"\nspectrum = \"iso3095\"\norigin = \"-6.5 m\"\n"),
      kName);
  const auto& r = std::get<RoughnessSpec>(c.spec.irregularities[0]);
  EXPECT_DOUBLE_EQ(r.origin, -6.5);
  EXPECT_TRUE(any_note_contains(c.spec.notes, "moved by origin = -6.5 m"));
  const auto d =
      load_case_text(with_irregularity("[[irregularity]]\ntype = \"roughness\"\nspectrum = \"iso3095\"\n"), kName);
  EXPECT_DOUBLE_EQ(std::get<RoughnessSpec>(d.spec.irregularities[0]).origin, 0.0);
  EXPECT_FALSE(any_note_contains(d.spec.notes, "origin"));
  const std::string text =
      with_irregularity("[[irregularity]]\ntype = \"roughness\"\nspectrum = \"iso3095\"\norigin = \"3 s\"\n");
  EXPECT_TRUE(Contains(error_of(text), "irregularity.0.origin")) << error_of(text);
}

TEST(IrregularityReader, RoughnessFromATableOrAFile) {
  auto c = load_case_text(with_irregularity("[[irregularity]]\ntype = \"roughness\"\nwavelengths = [\"10 cm\", \"5 "
                                            "cm\", \"2.5 cm\"]\nlevels = [10, 4, -2]\n"),
                          kName);
  auto r = std::get<RoughnessSpec>(c.spec.irregularities[0]);
  ASSERT_EQ(r.spectrum.size(), 3u);
  EXPECT_DOUBLE_EQ(r.spectrum[1].wavelength, 0.05);
  EXPECT_DOUBLE_EQ(r.spectrum[1].level, 4.0);
  EXPECT_DOUBLE_EQ(r.wavelength_min, 0.025);
  EXPECT_DOUBLE_EQ(r.wavelength_max, 0.1);
  EXPECT_EQ(r.seed, 1u);  // default
  const fs::path csv = write_file("spectrum.csv", "# measured\nwavelength_m,level_dB\n0.1,10\n0.08,8\n\n0.063,6\n");
  c = load_case_text(
      with_irregularity("[[irregularity]]\ntype = \"roughness\"\nspectrum_file = \"" + csv.string() + "\"\nseed = 7\n"),
      kName);
  r = std::get<RoughnessSpec>(c.spec.irregularities[0]);
  ASSERT_EQ(r.spectrum.size(), 3u);
  EXPECT_DOUBLE_EQ(r.spectrum[2].level, 6.0);
  // A wavelength that is not a band centre, with its line in the file.
  const fs::path bad = write_file("spectrum_bad.csv", "wavelength_m,level_dB\n0.1,10\n\n0.07,8\n");
  EXPECT_TRUE(Contains(
      error_of(with_irregularity("[[irregularity]]\ntype = \"roughness\"\nspectrum_file = \"" + bad.string() + "\"\n")),
      bad.string() + ":4: wavelength_m = 0.07: not the centre wavelength"));
}

TEST(IrregularityReader, RoughnessRejectsBadSpectra) {
  std::string text = with_irregularity(
      "[[irregularity]]\ntype = \"roughness\"\nspectrum = \"iso3095\"\nwavelengths = "
      "[0.1]\nlevels = [1]\n");
  EXPECT_TRUE(Contains(error_of(text), "give exactly one spectrum"));
  text = with_irregularity("[[irregularity]]\ntype = \"roughness\"\nwavelengths = [0.1, 0.07]\nlevels = [1, 2]\n");
  EXPECT_TRUE(Contains(error_of(text), at(line_of(text, "wavelengths")) + "irregularity.0.wavelengths: 0.07 m is not "
                                                                          "the centre wavelength"));
  text = with_irregularity("[[irregularity]]\ntype = \"roughness\"\nwavelengths = [0.1, 0.08]\nlevels = [1]\n");
  EXPECT_TRUE(Contains(error_of(text), "1 levels for 2 wavelengths"));
  text =
      with_irregularity("[[irregularity]]\ntype = \"roughness\"\nspectrum = \"iso3095\"\nwavelength_min = \"1 mm\"\n");
  EXPECT_TRUE(Contains(error_of(text), at(line_of(text, "wavelength_min")) +
                                           "irregularity.0.wavelength_min = \"1 mm\": "
                                           "roughness: the wavelength range"));
  text = with_irregularity("[[irregularity]]\ntype = \"roughness\"\nspectrum = \"iso3095\"\nseed = -1\n");
  EXPECT_TRUE(Contains(error_of(text), "irregularity.0.seed = -1: must be an integer in [0,"));
}

// ---------------------------------------------------------------------------
// Measured profile

std::string profile_case(const fs::path& csv, const std::string& extra = "") {
  return with_irregularity("[[irregularity]]\ntype = \"profile\"\nfile = \"" + csv.string() + "\"\n" + extra);
}

TEST(IrregularityReader, ProfileFromCsv) {
  const fs::path csv =
      write_file("profile.csv", "# rail head\nx_m,height_m\n28.000,0\n28.004,-1e-5\n28.008,-2e-5\n\n28.012,0\n");
  const auto c = load_case_text(profile_case(csv), kName);
  const auto& p = std::get<ProfileSpec>(c.spec.irregularities[0]);
  ASSERT_EQ(p.x.size(), 4u);
  EXPECT_DOUBLE_EQ(p.x[3], 28.012);
  EXPECT_DOUBLE_EQ(p.depth[2], 2e-5);  // depth = −height
  // Other column names.
  const fs::path csv2 = write_file("profile2.csv", "pos;z\n28;1e-6\n28.001;2e-6\n");
  const auto c2 = load_case_text(profile_case(csv2, "x_column = \"pos\"\nheight_column = \"z\"\n"), kName);
  EXPECT_DOUBLE_EQ(std::get<ProfileSpec>(c2.spec.irregularities[0]).depth[1], -2e-6);
}

TEST(IrregularityReader, ProfileRelativeToTheCaseFile) {
  write_file("rel_profile.csv", "x_m,height_m\n28,0\n28.005,-1e-5\n");
  const fs::path toml = write_file("rel_case.toml", profile_case("rel_profile.csv"));
  const auto c = load_case(toml.string());
  EXPECT_EQ(std::get<ProfileSpec>(c.spec.irregularities[0]).x.size(), 2u);
}

TEST(IrregularityReader, ProfileRejectsBadDataWithFileAndLine) {
  // NaN / text cell.
  fs::path csv = write_file("nan.csv", "x_m,height_m\n28,0\n28.001,nan\n");
  EXPECT_TRUE(
      Contains(error_of(profile_case(csv)), csv.string() + ":3: column 'height_m': 'nan' is not a finite number"));
  // x not increasing (a blank line in between shifts the line numbers).
  csv = write_file("order.csv", "x_m,height_m\n28,0\n\n28.002,0\n28.002,1e-6\n");
  EXPECT_TRUE(Contains(error_of(profile_case(csv)), csv.string() + ":5: x_m = 28.002 m does not increase (previous "
                                                                   "row, line 4"));
  // A gap larger than max_gap (default 10 mm).
  csv = write_file("gap.csv", "x_m,height_m\n28,0\n28.005,0\n28.05,0\n");
  EXPECT_TRUE(Contains(error_of(profile_case(csv)), csv.string() + ":4: gap of 0.045 m"));
  EXPECT_TRUE(Contains(error_of(profile_case(csv)), "irregularity.0.max_gap = 0.01 m"));
  EXPECT_NO_THROW(load_case_text(profile_case(csv, "max_gap = \"50 mm\"\n"), kName));
  // Missing column, missing file, a single row, off the rail.
  csv = write_file("cols.csv", "x,h\n28,0\n28.001,0\n");
  EXPECT_TRUE(Contains(error_of(profile_case(csv)), "no column 'x_m'"));
  EXPECT_TRUE(Contains(error_of(profile_case(scratch() / "missing.csv")), "cannot open"));
  csv = write_file("one.csv", "x_m,height_m\n28,0\n");
  EXPECT_TRUE(Contains(error_of(profile_case(csv)), "at least 2 rows"));
  csv = write_file("off.csv", "x_m,height_m\n64.999,0\n65.005,0\n");
  EXPECT_TRUE(Contains(error_of(profile_case(csv)), "must lie on the rail [0, 65] m"));
  const std::string text = with_irregularity("[[irregularity]]\ntype = \"profile\"\n");
  EXPECT_TRUE(Contains(error_of(text), "missing required key 'file'"));
}

TEST(IrregularityReader, UnknownTypeListsTheValidOnes) {
  const std::string text = with_irregularity("[[irregularity]]\ntype = \"squat\"\n");
  EXPECT_TRUE(Contains(error_of(text), at(line_of(text, "\"squat\"")) + "irregularity.0.type = \"squat\": unknown "
                                                                        "value (valid: cosine_dip, wheel_flat, "
                                                                        "corrugation, roughness, profile, "
                                                                        "dipped_joint, wheel_roughness, "
                                                                        "wheel_out_of_round, track_spectrum)"));
}

}  // namespace
}  // namespace raildyn
