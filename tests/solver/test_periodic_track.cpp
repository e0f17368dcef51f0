// Infinite periodically supported track (Floquet waves + exact semi-infinite
// boundary stiffnesses): finite long tracks converge to it, reciprocity,
// periodicity, pass/stop bands and the pinned–pinned band edge.
#include <gtest/gtest.h>

#include "raildyn/core/error.hpp"

#include <cmath>
#include <limits>
#include <numbers>

#include "../support/diff_track.hpp"
#include "raildyn/solver/frequency_response.hpp"
#include "raildyn/solver/periodic_track.hpp"

namespace raildyn {
namespace {

using Complex = std::complex<double>;
using testing::diff_track_a;

constexpr double kBay = 0.65;  // seed-002 sleeper spacing [m]

double rel(Complex a, Complex b) { return std::abs(a - b) / std::abs(b); }

/// Seed-002 track A as one periodic cell (pad and ballast damping as given).
PeriodicCell cell_a(int elements_per_bay = 6) { return periodic_cell(diff_track_a(10, elements_per_bay)); }

PeriodicCell undamped(PeriodicCell c) {
  c.support.pad.damping = 0;
  c.support.ballast.damping = 0;
  return c;
}

/// Euler rail (no rotary inertia) on practically rigid point supports.
PeriodicCell euler_on_rigid_supports(int elements_per_bay) {
  PeriodicCell c;
  c.rail_model = RailModel::euler_bernoulli;
  c.section = {6.4e6, 60.0, 0.0, 0.0};
  c.spacing = kBay;
  c.support.pad = {1e12, 0};
  c.support.sleeper_mass = 1e-3;
  c.support.ballast = {1e12, 0};
  c.elements_per_bay = elements_per_bay;
  return c;
}

/// Lower edge of the first pass band above `lo` (bisection on "wave 1 propagates").
double pass_band_start(const PeriodicTrack& t, double lo, double hi) {
  auto propagates = [&](double f) { return t.propagation_constants({f}).mu[0][0].real() < 1e-7; };
  EXPECT_FALSE(propagates(lo));
  EXPECT_TRUE(propagates(hi));
  for (int i = 0; i < 60; ++i) {
    const double mid = 0.5 * (lo + hi);
    if (propagates(mid))
      hi = mid;
    else
      lo = mid;
  }
  return 0.5 * (lo + hi);
}

TEST(PeriodicTrack, LongFiniteTrackConvergesToTheInfiniteTrack) {
  // Seed-002 track A (clamped ends, pad + ballast damping). A wave from the
  // load comes back from the ends after N/2 cells each way, so the finite
  // track differs from the infinite one by ≈ e^{−N Re μ₁} (μ₁ = least
  // attenuated wave: Re μ₁ ≥ 0.037 Np per cell at 0–3 kHz, smallest at the
  // pinned–pinned frequency ≈ 950 Hz). Above a sleeper and at mid-span, at
  // all these frequencies the difference falls with N as that bound says and
  // is < 1 % from 200 bays on (< 1e-6 for 400 bays).
  const std::vector<double> f = {0, 50, 100, 200, 400, 600, 800, 950, 1000, 1500, 2000, 3000};
  const PeriodicTrack inf(cell_a());
  const PropagationConstants mu = inf.propagation_constants(f);
  for (double offset : {kBay / 2, 0.0}) {  // above a sleeper, at mid-span
    std::vector<double> previous(f.size(), 1.0);
    for (int bays : {50, 100, 200, 400}) {
      const TrackSpec spec = diff_track_a(bays, 6);
      const double x = bays / 2 * kBay + offset;
      const auto finite = track_receptance(Track(spec), x, x, f);
      const auto infinite = infinite_track_receptance(spec, x, x, f);
      for (std::size_t i = 0; i < f.size(); ++i) {
        const double d = rel(finite[i], infinite[i]);
        const double bound = 5 * std::exp(-bays * mu.mu[i][0].real()) + 1e-10;
        EXPECT_LT(d, bound) << bays << " bays, x offset " << offset << ", " << f[i] << " Hz";
        EXPECT_LT(d, std::max(previous[i], 1e-10)) << bays << " bays, " << f[i] << " Hz";
        if (bays >= 200) {
          EXPECT_LT(d, 0.01) << bays << " bays, " << f[i] << " Hz";
        }
        if (bays == 400) {
          EXPECT_LT(d, 1e-6) << f[i] << " Hz";
        }
        previous[i] = d;
      }
    }
  }
}

TEST(PeriodicTrack, OtherCellsConvergeToo) {
  // Odd and small element counts (other cell boundaries inside the bay), a
  // ballast mass on a subgrade, an Euler rail: a 200-bay finite track agrees.
  std::vector<TrackSpec> specs;
  for (int n : {2, 4, 5}) specs.push_back(diff_track_a(200, n));
  specs.push_back(diff_track_a(200, 6, RailModel::euler_bernoulli));
  TrackSpec ballast = diff_track_a(200, 6);
  for (SupportSpec& s : ballast.supports) {
    s.ballast_mass = 300;
    s.subgrade = {80e6, 60e3};
  }
  specs.push_back(ballast);
  const std::vector<double> f = {0, 30, 120, 500, 2000};
  for (std::size_t k = 0; k < specs.size(); ++k) {
    const double x = 100 * kBay + 0.1;
    const auto finite = track_receptance(Track(specs[k]), x, x + 0.05, f);
    const auto infinite = infinite_track_receptance(specs[k], x, x + 0.05, f);
    const PropagationConstants mu = PeriodicTrack(periodic_cell(specs[k])).propagation_constants(f);
    for (std::size_t i = 0; i < f.size(); ++i) {
      EXPECT_LT(rel(finite[i], infinite[i]), 5 * std::exp(-200 * mu.mu[i][0].real()) + 1e-10) << k << ", " << f[i];
      EXPECT_LT(rel(finite[i], infinite[i]), 1e-4) << k << ", " << f[i] << " Hz";
    }
  }
}

TEST(PeriodicTrack, ResultDoesNotDependOnTheLengthOfTheFiniteRegion) {
  // The semi-infinite boundary stiffnesses are exact: a region of 3 cells and
  // one of 34 cells (a far response point widens it) give the same α(x, x).
  const PeriodicTrack t(cell_a());
  const std::vector<double> f = {0, 80, 310, 944, 1700, 4000};
  for (double x : {0.0, 0.1, 0.325}) {
    const Eigen::MatrixXcd small = t.receptances(x, {x}, f), large = t.receptances(x, {x, x + 20.0, x - 1.3}, f);
    for (Eigen::Index i = 0; i < small.rows(); ++i) EXPECT_LT(rel(large(i, 0), small(i, 0)), 1e-10) << f[i] << " Hz";
  }
}

TEST(PeriodicTrack, TransferReceptanceIsReciprocal) {
  const PeriodicTrack t(cell_a());
  const std::vector<double> f = {20, 150, 600, 950, 2500};
  for (auto [x1, x2] : {std::pair{0.1, 1.9}, {0.02, 0.07}, {-0.3, 3.2}}) {  // 1.8 m, one element, 3.5 m
    const auto a = t.receptance(x1, x2, f), b = t.receptance(x2, x1, f);
    for (std::size_t i = 0; i < f.size(); ++i) EXPECT_LT(rel(a[i], b[i]), 1e-10) << x1 << ", " << x2 << ", " << f[i];
  }
}

TEST(PeriodicTrack, ReceptanceIsPeriodicWithTheSleeperSpacing) {
  const PeriodicTrack t(cell_a());
  const std::vector<double> f = {10, 120, 480, 950, 1100, 3000};
  for (double x : {0.0, 0.11, 0.325}) {
    const auto a = t.receptance(x, x, f), b = t.receptance(x + kBay, x + kBay, f),
               c = t.receptance(x - 7 * kBay, x - 7 * kBay, f);
    const auto ta = t.receptance(x, x + 1.8, f), tb = t.receptance(x + kBay, x + kBay + 1.8, f);
    for (std::size_t i = 0; i < f.size(); ++i) {
      EXPECT_LT(rel(b[i], a[i]), 1e-10) << x << ", " << f[i] << " Hz";
      EXPECT_LT(rel(c[i], a[i]), 1e-10) << x << ", " << f[i] << " Hz";
      EXPECT_LT(rel(tb[i], ta[i]), 1e-10) << x << ", " << f[i] << " Hz";
    }
  }
}

TEST(PeriodicTrack, TwoWheelsAWholeNumberOfBaysApartSeeTheSameDirectReceptance) {
  // Seed 004: bay 0.6 m, wheelbase 1.8 m = 3 bays: G(x1, x1) = G(x2, x2);
  // with the 0.65 m bays of track A, 1.8 m is not a whole number of bays and
  // the two direct receptances differ (most near the pinned–pinned frequency).
  PeriodicCell c = cell_a();
  c.spacing = 0.6;
  const PeriodicTrack seed4(c), track_a(cell_a());
  const std::vector<double> f = {15, 80, 300, 1075, 1120, 2000};
  for (double x1 : {0.0, 0.3, 0.17}) {
    const auto g11 = seed4.receptance(x1, x1, f), g22 = seed4.receptance(x1 + 1.8, x1 + 1.8, f);
    for (std::size_t i = 0; i < f.size(); ++i) EXPECT_LT(rel(g22[i], g11[i]), 1e-10) << x1 << ", " << f[i] << " Hz";
  }
  const auto a11 = track_a.receptance(0.0, 0.0, {950.0}), a22 = track_a.receptance(1.8, 1.8, {950.0});
  EXPECT_GT(rel(a22[0], a11[0]), 0.5);
}

TEST(PeriodicTrack, FloquetMultipliersComeInPairsAndTheBoundaryStiffnessIsSymmetric) {
  for (const PeriodicCell& c : {cell_a(), undamped(cell_a()), euler_on_rigid_supports(8)}) {
    const PeriodicTrack t(c);
    for (double f = 0; f <= 5000; f += 97) {
      const FloquetWaves w = t.waves(f);
      // Every multiplier is known to ≈ ε ‖T‖ ≈ ε max|λ| absolutely, so the
      // small one of a pair (λ_k, 1/λ_k) to ε max|λ| / |λ_k| relatively:
      // ≈ 1e-8 for the near-rigid supports (|λ| up to 1e4), 1e-14 for track A.
      const double largest = std::max(std::abs(w.lambda[2]), std::abs(w.lambda[3]));
      for (int k : {0, 1}) {
        const double precision =
            1e-13 + 8 * std::numeric_limits<double>::epsilon() * largest * std::abs(w.lambda[k + 2]);
        EXPECT_LT(std::abs(w.lambda[k] * w.lambda[k + 2] - 1.0), precision) << f << " Hz, wave " << k;
      }
      EXPECT_LE(std::abs(w.lambda[0]), 1 + 1e-12);
      EXPECT_LE(std::abs(w.lambda[1]), std::abs(w.lambda[0]));
      for (const Eigen::MatrixXcd& z : {w.right_stiffness, w.left_stiffness})
        EXPECT_LT((z - z.transpose()).norm(), 1e-10 * z.norm()) << f << " Hz";
    }
  }
}

TEST(PeriodicTrack, ReceptanceIsSymmetricAboutASleeper) {
  // The track is symmetric about every sleeper, the cell (5 elements: its
  // boundaries are 2 elements right of a sleeper) is not: the boundary
  // stiffnesses of the two sides differ, the receptances do not.
  const PeriodicTrack t(cell_a(5));
  const std::vector<double> f = {40, 400, 950, 2600};
  for (double x : {0.05, 0.2, 0.325}) {
    const auto a = t.receptance(x, x, f), b = t.receptance(-x, -x, f);
    const auto ta = t.receptance(x, x + 1.3, f), tb = t.receptance(-x, -x - 1.3, f);
    for (std::size_t i = 0; i < f.size(); ++i) {
      EXPECT_LT(rel(b[i], a[i]), 1e-10) << x << ", " << f[i] << " Hz";
      EXPECT_LT(rel(tb[i], ta[i]), 1e-10) << x << ", " << f[i] << " Hz";
    }
  }
}

TEST(PeriodicTrack, UndampedCellHasPassBandsWithImaginaryAndStopBandsWithRealPropagationConstants) {
  // Undamped track A. In a pass band one wave has |λ| = 1 (μ imaginary) and
  // carries energy away: the direct receptance has Im α < 0 (input power
  // −ω|F|² Im α / 2 > 0). In a stop band both waves are attenuated (Re μ > 0)
  // and no power leaves: Im α = 0. The undamped result is the limit of a
  // lightly damped one (this checks the choice of the outgoing wave).
  const PeriodicTrack t(undamped(cell_a()));
  PeriodicCell light = undamped(cell_a());
  light.support.pad.damping = light.support.ballast.damping = 1.0;  // 4e-5 of track A
  const PeriodicTrack l(light);
  const std::vector<double> pass = {140, 180, 400, 800, 1100, 2000, 2800};
  const std::vector<double> stop = {0, 60, 110, 230, 300, 980, 1010, 2690};
  const PropagationConstants mp = t.propagation_constants(pass), ms = t.propagation_constants(stop);
  const auto ap = t.receptance(0.1, 0.1, pass), as = t.receptance(0.1, 0.1, stop);
  const auto lp = l.receptance(0.1, 0.1, pass), ltr = l.receptance(0.1, 1.9, pass), tr = t.receptance(0.1, 1.9, pass);
  for (std::size_t i = 0; i < pass.size(); ++i) {
    EXPECT_LT(std::abs(mp.mu[i][0].real()), 1e-9) << pass[i] << " Hz";
    EXPECT_GT(mp.mu[i][1].real(), 0.5) << pass[i] << " Hz";
    EXPECT_LT(ap[i].imag(), -0.05 * std::abs(ap[i])) << pass[i] << " Hz";
    EXPECT_LT(rel(ap[i], lp[i]), 1e-3) << pass[i] << " Hz";
    EXPECT_LT(rel(tr[i], ltr[i]), 1e-3) << pass[i] << " Hz";
  }
  for (std::size_t i = 0; i < stop.size(); ++i) {
    EXPECT_GT(ms.mu[i][0].real(), 0.01) << stop[i] << " Hz";
    EXPECT_LT(std::abs(as[i].imag()), 1e-10 * std::abs(as[i])) << stop[i] << " Hz";
  }
}

TEST(PeriodicTrack, EulerBeamOnRigidSupportsStartsToPropagateAtThePinnedPinnedFrequency) {
  // Below the pinned–pinned frequency (π/L)² √(EI/m) / 2π of one span no wave
  // propagates; there the flexural wave reaches μ = iπ (λ = −1: a half wave
  // per bay, nodes at the supports) and a pass band begins.
  const RailSection s{6.4e6, 60.0, 0.0, 0.0};
  const double pp = std::pow(std::numbers::pi / kBay, 2) * std::sqrt(s.bending_stiffness / s.mass_per_length) /
                    (2 * std::numbers::pi);  // 1214.3 Hz
  double previous_error = 1;
  for (int n : {4, 8, 16}) {
    const PeriodicTrack t(euler_on_rigid_supports(n));
    const double edge = pass_band_start(t, 0.9 * pp, 1.1 * pp);
    const double error = std::abs(edge / pp - 1);
    EXPECT_LT(error, n == 4 ? 1e-3 : 1e-4) << n << " elements per bay: band edge " << edge << " Hz vs " << pp;
    EXPECT_LT(error, previous_error);
    previous_error = error;
    const PropagationConstants p = t.propagation_constants({0.5 * pp, 0.999 * edge, 1.0001 * edge, 1.5 * pp});
    EXPECT_GT(p.mu[0][0].real(), 0.5);  // stop band: both waves attenuated
    EXPECT_GT(p.mu[1][0].real(), 0.0);
    EXPECT_NEAR(std::abs(p.mu[1][0].imag()), std::numbers::pi, 1e-9);  // μ = a + iπ just below the edge
    EXPECT_NEAR(std::abs(p.mu[2][0].imag()), std::numbers::pi, 0.05);  // μ → iπ just above it
    EXPECT_LT(std::abs(p.mu[2][0].real()), 1e-9);
    EXPECT_LT(std::abs(p.mu[3][0].real()), 1e-9);  // pass band
  }
  // The pass band ends where λ = +1 at the clamped–clamped frequency of one
  // span, (4.730/L)² √(EI/m) / 2π = 2752.6 Hz (Mead 1970). Unlike the
  // pinned–pinned mode, this one loads the supports: 1e14 N/m for rigid.
  PeriodicCell stiff = euler_on_rigid_supports(16);
  stiff.support.pad.stiffness = stiff.support.ballast.stiffness = 1e14;
  const double cc =
      std::pow(4.730040745 / kBay, 2) * std::sqrt(s.bending_stiffness / s.mass_per_length) / (2 * std::numbers::pi);
  const PeriodicTrack t(stiff);
  double lo = 0.95 * cc, hi = 1.05 * cc;  // lo propagates, hi does not
  for (int i = 0; i < 60; ++i) {
    const double mid = 0.5 * (lo + hi);
    if (t.propagation_constants({mid}).mu[0][0].real() < 1e-7)
      lo = mid;
    else
      hi = mid;
  }
  EXPECT_NEAR(lo, cc, 1e-3 * cc);
  EXPECT_LT(std::abs(t.propagation_constants({0.999 * lo}).mu[0][0].imag()), 0.1);  // μ → 0: λ → +1
}

TEST(PeriodicTrack, PinnedPinnedFrequencyOfTrackAIsAStopBandEdge) {
  // On elastic supports the pinned–pinned mode (nodes at the sleepers) is
  // still a Floquet wave with λ = −1: the undamped track A stops
  // propagating there. Timoshenko closed form for one span: 944 Hz.
  const RailSection s = testing::uic60_timoshenko();
  const double k = std::numbers::pi / kBay;
  const double a = s.rotary_inertia * s.mass_per_length / s.shear_stiffness;
  const double b = s.mass_per_length + k * k * s.rotary_inertia +
                   k * k * s.bending_stiffness * s.mass_per_length / s.shear_stiffness;
  const double c = s.bending_stiffness * std::pow(k, 4);
  const double pp = std::sqrt((b - std::sqrt(b * b - 4 * a * c)) / (2 * a)) / (2 * std::numbers::pi);
  const PeriodicTrack t(undamped(cell_a(12)));
  // Stop band edge: bisection on "wave 1 attenuated" between 900 and 1000 Hz.
  double lo = 900, hi = 1000;
  auto stops = [&](double f) { return t.propagation_constants({f}).mu[0][0].real() > 1e-7; };
  ASSERT_FALSE(stops(lo));
  ASSERT_TRUE(stops(hi));
  for (int i = 0; i < 50; ++i) {
    const double mid = 0.5 * (lo + hi);
    if (stops(mid))
      hi = mid;
    else
      lo = mid;
  }
  EXPECT_NEAR(lo, pp, 0.002 * pp) << "stop band from " << lo << " Hz, pinned-pinned " << pp << " Hz";
  RecordProperty("pinned_pinned_band_edge_Hz", std::to_string(lo));
}

TEST(PeriodicTrack, StopZonesOfTrackA) {
  // Undamped track A: stop bands below the first cut-on (rail on pads), at the
  // sleeper resonance between pad and ballast, and just above the first and
  // second pinned–pinned frequencies. With the damping of track A every wave
  // decays a little; at 0.5 Np per cell the first two zones remain.
  std::vector<double> f;
  for (double v = 0; v <= 3000; v += 2) f.push_back(v);
  const auto bands = stop_zones(PeriodicTrack(undamped(cell_a())).propagation_constants(f), 1e-6);
  ASSERT_EQ(bands.size(), 4u);
  EXPECT_EQ(bands[0].first, 0.0);
  EXPECT_NEAR(bands[0].second, 130, 10);
  EXPECT_NEAR(bands[1].first, 205, 10);
  EXPECT_NEAR(bands[1].second, 330, 10);
  EXPECT_NEAR(bands[2].first, 950, 10);
  EXPECT_NEAR(bands[2].second, 1030, 10);
  EXPECT_NEAR(bands[3].first, 2675, 10);
  EXPECT_NEAR(bands[3].second, 2710, 10);
  const auto damped = stop_zones(PeriodicTrack(cell_a()).propagation_constants(f), 0.5);
  ASSERT_EQ(damped.size(), 2u);
  EXPECT_EQ(damped[0].first, 0.0);
  EXPECT_GT(damped[0].second, 100);
  EXPECT_LT(damped[0].second, bands[0].second + 20);
  EXPECT_GT(damped[1].first, bands[0].second);
  EXPECT_LT(damped[1].second, bands[1].second + 20);
}

TEST(PeriodicTrack, StopZonesInterpolateTheBandEdges) {
  PropagationConstants p;
  p.f = {0, 10, 20, 30, 40};
  for (double a : {0.3, 0.1, 0.0, 0.2, 0.4}) p.mu.push_back({Complex(a, 0), Complex(a + 1, 0)});
  const auto z = stop_zones(p, 0.15);
  ASSERT_EQ(z.size(), 2u);
  EXPECT_DOUBLE_EQ(z[0].first, 0.0);
  EXPECT_NEAR(z[0].second, 7.5, 1e-12);
  EXPECT_NEAR(z[1].first, 27.5, 1e-12);
  EXPECT_DOUBLE_EQ(z[1].second, 40.0);
  EXPECT_THROW(stop_zones(p, 0.0), raildyn::InputError);
  p.f[2] = 5;
  EXPECT_THROW(stop_zones(p, 0.1), raildyn::InputError);
  p.f.pop_back();
  EXPECT_THROW(stop_zones(p, 0.1), raildyn::InputError);
}

TEST(PeriodicTrack, RejectsCellsThatAreNotPeriodicOrNotValid) {
  TrackSpec t = diff_track_a(10, 6);
  t.supports[4].position += 0.01;
  try {
    periodic_cell(t);
    ADD_FAILURE() << "no exception";
  } catch (const raildyn::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("support 4"), std::string::npos) << e.what();
  }
  t = diff_track_a(10, 6);
  t.supports[7].pad.stiffness *= 2;
  EXPECT_THROW(periodic_cell(t), raildyn::InputError);
  PeriodicCell c = cell_a();
  c.elements_per_bay = 1;
  EXPECT_THROW(PeriodicTrack{c}, raildyn::InputError);
  c = cell_a();
  c.spacing = 0;
  EXPECT_THROW(PeriodicTrack{c}, raildyn::InputError);
  c = cell_a();
  c.support.sleeper_mass = 0;
  EXPECT_THROW(PeriodicTrack{c}, raildyn::InputError);
  const PeriodicTrack p(cell_a());
  EXPECT_THROW(p.receptance(0, 0, {-1.0}), raildyn::InputError);
  EXPECT_THROW(p.receptance(std::nan(""), 0, {1.0}), raildyn::InputError);
  EXPECT_THROW(p.waves(-5), raildyn::InputError);
}

}  // namespace
}  // namespace raildyn
