// Seed 003 §4, Tables 4 and 5: the sensitivity cases V1–V9 of the RATP
// crossing at 55 km/h, run as `raildyn study examples/seed003_v1_v9.toml`
// runs them (load_study: the same cases and overrides), two at a time; about
// 0.1 s of CPU per case. The accelerations are the rms of the 500 Hz low-pass
// ([postprocess] probe_lowpass) of the rail at the nose and of the sleeper,
// ballast mass and soil under it, as the seed's Table 5.
//
// Asserted: the differences to V1 that docs/validation.md reports as
// reproduced, each within the seed's own ±3 dB ("Seed 003 … V1–V9"), and the
// contact statements of §4 that raildyn reproduces. What raildyn does not
// reproduce (the attenuation rail → sleeper → ballast → soil, the remaining
// unloading with a corrected profile, contact loss with USP) is stated there
// and not asserted here.
#include <gtest/gtest.h>

#include <cmath>
#include <future>
#include <iostream>
#include <string>
#include <vector>

#include "../support/cases.hpp"
#include "raildyn/io/case_reader.hpp"
#include "raildyn/io/study_reader.hpp"

namespace raildyn {
namespace {

struct Levels {
  double rail, sleeper, ballast, soil;  // rms of the 500 Hz low-pass [m/s²]
};

double lowpass_rms(const RunSummary& s, const std::string& probe) {
  for (const ProbeSummary& p : s.probes)
    if (p.name == probe) return p.channels.at(0).lowpass.value().rms;
  ADD_FAILURE() << "no probe " << probe;
  return 0;
}

Levels levels(const RunSummary& s) {
  return {lowpass_rms(s, "nose"), lowpass_rms(s, "sleeper"), lowpass_rms(s, "ballast"), lowpass_rms(s, "soil")};
}

double db(double a, double b) { return 20 * std::log10(a / b); }

TEST(Seed003V1V9, TheMeasuresActWhereTheSeedSaysWithinItsThreeDecibels) {
  const StudySpec study = load_study(RAILDYN_SOURCE_DIR "/examples/seed003_v1_v9.toml");
  ASSERT_EQ(study.cases.size(), 9u);
  std::vector<RunSummary> runs(study.cases.size());
  for (std::size_t c = 0; c < study.cases.size(); c += 2) {
    auto second = std::async(std::launch::async, [&, c] {
      if (c + 1 < study.cases.size()) runs[c + 1] = run(study.cases[c + 1].loaded.spec, nullptr);
    });
    runs[c] = run(study.cases[c].loaded.spec, nullptr);
    second.get();
  }
  std::vector<Levels> l;
  for (std::size_t c = 0; c < runs.size(); ++c) {
    l.push_back(levels(runs[c]));
    std::cout << study.cases[c].label << ": rail " << l[c].rail << ", sleeper " << l[c].sleeper << ", ballast "
              << l[c].ballast << ", soil " << l[c].soil << " m/s^2; P_max/P_static " << runs[c].wheels[0].impact_factor
              << ", contact loss " << runs[c].wheels[0].contact_loss << " s\n";
  }
  const auto d_rail = [&](int c) { return db(l[c].rail, l[0].rail); };
  const auto d_soil = [&](int c) { return db(l[c].soil, l[0].soil); };
  // Seed Table 5 (dB vs V1): V2 rail −5.7, soil −3.4; V3 ≈ 0; V5 soil −4.2;
  // V6 rail −1.5, soil −3.6; V7 soil −6.8; V8/V9 rail −7.5, soil −9.7/−9.9.
  constexpr double kTol = 3.0;  // the TURNOUTS project's ±3 dB
  EXPECT_NEAR(d_rail(1), -5.7, kTol);
  EXPECT_NEAR(d_soil(1), -3.4, kTol);
  EXPECT_LT(std::abs(d_rail(2)), 1.0);  // track geometry correction: "almost no effect"
  EXPECT_LT(std::abs(d_soil(2)), 1.0);
  EXPECT_LT(std::abs(db(l[3].rail, l[1].rail)), 1.0);  // V4 brings nothing over V2
  EXPECT_NEAR(d_soil(4), -4.2, kTol);
  EXPECT_NEAR(d_rail(4), -0.5, kTol);
  EXPECT_NEAR(d_rail(5), -1.5, kTol);
  EXPECT_NEAR(d_soil(5), -3.6, kTol);
  EXPECT_NEAR(d_soil(6), -6.8, kTol);
  for (int c : {7, 8}) {
    SCOPED_TRACE(study.cases[static_cast<std::size_t>(c)].label);
    EXPECT_NEAR(d_rail(c), -7.5, kTol);
    EXPECT_NEAR(d_soil(c), -9.8, kTol);
  }
  // The order of the measures on the soil: BM+USP below each alone.
  EXPECT_LT(l[6].soil, l[4].soil);
  EXPECT_LT(l[6].soil, l[5].soil);
  // §4: V1 loses contact and reaches nearly 3 × the static load; the profile
  // correction (V2, V4) avoids the contact loss and reduces the maximum load.
  EXPECT_GT(runs[0].wheels[0].contact_loss, 0.0);
  EXPECT_GT(runs[0].wheels[0].impact_factor, 2.0);
  EXPECT_LT(runs[0].wheels[0].impact_factor, 3.5);
  for (int c : {1, 3}) {
    EXPECT_EQ(runs[static_cast<std::size_t>(c)].wheels[0].contact_loss, 0.0);
    EXPECT_LT(runs[static_cast<std::size_t>(c)].wheels[0].impact_factor, 0.85 * runs[0].wheels[0].impact_factor);
  }
  // V3: the track geometry correction alone does not prevent the contact loss.
  EXPECT_GT(runs[2].wheels[0].contact_loss, 0.0);
}

// Seed 003 §3, Fig. 6: the RATP metro crossing (55 km/h, 78.5 kN/axle, poor
// geometry) is far louder than the STIB tram crossing (15 km/h, 48 kN/axle):
// "a difference of 30 dB or more"; Tables 1 and 2 give 32–35 dB in the nose's
// peaks. raildyn on its ASSUMED geometries (examples/seed003_crossing_run.toml,
// one wheel of the RATP case; examples/seed003_stib.toml): 21.3 dB (positive
// peak), 17.8 dB (negative), 23.4 dB (rms, over runs of different length).
// Asserted: the order and at least 15 dB in each peak; the seed's 30 dB is
// not reached (docs/validation.md "Seed 003", the STIB case).
TEST(Seed003Sites, TheMetroCrossingIsFarLouderThanTheTramCrossing) {
  const auto nose = [](const std::string& example) {
    const LoadedCase c =
        load_case(std::string(RAILDYN_SOURCE_DIR) + "/examples/" + example, {"postprocess.probe_lowpass=\"500 Hz\""});
    const RunSummary s = run(c.spec, nullptr);
    for (const ProbeSummary& p : s.probes)
      if (p.name == "nose") return p.channels.at(0).lowpass.value();
    ADD_FAILURE() << "no nose probe in " << example;
    return ProbeChannelSummary::Filtered{};
  };
  const auto ratp = nose("seed003_crossing_run.toml");
  const auto stib = nose("seed003_stib.toml");
  std::cout << "RATP nose +" << ratp.max << " / " << ratp.min << " m/s^2, rms " << ratp.rms << "; STIB +" << stib.max
            << " / " << stib.min << ", rms " << stib.rms << "; difference " << db(ratp.max, stib.max) << " / "
            << db(ratp.min, stib.min) << " dB\n";
  EXPECT_GT(db(ratp.max, stib.max), 15.0);
  EXPECT_GT(db(ratp.min, stib.min), 15.0);
  EXPECT_GT(db(ratp.rms, stib.rms), 15.0);
}

// Seed 003 §3.3 (De Lijn): on a flange-bearing crossing "the large impact on
// the crossing nose is avoided, replaced by two smaller impacts, produced when
// the contact is transferred from the wheel tread to the flange tape and when
// tread contact is restored". examples/seed003_delijn.toml (geometry ASSUMED,
// examples/data/make_delijn_table.py): the floor's up-ramp spans table x =
// -0.8 ... -0.5 m, its down-ramp 0.7 ... 1.0 m. raildyn: 1.187 × static on the
// up-ramp, 1.110 × at the landing on the nose, the plateau within 2 % of
// static; the same wheel and speed over the gap (the STIB geometry, no floor):
// one impact of 1.290 × static.
TEST(Seed003Sites, TheFlangeBearingCrossingGivesTwoSmallerImpactsInsteadOfOne) {
  const LoadedCase c = load_case(RAILDYN_SOURCE_DIR "/examples/seed003_delijn.toml", {"output.every=1"});
  testing::MemoryRecorder rec;
  const RunSummary s = run(c.spec, &rec);
  const double ip = c.spec.crossing->position, st = s.wheels[0].static_force;
  const auto x = rec.column("x_w1.wing_m");
  std::vector<double> f(x.size(), 0.0);
  for (const char* r : {"F_w1.wing_N", "F_w1.nose_N", "F_w1.floor_N"}) {
    const auto col = rec.column(r);
    ASSERT_EQ(col.size(), x.size()) << r;
    for (std::size_t k = 0; k < f.size(); ++k) f[k] += col[k];
  }
  const auto peak = [&](double lo, double hi) {
    double m = 0;
    for (std::size_t k = 0; k < f.size(); ++k)
      if (x[k] - ip >= lo && x[k] - ip < hi) m = std::max(m, f[k]);
    return m / st;
  };
  const double entry = peak(-0.8, -0.3), plateau = peak(-0.3, 0.6), landing = peak(0.6, 1.1);
  std::cout << "flange bearing: entry " << entry << ", plateau " << plateau << ", landing " << landing << " x static\n";
  EXPECT_GT(entry, 1.1);
  EXPECT_GT(landing, 1.05);
  EXPECT_LT(plateau, 1.03);
  EXPECT_EQ(s.wheels[0].contact_loss, 0.0);
  // The same wheel, load and speed over the crossing with a gap.
  const LoadedCase gap = load_case(
      RAILDYN_SOURCE_DIR "/examples/seed003_stib.toml",
      {"vehicle.speed=\"20 km/h\"", "vehicle.body.0.mass=\"3320 kg\"", "crossing.wheel.hollow_depth=\"0 mm\""});
  const RunSummary g = run(gap.spec, nullptr);
  std::cout << "gap crossing: " << g.wheels[0].impact_factor << " x static\n";
  EXPECT_NEAR(g.wheels[0].static_force, st, 1e-6 * st);
  EXPECT_GT(g.wheels[0].impact_factor, entry);
  EXPECT_GT(g.wheels[0].impact_factor, landing);
}

}  // namespace
}  // namespace raildyn
