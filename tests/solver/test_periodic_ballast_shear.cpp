// The infinite periodic track with Zhai's ballast shear coupling (seed 001):
// the shear element between neighbouring ballast masses couples a cell to the
// next one, so the ballast mass is a boundary DOF of the Floquet cell
// (docs/theory.md §7.1). A long finite track converges to the infinite one in
// receptance, decay rate and the moving-irregularity forces (`freq`).
#include <gtest/gtest.h>

#include <cmath>

#include "../support/seed001_track.hpp"
#include "../support/seed001_vehicle.hpp"
#include "raildyn/contact/hertz.hpp"
#include "raildyn/solver/decay_rate.hpp"
#include "raildyn/solver/frequency_response.hpp"
#include "raildyn/solver/moving_irregularity.hpp"
#include "raildyn/solver/periodic_track.hpp"

namespace raildyn {
namespace {

using Complex = std::complex<double>;
using testing::seed001_track;

constexpr double kBay = 0.6;  // seed-001 sleeper spacing [m]

double rel(Complex a, Complex b) { return std::abs(a - b) / std::abs(b); }

/// One-third-octave bands k_lo … k_hi (k = 0: 1 kHz), base 10.
std::vector<FrequencyBand> third_octaves(int k_lo, int k_hi) {
  std::vector<FrequencyBand> b;
  for (int k = k_lo; k <= k_hi; ++k) {
    const double fm = 1000 * std::pow(10.0, k / 10.0);
    b.push_back({fm * std::pow(10.0, -0.05), fm * std::pow(10.0, 0.05)});
  }
  return b;
}

TrackSpec without_shear(TrackSpec t) {
  for (SupportSpec& s : t.supports) s.ballast_shear = {};
  return t;
}

TEST(PeriodicBallastShear, LongFiniteTrackConvergesToTheInfiniteTrack) {
  // examples/seed001_track_receptance.toml's track. Before the ballast mass
  // was a boundary DOF, the infinite track dropped the shear coupling and
  // differed from the 103-bay finite track by 3–7 % at 20–100 Hz.
  const std::vector<double> f = {0, 20, 35, 50, 70, 100, 150, 250, 500, 1000, 2000};
  const PropagationConstants mu = PeriodicTrack(periodic_cell(seed001_track(10))).propagation_constants(f);
  ASSERT_EQ(mu.mu.size(), f.size());
  for (const auto& m : mu.mu) ASSERT_EQ(m.size(), 3u);  // rail: two wave types; the coupled ballast masses: one
  for (double offset : {0.0, kBay / 2}) {               // at mid-span, above a sleeper
    std::vector<double> previous(f.size(), 1.0);
    for (int bays : {50, 100, 200, 400}) {
      const TrackSpec spec = seed001_track(bays);
      const double x = bays / 2 * kBay + offset;
      const auto finite = track_receptance(Track(spec), x, x, f);
      const auto infinite = infinite_track_receptance(spec, x, x, f);
      for (std::size_t i = 0; i < f.size(); ++i) {
        const double d = rel(finite[i], infinite[i]);
        EXPECT_LT(d, 5 * std::exp(-bays * mu.mu[i][0].real()) + 1e-10)
            << bays << " bays, offset " << offset << ", " << f[i] << " Hz";
        EXPECT_LT(d, std::max(previous[i], 1e-10)) << bays << " bays, " << f[i] << " Hz";
        if (bays >= 100 && f[i] >= 20 && f[i] <= 100) {
          EXPECT_LT(d, 1e-3) << bays << " bays, " << f[i] << " Hz";
        }
        previous[i] = d;
      }
    }
  }
  // The shear coupling matters there: without it the infinite track is off by
  // more than 1 % (so the agreement above is not an accident).
  const TrackSpec spec = seed001_track(200);
  const double x = 100 * kBay;
  const auto finite = track_receptance(Track(spec), x, x, {50.0});
  const auto no_shear = infinite_track_receptance(without_shear(spec), x, x, {50.0});
  EXPECT_GT(rel(no_shear[0], finite[0]), 0.01);
}

TEST(PeriodicBallastShear, MultipliersComeInThreePairsAndTheBoundaryStiffnessIsSymmetric) {
  const PeriodicTrack t(periodic_cell(seed001_track(10)));
  for (double f = 0; f <= 3000; f += 97) {
    const FloquetWaves w = t.waves(f);
    ASSERT_EQ(w.lambda.size(), 6u);
    for (int k = 0; k < 3; ++k) {
      EXPECT_LT(std::abs(w.lambda[k] * w.lambda[k + 3] - 1.0), 1e-8) << f << " Hz, wave " << k;
      EXPECT_LE(std::abs(w.lambda[k]), 1 + 1e-12) << f << " Hz, wave " << k;
    }
    ASSERT_EQ(w.right_stiffness.rows(), 3);
    ASSERT_EQ(w.left_stiffness.cols(), 3);
    for (const Eigen::MatrixXcd* z : {&w.right_stiffness, &w.left_stiffness})
      EXPECT_LT((*z - z->transpose()).norm(), 1e-8 * z->norm()) << f << " Hz";
  }
}

TEST(PeriodicBallastShear, ResultDoesNotDependOnTheLengthOfTheFiniteRegion) {
  const PeriodicTrack t(periodic_cell(seed001_track(10)));
  const std::vector<double> f = {0, 40, 90, 310, 1200};
  for (double x : {0.0, 0.1, 0.3}) {
    const Eigen::MatrixXcd small = t.receptances(x, {x}, f), large = t.receptances(x, {x, x + 15.0, x - 1.3}, f);
    for (Eigen::Index i = 0; i < small.rows(); ++i) EXPECT_LT(rel(large(i, 0), small(i, 0)), 1e-9) << f[i] << " Hz";
  }
}

TEST(PeriodicBallastShear, DecayRateOfAFiniteLongTrackMatchesTheInfiniteTrack) {
  const TrackSpec spec = seed001_track(200);
  const auto d = en15461_distances(kBay);
  const auto bands = third_octaves(-13, 2);  // 50 Hz … 1.6 kHz
  const DecayRate fin = track_decay_rate(Track(spec), 66 * kBay, d, bands, 10, 2);
  const DecayRate inf = infinite_track_decay_rate(PeriodicTrack(periodic_cell(spec)), 0.5 * kBay, d, bands, 10);
  const DecayRate no_shear =
      infinite_track_decay_rate(PeriodicTrack(periodic_cell(without_shear(spec))), 0.5 * kBay, d, bands, 10);
  ASSERT_EQ(fin.rate.size(), bands.size());
  double largest_shear_effect = 0;
  for (std::size_t b = 0; b < bands.size(); ++b) {
    EXPECT_NEAR(fin.rate[b], inf.rate[b], 0.02) << "band " << b;
    largest_shear_effect = std::max(largest_shear_effect, std::abs(no_shear.rate[b] - fin.rate[b]));
  }
  EXPECT_GT(largest_shear_effect, 0.1);  // [dB/m]: the comparison can tell
}

TEST(PeriodicBallastShear, MovingIrregularityOnAFiniteLongTrackMatchesTheInfiniteTrack) {
  // `freq` with rail = "finite" (200 bays) and "infinite": the seed-001 bogie's
  // two wheels, 2.4 m apart, around the middle of the track.
  MovingIrregularitySpec s;
  s.x = {60.0, 57.6};
  s.speed = 100 / 3.6;
  const double kh = hertz_linear_stiffness(zhai_hertz_coefficient(0.43), 1350 * 9.81 + 38500 * 9.81 / 4);
  s.hertz_stiffness = {kh, kh};
  const WheelReceptance wheel = [](double w) { return rigid_wheel_receptance({1350, 1350}, w); };
  const std::vector<double> f = {10, 25, 50, 80, 120, 300, 700};
  s.rail = RailRepresentation::finite;
  const MovingIrregularityResult fin = moving_irregularity(seed001_track(200), s, wheel, f, 2);
  s.rail = RailRepresentation::infinite;
  const MovingIrregularityResult inf = moving_irregularity(seed001_track(200), s, wheel, f, 2);
  ASSERT_EQ(fin.force.size(), f.size());
  for (std::size_t k = 0; k < f.size(); ++k)
    for (int j = 0; j < 2; ++j) {
      EXPECT_LT(rel(fin.force[k][j], inf.force[k][j]), 1e-4) << f[k] << " Hz, wheel " << j;
      EXPECT_LT(rel(fin.rail[k](j, j), inf.rail[k](j, j)), 1e-4) << f[k] << " Hz, wheel " << j;
    }
}

}  // namespace
}  // namespace raildyn
