// Track FRFs of the finite FE track (solver/frequency_response.hpp): several
// excitation/response points per factorisation, reciprocity, the static limit,
// thread-count independence (bit for bit), frequency grids and the bending
// wavelength used for the mesh check.
#include <gtest/gtest.h>

#include "raildyn/core/error.hpp"

#include <Eigen/SparseCholesky>
#include <cmath>
#include <cstring>
#include <numbers>

#include "../support/diff_track.hpp"
#include "raildyn/solver/frequency_response.hpp"

namespace raildyn {
namespace {

using Complex = std::complex<double>;
using testing::diff_track_a;

double rel(Complex a, Complex b) { return std::abs(a - b) / std::abs(b); }

/// Static rail deflection at x_r per unit force at x_f from K alone (Cholesky).
double static_receptance(const Track& t, double x_f, double x_r) {
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> k(t.stiffness());
  const RailInterpolation f = t.rail_at(x_f), r = t.rail_at(x_r);
  Eigen::VectorXd load = Eigen::VectorXd::Zero(t.dofs());
  for (int i = 0; i < 4; ++i)
    if (f.dofs[i] >= 0) load[f.dofs[i]] += f.w[i];
  return t.rail_value(k.solve(load), r) + t.bubble(r, f);
}

/// A 30-bay seed-002 track with a few points that are not nodes (to exercise
/// the interpolation and the bubble term), two of them in one element.
Track test_track() { return Track(diff_track_a(30, 6)); }
const std::vector<double> kPoints = {9.75 + 0.02, 9.75 + 0.05, 10.0, 10.4, 13.3};
const std::vector<double> kFreq = {0, 5, 55, 107, 300, 944, 1500, 2700};

TEST(TrackReceptances, TransferReceptancesAreReciprocal) {
  const Track t = test_track();
  const auto a = track_receptances(t, kPoints, kPoints, kFreq);
  ASSERT_EQ(a.size(), kFreq.size());
  for (std::size_t k = 0; k < kFreq.size(); ++k) {
    ASSERT_EQ(a[k].rows(), 5);
    ASSERT_EQ(a[k].cols(), 5);
    for (int i = 0; i < 5; ++i)
      for (int j = 0; j < i; ++j)
        EXPECT_LT(rel(a[k](i, j), a[k](j, i)), 1e-9) << "f = " << kFreq[k] << " Hz, points " << i << ", " << j;
  }
  // The two points inside one element have a nonzero bubble term: reciprocity
  // holds with it (and the static values are those of the Cholesky solve).
  EXPECT_NE(t.bubble(t.rail_at(kPoints[0]), t.rail_at(kPoints[1])), 0.0);
}

TEST(TrackReceptances, EqualsTheSinglePointReceptance) {
  const Track t = test_track();
  const auto a = track_receptances(t, kPoints, kPoints, kFreq, 2);
  for (int i : {0, 2, 4})
    for (int j : {1, 3, 4}) {
      const auto single = track_receptance(t, kPoints[i], kPoints[j], kFreq);
      for (std::size_t k = 0; k < kFreq.size(); ++k) EXPECT_LT(rel(a[k](i, j), single[k]), 1e-12);
    }
}

TEST(TrackReceptances, StaticLimitIsTheStaticDeflection) {
  const Track t = test_track();
  const auto a = track_receptances(t, kPoints, kPoints, {0.0, 1e-3});
  for (int i = 0; i < 5; ++i)
    for (int j = 0; j < 5; ++j) {
      const double st = static_receptance(t, kPoints[i], kPoints[j]);
      EXPECT_NEAR(a[0](i, j).real(), st, 1e-10 * std::abs(st));
      EXPECT_EQ(a[0](i, j).imag(), 0.0);                        // K is real
      EXPECT_NEAR(a[1](i, j).real(), st, 1e-6 * std::abs(st));  // continuous at f -> 0
      if (i == j) {
        EXPECT_GT(st, 0.0);                 // downward force, downward deflection
        EXPECT_LT(a[1](i, j).imag(), 0.0);  // damping: the displacement lags the force
      }
    }
  // Beyond about 3/4 of the wavelength of the static deflection line the rail
  // lifts (beam on elastic supports): 9.77 m -> 13.3 m is negative.
  EXPECT_LT(a[0](0, 4).real(), 0.0);
}

TEST(TrackReceptances, ThreadCountDoesNotChangeASingleBit) {
  const Track t(diff_track_a(40, 6));
  std::vector<double> f;
  for (int i = 0; i < 203; ++i) f.push_back(7.3 * i);
  const auto one = track_receptances(t, kPoints, {kPoints[1], kPoints[3]}, f, 1);
  for (int threads : {2, 3, 8}) {
    const auto many = track_receptances(t, kPoints, {kPoints[1], kPoints[3]}, f, threads);
    ASSERT_EQ(many.size(), one.size());
    for (std::size_t k = 0; k < f.size(); ++k) {
      ASSERT_EQ(many[k].size(), one[k].size());
      EXPECT_EQ(std::memcmp(many[k].data(), one[k].data(), sizeof(Complex) * one[k].size()), 0)
          << threads << " threads, f = " << f[k] << " Hz";
    }
  }
}

TEST(TrackReceptances, RejectsBadArguments) {
  const Track t = test_track();
  EXPECT_THROW(track_receptances(t, {1.0}, {1.0}, {10.0}, 0), raildyn::InputError);
  EXPECT_THROW(track_receptances(t, {1.0}, {1.0}, {-1.0}), raildyn::InputError);
  EXPECT_THROW(track_receptances(t, {1.0}, {1.0}, {std::nan("")}), raildyn::InputError);
  EXPECT_THROW(track_receptances(t, {-0.1}, {1.0}, {10.0}), std::out_of_range);
  EXPECT_THROW(track_receptances(t, {1.0}, {30 * 0.65 + 0.01}, {10.0}), std::out_of_range);
  EXPECT_TRUE(track_receptances(t, {1.0}, {1.0}, {}).empty());
}

TEST(FrequencyGrid, LogarithmicGridHasConstantRatioAndExactEnds) {
  const auto f = frequencies(FrequencyGrid{10, 5000, 301, true});
  ASSERT_EQ(f.size(), 301u);
  EXPECT_EQ(f.front(), 10.0);
  EXPECT_EQ(f.back(), 5000.0);
  const double ratio = std::pow(500.0, 1.0 / 300);
  for (std::size_t i = 1; i < f.size(); ++i) EXPECT_NEAR(f[i] / f[i - 1], ratio, 1e-12);
  EXPECT_NEAR(f[150], std::sqrt(10.0 * 5000.0), 1e-9);  // geometric mean in the middle
}

TEST(FrequencyGrid, LinearGridHasConstantStepAndMayStartAtZero) {
  const auto f = frequencies(FrequencyGrid{0, 3000, 7, false});
  ASSERT_EQ(f.size(), 7u);
  for (std::size_t i = 0; i < f.size(); ++i) EXPECT_NEAR(f[i], 500.0 * i, 1e-12);
  EXPECT_EQ(f.back(), 3000.0);
  EXPECT_EQ(frequencies(FrequencyGrid{2, 4, 2, false}), (std::vector<double>{2, 4}));
}

TEST(FrequencyGrid, RejectsInvalidGrids) {
  EXPECT_THROW(frequencies(FrequencyGrid{10, 100, 1, true}), raildyn::InputError);
  EXPECT_THROW(frequencies(FrequencyGrid{100, 100, 10, true}), raildyn::InputError);
  EXPECT_THROW(frequencies(FrequencyGrid{200, 100, 10, false}), raildyn::InputError);
  EXPECT_THROW(frequencies(FrequencyGrid{0, 100, 10, true}), raildyn::InputError);
  EXPECT_THROW(frequencies(FrequencyGrid{-1, 100, 10, false}), raildyn::InputError);
}

TEST(RailBendingWavelength, EulerMatchesTheClosedFormAndTimoshenkoIsShorter) {
  TrackSpec euler = diff_track_a(10, 6, RailModel::euler_bernoulli);
  euler.section.rotary_inertia = 0;
  const TrackSpec tim = diff_track_a(10, 6, RailModel::timoshenko);
  for (double f : {50.0, 500.0, 3000.0}) {
    const double w = 2 * std::numbers::pi * f;
    const double k = std::pow(60.0 * w * w / 6.4e6, 0.25);  // free Euler beam: EI k^4 = m w^2
    EXPECT_NEAR(rail_bending_wavelength(euler, f), 2 * std::numbers::pi / k, 1e-12 * 2 * std::numbers::pi / k);
    EXPECT_LT(rail_bending_wavelength(tim, f), rail_bending_wavelength(euler, f));
  }
  // Timoshenko, 3 kHz, seed-002 rail: 0.58 m (shear and rotary inertia shorten it by 15 %).
  EXPECT_NEAR(rail_bending_wavelength(tim, 3000), 0.580, 0.005);
}

}  // namespace
}  // namespace raildyn
