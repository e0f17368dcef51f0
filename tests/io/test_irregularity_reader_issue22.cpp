// Tests of the irregularity types of issue 22 §3 in the [[irregularity]]
// reader (src/raildyn/io/read_irregularity.cpp): bumps, dipped joints, wheel
// roughness, out-of-round wheels, track-geometry spectra; each with its keys
// and a bad input with file:line. Cases: the flagship with its block replaced.

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>
#include <string>
#include <variant>

#include "raildyn/core/error.hpp"
#include "raildyn/excitation/profile.hpp"
#include "raildyn/io/case_reader.hpp"

namespace raildyn {
namespace {

namespace fs = std::filesystem;
constexpr double kPi = std::numbers::pi;
const char* const kName = "case.toml";
const char* const kFlagshipBlock =
    "[[irregularity]]\ntype = \"cosine_dip\"\ndepth = \"0.1 mm\"\nlength = \"40 mm\"\nstart = \"29.88 m\"\n";

std::string with_irregularity(const std::string& block) {
  std::ifstream in(fs::path(RAILDYN_SOURCE_DIR) / "examples/flagship_diff_dip.toml", std::ios::binary);
  std::stringstream buf;
  buf << in.rdbuf();
  std::string text = buf.str();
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
  if (p == std::string::npos) return -1;
  return 1 + static_cast<int>(std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(p), '\n'));
}

std::string error_of(const std::string& text, const std::string& file = kName) {
  try {
    load_case_text(text, file);
  } catch (const InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << "expected InputError";
  return {};
}

bool has(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

bool any_note(const std::vector<std::string>& notes, const std::string& part) {
  return std::any_of(notes.begin(), notes.end(), [&](const std::string& n) { return has(n, part); });
}

fs::path scratch_file(const std::string& name, const std::string& text) {
  const char* env = std::getenv("RAILDYN_TEST_TMP");
  const fs::path dir = (env && *env ? fs::path(env) : fs::temp_directory_path() / "raildyn_test_tmp") / "issue22";
  fs::create_directories(dir);
  std::ofstream(dir / name, std::ios::binary) << text;
  return dir / name;
}

TEST(IrregularityReaderIssue22, NegativeDepthIsABump) {
  const auto c = load_case_text(with_irregularity("[[irregularity]]\ntype = \"cosine_dip\"\ndepth = \"-0.2 mm\"\n"
                                                  "length = \"30 mm\"\nstart = \"29.9 m\"\n"),
                                kName);
  EXPECT_DOUBLE_EQ(std::get<CosineDipSpec>(c.spec.irregularities[0]).depth, -0.2e-3);
  EXPECT_TRUE(any_note(c.spec.notes, "cosine bump (raised rail, e.g. a weld crown) of height 0.2 mm"));
  const std::string zero =
      with_irregularity("[[irregularity]]\ntype = \"cosine_dip\"\ndepth = 0\nlength = \"30 mm\"\nstart = \"29.9 m\"\n");
  const std::string msg = error_of(zero);
  EXPECT_TRUE(
      has(msg, fmt::format("{}:{}: irregularity.0.depth = 0: must not be 0", kName, line_of(zero, "depth = 0"))))
      << msg;
}

TEST(IrregularityReaderIssue22, DippedJointIsAVOfTheDipAngle) {
  // 2α = 20 mrad, ramps a = 0.5 m: d = αa = 5 mm at the joint.
  const auto c = load_case_text(with_irregularity("[[irregularity]]\ntype = \"dipped_joint\"\nx = \"30 m\"\n"
                                                  "angle = \"20 mrad\"\nlength = \"0.5 m\"\n"),
                                kName);
  const auto& p = std::get<ProfileSpec>(c.spec.irregularities[0]);
  ASSERT_EQ(p.x.size(), 3u);
  EXPECT_DOUBLE_EQ(p.x[0], 29.5);
  EXPECT_DOUBLE_EQ(p.x[2], 30.5);
  EXPECT_NEAR(p.depth[1], 5e-3, 1e-15);
  const MeasuredProfile r(p.x, p.depth);
  EXPECT_NEAR(r.depth(29.75), 2.5e-3, 1e-15);
  EXPECT_NEAR((r.depth(30.2) - r.depth(30.1)) / 0.1, -0.01, 1e-12);  // slope −α after the joint
  EXPECT_NEAR((r.depth(29.7) - r.depth(29.6)) / 0.1, 0.01, 1e-12);   // +α before it
  EXPECT_NEAR(c.effective["irregularity"][0]["depth"].get<double>(), 5e-3, 1e-15);
  // Given by its depth: a = d/α.
  const auto d = load_case_text(with_irregularity("[[irregularity]]\ntype = \"dipped_joint\"\nx = \"30 m\"\n"
                                                  "angle = \"10 mrad\"\ndepth = \"1 mm\"\n"),
                                kName);
  EXPECT_NEAR(std::get<ProfileSpec>(d.spec.irregularities[0]).x[0], 29.8, 1e-12);
  const std::string both = with_irregularity(
      "[[irregularity]]\ntype = \"dipped_joint\"\nx = \"30 m\"\n"
      "angle = \"10 mrad\"\ndepth = \"1 mm\"\nlength = \"1 m\"\n");
  EXPECT_TRUE(has(error_of(both), "give exactly one of 'length'"));
}

TEST(IrregularityReaderIssue22, PolygonalWheel) {
  const std::string text = with_irregularity(
      "[[irregularity]]\ntype = \"wheel_out_of_round\"\norders = [1, 20]\namplitudes = [\"0.1 mm\", \"0.02 mm\"]\n"
      "phases = [0, 1.5]\n");
  const auto c = load_case_text(text, kName);
  const auto& w = std::get<WheelProfileSpec>(c.spec.irregularities[0]);
  ASSERT_EQ(w.harmonics.size(), 2u);
  const double circ = 2 * kPi * 0.44;
  EXPECT_NEAR(w.harmonics[1].wavenumber, 20 / circ, 1e-12);
  EXPECT_DOUBLE_EQ(w.harmonics[1].amplitude, 0.02e-3);
  EXPECT_NEAR(w.harmonics[1].phase, 1.5 + kPi, 1e-15);  // r = −Δρ
  EXPECT_NEAR(w.shortest_wavelength, circ / 20, 1e-12);
  EXPECT_TRUE(any_note(c.spec.notes, "polygonal wheel w1"));
  const std::string bad =
      with_irregularity("[[irregularity]]\ntype = \"wheel_out_of_round\"\norders = [1.5]\namplitudes = [\"0.1 mm\"]\n");
  EXPECT_TRUE(has(error_of(bad), fmt::format("{}:{}: irregularity.0.orders", kName, line_of(bad, "orders ="))))
      << error_of(bad);
  const std::string rail = with_irregularity(
      "[[irregularity]]\ntype = \"wheel_out_of_round\"\norders = [2]\namplitudes = [\"0.1 mm\"]\nrail = \"left\"\n");
  EXPECT_TRUE(has(error_of(rail), "rail"));  // a wheel irregularity lies on no rail
}

TEST(IrregularityReaderIssue22, MeasuredWheelRadiusIsTakenAboutItsMean) {
  const fs::path csv = scratch_file("radius.csv", "angle_deg,radius_m\n0,0.4401\n90,0.4400\n180,0.4399\n270,0.4400\n");
  const auto c = load_case_text(
      with_irregularity(fmt::format("[[irregularity]]\ntype = \"wheel_out_of_round\"\nfile = \"{}\"\n", csv.string())),
      kName);
  const auto& w = std::get<WheelProfileSpec>(c.spec.irregularities[0]);
  ASSERT_EQ(w.depth.size(), 4u);
  EXPECT_NEAR(w.depth[0], -1e-4, 1e-12);  // larger radius: material added
  EXPECT_NEAR(w.depth[2], 1e-4, 1e-12);
  EXPECT_NEAR(w.angle[1], kPi / 2, 1e-15);
  const fs::path mm = scratch_file("radius_mm.csv", "angle_deg,radius_m\n0,440.1\n90,440\n180,439.9\n270,440\n");
  const std::string msg = error_of(
      with_irregularity(fmt::format("[[irregularity]]\ntype = \"wheel_out_of_round\"\nfile = \"{}\"\n", mm.string())));
  EXPECT_TRUE(has(msg, mm.string() + ":2:")) << msg;
  EXPECT_TRUE(has(msg, "is the column in mm?")) << msg;
}

TEST(IrregularityReaderIssue22, WheelRoughnessOnTheHarmonics) {
  const auto c = load_case_text(with_irregularity("[[irregularity]]\ntype = \"wheel_roughness\"\nspectrum = "
                                                  "\"iso3095\"\nwavelength_min = \"10 mm\"\nseed = 3\n"),
                                kName);
  const auto& w = std::get<WheelProfileSpec>(c.spec.irregularities[0]);
  const double circ = 2 * kPi * 0.44;
  ASSERT_FALSE(w.harmonics.empty());
  for (const auto& h : w.harmonics) EXPECT_NEAR(h.wavenumber * circ, std::round(h.wavenumber * circ), 1e-9);
  EXPECT_EQ(c.effective["irregularity"][0]["wheel"], "w1");
  EXPECT_TRUE(any_note(c.spec.notes, "random wheel roughness on wheel w1"));
}

TEST(IrregularityReaderIssue22, TrackSpectrum) {
  const auto c = load_case_text(with_irregularity("[[irregularity]]\ntype = \"track_spectrum\"\nspectrum = \"fra_4\"\n"
                                                  "wavelength_min = \"2 m\"\nwavelength_max = \"30 m\"\ncount = 300\n"),
                                kName);
  const auto& g = std::get<TrackSpectrumSpec>(c.spec.irregularities[0]);
  EXPECT_EQ(g.spectrum, TrackSpectrum::fra_4);
  EXPECT_EQ(g.count, 300);
  EXPECT_FALSE(g.two_sided);
  EXPECT_TRUE(any_note(c.spec.notes, "spectrum fra_4 (one-sided)"));
  const std::string unknown = with_irregularity(
      "[[irregularity]]\ntype = \"track_spectrum\"\nspectrum = \"fra_7\"\n"
      "wavelength_min = \"2 m\"\nwavelength_max = \"30 m\"\n");
  EXPECT_TRUE(has(error_of(unknown), fmt::format("{}:{}: irregularity.0.spectrum = \"fra_7\": unknown value (valid: "
                                                 "china_ballasted, china_slab",
                                                 kName, line_of(unknown, "spectrum ="))))
      << error_of(unknown);
  const std::string range = with_irregularity(
      "[[irregularity]]\ntype = \"track_spectrum\"\nspectrum = \"china_slab\"\n"
      "wavelength_min = \"1 m\"\nwavelength_max = \"30 m\"\n");
  EXPECT_TRUE(has(error_of(range), "reach beyond the spectrum's range 2 … 200 m")) << error_of(range);
}

// scale (seed 003's "good quality", 5 times lower) and origin, as for roughness.
TEST(IrregularityReaderIssue22, TrackSpectrumScaleAndOrigin) {
  const std::string block =
      "[[irregularity]]\ntype = \"track_spectrum\"\nspectrum = \"german_high\"\n"
      "wavelength_min = \"1 m\"\nwavelength_max = \"30 m\"\n";
  const auto base = load_case_text(with_irregularity(block), kName);
  const auto c = load_case_text(with_irregularity(block + "scale = 0.2\norigin = \"-12.5 m\"\n"), kName);
  const auto& g = std::get<TrackSpectrumSpec>(c.spec.irregularities[0]);
  EXPECT_EQ(g.scale, 0.2);
  EXPECT_EQ(g.origin, -12.5);
  EXPECT_EQ(std::get<TrackSpectrumSpec>(base.spec.irregularities[0]).scale, 1.0);
  EXPECT_TRUE(any_note(c.spec.notes, "(the spectrum's amplitudes × 0.2), moved by origin = -12.5 m"))
      << c.spec.notes[0];
  const std::string bad = with_irregularity(block + "scale = 0\n");
  EXPECT_TRUE(has(error_of(bad), fmt::format("{}:{}: irregularity.0.scale = 0", kName, line_of(bad, "scale ="))))
      << error_of(bad);
}

}  // namespace
}  // namespace raildyn
