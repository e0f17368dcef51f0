// Seed 000 (Yang et al. 2018, insulated rail joint): the examples
// seed000_irj_hammer.toml and seed000_irj_decay.toml at full length, as
// regression tests of the numbers docs/validation.md "Seed 000" reports
// (ctest label "long"), and the independence of the track length.
//
// The stored values are raildyn's own (beam model), not the paper's: where
// they differ from the paper the validation table says so and why.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "../support/cli.hpp"

namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using raildyn::testing::read_text;
using raildyn::testing::run_cli;
using raildyn::testing::scratch;

const std::string kHammer = std::string(RAILDYN_SOURCE_DIR) + "/examples/seed000_irj_hammer.toml";
const std::string kDecay = std::string(RAILDYN_SOURCE_DIR) + "/examples/seed000_irj_decay.toml";

using Columns = std::map<std::string, std::vector<double>>;

Columns read_columns(const fs::path& file) {
  Columns col;
  std::istringstream in(read_text(file));
  std::string line;
  std::vector<std::string> header;
  if (!std::getline(in, line)) return col;
  std::stringstream h(line);
  for (std::string name; std::getline(h, name, ',');) header.push_back(name);
  while (std::getline(in, line)) {
    std::stringstream r(line);
    std::size_t k = 0;
    for (std::string v; std::getline(r, v, ',') && k < header.size(); ++k) {
      try {
        col[header[k]].push_back(std::stod(v));
      } catch (const std::exception&) {
        col[header[k]].push_back(std::nan(""));  // the nominal band labels of decay_rate.csv
      }
    }
  }
  return col;
}

/// Energy mean of |A|² over [lo, hi) in dB re 1 m/(s² N).
double band_level(const Columns& c, const std::string& frf, double lo, double hi) {
  const auto& f = c.at("f_Hz");
  const auto& a = c.at(frf + "_abs_m_per_s2_per_N");
  double s = 0;
  int n = 0;
  for (std::size_t k = 0; k < f.size(); ++k)
    if (f[k] >= lo && f[k] < hi) {
      s += a[k] * a[k];
      ++n;
    }
  return 10 * std::log10(s / n);
}

/// Frequencies of the direct FRF's accelerance peaks (or troughs) of hit point p.
std::vector<double> extremes(const json& s, const std::string& p, const char* kind) {
  std::vector<double> out;
  for (const auto& g : s["hit_points"])
    if (g["point"] == p)
      for (const auto& fr : g["frfs"])
        if (fr["sensor"] == p)
          for (const auto& e : fr[kind]["accelerance"]) out.push_back(e["f_Hz"].get<double>());
  return out;
}

/// The extreme nearest f0.
double nearest(const std::vector<double>& list, double f0) {
  double best = std::nan("");
  for (double f : list)
    if (!(std::abs(f - f0) >= std::abs(best - f0))) best = f;
  return best;
}

struct Runs {
  fs::path dir;
  json summary, longer_summary;
  Columns acc, longer_acc;
};

const Runs& runs() {
  static const Runs r = [] {
    Runs x;
    x.dir = scratch("seed000_irj_");
    const auto a = run_cli({"hammer", kHammer, "-o", (x.dir / "base").string(), "-q"}, x.dir);
    EXPECT_EQ(a.code, 0) << a.err;
    const auto b = run_cli({"hammer", kHammer, "-o", (x.dir / "long").string(), "-q", "--set", "track.bays=80"}, x.dir);
    EXPECT_EQ(b.code, 0) << b.err;
    x.summary = json::parse(read_text(x.dir / "base" / "summary.json"));
    x.longer_summary = json::parse(read_text(x.dir / "long" / "summary.json"));
    x.acc = read_columns(x.dir / "base" / "accelerance.csv");
    x.longer_acc = read_columns(x.dir / "long" / "accelerance.csv");
    return x;
  }();
  return r;
}

TEST(Seed000Irj, PinnedPinnedResonancesOfTheHammerTest) {
  const Runs& r = runs();
  // Valid band of the 0.2 ms hit: 10 dB down at 1.02/T_p = 5.10 kHz.
  for (const auto& g : r.summary["hit_points"]) EXPECT_NEAR(g["valid_band_Hz"][1].get<double>(), 5101, 5);
  // 1st pinned–pinned: the mid-span accelerance peak (seed: 1050 Hz measured, 1100 Hz FE).
  EXPECT_NEAR(nearest(extremes(r.summary, "midspan", "peaks"), 1050), 1031, 6);
  // 2nd pinned–pinned: the mid-span and on-support peaks at 2.71 kHz (seed: 2750 Hz measured, 2550 Hz FE).
  EXPECT_NEAR(nearest(extremes(r.summary, "midspan", "peaks"), 2700), 2711, 6);
  EXPECT_NEAR(nearest(extremes(r.summary, "support", "peaks"), 2700), 2707, 6);
  // Sleeper on pad and ballast: the antiresonance of a rigid half sleeper,
  // sqrt((k_p + k_b)/M_s)/2π = 144 Hz, not the seed's 440–460 Hz.
  EXPECT_NEAR(nearest(extremes(r.summary, "support", "troughs"), 150), 143, 6);
}

