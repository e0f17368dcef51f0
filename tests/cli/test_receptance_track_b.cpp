// `raildyn receptance` on DIFF track model B (examples/seed002_track_receptance_b.toml):
// the support_stiffness.csv output against the closed-form dynamic stiffness
// (docs/theory.md §1.6), the summary's model names, the two low resonances as
// a regression (docs/validation.md "Track model B"), and bad input.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <map>
#include <nlohmann/json.hpp>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "raildyn/commands/receptance.hpp"

#include "../support/cli.hpp"

namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;
using Complex = std::complex<double>;
using raildyn::testing::read_text;
using raildyn::testing::Result;

const std::string kExampleB = std::string(RAILDYN_SOURCE_DIR) + "/examples/seed002_track_receptance_b.toml";

std::map<std::string, std::vector<double>> read_csv(const fs::path& file, std::vector<std::string>& header) {
  std::map<std::string, std::vector<double>> col;
  std::istringstream in(read_text(file));
  std::string line;
  std::getline(in, line);
  std::stringstream h(line);
  for (std::string name; std::getline(h, name, ',');) header.push_back(name);
  while (std::getline(in, line)) {
    std::stringstream r(line);
    std::size_t k = 0;
    for (std::string v; std::getline(r, v, ',') && k < header.size(); ++k) col[header[k]].push_back(std::stod(v));
  }
  return col;
}

std::vector<double> peaks(const json& s, const std::string& name) {
  std::vector<double> f;
  for (const auto& o : s["frfs"])
    if (o["name"] == name)
      for (const auto& p : o["peaks"]["receptance"]) f.push_back(p["f_Hz"].get<double>());
  return f;
}

TEST(ReceptanceTrackB, WritesTheSupportStiffnessOfTheClosedForms) {
  const fs::path dir = raildyn::testing::scratch("receptance_b_");
  const Result r = raildyn::testing::run_cli({"receptance", kExampleB, "-o", (dir / "out").string(), "-q"}, dir);
  ASSERT_EQ(r.code, 0) << r.err;
  const json s = json::parse(read_text(dir / "out" / "summary.json"));
  EXPECT_EQ(s["track"]["pad_model"], "three_parameter");
  EXPECT_EQ(s["track"]["ballast_model"], "four_parameter");
  EXPECT_EQ(s["track"]["massless_dofs"], 200);
  EXPECT_EQ(s["support_stiffness"]["file"], "support_stiffness.csv");
  EXPECT_NEAR(s["support_stiffness"]["pad_static_stiffness_N_per_m"].get<double>(), 120e6, 1e-6);
  EXPECT_NEAR(s["support_stiffness"]["ballast_static_stiffness_N_per_m"].get<double>(), 100e6, 1e-6);
  // Static support: 120 and 100 MN/m in series.
  EXPECT_NEAR(s["support_stiffness"]["support_static_stiffness_N_per_m"].get<double>(), 12e3 / 220 * 1e6, 1e-3);

  std::vector<std::string> header;
  auto c = read_csv(dir / "out" / "support_stiffness.csv", header);
  ASSERT_EQ(header.size(), 16u);
  EXPECT_EQ(header[0], "f_Hz");
  EXPECT_EQ(header[1], "pad_abs_N_per_m");
  EXPECT_EQ(header[3], "pad_loss_factor");
  EXPECT_EQ(header[15], "support_im_N_per_m");
  ASSERT_EQ(c["f_Hz"].size(), 400u);
  // Against the closed forms written out here with the seed-002 values.
  const double kp1 = 240e6, kp2 = 240e6, cp = 80e3, kb1 = 300e6, cb1 = 6e3, kb2 = 150e6, cb2 = 190e3, ms = 125;
  for (std::size_t i = 0; i < c["f_Hz"].size(); i += 7) {
    const double w = 2 * std::numbers::pi * c["f_Hz"][i];
    const Complex pad = kp1 * Complex(kp2, w * cp) / Complex(kp1 + kp2, w * cp);
    const Complex bal = Complex(kb1, w * cb1) * Complex(kb2, w * cb2) / Complex(kb1 + kb2, w * (cb1 + cb2));
    const Complex sup = 1.0 / (1.0 / pad + 1.0 / (bal - w * w * ms));
    const std::vector<std::pair<std::string, Complex>> parts = {{"pad", pad}, {"ballast", bal}, {"support", sup}};
    for (const auto& [name, k] : parts) {
      EXPECT_NEAR(c[name + "_abs_N_per_m"][i], std::abs(k), 1e-12 * std::abs(k)) << name << " row " << i;
      EXPECT_NEAR(c[name + "_phase_rad"][i], std::arg(k), 1e-12) << name << " row " << i;
      EXPECT_NEAR(c[name + "_loss_factor"][i], k.imag() / k.real(), 1e-11 * std::abs(k.imag() / k.real()) + 1e-15)
          << name << " row " << i;
      EXPECT_NEAR(c[name + "_re_N_per_m"][i], k.real(), 1e-12 * std::abs(k)) << name << " row " << i;
      EXPECT_NEAR(c[name + "_im_N_per_m"][i], k.imag(), 1e-12 * std::abs(k)) << name << " row " << i;
    }
  }
  // The pad stiffens from 120 MN/m towards k_p1 = 240 MN/m.
  EXPECT_NEAR(c["pad_abs_N_per_m"].front(), 120e6, 0.001 * 120e6);
  EXPECT_GT(c["pad_abs_N_per_m"].back(), 0.95 * 240e6);

  // Regression of docs/validation.md "Track model B": the full-track and
  // rail-on-pads resonances (track A: 107 / 307 Hz).
  const std::map<std::string, std::vector<double>> expected{{"sleeper", {121.2, 348.7}}, {"midspan", {120.4, 348.3}}};
  for (const auto& [name, fe] : expected) {
    const auto got = peaks(s, name);
    ASSERT_GE(got.size(), 2u) << name;
    for (std::size_t i = 0; i < fe.size(); ++i) EXPECT_NEAR(got[i], fe[i], 0.005 * fe[i]) << name << " peak " << i;
  }
}

