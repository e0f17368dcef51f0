// Seed 002 targets (3) and (4) (Nielsen 2008 §7-8, Figs. 14 and 15): the
// influence of the vehicle model and of the track model on the contact force
// on the corrugated rail at 160 km/h. Runs the cases of the shipped studies
//     examples/seed002_vehicle_models.toml   (D, A, B, C on track B)
//     examples/seed002_track_models.toml     (pad B/A x ballast B/A, vehicle D)
// read by load_study (as `raildyn study` reads them), 4 cases each, about
// 0.5 s of CPU per case, two at a time, and compares band powers of the
// Welch PSD of the contact force (5 Hz bins, as in cases/NNN/psd.csv) and P_max.

#include <gtest/gtest.h>

#include <cmath>
#include <future>
#include <string>
#include <vector>

#include "raildyn/io/study_reader.hpp"
#include "seed002.hpp"

namespace {

using namespace raildyn::seed002;

/// Runs every case of the study examples/<name> (load_study: the same cases,
/// overrides and validation as `raildyn study`) with raildyn::run, two at a
/// time; returns the run summaries in case order.
std::vector<raildyn::RunSummary> run_study(const std::string& name) {
  const raildyn::StudySpec study = raildyn::load_study((kExamples / name).string());
  std::vector<raildyn::RunSummary> out(study.cases.size());
  for (std::size_t c = 0; c < study.cases.size(); c += 2) {
    auto second = std::async(std::launch::async, [&, c] {
      if (c + 1 < study.cases.size())
        out[c + 1] = raildyn::run(raildyn::load_case(study.base_file, study.cases[c + 1].overrides).spec, nullptr);
    });
    out[c] = raildyn::run(raildyn::load_case(study.base_file, study.cases[c].overrides).spec, nullptr);
    second.get();
  }
  return out;
}

struct Bands {
  double low, mid, high;  // 20-500, 500-1000, 1000-2000 Hz [N²]
};
Bands bands(const raildyn::analysis::Psd& p) {
  return {band_power(p, 20, 500), band_power(p, 500, 1000), band_power(p, 1000, 2000)};
}

TEST(Seed002VehicleModels, RigidWheelGivesTheHighestForcesAbove1kHz) {
  // Paper (§7, Fig. 14): "All four vehicle models lead to similar results ...
  // Vehicle model A generates the highest contact forces at frequencies above
  // 1000 Hz" (its dynamic stiffness Mw ω² grows without bound; B, C and D are
  // limited by the contact spring kw). raildyn, power of w1's force in
  // 1-2 kHz: A 77.5 dB re 1 N², D 76.3, C 74.7, B 74.5. Asserted: A above each
  // of B, C, D by ≥ 0.5 dB in 1-2 kHz; below 1 kHz all four within 3 dB of B
  // ("similar"); P_max of A ≥ P_max of B and C.
  const auto runs = run_study("seed002_vehicle_models.toml");
  ASSERT_EQ(runs.size(), 4u);  // 0 = D (base), 1 = A, 2 = B, 3 = C
  const char* names[4] = {"D", "A", "B", "C"};
  Bands b[4];
  double pmax[4];
  for (int c = 0; c < 4; ++c) {
    b[c] = bands(psd_of(runs[c], 0));
    pmax[c] = runs[c].wheels[0].max_force;
    std::cout << names[c] << ": 20-500 Hz " << db(b[c].low) << " dB, 500-1000 Hz " << db(b[c].mid) << " dB, 1-2 kHz "
              << db(b[c].high) << " dB re 1 N^2; P_max " << pmax[c] / 1e3 << " kN\n";
  }
  for (int c : {0, 2, 3}) {
    SCOPED_TRACE(names[c]);
    EXPECT_GE(db(b[1].high / b[c].high), 0.5);
  }
  for (int c : {0, 1, 3}) {
    SCOPED_TRACE(names[c]);
    EXPECT_LE(std::abs(db(b[c].low / b[2].low)), 3.0);
    EXPECT_LE(std::abs(db(b[c].mid / b[2].mid)), 3.0);
  }
  EXPECT_GE(pmax[1], pmax[2]);
  EXPECT_GE(pmax[1], pmax[3]);
}

TEST(Seed002TrackModels, AAndBGiveNearlyTheSameContactForce) {
  // Paper (§8, Fig. 15): "the choice of track model has a negligible effect on
  // calculated contact forces". raildyn (vehicle D, w1): track A vs B band
  // powers -1.0 / -1.1 / -1.6 dB in 20-500 / 500-1000 / 1000-2000 Hz, P_max
  // 107.3 vs 114.4 kN (-6 %). Asserted: within 2 dB in each band and 8 % in
  // P_max for both wheels. Which element matters: the pad. Pad B with
  // ballast A stays within 0.3 dB of track B above 500 Hz, pad A with ballast
  // B within 0.3 dB of track A (asserted).
  const auto runs = run_study("seed002_track_models.toml");
  ASSERT_EQ(runs.size(), 4u);  // 0 = pad B/ballast B (track B), 1 = B/A, 2 = A/B, 3 = A/A (track A)
  for (std::size_t j = 0; j < 2; ++j) {
    const std::string w = j == 0 ? "w1" : "w2";
    SCOPED_TRACE(w);
    Bands b[4];
    for (int c = 0; c < 4; ++c) b[c] = bands(psd_of(runs[c], j));
    const double pa = runs[3].wheels[j].max_force, pb = runs[0].wheels[j].max_force;
    std::cout << w << ": A - B = " << db(b[3].low / b[0].low) << " / " << db(b[3].mid / b[0].mid) << " / "
              << db(b[3].high / b[0].high) << " dB; P_max A " << pa / 1e3 << " kN, B " << pb / 1e3 << " kN\n";
    EXPECT_LE(std::abs(db(b[3].low / b[0].low)), 2.0);
    EXPECT_LE(std::abs(db(b[3].mid / b[0].mid)), 2.0);
    EXPECT_LE(std::abs(db(b[3].high / b[0].high)), 2.0);
    EXPECT_NEAR(pa / pb, 1.0, 0.08);
    EXPECT_LE(std::abs(db(b[1].mid / b[0].mid)), 0.3);
    EXPECT_LE(std::abs(db(b[1].high / b[0].high)), 0.3);
    EXPECT_LE(std::abs(db(b[2].mid / b[3].mid)), 0.3);
    EXPECT_LE(std::abs(db(b[2].high / b[3].high)), 0.3);
  }
}

}  // namespace
