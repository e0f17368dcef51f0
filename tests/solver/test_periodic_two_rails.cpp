// The infinite periodic track on two rails (docs/theory.md §7.1, §1.12): the
// cell boundaries carry (w, θ) of both rails, four Floquet waves each way.
// Checks: the symmetric and antisymmetric one-rail problems superpose to it
// on rigid sleepers; a long finite two-rail track converges to it on beam
// sleepers with distributed ballast and with different pads under the right
// rail; reciprocity between the rails.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <cstdio>
#include <vector>

#include "../support/diff_track.hpp"
#include "raildyn/core/error.hpp"
#include "raildyn/solver/frequency_response.hpp"
#include "raildyn/solver/periodic_track.hpp"

namespace raildyn {
namespace {

using Complex = std::complex<double>;

constexpr double kBay = 0.65;   // seed-002 sleeper spacing [m]
constexpr double kSeat = 1.5;   // rail seat spacing s [m]
constexpr double kRoll = 95.0;  // rigid sleeper roll inertia J [kg m²]

double rel(Complex a, Complex b) { return std::abs(a - b) / std::abs(b); }

TrackSpec two_rails_of(TrackSpec one) { return raildyn::testing::two_rails_of(one, kRoll, kSeat); }

/// A concrete beam sleeper (2.6 m, 10 elements) on distributed ballast.
TrackSpec beam_sleeper_track(int bays) {
  return testing::on_concrete_beam_sleepers(two_rails_of(testing::diff_track_a(bays)));
}

const std::vector<double> kFrequencies = {40, 120, 300, 520, 800, 945, 1300, 2000, 2900};

TEST(PeriodicTwoRails, RigidSleepersAreTheSymmetricAndAntisymmetricOneRailProblems) {
  // α_LL + α_LR: both rails loaded alike, the sleeper bounces: one rail on half
  // the sleeper. α_LL − α_LR: loaded in opposition, the sleeper rolls: one rail
  // on the mass 2J/s² under its seat (docs/theory.md §1.12).
  const TrackSpec one = testing::diff_track_a(10);
  TrackSpec anti = one;
  for (SupportSpec& s : anti.supports) s.sleeper_mass = 2 * kRoll / (kSeat * kSeat);
  const PeriodicTrack sym(periodic_cell(one)), asym(periodic_cell(anti)), two(periodic_cell(two_rails_of(one)));
  EXPECT_EQ(two.rails(), 2);
  const std::vector<double> xr = {0.0, 0.5 * kBay, 0.2, 2 * kBay + 0.1};
  for (double xf : {0.0, 0.5 * kBay, 0.1}) {
    std::vector<RailPosition> left, right;
    for (double x : xr) {
      left.push_back({x, 0});
      right.push_back({x, 1});
    }
    const Eigen::MatrixXcd ll = two.receptances({xf, 0}, left, kFrequencies);
    const Eigen::MatrixXcd lr = two.receptances({xf, 0}, right, kFrequencies);
    const Eigen::MatrixXcd rr = two.receptances({xf, 1}, right, kFrequencies);
    const Eigen::MatrixXcd s = sym.receptances(xf, xr, kFrequencies), a = asym.receptances(xf, xr, kFrequencies);
    for (Eigen::Index i = 0; i < s.rows(); ++i)
      for (Eigen::Index j = 0; j < s.cols(); ++j) {
        EXPECT_LT(rel(ll(i, j) + lr(i, j), s(i, j)), 1e-9) << kFrequencies[i] << " Hz, x = " << xr[j];
        EXPECT_LT(rel(ll(i, j) - lr(i, j), a(i, j)), 1e-9) << kFrequencies[i] << " Hz, x = " << xr[j];
        EXPECT_LT(rel(rr(i, j), ll(i, j)), 1e-9) << "mirror symmetry, " << kFrequencies[i] << " Hz";
      }
  }
  // The Floquet waves: the union of the two one-rail problems' (four each way).
  const FloquetWaves w = two.waves(945);
  ASSERT_EQ(w.lambda.size(), 8u);
  EXPECT_EQ(w.right_stiffness.rows(), 4);
  std::vector<Complex> expected;
  for (const PeriodicTrack* p : {&sym, &asym})
    for (int k = 0; k < 2; ++k) expected.push_back(p->waves(945).lambda[static_cast<std::size_t>(k)]);
  for (const Complex& e : expected) {
    double best = 1e300;
    for (int k = 0; k < 4; ++k) best = std::min(best, std::abs(w.lambda[static_cast<std::size_t>(k)] - e));
    EXPECT_LT(best, 1e-9 * std::max(1.0, std::abs(e))) << e;
  }
}

TEST(PeriodicTwoRails, LongFiniteBeamSleeperTrackConvergesToIt) {
  // A finite track far from its clamped ends approaches the infinite one where
  // the waves decay over the distance to the ends and back. Two cases: beam
  // sleepers on distributed ballast (mirror symmetric), and the same track with
  // pads of a quarter of the stiffness under the right rail (right_seat).
  TrackSpec soft = beam_sleeper_track(300);
  for (SupportSpec& s : soft.supports) {
    SupportModel r = s.model();
    r.pad.stiffness /= 4;
    s.right_seat = r;
  }
  for (const TrackSpec& spec : {beam_sleeper_track(300), soft}) {
    const Track finite(spec);
    const PeriodicTrack inf(periodic_cell(spec));
    const double x0 = spec.supports.front().position;
    const double xf = spec.supports[150].position + 0.5 * kBay;  // mid-span in the middle
    const std::vector<double> f = {60, 150, 400, 700, 1500, 2500};
    for (int rf = 0; rf < 2; ++rf) {
      const std::vector<TrackPoint> pe = {{xf, rf, false}};
      const std::vector<TrackPoint> pr = {
          {xf, 0, false}, {xf, 1, false}, {xf + 0.5 * kBay, 0, false}, {xf + 3 * kBay, 1, false}};
      const std::vector<Eigen::MatrixXcd> a = track_point_receptances(finite, pe, pr, f);
      std::vector<RailPosition> resp;
      for (const TrackPoint& p : pr) resp.push_back({p.x - x0, p.rail});
      const Eigen::MatrixXcd b = inf.receptances({xf - x0, rf}, resp, f);
      for (std::size_t i = 0; i < f.size(); ++i)
        for (std::size_t j = 0; j < pr.size(); ++j) {
          const Complex fin = a[i](0, static_cast<Eigen::Index>(j));
          const Complex infi = b(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j));
          // The direct receptance to 1 %, transfers to the rail opposite, which
          // can be smaller, to 1 % of the direct one.
          const double scale = std::abs(b(static_cast<Eigen::Index>(i), rf));
          EXPECT_LT(std::abs(fin - infi), 0.01 * scale)
              << "force on rail " << rf << ", response " << j << ", " << f[i] << " Hz";
        }
    }
    // Reciprocity: the left rail's response to a force on the right rail is the
    // right rail's to the same force on the left, at swapped positions.
    const Eigen::MatrixXcd lr = inf.receptances({0.1, 0}, {{0.9, 1}}, f);
    const Eigen::MatrixXcd rl = inf.receptances({0.9, 1}, {{0.1, 0}}, f);
    for (std::size_t i = 0; i < f.size(); ++i)
      EXPECT_LT(rel(lr(static_cast<Eigen::Index>(i), 0), rl(static_cast<Eigen::Index>(i), 0)), 1e-8) << f[i];
  }
}

TEST(PeriodicTwoRails, RefusesWhatItCannotModel) {
  const PeriodicTrack two(periodic_cell(two_rails_of(testing::diff_track_a(10))));
  EXPECT_THROW((void)two.receptances({0.0, 2}, {{0.0, 0}}, {100}), InputError);
  const PeriodicTrack one(periodic_cell(testing::diff_track_a(10)));
  EXPECT_THROW((void)one.receptances({0.0, 0}, {{0.0, 1}}, {100}), InputError);
  TrackSpec shear = two_rails_of(testing::diff_track_a(10));
  for (SupportSpec& s : shear.supports) {
    s.ballast_mass = 200;
    s.ballast_shear = {10e6, 1e3};
  }
  EXPECT_THROW((void)periodic_cell(shear), InputError);
}

}  // namespace
}  // namespace raildyn
