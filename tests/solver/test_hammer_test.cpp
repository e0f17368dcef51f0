// Simulated hammer test (solver/hammer_test.hpp): the FFT-ratio FRF of a
// Newmark time simulation against the direct solve (track_receptance), its
// second-order error in Δt (period elongation), the exact agreement with the
// direct solve at the trapezoidal-warped frequency, linearity, reciprocity,
// averaging of hits and the valid band of the half-sine pulse.
#include <gtest/gtest.h>

#include "raildyn/core/error.hpp"

#include <Eigen/SparseCholesky>
#include <cmath>
#include <complex>
#include <cstdio>
#include <numbers>

#include "../support/diff_track.hpp"
#include "raildyn/solver/frequency_response.hpp"
#include "raildyn/solver/hammer_test.hpp"

namespace raildyn {
namespace {

using Complex = std::complex<double>;
using testing::diff_track_a;

constexpr double kSleeper50 = 50.5 * 0.65;  // a sleeper in the middle of the 100-bay track

struct Errors {
  double magnitude = 0, phase = 0, complex = 0;  // max over the band
};

// Max errors of the simulated FRF of sensor s against the direct solve at the
// bins in [f_lo, f_hi]; `warp` evaluates the direct solve at the trapezoidal
// frequency Ω = (2/Δt) tan(ωΔt/2) instead of ω.
Errors compare(const Track& t, double x_f, double x_r, const HammerTestResult& h, std::size_t s, double f_lo,
               double f_hi, bool warp = false) {
  std::vector<double> f;
  std::vector<std::size_t> k_of;
  for (std::size_t k = 0; k < h.frequency.size(); ++k)
    if (h.frequency[k] >= f_lo && h.frequency[k] <= f_hi) {
      const double fk = h.frequency[k];
      f.push_back(warp ? std::tan(std::numbers::pi * fk * h.time_step) / (std::numbers::pi * h.time_step) : fk);
      k_of.push_back(k);
    }
  const auto direct = track_receptance(t, x_f, x_r, f);
  Errors e;
  for (std::size_t i = 0; i < f.size(); ++i) {
    const Complex a = h.frf[s][k_of[i]], b = direct[i];
    e.magnitude = std::max(e.magnitude, std::abs(std::abs(a) / std::abs(b) - 1));
    e.phase = std::max(e.phase, std::abs(std::arg(a / b)));
    e.complex = std::max(e.complex, std::abs(a - b) / std::abs(b));
  }
  return e;
}

TEST(HammerTest, AgreesWithDirectSolveInTheValidBand) {
  const Track t(diff_track_a());
  const double x_f = kSleeper50, x_t = kSleeper50 + 1.3;  // direct above a sleeper, transfer 2 bays away
  HammerOptions o;                                        // 0.2 s record, 0.2 ms half-sine of 1 kN
  // Δt = 4 µs: the transfer FRF has a deep antiresonance at ≈ 945 Hz where
  // Newmark's frequency shift of (ωΔt)²/12 ≈ 5e-5 still gives ≈ 1 % (8 % with Δt = 10 µs).
  o.time_step = 4e-6;
  const auto h = simulated_hammer_test(t, x_f, {x_f, x_t}, o);
  EXPECT_GT(h.valid_band, 1500);
  const Errors d = compare(t, x_f, x_f, h, 0, 20, 1500), tr = compare(t, x_f, x_t, h, 1, 20, 1500);
  std::printf("direct: mag %.3e phase %.3e | transfer: mag %.3e phase %.3e | valid band %.1f Hz, N_fft %zu\n",
              d.magnitude, d.phase, tr.magnitude, tr.phase, h.valid_band, h.fft_length);
  EXPECT_LT(d.magnitude, 0.02);
  EXPECT_LT(d.phase, 0.05);
  EXPECT_LT(tr.magnitude, 0.02);
  EXPECT_LT(tr.phase, 0.05);

  // Almost all the difference is Newmark's frequency warping: against the
  // direct solve at Ω = (2/Δt) tan(ωΔt/2) the simulated FRF agrees to the
  // truncation of the 0.2 s record (the weakly damped pinned-pinned waves
  // near 945 Hz have not quite died out; 0.4 s gives 7e-6 and 1.3e-4).
  const Errors dw = compare(t, x_f, x_f, h, 0, 20, 1500, true), tw = compare(t, x_f, x_t, h, 1, 20, 1500, true);
  std::printf("warped: direct %.3e transfer %.3e\n", dw.complex, tw.complex);
  EXPECT_LT(dw.complex, 1e-3);
  EXPECT_LT(tw.complex, 5e-3);
}

TEST(HammerTest, ErrorIsSecondOrderInTheTimeStep) {
  const Track t(diff_track_a());
  const double x_f = kSleeper50, x_t = kSleeper50 + 1.3;
  HammerOptions o;
  o.duration = 0.1;
  o.time_step = 1e-5;
  const auto h1 = simulated_hammer_test(t, x_f, {x_f, x_t}, o);
  o.time_step = 5e-6;
  const auto h2 = simulated_hammer_test(t, x_f, {x_f, x_t}, o);
  const Errors d1 = compare(t, x_f, x_f, h1, 0, 1400, 1500), d2 = compare(t, x_f, x_f, h2, 0, 1400, 1500);
  const Errors t1 = compare(t, x_f, x_t, h1, 1, 1400, 1500), t2 = compare(t, x_f, x_t, h2, 1, 1400, 1500);
  std::printf("halving: direct %.3e -> %.3e (%.3f), transfer %.3e -> %.3e (%.3f)\n", d1.complex, d2.complex,
              d1.complex / d2.complex, t1.complex, t2.complex, t1.complex / t2.complex);
  EXPECT_NEAR(d1.complex / d2.complex, 4.0, 0.5);
  EXPECT_NEAR(t1.complex / t2.complex, 4.0, 0.5);
}

TEST(HammerTest, IsLinearInTheForce) {
  const Track t(diff_track_a());
  HammerOptions o;
  o.duration = 0.05;
  const auto h1 = simulated_hammer_test(t, kSleeper50, {kSleeper50 + 0.3}, o);
  o.peak_force *= 2;
  const auto h2 = simulated_hammer_test(t, kSleeper50, {kSleeper50 + 0.3}, o);
  double err = 0, ref = 0;
  for (std::size_t k = 0; k < h1.frequency.size() && h1.frequency[k] <= h1.valid_band; ++k) {
    err = std::max(err, std::abs(h2.frf[0][k] - h1.frf[0][k]));
    ref = std::max(ref, std::abs(h1.frf[0][k]));
  }
  EXPECT_LT(err / ref, 1e-12);
}

TEST(HammerTest, TransferFrfsAreReciprocal) {
  const Track t(diff_track_a());
  const double a = kSleeper50 + 0.1, b = kSleeper50 + 1.4;  // inside elements, not nodes
  HammerOptions o;
  o.duration = 0.1;
  const auto ab = simulated_hammer_test(t, a, {b}, o);
  const auto ba = simulated_hammer_test(t, b, {a}, o);
  double err = 0;
  for (std::size_t k = 1; k < ab.frequency.size() && ab.frequency[k] <= ab.valid_band; ++k)
    err = std::max(err, std::abs(ab.frf[0][k] - ba.frf[0][k]) / std::abs(ab.frf[0][k]));
  EXPECT_LT(err, 1e-6);
}

TEST(HammerTest, AveragesHitsAndReportsTheValidBand) {
  const Track t(diff_track_a(20));
  const double x_f = 10.5 * 0.65;
  HammerOptions o;
  o.duration = 0.05;
  const auto single = simulated_hammer_test(t, x_f, {x_f, x_f + 0.2}, o);
  // Two hits of 1 kN and 1.1 kN given as force histories: H1 average, same FRF.
  HammerOptions oh = o;
  for (double f0 : {1e3, 1.1e3}) {
    std::vector<double> f;
    for (double tn = 0; tn <= o.pulse_duration + 1e-12; tn += o.time_step)
      f.push_back(f0 * std::sin(std::numbers::pi * tn / o.pulse_duration));
    oh.force_histories.push_back(f);
  }
  const auto avg = simulated_hammer_test(t, x_f, {x_f, x_f + 0.2}, oh);
  ASSERT_EQ(avg.frequency.size(), single.frequency.size());
  for (std::size_t s = 0; s < 2; ++s)
    for (std::size_t k = 0; k < single.frequency.size() && single.frequency[k] <= single.valid_band; ++k)
      EXPECT_LT(std::abs(avg.frf[s][k] - single.frf[s][k]), 1e-10 * std::abs(single.frf[s][k])) << k;
  // The half-sine's spectrum falls to 10 % of F(0) at ≈ 1.303/T_p; F(0) = 2 F0 T_p/π.
  const double df = single.frequency[1];
  EXPECT_NEAR(single.valid_band, 1.3033 / o.pulse_duration, 1.5 * df);
  EXPECT_NEAR(std::abs(single.force_spectrum[0]), 2 * 1e3 * o.pulse_duration / std::numbers::pi, 1e-3 * 2e3 * 2e-4);
  // Records: one sample per step, the force peak F0 at T_p/2.
  ASSERT_EQ(single.force.size(), 5001u);
  EXPECT_NEAR(single.force[10], 1e3, 1e-9);
  EXPECT_EQ(single.displacement.size(), 2u);
  EXPECT_EQ(single.acceleration[1].size(), 5001u);
  EXPECT_GT(single.displacement[0][30], 0);  // pushed down (positive)
}

// The batch (every hit one column of one Newmark loop) gives each point
// exactly what a one-point test gives it, whichever hits share the block and
// however many blocks (threads); a repeated hit is simulated once, exactly.
TEST(HammerTest, BatchOfPointsEqualsOnePointAtATimeExactly) {
  const Track t(diff_track_a(20));
  HammerOptions o;
  o.duration = 0.02;
  std::vector<double> pulse, longer;
  for (double tn = 0; tn <= 3e-4 + 1e-12; tn += o.time_step)
    pulse.push_back(800 * std::sin(std::numbers::pi * tn / 3e-4));
  for (double tn = 0; tn <= 5e-4 + 1e-12; tn += o.time_step)
    longer.push_back(1e3 * std::sin(std::numbers::pi * tn / 5e-4));
  const std::vector<HammerPointHits> points = {
      {10.5 * 0.65, {}}, {11 * 0.65 + 0.1, {pulse, longer, pulse}}, {8.5 * 0.65, {longer}}};
  const std::vector<double> sensors = {10.5 * 0.65, 11 * 0.65, 12.5 * 0.65 + 0.2};
  for (int threads : {1, 2, 3}) {
    const auto batch = simulated_hammer_tests(t, points, sensors, o, threads);
    ASSERT_EQ(batch.size(), points.size());
    for (std::size_t p = 0; p < points.size(); ++p) {
      HammerOptions one = o;
      one.force_histories = points[p].force_histories;
      const auto ref = simulated_hammer_test(t, points[p].x, sensors, one);
      EXPECT_EQ(batch[p].frf, ref.frf) << "point " << p << ", threads " << threads;
      EXPECT_EQ(batch[p].displacement, ref.displacement) << "point " << p;
      EXPECT_EQ(batch[p].acceleration, ref.acceleration) << "point " << p;
      EXPECT_EQ(batch[p].force_power, ref.force_power) << "point " << p;
      EXPECT_EQ(batch[p].valid_band, ref.valid_band) << "point " << p;
    }
  }
  EXPECT_THROW(simulated_hammer_tests(t, {}, sensors, o), raildyn::InputError);
}

// The band kernels march the same Newmark scheme as a plain one-vector loop
// with Eigen's sparse LDLᵀ and sparse products (the implementation before
// session 15): the records agree to round-off.
TEST(HammerTest, BandedBlockNewmarkEqualsAPlainSparseNewmarkToRoundOff) {
  const Track t(diff_track_a(20));
  HammerOptions o;
  o.duration = 0.05;
  const double x_f = 10.5 * 0.65 + 0.1, x_s = 11.5 * 0.65;
  const auto h = simulated_hammer_test(t, x_f, {x_s}, o);
  const int n = t.dofs();
  const double dt = o.time_step, a0 = 4 / (dt * dt), a1 = 2 / dt, a2 = 4 / dt, a3 = 1;
  const auto& M = t.mass();
  const auto& C = t.damping();
  const Eigen::SparseMatrix<double> Kh = t.stiffness() + a1 * C + a0 * M;
  const Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>, Eigen::Lower, Eigen::NaturalOrdering<int>> kh(Kh);
  const RailInterpolation pf = t.rail_at(x_f), ps = t.rail_at(x_s);
  Eigen::VectorXd load = Eigen::VectorXd::Zero(n);
  for (int k = 0; k < 4; ++k)
    if (pf.dofs[k] >= 0) load[pf.dofs[k]] += pf.w[k];
  Eigen::VectorXd u = Eigen::VectorXd::Zero(n), v = u, a = u;  // F(0) = 0: a(0) = 0
  double err = 0, peak = 0;
  for (std::size_t i = 1; i < h.force.size(); ++i) {
    Eigen::VectorXd rhs = M * (a0 * u + a2 * v + a3 * a) + C * (a1 * u + v) + load * h.force[i];
    const Eigen::VectorXd u1 = kh.solve(rhs);
    const Eigen::VectorXd an = a0 * (u1 - u) - a2 * v - a3 * a;
    v += dt * 0.5 * (a + an);
    a = an;
    u = u1;
    const double w = t.rail_value(u, ps) + t.bubble(ps, pf) * h.force[i];
    err = std::max(err, std::abs(w - h.displacement[0][i]));
    peak = std::max(peak, std::abs(w));
  }
  EXPECT_LT(err, 1e-11 * peak);
}

TEST(HammerTest, RejectsInvalidOptions) {
  const Track t(diff_track_a(10));
  HammerOptions o;
  o.duration = 0.01;
  HammerOptions bad = o;
  bad.time_step = 0;
  EXPECT_THROW(simulated_hammer_test(t, 3.0, {3.0}, bad), raildyn::InputError);
  bad = o;
  bad.pulse_duration = -1;
  EXPECT_THROW(simulated_hammer_test(t, 3.0, {3.0}, bad), raildyn::InputError);
  bad = o;
  bad.force_histories = {std::vector<double>(2000, 1.0)};  // longer than the record
  EXPECT_THROW(simulated_hammer_test(t, 3.0, {3.0}, bad), raildyn::InputError);
  EXPECT_THROW(simulated_hammer_test(t, 3.0, {}, o), raildyn::InputError);
  EXPECT_THROW(simulated_hammer_test(t, 3.0, {100.0}, o), std::out_of_range);
}

}  // namespace
}  // namespace raildyn
