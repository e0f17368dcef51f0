// The moving-irregularity model of N wheels on one rail (seed 004;
// solver/moving_irregularity.hpp, docs/theory.md §10): closed forms, the sign
// of the roughness delay, the limit without rail coupling, and seed 004's
// targets on a documented ballasted track (DIFF track A of seed 002 on the
// 0.6 m bays of seed 004, see seed004_track below and docs/validation.md).

#include <gtest/gtest.h>

#include "raildyn/core/error.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <numeric>

#include "../support/diff_track.hpp"
#include "raildyn/analysis/peaks.hpp"
#include "raildyn/contact/hertz.hpp"
#include "raildyn/solver/moving_irregularity.hpp"
#include "raildyn/solver/periodic_track.hpp"

namespace {

using namespace raildyn;
using Complex = std::complex<double>;
constexpr double kPi = std::numbers::pi;

/// Seed 004's track is not printed: DIFF track A (Nielsen 2008, seed 002 §3.1:
/// UIC60 Rayleigh–Timoshenko rail, pad 120 MN/m ‖ 25 kNs/m, half sleeper
/// 125 kg, ballast 100 MN/m ‖ 82 kNs/m) on seed 004's 0.6 m sleeper bays.
TrackSpec seed004_track(int bays = 100) {
  TrackSpec t;
  t.section = raildyn::testing::uic60_timoshenko();
  t.length = bays * 0.6;
  t.supports = uniform_supports(bays, 0.6, raildyn::testing::diff_support_a());
  t.elements_per_bay = 6;
  return t;
}

constexpr double kSpeed = 120 / 3.6;  // [m/s], seed 004
constexpr double kWheelbase = 1.8;    // [m], seed 004 (3 bays)
constexpr double kWheelMass = 750;    // [kg], seed 004
constexpr double kMidspan = 30.0;     // a mid-span of the 100-bay track (sleepers at 0.3 + 0.6 k)
constexpr double kSleeper = 29.7;     // sleeper 50

double hertz_stiffness() { return hertz_linear_stiffness(9.3e10, 98.1e3); }  // C_H of seed 002, P0 = 20 t axle / 2

std::vector<double> grid(double f0, double f1, double df) {
  std::vector<double> f;
  for (double x = f0; x <= f1 + 1e-9; x += df) f.push_back(x);
  return f;
}

/// Frequencies of the peaks (prominence ≥ p) of y, between f_lo and f_hi.
std::vector<double> peak_frequencies(const std::vector<double>& f, const std::vector<double>& y, double p,
                                     double f_lo = 0, double f_hi = 1e9, int sign = 1) {
  std::vector<double> s(y.size());
  for (std::size_t i = 0; i < y.size(); ++i) s[i] = sign * y[i];
  std::vector<double> out;
  for (const auto& pk : analysis::find_peaks(s, p))
    if (f[pk.index] >= f_lo && f[pk.index] <= f_hi) out.push_back(f[pk.index]);
  return out;
}

double db(Complex z) { return 20 * std::log10(std::abs(z)); }

MovingIrregularityResult seed004_two_wheels(double x1, double speed, RailRepresentation rail,
                                            const std::vector<double>& f, int threads = 2, int bays = 100) {
  MovingIrregularitySpec s;
  s.x = {x1, x1 - kWheelbase};
  s.speed = speed;
  s.hertz_stiffness = {hertz_stiffness(), hertz_stiffness()};
  s.rail = rail;
  return moving_irregularity(
      seed004_track(bays), s,
      [](double w) {
        return rigid_wheel_receptance({kWheelMass, kWheelMass}, w);
      },
      f, threads);
}

// ---------------------------------------------------------------------------

TEST(MovingIrregularity, RigidMassOnMasslessSpringRailMatchesClosedForm) {
  // One wheel (mass m) on a rail that is a massless spring k: with
  // 1/k_eff = 1/k + 1/k_H, P/r = −1/(1/k_eff − 1/(m ω²)) = k_eff m ω² / (k_eff − m ω²).
  const double m = 750, k = 80e6, kh = 1.4e9;
  const double keff = 1 / (1 / k + 1 / kh);
  for (double f : {5.0, 30.0, 51.0, 52.5, 60.0, 200.0, 2000.0}) {
    const double w = 2 * kPi * f;
    const Eigen::MatrixXcd gw = rigid_wheel_receptance({m}, w);
    Eigen::MatrixXcd gr(1, 1);
    gr(0, 0) = 1 / k;
    const Eigen::VectorXd khv = Eigen::VectorXd::Constant(1, kh);
    const Complex p = contact_forces(gw, gr, khv, Eigen::VectorXcd::Ones(1))[0];
    const double expected = keff * m * w * w / (keff - m * w * w);
    EXPECT_NEAR(p.real(), expected, 1e-12 * std::abs(expected)) << f << " Hz";
    EXPECT_EQ(p.imag(), 0.0);
    EXPECT_NEAR(single_wheel_contact_forces(gw, gr, khv)[0].real(), expected, 1e-12 * std::abs(expected));
  }
  // Below the contact resonance sqrt(k_eff/m)/2π ≈ 50.7 Hz a dip (r > 0) raises the force: the wheel follows it
  // and is decelerated at its bottom (P ≈ m ω² r).
  const double w = 2 * kPi * 5.0;
  Eigen::MatrixXcd gr(1, 1);
  gr(0, 0) = 1 / k;
  const Complex p = contact_forces(rigid_wheel_receptance({m}, w), gr, Eigen::VectorXd::Constant(1, kh),
                                   Eigen::VectorXcd::Ones(1))[0];
  EXPECT_GT(p.real(), 0);
  EXPECT_NEAR(p.real(), m * w * w, 0.02 * m * w * w);
}

TEST(MovingIrregularity, TrailingWheelSeesTheRoughnessLater) {
  // Leading wheel at 10 m, trailing 1.8 m behind: the roughness reaches it
  // τ = a/V later, r_2(t) = r_1(t − τ), i.e. r_2 = r_1 e^{−iωτ}.
  const double w = 2 * kPi * 37.0, tau = kWheelbase / kSpeed;
  const Eigen::VectorXcd r = roughness_at_wheels({10.0, 10.0 - kWheelbase}, kSpeed, w);
  EXPECT_EQ(r[0], Complex(1, 0));
  for (double t : {0.0, 0.0123, 0.5}) {
    const double r1_earlier = std::cos(w * (t - tau));  // Re r_1 e^{iω(t − τ)}
    const double r2_now = (r[1] * std::polar(1.0, w * t)).real();
    EXPECT_NEAR(r2_now, r1_earlier, 1e-12);
  }
  // A wheel ahead of wheel 1 sees it earlier.
  EXPECT_NEAR(std::arg(roughness_at_wheels({10.0, 11.0}, kSpeed, w)[1]), std::remainder(w / kSpeed, 2 * kPi), 1e-12);
}

TEST(MovingIrregularity, WheelsWithoutRailCouplingEqualTheSingleWheel) {
  // G_r diagonal (no wave between the wheels): each wheel behaves as if alone.
  const std::vector<double> f = grid(20, 1500, 20);
  const auto full = seed004_two_wheels(kMidspan, kSpeed, RailRepresentation::infinite, f, 1);
  const Eigen::VectorXd kh = Eigen::VectorXd::Constant(2, hertz_stiffness());
  for (std::size_t k = 0; k < f.size(); ++k) {
    Eigen::MatrixXcd gr = full.rail[k];
    gr(0, 1) = gr(1, 0) = 0;
    const double w = 2 * kPi * f[k];
    const Eigen::VectorXcd r = roughness_at_wheels({kMidspan, kMidspan - kWheelbase}, kSpeed, w);
    const Eigen::VectorXcd p = contact_forces(full.wheel[k], gr, kh, r);
    for (int j = 0; j < 2; ++j) EXPECT_NEAR(std::abs(p[j] / r[j] - full.single[k][j]), 0, 1e-13 * std::abs(p[j]));
  }
}

TEST(MovingIrregularity, OneWheelEqualsItsSingleWheelResult) {
  const std::vector<double> f = grid(10, 1000, 10);
  MovingIrregularitySpec s;
  s.x = {kMidspan};
  s.speed = kSpeed;
  s.hertz_stiffness = {hertz_stiffness()};
  const auto r = moving_irregularity(
      seed004_track(), s, [](double w) { return rigid_wheel_receptance({750}, w); }, f);
  for (std::size_t k = 0; k < f.size(); ++k) EXPECT_EQ(r.force[k][0], r.single[k][0]);
}

// --- Seed 004: rail Green's functions ------------------------------------

TEST(MovingIrregularitySeed004, RailReceptanceTwoResonancesAntiresonanceAndPinnedPinned) {
  const std::vector<double> f = grid(20, 1500, 1);
  const auto g = rail_receptance_matrices(seed004_track(), RailRepresentation::infinite, {kSleeper, kMidspan}, f, 2);
  std::vector<double> sleeper, mid;
  for (const auto& m : g) {
    sleeper.push_back(db(m(0, 0)));
    mid.push_back(db(m(1, 1)));
  }
  // Two resonances with an antiresonance between them (paper ≈ 120 / 240 / 480 Hz; measured 106 / 221 / 320 Hz).
  for (const auto* y : {&sleeper, &mid}) {
    const auto peaks = peak_frequencies(f, *y, 1.0, 20, 600);
    const auto troughs = peak_frequencies(f, *y, 1.0, 20, 600, -1);
    ASSERT_EQ(peaks.size(), 2u);
    ASSERT_EQ(troughs.size(), 1u);
    EXPECT_NEAR(peaks[0], 106, 5);
    EXPECT_NEAR(troughs[0], 221, 8);
    EXPECT_NEAR(peaks[1], 320, 10);
  }
  // Pinned–pinned: a peak at mid-span (paper ≈ 1075 Hz; measured 1081 Hz) and an
  // antiresonance above the sleeper just above it (paper ≈ 1120 Hz; measured 1100 Hz).
  const auto pp = peak_frequencies(f, mid, 3.0, 900, 1500);
  const auto anti = peak_frequencies(f, sleeper, 3.0, 900, 1500, -1);
  ASSERT_EQ(pp.size(), 1u);
  ASSERT_EQ(anti.size(), 1u);
  EXPECT_NEAR(pp[0], 1075, 0.02 * 1075);
  EXPECT_NEAR(anti[0], 1120, 0.03 * 1120);
  EXPECT_GT(anti[0], pp[0]);
  const std::size_t i = static_cast<std::size_t>(pp[0] - f[0]);
  EXPECT_GT(mid[i] - sleeper[i], 20.0);  // |G_mid| / |G_sleeper| > 10 at the pinned–pinned frequency
}

TEST(MovingIrregularitySeed004, TransferReceptanceAt1p8mHasStopZones) {
  const std::vector<double> f = grid(5, 1500, 1);
  const auto g =
      rail_receptance_matrices(seed004_track(), RailRepresentation::infinite, {kMidspan, kMidspan - 1.8}, f, 2);
  const PeriodicTrack periodic(periodic_cell(seed004_track()));
  const auto zones = stop_zones(periodic.propagation_constants(f), 0.5);  // both waves lose > 4.3 dB per bay
  // Measured: 5 (grid start) … 124 Hz and 179 … 310 Hz (paper: 0–20, 60–100, ≈ 300 Hz).
  ASSERT_EQ(zones.size(), 2u);
  EXPECT_NEAR(zones[0].second, 124, 5);
  EXPECT_NEAR(zones[1].first, 179, 5);
  EXPECT_NEAR(zones[1].second, 310, 5);
  // In the stop zones the wave hardly reaches the other wheel; above them it propagates.
  for (std::size_t k = 0; k < f.size(); ++k) {
    const double ratio = std::abs(g[k](1, 0)) / std::abs(g[k](0, 0));
    const bool stop = (f[k] < zones[0].second - 20) || (f[k] > zones[1].first + 20 && f[k] < zones[1].second - 60);
    if (stop) {
      EXPECT_LT(ratio, 0.15) << f[k] << " Hz";
    }
    if (f[k] > 400 && f[k] < 1000) {
      EXPECT_GT(ratio, 0.3) << f[k] << " Hz";
    }
  }
}

TEST(MovingIrregularitySeed004, ReciprocityAndWholeBayWheelbase) {
  const std::vector<double> f = grid(20, 1500, 7);
  for (RailRepresentation rail : {RailRepresentation::infinite, RailRepresentation::finite}) {
    // 1.8 m = 3 bays: G(x1, x1) = G(x2, x2) (exactly on the infinite track, to the end reflections on the finite one).
    const auto g = rail_receptance_matrices(seed004_track(), rail, {kMidspan, kMidspan - 1.8}, f, 2);
    double recip = 0, same = 0;
    for (const auto& m : g) {
      recip = std::max(recip, std::abs(m(0, 1) - m(1, 0)) / std::abs(m(0, 1)));
      same = std::max(same, std::abs(m(0, 0) - m(1, 1)) / std::abs(m(0, 0)));
    }
    EXPECT_LT(recip, 1e-10);  // measured ≈ 3e-14 (infinite), 1e-15 (finite)
    EXPECT_LT(same, rail == RailRepresentation::infinite ? 1e-10 : 0.02);
    // 1.7 m is not a whole number of bays: the trailing wheel is 0.1 m off mid-span.
    const auto h = rail_receptance_matrices(seed004_track(), rail, {kMidspan, kMidspan - 1.7}, f, 2);
    double differ = 0;
    for (const auto& m : h) differ = std::max(differ, std::abs(m(0, 0) - m(1, 1)) / std::abs(m(0, 0)));
    EXPECT_GT(differ, 0.1);
  }
}

// --- Seed 004: contact forces -------------------------------------------

/// Spacing of the peaks of 20 log10 |ΔP_1/ΔP_1,single| in [f_lo, f_hi]: the
/// median gap (robust) and the mean gap (last − first)/(n − 1) (finer than the grid).
struct Spacing {
  double median = 0, mean = 0;
};
Spacing coupling_peak_spacing(const MovingIrregularityResult& r, double f_lo, double f_hi) {
  std::vector<double> y;
  for (std::size_t k = 0; k < r.f.size(); ++k) y.push_back(db(r.force[k][0]) - db(r.single[k][0]));
  const auto peaks = peak_frequencies(r.f, y, 0.1, f_lo, f_hi);
  std::vector<double> gaps;
  for (std::size_t i = 1; i < peaks.size(); ++i) gaps.push_back(peaks[i] - peaks[i - 1]);
  if (gaps.empty()) return {};
  std::nth_element(gaps.begin(), gaps.begin() + static_cast<std::ptrdiff_t>(gaps.size() / 2), gaps.end());
  return {gaps[gaps.size() / 2], (peaks.back() - peaks.front()) / static_cast<double>(peaks.size() - 1)};
}

TEST(MovingIrregularitySeed004, ContactForcesOscillateAroundSingleWheelEveryVOverA) {
  const std::vector<double> f = grid(2, 1500, 0.5);
  const auto r = seed004_two_wheels(kMidspan, kSpeed, RailRepresentation::infinite, f);
  const double va = kSpeed / kWheelbase;  // 18.52 Hz
  // The coupling term G12 e^{−iωa/V} turns by 2π every 1/(a/V + a/c_g) Hz, c_g the group velocity of the
  // rail's bending wave: a little below V/a (measured: median gap 18.0 Hz on the 0.5 Hz grid, mean gap
  // 18.08 Hz at 400–1000 Hz and 18.19 Hz at 1150–1500 Hz vs 18.13 / 18.34 Hz from the phase of G12).
  for (auto [lo, hi] : {std::pair{400.0, 1000.0}, std::pair{1150.0, 1500.0}}) {
    const Spacing spacing = coupling_peak_spacing(r, lo, hi);
    EXPECT_NEAR(spacing.median, va, 0.03 * va) << lo << "-" << hi << " Hz";
    // Cross-check with the phase of the model's own G12: period = 2π / |d(ωτ − arg G12)/dω|.
    const std::size_t a = static_cast<std::size_t>((lo - f[0]) / 0.5), b = static_cast<std::size_t>((hi - f[0]) / 0.5);
    double turn = 0;  // unwrapped change of arg G12 over [lo, hi]
    for (std::size_t k = a; k < b; ++k) turn += std::arg(r.rail[k + 1](0, 1) / r.rail[k](0, 1));
    const double predicted = (hi - lo) / ((hi - lo) * kWheelbase / kSpeed - turn / (2 * kPi));
    EXPECT_NEAR(spacing.mean, predicted, 0.01 * predicted) << lo << "-" << hi << " Hz";
  }
  // Outside the stop zones the oscillation is large; in the first stop zone (< 40 Hz) there is none.
  double low = 0, high = 0, mean = 0;
  int count = 0;
  for (std::size_t k = 0; k < f.size(); ++k) {
    for (int j = 0; j < 2; ++j) {
      const double ratio = db(r.own(k, j)) - db(r.single[k][j]);
      if (f[k] < 40) low = std::max(low, std::abs(ratio));
      if (f[k] > 400 && f[k] < 1000) {
        high = std::max(high, std::abs(ratio));
        mean += ratio;
        ++count;
      }
    }
  }
  EXPECT_LT(low, 0.3);   // measured 0.08 dB
  EXPECT_GT(high, 6.0);  // measured ≈ 13 dB
  EXPECT_NEAR(mean / count, 0.0, 2.0) << "Q1, Q2 oscillate around the single-wheel Q";
  // Half the speed: peaks twice as dense.
  const auto slow = seed004_two_wheels(kMidspan, kSpeed / 2, RailRepresentation::infinite, grid(300, 1000, 0.25));
  EXPECT_NEAR(coupling_peak_spacing(slow, 400, 1000).median, va / 2, 0.03 * va / 2);
}

TEST(MovingIrregularitySeed004, SingleWheelResonanceAndRailAntiresonanceMaximum) {
  // Paper (wheels at mid-span): wheel–rail resonance ≈ 60 Hz, a maximum at the rail antiresonance ≈ 240 Hz.
  const std::vector<double> f = grid(20, 600, 0.5);
  const auto r = seed004_two_wheels(kMidspan, kSpeed, RailRepresentation::infinite, f);
  std::vector<double> y;
  for (std::size_t k = 0; k < f.size(); ++k) y.push_back(db(r.single[k][0]));
  const auto peaks = peak_frequencies(f, y, 1.0);
  ASSERT_GE(peaks.size(), 2u);
  EXPECT_NEAR(peaks[0], 58, 4);   // measured 58 Hz
  EXPECT_NEAR(peaks[1], 222, 8);  // measured at the antiresonance of G_r (221 Hz)
}

TEST(MovingIrregularity, ResultsDoNotDependOnTheThreadCount) {
  const std::vector<double> f = grid(10, 1500, 13);
  for (RailRepresentation rail : {RailRepresentation::infinite, RailRepresentation::finite}) {
    const auto one = seed004_two_wheels(11.7, kSpeed, rail, f, 1, 40);
    const auto three = seed004_two_wheels(11.7, kSpeed, rail, f, 3, 40);
    for (std::size_t k = 0; k < f.size(); ++k) {
      EXPECT_TRUE(one.rail[k] == three.rail[k]);
      EXPECT_TRUE(one.force[k] == three.force[k]);
      EXPECT_TRUE(one.single[k] == three.single[k]);
    }
  }
}

TEST(MovingIrregularity, RejectsBadInput) {
  EXPECT_THROW(rigid_wheel_receptance({750}, 0.0), raildyn::InputError);
  EXPECT_THROW(rigid_wheel_receptance({-1}, 1.0), raildyn::InputError);
  EXPECT_THROW(roughness_at_wheels({0.0}, 0.0, 1.0), raildyn::InputError);
  MovingIrregularitySpec s;
  s.x = {kMidspan, kMidspan - 1.8};
  s.speed = kSpeed;
  s.hertz_stiffness = {1e9};  // one value for two wheels
  auto gw = [](double w) { return rigid_wheel_receptance({750, 750}, w); };
  EXPECT_THROW(moving_irregularity(seed004_track(), s, gw, {100.0}), raildyn::InputError);
  s.hertz_stiffness = {1e9, 1e9};
  EXPECT_THROW(moving_irregularity(seed004_track(), s, gw, {0.0}), raildyn::InputError);
  s.rail = RailRepresentation::finite;
  s.x = {70.0, 68.2};  // off the 60 m rail
  EXPECT_THROW(moving_irregularity(seed004_track(), s, gw, {100.0}), std::out_of_range);
}

}  // namespace
