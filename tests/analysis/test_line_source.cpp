// Tests of line_source.hpp: incoherent 1/r (long line) and 1/r² (short line)
// decay with their closed-form constants, the coherent in-phase line against
// the 2D field and its radiated power (energy), and the rigid-ground image
// doubling at grazing incidence.
#include <gtest/gtest.h>

#include "raildyn/core/error.hpp"

#include <cmath>
#include <numbers>
#include <vector>

#include "raildyn/analysis/line_source.hpp"
#include "raildyn/analysis/radiation.hpp"

#include "../support/signals.hpp"

namespace raildyn::analysis {
namespace {

using raildyn::testing::message_of;
constexpr double kPi = std::numbers::pi;
using cd = std::complex<double>;

struct Sampled {
  std::vector<double> x, w;
};

/// Midpoint samples of [−L/2, L/2] with step h.
Sampled line_samples(double L, double h) {
  Sampled s;
  const int n = static_cast<int>(std::round(L / h));
  for (int i = 0; i < n; ++i) {
    s.x.push_back(-L / 2 + (i + 0.5) * L / n);
    s.w.push_back(L / n);
  }
  return s;
}

TEST(IncoherentLine, LongLineDecaysAsOneOverDistanceWithClosedFormConstant) {
  const Air air;
  const Sampled s = line_samples(4000, 0.05);
  const std::vector<double> W(s.x.size(), 1e-3);  // [W/m]
  const LineGeometry line{s.x, s.w, 0.0, Ground::none};
  for (double d : {1.0, 2.0, 4.0, 7.5}) {
    const double p2 = incoherent_line_pressure_squared(line, W, {0, d, 0}, air);
    // Finite line of length L: ρ c W' atan(L/2d)/(2π d) → ρ c W'/(4d) for L ≫ d.
    const double exact = air.density * air.speed_of_sound * 1e-3 * std::atan(2000 / d) / (2 * kPi * d);
    EXPECT_NEAR(p2 / exact, 1.0, 1e-6) << "d=" << d;
    EXPECT_NEAR(p2 / (air.density * air.speed_of_sound * 1e-3 / (4 * d)), 1.0, 3e-3) << "d=" << d;
  }
  const double p1 = incoherent_line_pressure_squared(line, W, {0, 1.0, 0}, air);
  const double p2 = incoherent_line_pressure_squared(line, W, {0, 2.0, 0}, air);
  EXPECT_NEAR(10 * std::log10(p1 / p2), 10 * std::log10(2.0), 0.01);  // 3 dB per doubling
}

TEST(IncoherentLine, ShortLineFarAwayDecaysAsOneOverDistanceSquared) {
  const Air air;
  const Sampled s = line_samples(0.5, 0.01);
  const std::vector<double> W(s.x.size(), 2e-3);
  const LineGeometry line{s.x, s.w, 0.0, Ground::none};
  for (double r : {50.0, 100.0}) {
    const double p2 = incoherent_line_pressure_squared(line, W, {0, r, 0}, air);
    EXPECT_NEAR(p2 / (air.density * air.speed_of_sound * 2e-3 * 0.5 / (4 * kPi * r * r)), 1.0, 1e-4);
  }
}

TEST(CoherentLine, UniformInPhaseLineGivesThe2DFieldAndItsPower) {
  const Air air;
  const double f = 1000, k = 2 * kPi * f / air.speed_of_sound, lambda = 2 * kPi / k;
  const Sampled s = line_samples(800, lambda / 20);
  // A rail vibrating uniformly with v = 1 mm/s, σ_V = 0.4, P = 0.6 m.
  const double sigma = 0.4, P = 0.6;
  const cd v = 1e-3;
  const cd Q = rail_volume_velocity(v, sigma, P, f, air);
  const std::vector<cd> q(s.x.size(), Q);
  const LineGeometry line{s.x, s.w, 0.0, Ground::none};
  for (double d : {1.0, 7.5}) {
    const cd p = coherent_line_pressure(line, q, f, {0, d, 0}, air);
    const cd exact = cd(0, -2 * kPi * f * air.density) * Q * cd(0, 0.25) * hankel1(0, k * d);
    EXPECT_NEAR(std::abs(p / exact), 1.0, 2e-3) << "d=" << d;
    // Energy: the intensity through a cylinder of radius d is the 2D power ρ c σ_V P ½|v|².
    // |H_0| → √(2/(πkd)) only for kd ≫ 1, so use the exact far-field intensity of the 2D field:
    // I = ½ Re(p v_r*) with v_r = ∂p/∂r / (iωρ).
    const cd dp = cd(0, -2 * kPi * f * air.density) * Q * cd(0, 0.25) * k * hankel1_derivative(0, k * d);
    const cd vr = dp / cd(0, 2 * kPi * f * air.density);
    const double W2d = 2 * kPi * d * 0.5 * std::real(exact * std::conj(vr));
    EXPECT_NEAR(W2d / (air.density * air.speed_of_sound * sigma * P * 0.5 * std::norm(v)), 1.0, 1e-9);
  }
  // Far from the line |p|² ∝ 1/d (the coherent line is a 2D source).
  const double r1 = std::norm(coherent_line_pressure(line, q, f, {0, 4, 0}, air));
  const double r2 = std::norm(coherent_line_pressure(line, q, f, {0, 8, 0}, air));
  EXPECT_NEAR(10 * std::log10(r1 / r2), 10 * std::log10(2.0), 0.05);
}

TEST(RigidGround, ImageDoublesPressureAtGrazingIncidence) {
  const Air air;
  const Sampled s = line_samples(20, 0.01);
  const std::vector<double> W(s.x.size(), 1e-3);
  const std::vector<cd> q(s.x.size(), cd(1e-4, 2e-5));
  LineGeometry free{s.x, s.w, 0.0, Ground::none};
  LineGeometry rigid{s.x, s.w, 0.0, Ground::rigid};
  const ReceiverPosition rec{1.5, 7.5, 0.0};
  // Incoherent: energy doubles (+3.01 dB); coherent: pressure doubles (+6.02 dB).
  EXPECT_NEAR(
      incoherent_line_pressure_squared(rigid, W, rec, air) / incoherent_line_pressure_squared(free, W, rec, air), 2.0,
      1e-12);
  EXPECT_NEAR(
      std::abs(coherent_line_pressure(rigid, q, 800, rec, air) / coherent_line_pressure(free, q, 800, rec, air)), 2.0,
      1e-12);
  // Raised source and receiver: the image adds less than doubling on energy average.
  rigid.source_height = 0.2;
  free.source_height = 0.2;
  const ReceiverPosition up{1.5, 7.5, 1.2};
  const double ratio =
      incoherent_line_pressure_squared(rigid, W, up, air) / incoherent_line_pressure_squared(free, W, up, air);
  EXPECT_GT(ratio, 1.9);
  EXPECT_LT(ratio, 2.0);
}

TEST(LineSourceChecks, RejectsBadInput) {
  const std::vector<double> x{0, 1}, w{1, 1}, W{1, 1};
  const LineGeometry line{x, w, 0.0, Ground::none};
  EXPECT_NE(message_of([&] {
              incoherent_line_pressure_squared(line, W, {0, 0, 0});
            }).find("coincides"),
            std::string::npos);
  const std::vector<double> W1{1};
  EXPECT_NE(message_of([&] {
              incoherent_line_pressure_squared(line, W1, {0, 1, 0});
            }).find("must be equal"),
            std::string::npos);
  EXPECT_NE(message_of([] { parse_ground("soft"); }).find("valid: rigid, none"), std::string::npos);
  EXPECT_EQ(parse_ground("rigid"), Ground::rigid);
}

}  // namespace
}  // namespace raildyn::analysis