TEST(ReceptanceTrackB, SupportStiffnessIsOffByDefaultAndMustBeABoolean) {
  const fs::path dir = raildyn::testing::scratch("receptance_b_");
  Result r = raildyn::testing::run_cli(
      {"receptance", kExampleB, "-o", (dir / "out").string(), "-q", "--set", "receptance.support_stiffness=false"},
      dir);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_FALSE(fs::exists(dir / "out" / "support_stiffness.csv"));
  EXPECT_FALSE(json::parse(read_text(dir / "out" / "summary.json")).contains("support_stiffness"));
  r = raildyn::testing::run_cli(
      {"receptance", kExampleB, "-o", (dir / "bad").string(), "-q", "--set", "receptance.support_stiffness=\"yes\""},
      dir);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("receptance.support_stiffness"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("expected true or false"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "bad"));
}

// Issue 21 §6: on a finite track the peaks of end reflections are standing
// waves, not resonances; the infinite periodic track is the reference.
TEST(FrfPeakKinds, EachReferencePeakClaimsTheNearestFinitePeakWithinTheWindow) {
  using raildyn::FrfPeakKind;
  const std::vector<double> finite = {100, 300, 940, 960, 1500, 2120};
  const std::vector<double> reference = {101, 950, 2000};  // 2120 Hz is 6 % above 2000 Hz: outside 5 %
  const std::vector<FrfPeakKind> k = raildyn::classify_frf_peaks(finite, reference);
  ASSERT_EQ(k.size(), finite.size());
  EXPECT_EQ(k[0], FrfPeakKind::resonance);
  EXPECT_EQ(k[1], FrfPeakKind::standing_wave);  // no counterpart
  EXPECT_EQ(k[2], FrfPeakKind::standing_wave);  // 950 Hz claims 960 Hz (nearer in ln f), not both
  EXPECT_EQ(k[3], FrfPeakKind::resonance);
  EXPECT_EQ(k[4], FrfPeakKind::standing_wave);
  EXPECT_EQ(k[5], FrfPeakKind::standing_wave);
  EXPECT_EQ(raildyn::classify_frf_peaks(finite, {2000}, 0.07)[5], FrfPeakKind::resonance);
  EXPECT_TRUE(raildyn::classify_frf_peaks({}, reference).empty());
}

TEST(ReceptanceTrackB, FinitePeaksWithoutAnInfiniteTrackCounterpartAreStandingWaves) {
  const fs::path dir = raildyn::testing::scratch("rb_kind_");
  const Result fin =
      raildyn::testing::run_cli({"receptance", kExampleB, "-o", (dir / "fin").string(), "--threads", "2"}, dir);
  ASSERT_EQ(fin.code, 0) << fin.err;
  const Result inf = raildyn::testing::run_cli({"receptance", kExampleB, "-o", (dir / "inf").string(), "-q", "--set",
                                                "receptance.rail=infinite", "--set", "receptance.peak_prominence=0.1"},
                                               dir);
  ASSERT_EQ(inf.code, 0) << inf.err;
  const json f = json::parse(read_text(dir / "fin" / "summary.json"));
  const json i = json::parse(read_text(dir / "inf" / "summary.json"));
  EXPECT_TRUE(f["conventions"].contains("peak_kind"));
  EXPECT_FALSE(i["conventions"].contains("peak_kind"));
  ASSERT_EQ(f["frfs"].size(), i["frfs"].size());
  int standing = 0, resonances_above_1k = 0;
  for (std::size_t j = 0; j < f["frfs"].size(); ++j) {
    const json& ip = i["frfs"][j]["peaks"]["receptance"];
    for (const auto& p : ip) EXPECT_FALSE(p.contains("kind"));  // the reference itself has no ends
    for (const auto& p : f["frfs"][j]["peaks"]["receptance"]) {
      const double fp = p["f_Hz"].get<double>();
      double nearest = HUGE_VAL;
      for (const auto& q : ip) nearest = std::min(nearest, std::abs(std::log(fp / q["f_Hz"].get<double>())));
      const std::string kind = p["kind"].get<std::string>();
      if (kind == "resonance") {
        EXPECT_LE(nearest, std::log(1.05)) << fp;
        if (fp > 1000) ++resonances_above_1k;
      } else {
        ASSERT_EQ(kind, "standing_wave");
        ++standing;
        EXPECT_GT(fp, 850.0);  // end reflections are damped out below the pinned-pinned band
      }
    }
    // The two support resonances (about 120 and 350 Hz) are resonances on every FRF.
    const json& fp = f["frfs"][j]["peaks"]["receptance"];
    ASSERT_GE(fp.size(), 2u);
    EXPECT_EQ(fp[0]["kind"], "resonance");
    EXPECT_EQ(fp[1]["kind"], "resonance");
  }
  // Track B (72 m, lightly damped pads) shows the rail ends above 1 kHz: most peaks there are standing waves.
  EXPECT_GE(standing, 20);
  EXPECT_LE(resonances_above_1k, 8);
  EXPECT_NE(fin.out.find("standing wave"), std::string::npos) << fin.out;
}

}  // namespace
