// The decay rate of a simulated roving-sensor hammer test
// (roving_sensor_decay_rate, solver/decay_rate.hpp) against the analytic
// decay of an Euler–Bernoulli rail on a continuous foundation, and against
// the roving hammer (reciprocity) and the frequency-domain decay rate.
//
// Analytic model: EI w'''' − m ω² w + s(ω) w = F δ(x), s(ω) the support's
// dynamic stiffness per unit length (support_dynamic_stiffness / L of the
// closely spaced supports). With κ⁴ = (m ω² − s)/EI and κ the root with
// Re κ > 0, Im κ < 0 (outgoing, decaying waves),
//     w(x) = −F/(4 EI κ³) (i e^{−iκ|x|} + e^{−κ|x|}),
// a propagating and a near-field wave. The EN 15461 sum of |w(d_n)/w(0)|²
// at the same distances and band frequencies as the simulation gives the
// analytic decay rate.

#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <numbers>

#include "raildyn/analysis/octave.hpp"
#include "raildyn/core/error.hpp"
#include "raildyn/solver/decay_rate.hpp"
#include "raildyn/solver/hammer_test.hpp"

namespace raildyn {
namespace {

using Complex = std::complex<double>;

constexpr double kSpan = 0.05;  // support spacing [m]: 20 per bending wavelength at 2 kHz
constexpr int kBays = 800;      // 40 m of rail, clamped ends far from the hammer

// Seed-002 track A's support smeared to the 0.05 m spacing (the same foundation per metre).
SupportSpec smeared_support() {
  const double r = kSpan / 0.65;
  SupportSpec s;
  s.pad = {120e6 * r, 25e3 * r};
  s.sleeper_mass = 125.0 * r;
  s.ballast = {100e6 * r, 82e3 * r};
  return s;
}

TrackSpec continuous_track() {
  TrackSpec t;
  t.rail_model = RailModel::euler_bernoulli;
  t.section = RailSection{6.4e6, 60.0, 0.0, 0.0};
  t.length = kBays * kSpan;
  t.supports = uniform_supports(kBays, kSpan, smeared_support());
  t.elements_per_bay = 1;
  return t;
}

/// |w(d)/w(0)|² of the infinite beam on the continuous foundation at f.
double analytic_ratio2(double f, double d) {
  const double w = 2 * std::numbers::pi * f;
  const Complex s = support_dynamic_stiffness(smeared_support(), w) / kSpan;
  const Complex k4 = (60.0 * w * w - s) / 6.4e6;
  Complex kappa;
  for (int n = 0; n < 4; ++n) {
    const Complex c = std::polar(std::pow(std::abs(k4), 0.25), (std::arg(k4) + 2 * std::numbers::pi * n) / 4);
    if (c.real() > 0 && c.imag() < 0) kappa = c;
  }
  const Complex i(0, 1);
  const Complex r = (i * std::exp(-i * kappa * d) + std::exp(-kappa * d)) / (i + 1.0);
  return std::norm(r);
}

double analytic_rate(const FrequencyBand& band, const std::vector<double>& d, int per_band) {
  std::vector<double> mean(d.size(), 0.0);
  for (double f : band_frequencies(band, per_band))
    for (std::size_t n = 0; n < d.size(); ++n) mean[n] += f * analytic_ratio2(f, d[n]);
  return decay_rate_from_squares(d, mean);
}

TEST(HammerDecay, RovingSensorsMatchTheRailOnAContinuousFoundation) {
  const Track track(continuous_track());
  const double x0 = 15.0 + 0.5 * kSpan;  // a mid-span, 15 m from the left end
  std::vector<double> d;
  for (int n = 0; n <= 32; ++n) d.push_back(0.25 * n);  // 0 … 8 m every 0.25 m
  std::vector<FrequencyBand> bands;
  for (const auto& b : analysis::third_octave_bands(250, 1600)) bands.push_back({b.lower, b.upper});
  HammerOptions o;
  o.time_step = 1 / (40 * bands.back().second);
  o.duration = 0.1;
  o.pulse_duration = 0.2e-3;
  const DecayRate sim = roving_sensor_decay_rate(track, x0, d, bands, 10, o);
  const DecayRate freq = track_decay_rate(track, x0, d, bands, 10);
  ASSERT_EQ(sim.rate.size(), 9u);  // 250 Hz … 1.6 kHz
  double worst_analytic = 0, worst_freq = 0;
  for (std::size_t b = 0; b < bands.size(); ++b) {
    const double exact = analytic_rate(bands[b], d, 10);
    worst_analytic = std::max(worst_analytic, std::abs(sim.rate[b] / exact - 1));
    worst_freq = std::max(worst_freq, std::abs(sim.rate[b] / freq.rate[b] - 1));
    EXPECT_GT(exact, 0.1) << "the waves decay within the 8 m measured";
  }
  // The discrete supports (0.05 m), the finite clamped track and Newmark's
  // Δt are the only differences from the analytic beam: measured 2.5 %
  // (analytic) and 0.06 % (frequency-domain solve of the same FE track).
  EXPECT_LT(worst_analytic, 0.03);
  EXPECT_LT(worst_freq, 0.01);
}

TEST(HammerDecay, RovingSensorsEqualRovingHammerByReciprocity) {
  const Track track(continuous_track());
  const double x0 = 15.0 + 0.5 * kSpan;
  const std::vector<double> d = {0, 0.25, 0.5, 1, 2, 4};
  const std::vector<FrequencyBand> bands = {{890, 1120}};
  HammerOptions o;
  o.time_step = 1 / (40 * 1120.0);
  o.duration = 0.05;
  o.pulse_duration = 0.2e-3;
  const DecayRate a = roving_sensor_decay_rate(track, x0, d, bands, 5, o);
  const DecayRate b = roving_decay_rate(track, x0, d, bands, 5, o, 2);
  EXPECT_NEAR(a.rate[0], b.rate[0], 1e-8 * a.rate[0]);
}

TEST(HammerDecay, RovingSensorsRefuseABandAboveThePulse) {
  const Track track(continuous_track());
  HammerOptions o;
  o.time_step = 1e-5;
  o.duration = 0.01;
  o.pulse_duration = 2e-3;  // 10 % of F(0) at 650 Hz
  EXPECT_THROW(roving_sensor_decay_rate(track, 15.025, {0, 1}, {{890, 1120}}, 5, o), InputError);
}

}  // namespace
}  // namespace raildyn