TEST(Seed000Irj, RailEndAccelerance) {
  const Runs& r = runs();
  const double end_low = band_level(r.acc, "rail_end", 200, 600), sup_low = band_level(r.acc, "support", 200, 600),
               mid_low = band_level(r.acc, "midspan", 200, 600);
  // 200–600 Hz: the rail end 4.8 dB above on-support and mid-span (seed: "similar").
  EXPECT_NEAR(end_low - sup_low, 4.8, 0.3);
  EXPECT_NEAR(end_low - mid_low, 4.6, 0.3);
  // Above 4 kHz the rail end is well above both (seed: "evidently higher").
  const double end_hi = band_level(r.acc, "rail_end", 4000, 5000);
  EXPECT_NEAR(end_hi - band_level(r.acc, "support", 4000, 5000), 12.7, 0.3);
  EXPECT_NEAR(end_hi - band_level(r.acc, "midspan", 4000, 5000), 5.8, 0.3);
}

TEST(Seed000Irj, ResultDoesNotDependOnTheTrackLength) {
  const Runs& r = runs();  // 60 bays (35.6 m) and 80 bays (47.6 m), both with absorbing ends
  for (const std::string p : {"rail_end", "support", "midspan"}) {
    const auto& a = r.acc.at(p + "_abs_m_per_s2_per_N");
    const auto& b = r.longer_acc.at(p + "_abs_m_per_s2_per_N");
    const auto& f = r.acc.at("f_Hz");
    ASSERT_EQ(a.size(), b.size());
    double s = 0;
    int n = 0;
    for (std::size_t k = 0; k < a.size(); ++k)
      if (f[k] >= 50) {
        s += std::pow(20 * std::log10(a[k] / b[k]), 2);
        ++n;
      }
    EXPECT_LT(std::sqrt(s / n), 0.15) << p << ": rms level difference [dB], 50 Hz – 5 kHz";  // measured 0.03–0.08
    const auto pa = extremes(r.summary, p, "peaks"), pb = extremes(r.longer_summary, p, "peaks");
    ASSERT_EQ(pa.size(), pb.size()) << p;
    for (std::size_t i = 0; i < pa.size(); ++i) EXPECT_NEAR(pa[i], pb[i], 6) << p;  // one 4.9 Hz bin
  }
}

TEST(Seed000Irj, RailOnPadResonanceWithLightPadDamping) {
  // The chosen pad stiffness (70 MN/m) puts the rail-on-pad resonance at
  // 264–273 Hz; with the Table 1 pad damping it is overdamped (ζ ≈ 0.7), so
  // it is identified with a tenth of it (docs/validation.md "Seed 000").
  const fs::path dir = scratch("seed000_pad_");
  const auto a =
      run_cli({"hammer", kHammer, "-o", (dir / "out").string(), "-q", "--set", "track.pad.damping=\"6.75 kN s/m\"",
               "--set", "track.zone.0.pad.damping=\"4.5 kN s/m\"", "--set", "hammer.f_max=\"1.5 kHz\""},
              dir);
  ASSERT_EQ(a.code, 0) << a.err;
  const json s = json::parse(read_text(dir / "out" / "summary.json"));
  const double f2 = nearest(extremes(s, "midspan", "peaks"), 270);
  EXPECT_GE(f2, 260);
  EXPECT_LE(f2, 280);
  EXPECT_NEAR(f2, 273, 6);
}

TEST(Seed000Irj, DecayRateOfTheIrjTrack) {
  const fs::path dir = scratch("seed000_decay_");
  const auto a = run_cli({"hammer", kDecay, "-o", (dir / "out").string(), "-q"}, dir);
  ASSERT_EQ(a.code, 0) << a.err;
  const Columns d = read_columns(dir / "out" / "decay_rate.csv");
  const auto& fc = d.at("f_centre_Hz");
  const auto& dr = d.at("decay_rate_dB_per_m");
  ASSERT_EQ(dr.size(), 18u);  // 100 Hz … 5 kHz
  auto at = [&](double f) {
    std::size_t best = 0;
    for (std::size_t b = 0; b < fc.size(); ++b)
      if (std::abs(std::log(fc[b] / f)) < std::abs(std::log(fc[best] / f))) best = b;
    return dr[best];
  };
  // The trough near 900 Hz (seed: 900 Hz): 800 and 1000 Hz bands.
  EXPECT_NEAR(at(800), 3.82, 0.1);
  EXPECT_NEAR(at(1000), 3.84, 0.1);
  // The highest decay above 1 kHz is at 2 kHz (seed: near 3 kHz), beyond the
  // 1st pinned–pinned frequency.
  std::size_t top = 0;
  for (std::size_t b = 0; b < fc.size(); ++b)
    if (fc[b] > 1100 && (fc[top] <= 1100 || dr[b] > dr[top])) top = b;
  EXPECT_NEAR(fc[top], 1995, 10);
  EXPECT_NEAR(dr[top], 33.9, 0.5);
  EXPECT_NEAR(at(4000), 7.53, 0.2);  // no trough at 4 kHz (seed: trough near 4 kHz)
}

}  // namespace
