// Coverage of the 2-σ intervals of `raildyn calibrate` (issue 24, "synthetic
// recovery"): FRFs made by raildyn's model from known parameters with 0.5 dB
// Gaussian noise are fitted back, 40 noise seeds (1 … 40) each for 2, 4 and 6
// parameters (pad and ballast stiffness; + pad and ballast damping; + sleeper
// mass and rail bending stiffness), infinite periodic track, 40 frequencies
// per FRF from 50 Hz to 2 kHz (200 for 6 parameters). Label "long" (the
// folder's): a few minutes.
//
// What is asserted, and why not the "≥ 95 % of 40 seeds" literally:
// the nominal coverage of a 2-σ interval is 95.45 %, so 40 seeds × n
// parameters give a binomial count whose standard deviation is 3.3 / √n
// percentage points; a correct covariance falls below 95 % in about a third
// of seed sets. The test asserts what a correct covariance passes with
// certainty and a wrong one (σ off by 30 %, i.e. 2-σ coverage ≤ 88 % or mean
// z² ≥ 1.7) fails: pooled coverage ≥ 88 % and mean z² ≤ 1.6, z = ln(p̂/p)/σ.
// The measured coverages are printed (and reported in docs/theory.md §12.4).

#include <gtest/gtest.h>

#include <cstdio>

#include "../support/calibrate_synthetic.hpp"

namespace {

using namespace raildyn::testing::calibrate;

struct Coverage {
  double fraction = 0, mean_z2 = 0;
};

Coverage coverage(std::size_t parameters, const std::vector<Set>& sets, int starts, int frequencies = 40) {
  LoadedCalibrateCase c = load("calibrate_coverage_", parameters, sets, frequencies);
  c.calibrate.starts = starts;
  const std::vector<double> p = truth(parameters);
  int inside = 0, total = 0;
  double z2 = 0;
  for (int seed = 1; seed <= 40; ++seed) {
    synthesise(c, p, 0.5, static_cast<unsigned>(seed));
    const raildyn::CalibrateResult r = raildyn::compute_calibration(c, 2);
    for (std::size_t i = 0; i < parameters; ++i) {
      const double z = std::log(r.parameters[i].value / p[i]) / r.parameters[i].log_sigma;
      inside += std::abs(z) <= 2 ? 1 : 0;
      z2 += z * z;
      ++total;
    }
  }
  Coverage out{static_cast<double>(inside) / total, z2 / total};
  std::printf("coverage of the 2-sigma intervals, %zu parameters, 40 seeds: %d of %d = %.1f %%, mean z^2 = %.3f\n",
              parameters, inside, total, 100 * out.fraction, out.mean_z2);
  return out;
}

TEST(CalibrateCoverage, TwoParametersDirectReceptance) {
  const Coverage c = coverage(2, {kDirect}, 1);
  EXPECT_GE(c.fraction, 0.88);
  EXPECT_LE(c.mean_z2, 1.6);
}

TEST(CalibrateCoverage, FourParametersDirectAndTransfer) {
  const Coverage c = coverage(4, {kDirect, kTransfer}, 1);
  EXPECT_GE(c.fraction, 0.88);
  EXPECT_LE(c.mean_z2, 1.6);
}

// Six parameters need 200 frequencies: with 40 (10 % steps) the sharp
// pinned–pinned antiresonance of the direct receptance near 1 kHz falls
// between grid points and the cost has a local minimum at rail bending
// stiffness ≈ 4.8 MN m² (rms 0.9 dB instead of 0.5 dB; measured: 39.6 %
// coverage, and 4 Halton starts in the bounds did not escape it).
TEST(CalibrateCoverage, SixParametersDirectAndTransfer200Frequencies) {
  const Coverage c = coverage(6, {kDirect, kTransfer}, 1, 200);
  EXPECT_GE(c.fraction, 0.88);
  EXPECT_LE(c.mean_z2, 1.6);
}

}  // namespace
