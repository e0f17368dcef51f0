// Track decay rate (solver/decay_rate.hpp, docs/theory.md §7.2): the EN 15461
// estimator against the closed form of one exponentially decaying wave, the
// finite long track against the infinite periodic track, and the decay rate
// against the propagation constant of the least attenuated Floquet wave
// (periodic_track.hpp). Values of track A are listed in docs/validation.md.

#include <gtest/gtest.h>

#include "raildyn/core/error.hpp"

#include <cmath>
#include <cstdio>
#include <numbers>
#include <stdexcept>

#include "raildyn/solver/decay_rate.hpp"
#include "raildyn/solver/frequency_response.hpp"
#include "raildyn/solver/periodic_track.hpp"

#include "../support/diff_track.hpp"

namespace {

using namespace raildyn;

constexpr double kSpacing = 0.65;  // track A

/// One-third-octave bands k_lo … k_hi (k = 0: 1 kHz), base 10.
std::vector<FrequencyBand> third_octaves(int k_lo, int k_hi) {
  std::vector<FrequencyBand> b;
  for (int k = k_lo; k <= k_hi; ++k) {
    const double fm = 1000 * std::pow(10.0, k / 10.0);
    b.push_back({fm * std::pow(10.0, -0.05), fm * std::pow(10.0, 0.05)});
  }
  return b;
}

TEST(DecayRate, En15461PositionsAndWeights) {
  const auto d = en15461_distances(0.6);
  ASSERT_EQ(d.size(), 25u);
  EXPECT_DOUBLE_EQ(d[1], 0.15);
  EXPECT_DOUBLE_EQ(d.back(), 66 * 0.6);
  const auto w = decay_weights(d);
  double sum = 0;
  for (double v : w) sum += v;
  EXPECT_NEAR(sum, d.back(), 1e-12);  // the weights tile [0, d_N]
  EXPECT_DOUBLE_EQ(w[0], 0.075);
  EXPECT_DOUBLE_EQ(w.back(), 0.5 * 12 * 0.6);
  EXPECT_THROW(decay_weights({0.0, 1.0, 1.0}), raildyn::InputError);
  EXPECT_THROW(decay_rate_from_squares({0.0, 1.0}, {0.0, 1.0}), raildyn::InputError);
}

TEST(DecayRate, OneExponentialWaveGives8686Beta) {
  // |A|² = |A0|² e^{−2βx} on a fine uniform grid: the trapezoid sum is
  // (1 − e^{−2βX})/(2β) (1 + (2βh)²/12 + …), so DR = 8.686 β / (1 − e^{−2βX}).
  for (double beta : {0.05, 0.2, 1.0}) {  // 0.43, 1.7, 8.7 dB/m
    const double X = 200.0, h = 0.01;
    std::vector<double> d, a2;
    for (int n = 0; n * h <= X + 1e-9; ++n) {
      d.push_back(n * h);
      a2.push_back(3.7e-18 * std::exp(-2 * beta * n * h));  // any scale: only ratios enter
    }
    const double expected = 20 * std::log10(std::numbers::e) * beta / (1 - std::exp(-2 * beta * X));
    // trapezoid rule: relative error (2βh)²/12 (3.3e-5 for β = 1/m)
    EXPECT_NEAR(decay_rate_from_squares(d, a2) / expected, 1.0, 1.1 * std::pow(2 * beta * h, 2) / 12) << beta;
    EXPECT_NEAR(decay_rate_from_squares(d, a2), 8.686 * beta, 1e-3 * 8.686 * beta) << beta;
  }
}

TEST(DecayRate, BandFrequencies) {
  const auto f = band_frequencies({100.0, 200.0}, 4);
  ASSERT_EQ(f.size(), 4u);
  EXPECT_NEAR(f[0], 100 * std::pow(2.0, 1.0 / 8), 1e-12);
  EXPECT_NEAR(f[3], 100 * std::pow(2.0, 7.0 / 8), 1e-9);
}

/// Track A, 200 bays, excitation at the mid-span 66 L from the left rail end:
/// the EN 15461 range (66 L = 42.9 m) ends 64 bays (41.6 m) before the right end.
/// Reflections from the ends travel ≥ 2 × 41.6 m more than the direct wave and
/// so are down by ≥ 83 m × DR ≥ 33 dB even at the lowest DR (0.4 dB/m): the
/// finite and the infinite track must agree closely in every band.
TEST(DecayRate, FiniteLongTrackMatchesInfiniteTrack) {
  const TrackSpec spec = raildyn::testing::diff_track_a(200, 6);
  const auto d = en15461_distances(kSpacing);
  const auto bands = third_octaves(-10, 4);  // 100 Hz … 2.5 kHz (6 elements per bay resolve 2.6 kHz)
  const DecayRate fin = track_decay_rate(Track(spec), 66 * kSpacing, d, bands, 10, 2);
  const DecayRate inf = infinite_track_decay_rate(PeriodicTrack(periodic_cell(spec)), 0.5 * kSpacing, d, bands, 10);
  ASSERT_EQ(fin.rate.size(), bands.size());
  for (std::size_t b = 0; b < bands.size(); ++b) {
    EXPECT_NEAR(fin.rate[b], inf.rate[b], 0.05) << "band " << b;
    EXPECT_GT(inf.rate[b], 0.3) << "band " << b;
    EXPECT_LT(inf.rate[b], 10.0) << "band " << b;
  }
  // The shape (docs/validation.md): high (≈ 7–9 dB/m) below 300 Hz where the
  // rail is held by the pads, falling through the propagating region, a
  // minimum in the 1 kHz band (pinned–pinned: the wave hardly moves the
  // supports), higher again just above it.
  EXPECT_GT(inf.rate[0], 6.5);            // 100 Hz
  EXPECT_GT(inf.rate[4], 8.0);            // 250 Hz
  EXPECT_NEAR(inf.rate[10], 0.40, 0.05);  // 1 kHz
  EXPECT_GT(inf.rate[11], 1.8);           // 1.25 kHz
}

/// Far from the load only the least attenuated Floquet wave is left (the other
/// one decays by 8.686 Re μ₁/L ≈ 30–38 dB/m above 1 kHz): the transfer FRF at
/// the mid-spans d = 8 L … 66 L falls by exactly 8.686 Re μ₀/L dB/m. The
/// EN 15461 DR divides by |A(x_0)|², which also holds the near field: if
/// |A(d)|²/|A(0)|² = c e^{−2βd} in the far field, DR ≈ 8.686 β / c
/// (c = 1/2 for the Euler beam on an elastic foundation, where the
/// propagating and the evanescent wave have equal amplitude at the load). So
/// 8.686 β ≤ DR ≤ 2 × 8.686 β, and DR·c = 8.686 β up to the near-field part of
/// the sum (≈ 1/(2 Re μ₁/L) ≈ 0.1 m against c/(2β) ≈ 3 m: a few %).
TEST(DecayRate, MatchesLeastAttenuatedWaveWhereItDominates) {
  const TrackSpec spec = raildyn::testing::diff_track_a(10, 6);
  const PeriodicTrack inf(periodic_cell(spec));
  const auto d = en15461_distances(kSpacing);
  std::vector<double> x;
  for (double v : d) x.push_back(0.5 * kSpacing + v);
  for (int k : {2, 3, 4}) {  // 1.6, 2.0, 2.5 kHz bands: Re μ₁/Re μ₀ > 25
    const FrequencyBand band = third_octaves(k, k)[0];
    const double f = std::sqrt(band.first * band.second);
    const auto mu = inf.propagation_constants({f}).mu[0];
    ASSERT_GT(mu[1].real(), 25 * mu[0].real());
    const double wave = 20 * std::log10(std::numbers::e) * mu[0].real() / kSpacing;  // [dB/m]

    // Single frequency: far-field slope and intercept of 10 log10 |A|²/|A0|².
    const Eigen::MatrixXcd a = inf.receptances(0.5 * kSpacing, x, {f});
    std::vector<double> a2;
    double sx = 0, sy = 0, sxx = 0, sxy = 0;
    int m = 0;
    for (std::size_t n = 0; n < d.size(); ++n) {
      a2.push_back(std::norm(a(0, static_cast<Eigen::Index>(n))));
      if (d[n] < 8 * kSpacing - 1e-9) continue;
      const double y = 10 * std::log10(a2.back() / a2.front());
      sx += d[n], sy += y, sxx += d[n] * d[n], sxy += d[n] * y, ++m;
    }
    const double slope = (m * sxy - sx * sy) / (m * sxx - sx * sx);
    const double c = std::pow(10.0, (sy - slope * sx) / m / 10);
    EXPECT_NEAR(-slope / wave, 1.0, 1e-3) << f;
    const double dr = decay_rate_from_squares(d, a2);
    EXPECT_NEAR(dr * c / wave, 1.0, 0.06) << f;

    // The band value (10 frequencies): between 8.686 β and 1.3 × 8.686 β here (c ≈ 0.78 … 0.85).
    const double band_dr = infinite_track_decay_rate(inf, 0.5 * kSpacing, d, {band}, 10).rate[0];
    EXPECT_GT(band_dr, wave) << f;
    EXPECT_LT(band_dr, 1.3 * wave) << f;
  }
}

/// Two rails (docs/theory.md §1.12): the one-rail track `one` as a two-rail
/// track on rigid sleepers of twice its sleeper mass and roll inertia J.
constexpr double kSeat = 1.5, kRoll = 95.0;
TrackSpec two_rails_of(TrackSpec one) { return raildyn::testing::two_rails_of(one, kRoll, kSeat); }

TEST(DecayRate, PerRailOnTwoRailsIsTheSuperpositionOfTheOneRailProblems) {
  // EN 15461 on one rail of the two-rail track: force and responses on that
  // rail, A = α_LL = (α_s + α_a)/2 of the one-rail problems (the symmetric:
  // half the sleeper; the antisymmetric: the mass 2J/s² under each seat).
  // The mirror-symmetric track gives the right rail the left rail's decay
  // rate; softer pads under the right rail give it its own.
  const TrackSpec one = raildyn::testing::diff_track_a(40);
  TrackSpec anti = one;
  for (SupportSpec& s : anti.supports) s.sleeper_mass = 2 * kRoll / (kSeat * kSeat);
  const Track t1(one), ta(anti), t2(two_rails_of(one));
  const double xe = 10 * kSpacing + 0.5 * kSpacing;
  const std::vector<double> d = {0, 0.1625, 0.325, 0.65, 1.3, 2.6, 3.9, 6.5};
  const std::vector<FrequencyBand> bands = {{180, 224}, {450, 560}, {900, 1120}, {1800, 2240}};
  const int per_band = 4;
  const DecayRate left = track_decay_rate(t2, xe, d, bands, per_band, 1, 0);
  const DecayRate right = track_decay_rate(t2, xe, d, bands, per_band, 1, 1);
  std::vector<double> xr;
  for (double v : d) xr.push_back(xe + v);
  for (std::size_t b = 0; b < bands.size(); ++b) {
    std::vector<double> mean(d.size(), 0.0);
    for (double f : band_frequencies(bands[b], per_band)) {
      const Eigen::MatrixXcd s = track_receptances(t1, {xe}, xr, {f})[0], a = track_receptances(ta, {xe}, xr, {f})[0];
      for (std::size_t n = 0; n < d.size(); ++n) {
        const auto k = static_cast<Eigen::Index>(n);
        mean[n] += f * std::norm(0.5 * (s(0, k) + a(0, k)));
      }
    }
    const double expected = decay_rate_from_squares(d, mean);
    EXPECT_NEAR(left.rate[b], expected, 1e-9 * expected) << "band " << bands[b].first;
    EXPECT_NEAR(right.rate[b], left.rate[b], 1e-9 * left.rate[b]) << "band " << bands[b].first;
    std::printf("two rails, band %.0f Hz: DR %.4f dB/m\n", bands[b].first, left.rate[b]);
  }
  // Soft pads (k_p/4) under the right rail only: that rail's decay rate differs.
  TrackSpec soft = two_rails_of(one);
  for (SupportSpec& s : soft.supports) {
    SupportModel r = s.model();
    r.pad.stiffness /= 4;
    s.right_seat = r;
  }
  const Track ts(soft);
  const DecayRate sl = track_decay_rate(ts, xe, d, bands, per_band, 1, 0);
  const DecayRate sr = track_decay_rate(ts, xe, d, bands, per_band, 1, 1);
  for (std::size_t b = 0; b < bands.size(); ++b)
    std::printf("soft right pads, band %.0f Hz: DR left %.4f, right %.4f dB/m\n", bands[b].first, sl.rate[b],
                sr.rate[b]);
  // Softer pads couple that rail less to the sleeper mass and the ballast
  // damping below the rail-on-pad resonance, so its waves decay more slowly
  // there (measured 3.58 vs 6.71 dB/m at 200 Hz, 2.57 vs 3.32 at 500 Hz).
  EXPECT_LT(sr.rate[0], 0.7 * sl.rate[0]);
  EXPECT_LT(sr.rate[1], 0.9 * sl.rate[1]);
  EXPECT_THROW((void)track_decay_rate(t2, xe, d, bands, per_band, 1, 2), std::out_of_range);
  EXPECT_THROW((void)track_decay_rate(t1, xe, d, bands, per_band, 1, 1), std::out_of_range);
}

}  // namespace

