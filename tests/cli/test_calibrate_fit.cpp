// Evidence for `raildyn calibrate` (issue 24) on synthetic data made by
// raildyn's own model (commands/calibrate.hpp: calibration_model) on the
// infinite periodic track (tests/support/calibrate_synthetic.hpp; the coverage
// of the 2-σ intervals is tests/regression/test_calibrate_coverage.cpp, label
// long): identifiability (a correlated pair
// with a direct FRF alone, less correlated with a transfer FRF or the decay
// rate); robustness (starts a factor 5 off reach the same optimum); and a
// measurement with a resonance the model cannot make is reported as a
// systematic misfit, not as a precise fit.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "raildyn/commands/calibrate.hpp"
#include "raildyn/solver/decay_rate.hpp"

#include "../support/calibrate_synthetic.hpp"

namespace {

using namespace raildyn::testing::calibrate;

/// The largest |ρ| of a 4-parameter fit of 0.5 dB noisy data (seed 3), and its pair.
struct Worst {
  double rho = 0;
  int i = 0, j = 0;
};
Worst worst_correlation(const std::vector<Set>& sets) {
  LoadedCalibrateCase c = load("calibrate_ident_", 4, sets);
  synthesise(c, truth(4), 0.5, 3);
  const raildyn::CalibrateResult r = raildyn::compute_calibration(c, 2);
  Worst w;
  for (int i = 0; i < 4; ++i)
    for (int j = i + 1; j < 4; ++j)
      if (std::abs(r.fit.correlation(i, j)) > w.rho) w = {std::abs(r.fit.correlation(i, j)), i, j};
  return w;
}

// Identifiability: a direct receptance above a sleeper over 300 Hz … 2 kHz
// (a hammer test that misses the sleeper-on-ballast resonance) leaves two of
// pad/ballast stiffness/damping correlated (measured |ρ| = 0.78: pad stiffness
// and ballast damping, not the two dampings the issue expected — over
// 50 Hz … 2 kHz a direct receptance separates all four, |ρ| < 0.25); the
// decay rate separates them (0.35). docs/theory.md §12.4.
TEST(CalibrateIdentifiability, DecayRateLowersTheWorstCorrelation) {
  Set direct = kDirect, transfer = kTransfer;
  direct.band = transfer.band = "[\"300 Hz\", \"2 kHz\"]";
  const Worst alone = worst_correlation({direct});
  const Worst with_transfer = worst_correlation({direct, transfer});
  const Worst with_decay = worst_correlation({direct, kDecay});
  std::printf("max |rho|: direct %.3f (%s, %s), + transfer to mid-span %.3f, + decay rate %.3f\n", alone.rho,
              kTruth[static_cast<std::size_t>(alone.i)].key, kTruth[static_cast<std::size_t>(alone.j)].key,
              with_transfer.rho, with_decay.rho);
  EXPECT_GT(alone.rho, 0.7);
  EXPECT_LT(with_decay.rho, alone.rho - 0.3);
  // Measured, not asserted as a decrease: the transfer receptance to the
  // mid-span does not separate this pair (0.80; one to 3.5 bays away gave
  // 0.96 for another pair during development, kFarTransfer).
  EXPECT_TRUE(std::isfinite(with_transfer.rho));
}

// The warning and the hint: the correlated pair of the direct receptance over
// 300 Hz … 2 kHz is listed with correlation_limit = 0.7, with the advice to
// add the decay rate or a transfer FRF.
TEST(CalibrateIdentifiability, FlagsTheCorrelatedPairWithAHint) {
  Set direct = kDirect;
  direct.band = "[\"300 Hz\", \"2 kHz\"]";
  LoadedCalibrateCase c = load("calibrate_flag_", 4, {direct});
  synthesise(c, truth(4), 0.5, 3);
  c.calibrate.correlation_limit = 0.7;
  const raildyn::CalibrateResult r = raildyn::compute_calibration(c, 2);
  bool found = false;
  for (const auto& p : r.correlated) {
    found = true;
    EXPECT_NE(p.hint.find("transfer FRF"), std::string::npos) << p.hint;
    EXPECT_NE(p.hint.find("decay rate"), std::string::npos) << p.hint;
  }
  EXPECT_TRUE(found);
}

// Robustness: starts a factor 5 above and below the true values (inside the
// bounds) reach the same optimum as the start near the truth.
TEST(CalibrateRobustness, StartsFiveTimesOffReachTheSameOptimum) {
  LoadedCalibrateCase c = load("calibrate_robust_", 4, {kDirect, kTransfer});
  synthesise(c, truth(4), 0.5, 11);
  const raildyn::CalibrateResult near = raildyn::compute_calibration(c, 2);
  for (double factor : {5.0, 0.2}) {
    LoadedCalibrateCase off = c;
    for (std::size_t i = 0; i < 4; ++i) off.calibrate.parameters[i].start = kTruth[i].value * factor;
    const raildyn::CalibrateResult r = raildyn::compute_calibration(off, 2);
    for (std::size_t i = 0; i < 4; ++i)
      EXPECT_NEAR(std::log(r.parameters[i].value / near.parameters[i].value), 0.0, 1e-4)
          << kTruth[i].key << " from " << factor << " x truth";
    EXPECT_NEAR(r.fit.cost, near.fit.cost, 1e-8 * near.fit.cost);
  }
}

// A measured resonance outside the model's reach (a sharp 6 dB peak at
// 700 Hz that no pad or ballast value makes): the fit is poor and says so —
// the residuals of that data set are systematic (runs test) and a warning
// names it; the noise-only fit is not flagged.
TEST(CalibrateRobustness, AResonanceOutsideTheModelIsReportedAsSystematic) {
  LoadedCalibrateCase c = load("calibrate_misfit_", 2, {kDirect}, 80);
  synthesise(c, truth(2), 0.5, 5);
  const raildyn::CalibrateResult clean = raildyn::compute_calibration(c, 2);
  EXPECT_FALSE(clean.data[0].systematic) << clean.data[0].runs_z;
  raildyn::CalibrateData& d = c.calibrate.data[0];
  for (std::size_t k = 0; k < d.f.size(); ++k) {
    const double x = std::log(d.f[k] / 700) / 0.08;
    d.magnitude[k] *= std::pow(10.0, 6 * std::exp(-x * x) / 20);
  }
  const raildyn::CalibrateResult r = raildyn::compute_calibration(c, 2);
  EXPECT_TRUE(r.data[0].systematic) << r.data[0].runs_z;
  EXPECT_GT(r.data[0].rms_dB, clean.data[0].rms_dB);
  bool warned = false;
  for (const auto& w : r.warnings) warned = warned || w.find("systematic") != std::string::npos;
  EXPECT_TRUE(warned);
}

}  // namespace
