// Tests of rolling_noise.hpp: the speed exponent for a power-law roughness
// (exact), the measured slope for the ISO 3095 limit spectrum, a single band
// against hand evaluation (decay integral included) and the input checks.
// Fixture: an Euler rail on a damped Winkler foundation (closed-form point
// receptance and decay rate), a rigid wheel mass, a linearised Hertz spring.
#include <gtest/gtest.h>

#include "raildyn/core/error.hpp"

#include <cmath>
#include <complex>
#include <numbers>
#include <vector>

#include "raildyn/analysis/octave.hpp"
#include "raildyn/analysis/radiation.hpp"
#include "raildyn/analysis/rolling_noise.hpp"

#include "../support/signals.hpp"

namespace raildyn::analysis {
namespace {

using raildyn::testing::message_of;
using cd = std::complex<double>;
constexpr double kPi = std::numbers::pi;

// UIC60-like Euler rail on a continuous foundation (pad + support smeared).
constexpr double kEI = 6.4e6, kMass = 60, kFoundation = 2e8 / 0.6, kLoss = 0.25;

/// First-quadrant root k of k⁴ = (mω² − s)/EI: w(0) = F (i − 1)/(4 EI k³) and
/// the propagating wave e^{ik|x|} decays by 20 log10(e) Im k dB/m.
cd beam_wavenumber(double f) {
  const double w = 2 * kPi * f;
  const cd s = kFoundation * cd(1, kLoss);
  const cd k4 = (kMass * w * w - s) / kEI;
  for (int m = 0; m < 4; ++m) {
    const cd k = std::pow(k4, 0.25) * std::pow(cd(0, 1), m);
    if (k.real() >= 0 && k.imag() > 0) return k;
  }
  return {};
}

RollingNoiseInput fixture(double speed, std::vector<double> lam, std::vector<double> lev) {
  RollingNoiseInput in;
  in.speed = speed;
  in.roughness_wavelength = std::move(lam);
  in.roughness_level = std::move(lev);
  const double kH = 1.4e9, Mw = 600, a_wheel = 0.4;
  for (const ThirdOctaveBand& b : third_octave_bands(100, 5000)) {
    const double f = b.centre, w = 2 * kPi * f, k = w / in.air.speed_of_sound;
    const cd kb = beam_wavenumber(f);
    in.frequency.push_back(f);
    in.rail_receptance.push_back((cd(0, 1) - 1.0) / (4 * kEI * kb * kb * kb));
    in.wheel_receptance.push_back(-1 / (Mw * w * w));
    in.contact_receptance.push_back(1 / kH);
    in.decay_rate.push_back(20 * std::log10(std::numbers::e) * kb.imag());
    in.rail_efficiency.push_back(0.5 * equivalent_cylinder_radiation_efficiency(f, 0.7));
    in.wheel_efficiency.push_back(circular_piston_radiation_efficiency(a_wheel, k));
    in.sleeper_transfer.push_back(0.3 / (1 + std::pow(f / 150, 2)));
    in.sleeper_efficiency.push_back(rectangular_piston_radiation_efficiency(1.25, 0.25, k));
  }
  in.rail_perimeter = 0.7;
  in.wheel_area = 2 * kPi * a_wheel * a_wheel;
  in.sleeper_area = 1.25 * 0.25;
  in.sleeper_spacing = 0.6;
  return in;
}

TEST(RollingNoise, StaticBeamReceptanceFixtureIsTheWinklerFormula) {
  // w0 = F/(8EIβ³), β = (s/4EI)^{1/4}: the fixture's receptance at ω → 0 (no loss).
  const cd k = std::pow(cd(-kFoundation / kEI), 0.25);  // principal root is first-quadrant
  const cd alpha = (cd(0, 1) - 1.0) / (4 * kEI * k * k * k);
  const double beta = std::pow(kFoundation / (4 * kEI), 0.25);
  EXPECT_NEAR(alpha.real() * 8 * kEI * beta * beta * beta, 1.0, 1e-12);
  EXPECT_NEAR(alpha.imag(), 0.0, 1e-20);
}

TEST(RollingNoise, PowerLawRoughnessGivesAnExactSpeedExponent) {
  // L_r = 10 n log10(λ / 0.01 m): every band's power ∝ V^n.
  for (double n : {2.0, 3.0}) {
    std::vector<double> lam, lev;
    for (double l = 1e-3; l < 2.0; l *= 1.2) lam.push_back(l), lev.push_back(10 * n * std::log10(l / 0.01));
    const RollingNoise a = rolling_noise(fixture(20.0, lam, lev));
    const RollingNoise b = rolling_noise(fixture(40.0, lam, lev));
    const double expected = 10 * n * std::log10(2.0);
    EXPECT_NEAR(b.totals.total_level_A - a.totals.total_level_A, expected, 1e-9) << n;
    EXPECT_NEAR(b.totals.rail_level - a.totals.rail_level, expected, 1e-9) << n;
    EXPECT_NEAR(b.totals.wheel_level_A - a.totals.wheel_level_A, expected, 1e-9) << n;
    EXPECT_NEAR(b.totals.sleeper_level_A - a.totals.sleeper_level_A, expected, 1e-9) << n;
  }
}

TEST(RollingNoise, Iso3095LimitSpectrumSpeedSlope) {
  // ISO 3095:2013 limit spectrum (as in excitation/roughness.cpp), extended
  // beyond 0.4 m at its 20 dB/decade long-wave slope for the lowest bands at 160 km/h.
  std::vector<double> lam{1.0,    0.400, 0.315, 0.250, 0.200,  0.160, 0.125, 0.100,  0.080, 0.063, 0.050,  0.040,
                          0.0315, 0.025, 0.020, 0.016, 0.0125, 0.010, 0.008, 0.0063, 0.005, 0.004, 0.00315};
  std::vector<double> lev{25.1, 17.1, 15.0, 13.0, 11.0, 9.0,  7.0,  4.9,  2.9,  0.9,   -1.1, -3.2,
                          -5.0, -5.6, -6.2, -6.8, -7.4, -8.0, -8.6, -9.2, -9.8, -10.4, -11.0};
  // Below 0.00315 m (5 kHz at 56 km/h) extend at the short-wave slope.
  lam.push_back(0.001), lev.push_back(-11.0 - 6.0 * std::log10(3.15));
  std::vector<double> x, y;
  for (double kmh : {60.0, 80.0, 100.0, 120.0, 140.0, 160.0}) {
    const RollingNoise r = rolling_noise(fixture(kmh / 3.6, lam, lev));
    x.push_back(std::log10(kmh)), y.push_back(r.totals.total_level_A);
  }
  // Least-squares slope of L_WA against log10 V.
  double mx = 0, my = 0;
  for (std::size_t i = 0; i < x.size(); ++i) mx += x[i] / x.size(), my += y[i] / y.size();
  double sxy = 0, sxx = 0;
  for (std::size_t i = 0; i < x.size(); ++i) sxy += (x[i] - mx) * (y[i] - my), sxx += (x[i] - mx) * (x[i] - mx);
  const double slope = sxy / sxx;
  RecordProperty("slope_dB_per_decade", std::to_string(slope));
  // Each band's power follows the local roughness slope (10 n log10 V for a
  // local λ^n): a mixture lies between the spectrum's short-wave 6 and
  // long-wave 20.3 dB/decade slopes. Measured: 12.8.
  EXPECT_GT(slope, 6.0);
  EXPECT_LT(slope, 20.3);
}

TEST(RollingNoise, SingleBandMatchesHandEvaluation) {
  RollingNoiseInput in;
  in.speed = 30;
  in.roughness_wavelength = {0.01, 0.1};
  in.roughness_level = {0.0, 20.0};  // at λ = 0.03 m: 20·log10(3)... linear in log λ: 9.5424 dB
  in.frequency = {1000};
  in.wheel_receptance = {cd(-2e-10, 0)};
  in.contact_receptance = {cd(7e-10, 0)};
  in.rail_receptance = {cd(-1e-9, -2e-9)};
  in.decay_rate = {3.0};
  in.rail_efficiency = {0.8};
  in.rail_perimeter = 0.7;
  const RollingNoise r = rolling_noise(in);
  const double L = 20 * std::log10(3.0), r2 = 1e-12 * std::pow(10, L / 10);
  EXPECT_NEAR(r.bands.roughness_ms[0] / r2, 1.0, 1e-12);
  const double f2 = r2 / std::norm(cd(-0.5e-9, -2e-9));
  EXPECT_NEAR(r.bands.force_ms[0] / f2, 1.0, 1e-12);
  const double w = 2 * kPi * 1000, v2 = w * w * std::norm(cd(-1e-9, -2e-9)) * f2;
  EXPECT_NEAR(r.bands.rail_velocity_ms[0] / v2, 1.0, 1e-12);
  // W = ρcσP ∫ v² e^{−2β|x|} dx with |v| falling 3 dB per metre: integrate numerically.
  double integral = 0;
  const double h = 1e-3;
  for (double x = -60 + h / 2; x < 60; x += h) integral += v2 * std::pow(10.0, -2 * 3.0 * std::abs(x) / 20) * h;
  EXPECT_NEAR(r.bands.rail_power[0] / (in.air.density * in.air.speed_of_sound * 0.8 * 0.7 * integral), 1.0, 1e-6);
  EXPECT_EQ(r.bands.wheel_power[0], 0.0);
  EXPECT_EQ(r.totals.wheel_level, -std::numeric_limits<double>::infinity());
}

TEST(RollingNoise, RejectsBandsOutsideTheRoughnessSpectrumAndSizeMismatch) {
  RollingNoiseInput in = fixture(30.0, {0.01, 0.1}, {0, 10});
  EXPECT_NE(message_of([&] { rolling_noise(in); }).find("outside the roughness spectrum"), std::string::npos);
  in = fixture(30.0, {0.001, 1.0}, {0, 10});
  in.decay_rate.pop_back();
  EXPECT_NE(message_of([&] { rolling_noise(in); }).find("decay_rate has"), std::string::npos);
}

}  // namespace
}  // namespace raildyn::analysis
