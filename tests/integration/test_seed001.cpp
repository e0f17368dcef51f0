// Seed 001 (Tao & Zhang 2022 §3.1): Zhai half car over a 0.1 mm × 40 mm
// singular defect at 100 km/h, run from examples/seed001_singular_defect.toml
// shortened around the defect. Each check states the paper's value; where
// raildyn disagrees the assertion is a tight regression on raildyn's
// physically justified value (no parameter tuned), and docs/validation.md
// "Seed 001" explains the difference.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "../support/cases.hpp"
#include "raildyn/io/case_reader.hpp"

namespace raildyn {
namespace {

using testing::MemoryRecorder;

constexpr double kSpeed = 100 / 3.6;                // [m/s]
constexpr double kOnset = (45.48 - 45.0) / kSpeed;  // wheel 1 reaches the dip [s]

CaseSpec seed001(const std::string& dt = "1e-4 s") {
  const std::string path = std::string(RAILDYN_SOURCE_DIR) + "/examples/seed001_singular_defect.toml";
  return load_case(path, {"vehicle.position=\"45 m\"", "solver.distance=\"1.2 m\"", "postprocess.skip=\"0.2 m\"",
                          "solver.time_step=\"" + dt + "\""})
      .spec;
}

struct Impact {
  RunSummary sum;
  std::vector<double> t, f;
};

Impact run_seed001(const std::string& dt = "1e-4 s") {
  MemoryRecorder rec;
  Impact r;
  r.sum = run(seed001(dt), &rec);
  r.t = rec.column("t_s");
  r.f = rec.column("F_w1_N");
  return r;
}

/// Last time after which |F − P0| ≤ tol·P0 for good, relative to the onset [s].
double settles_after(const Impact& r, double tol) {
  const double p0 = r.sum.wheels[0].static_force;
  double last = 0;
  for (std::size_t k = 0; k < r.f.size(); ++k)
    if (std::abs(r.f[k] - p0) > tol * p0) last = r.t[k];
  return last - kOnset;
}

TEST(Seed001, ModelSizeAndZhaiContactConstant) {
  const Impact r = run_seed001();
  EXPECT_EQ(r.sum.vehicle_dofs, 10);
  EXPECT_EQ(r.sum.wheels.size(), 4u);
  EXPECT_NEAR(r.sum.hertz_coefficient, std::pow(4.57e-8 * std::pow(0.43, -0.149), -1.5), 1.0);
}

TEST(Seed001, QuasiStaticWheelLoadIsTheStaticShareOfTheWeight) {
  // Paper: P_sta = 110 kN. raildyn: gravity on every mass, so by statics
  // (Mc/4 + Mt/2 + Mw) g = 122.28 kN; the paper's 110 kN matches the sprung
  // weight alone, (Mc/4 + Mt/2) g = 109.0 kN (see docs/validation.md).
  const Impact r = run_seed001();
  const double statics = (38500.0 / 4 + 2980.0 / 2 + 1350.0) * kGravity;
  for (const WheelSummary& w : r.sum.wheels) EXPECT_NEAR(w.static_force, statics, 1e-6 * statics);
  EXPECT_NEAR((38500.0 / 4 + 2980.0 / 2) * kGravity, 110e3, 0.01 * 110e3);
  // Before the defect the force stays quasi-static (within 2 % of P_sta: the
  // sleeper-passing ripple at 0.7 m spacing is ≈ ±1.2 %).
  for (std::size_t k = 0; k < r.t.size() && r.t[k] < kOnset; ++k) EXPECT_NEAR(r.f[k], statics, 0.02 * statics);
}

TEST(Seed001, MaximumImpactForceRegression) {
  // Paper: P_max = 227 kN, impact factor ≈ 2.0. raildyn (same parameters):
  // 161.4 kN, 1.320 with the 0.7 m sleeper spacing of the example (0.6 m:
  // 168.3 kN, 1.376) — a regression with 1 % tolerance; the difference is
  // discussed in docs/validation.md.
  const Impact r = run_seed001();
  const WheelSummary& w = r.sum.wheels[0];
  EXPECT_NEAR(w.max_force, 161.41e3, 0.01 * 161.41e3);
  EXPECT_NEAR(w.impact_factor, 1.320, 0.01 * 1.320);
  EXPECT_EQ(w.contact_loss, 0.0);
  // The other wheels do not reach the defect in this run; wheel 2, 2.4 m
  // behind, still feels wheel 1's impact through the rail (bending waves at
  // ≈ 1 kHz travel the 2.4 m in ≈ 1 ms): +12.2 % (regression); wheels 3 and 4
  // in the other bogie 18 m behind: < 2 %.
  EXPECT_NEAR(r.sum.wheels[1].impact_factor, 1.122, 0.01);
  for (int j = 2; j < 4; ++j) EXPECT_LT(r.sum.wheels[j].impact_factor, 1.02);
}

TEST(Seed001, ForcedVibrationStageMatchesThePaper) {
  // Paper: valley at 0.4 ms, peak at 0.9 ms, forced vibration 0–1.5 ms after
  // the onset (the dip lasts L/v = 1.44 ms). raildyn: valley 0.42 ms, peak
  // 1.12 ms (0.22 ms later than the paper: regression), forced stage 1.48 ms.
  const Impact r = run_seed001();
  const auto imax = std::max_element(r.f.begin(), r.f.end()) - r.f.begin();
  const auto imin = std::min_element(r.f.begin(), r.f.end()) - r.f.begin();
  EXPECT_NEAR(r.t[imin] - kOnset, 0.4e-3, 0.15e-3);   // paper 0.4 ms
  EXPECT_NEAR(r.t[imax] - kOnset, 1.12e-3, 0.11e-3);  // regression; paper 0.9 ms
  const auto& ind = r.sum.postprocess.at(0).indicators;
  ASSERT_TRUE(ind.has_value());
  ASSERT_TRUE(std::isfinite(ind->t_forced_end));
  EXPECT_NEAR(ind->t_forced_end - kOnset, 1.5e-3, 0.1e-3);  // paper 1.5 ms
}

TEST(Seed001, FreeVibrationDecaysFasterThanInThePaper) {
  // Paper: free vibration until ≈ 15 ms after the onset. raildyn: the force
  // stays within 5 % of P_sta after 5.2 ms and within 2 % after ≈ 9.4 ms with
  // the example's 0.7 m spacing (0.6 m: 1.8 and 5.9 ms) — regression;
  // explanation in docs/validation.md.
  const Impact r = run_seed001();
  EXPECT_NEAR(settles_after(r, 0.05), 5.2e-3, 0.5e-3);
  EXPECT_NEAR(settles_after(r, 0.02), 9.4e-3, 0.8e-3);
  EXPECT_LT(settles_after(r, 0.02), 15e-3);
}

TEST(Seed001, PaperTimeStepIsConverged) {
  // dt = 1e-4 s (paper) vs 2e-5 s: P_max differs by < 0.5 %.
  const double coarse = run_seed001("1e-4 s").sum.wheels[0].max_force;
  const double fine = run_seed001("2e-5 s").sum.wheels[0].max_force;
  EXPECT_NEAR(coarse, fine, 0.005 * fine);
}

}  // namespace
}  // namespace raildyn