/// The simulated roving-hammer measurement (time domain, one Newmark hammer
/// test per hit position, U/F by DFT) against the frequency-domain decay rate
/// of the same finite track (exact harmonic solution): they differ only by
/// Newmark's period elongation (ωΔt)²/12 and the record truncation, so they
/// agree closely in every band and the difference shrinks with Δt.
TEST(DecayRate, RovingHammerTestMatchesFrequencyDomain) {
  const TrackSpec spec = raildyn::testing::diff_track_a(60, 4);
  const Track track(spec);
  std::vector<double> d = en15461_distances(kSpacing);
  d.resize(17);                              // 0 … 16 L (10.4 m): the range fits on the 39 m track
  const auto bands = third_octaves(-10, 1);  // 100 Hz … 1.25 kHz
  const double x0 = 10.5 * kSpacing;         // a mid-span 6.8 m from the left end
  const DecayRate direct = track_decay_rate(track, x0, d, bands, 10, 2);

  HammerOptions h;
  h.duration = 0.1;         // long enough: the records have decayed (truncation error < dt error)
  h.pulse_duration = 2e-4;  // valid band (|F| ≥ 0.1 |F(0)|) up to ≈ 6.5 kHz
  h.time_step = 4e-5;
  const DecayRate coarse = roving_decay_rate(track, x0, d, bands, 10, h, 2);
  h.time_step = 2e-5;
  const DecayRate fine = roving_decay_rate(track, x0, d, bands, 10, h, 2);
  ASSERT_EQ(fine.rate.size(), bands.size());
  double err_coarse = 0, err_fine = 0;
  for (std::size_t b = 0; b < bands.size(); ++b) {
    const double ef = std::abs(fine.rate[b] - direct.rate[b]) / direct.rate[b];
    const double ec = std::abs(coarse.rate[b] - direct.rate[b]) / direct.rate[b];
    EXPECT_LT(ef, 0.02) << "band " << b << ": roving " << fine.rate[b] << " vs direct " << direct.rate[b];
    err_fine = std::max(err_fine, ef);
    err_coarse = std::max(err_coarse, ec);
  }
  EXPECT_LT(err_fine, 0.5 * err_coarse) << "the roving estimate must converge with the time step";
  std::printf("roving vs direct: max relative DR difference %.4f at dt = 4e-5 s, %.4f at 2e-5 s\n", err_coarse,
              err_fine);

  // A band above the pulse's valid band is refused, not silently wrong.
  h.pulse_duration = 2e-3;  // valid band only up to ≈ 650 Hz
  EXPECT_THROW(roving_decay_rate(track, x0, d, bands, 10, h, 2), raildyn::InputError);
}
