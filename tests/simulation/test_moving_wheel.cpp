// The coupled time-domain run: the pitfalls of SPEC §4 and convergence.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "../support/cases.hpp"

namespace raildyn {
namespace {

using testing::amplitude_at;
using testing::diff_case;
using testing::MemoryRecorder;

constexpr double kSpeed = 100 / 3.6;  // [m/s]
constexpr double kBay = 0.65;         // [m]

double max_of(const std::vector<double>& v) { return *std::max_element(v.begin(), v.end()); }

/// Contact force over a whole number of bays after the first `skip` bays.
std::vector<double> smooth_force(CaseSpec c, int bays, int skip) {
  c.duration = (bays + skip) * kBay / c.vehicle.speed;
  MemoryRecorder rec;
  run(c, &rec);
  std::vector<double> f = rec.column("F_w1_N");
  const auto first = static_cast<std::size_t>(std::lround(skip * kBay / c.vehicle.speed / c.time.time_step));
  const auto count = static_cast<std::size_t>(std::lround(bays * kBay / c.vehicle.speed / c.time.time_step));
  return {f.begin() + static_cast<long>(first), f.begin() + static_cast<long>(first + count)};
}

TEST(MovingWheel, SmoothTrackForceAveragesStaticLoadWithRippleAtSleeperPassing) {
  // On a smooth track the only excitation is the periodic support: the force
  // averages the static load and oscillates at v/L and its harmonics.
  CaseSpec c = diff_case(kSpeed, 0);
  const std::vector<double> f = smooth_force(c, 8, 3);
  double mean = 0;
  for (double v : f) mean += v;
  mean /= static_cast<double>(f.size());
  EXPECT_NEAR(mean, 66.2e3, 0.002 * 66.2e3);
  const double dt = c.time.time_step, fs = kSpeed / kBay;
  const double a1 = amplitude_at(f, dt, fs);
  EXPECT_GT(a1, 100.0) << "sleeper-passing ripple must be visible";
  EXPECT_GT(a1, 2 * amplitude_at(f, dt, 2 * fs)) << "v/L dominates";
}

TEST(MovingWheel, NoNodePassingRippleAtSpeedOverElementLength) {
  // SPEC §4: a wrong interpolation under the wheel adds a force oscillation
  // at v/ℓ_e. With n elements per bay v/ℓ_e is the n-th harmonic of v/L, which
  // the periodic supports excite too; so compare that harmonic with the one
  // of a mesh twice as fine, where it is not a node-passing frequency.
  for (RailModel rail : {RailModel::timoshenko, RailModel::euler_bernoulli})
    for (int n : {6, 12}) {
      CaseSpec c = diff_case(kSpeed, 0);
      c.track.rail_model = rail;
      c.track.elements_per_bay = n;
      const std::vector<double> coarse = smooth_force(c, 8, 3);
      c.track.elements_per_bay = 2 * n;
      const std::vector<double> fine = smooth_force(c, 8, 3);
      const double dt = c.time.time_step, fs = kSpeed / kBay;
      const double a1 = amplitude_at(fine, dt, fs);
      const double spurious = std::abs(amplitude_at(coarse, dt, n * fs) - amplitude_at(fine, dt, n * fs));
      EXPECT_LT(spurious, 0.015 * a1) << n << " elements per bay";
      EXPECT_LT(spurious, 2e-4 * 66.2e3) << n << " elements per bay";
    }
}

TEST(MovingWheel, SlowRunOnSmoothTrackStaysAtTheStaticLoadFromTheFirstStep) {
  // Inconsistent start (SPEC §4): a wrong initial state makes the wheel bounce.
  CaseSpec c = diff_case(1.0, 0.05);
  MemoryRecorder rec;
  run(c, &rec);
  const std::vector<double> f = rec.column("F_w1_N");
  ASSERT_GT(f.size(), 100u);
  for (std::size_t i = 0; i < f.size(); ++i) ASSERT_NEAR(f[i], 66.2e3, 1e-3 * 66.2e3) << "step " << i;
}

TEST(MovingWheel, CompressionObeysTheSignConvention) {
  // δ = z_contact − w_rail(x) − r(x) with the rigid wheel (contact DOF = wheel).
  CaseSpec c = diff_case(kSpeed, 0.02);
  c.vehicle.wheels[0].model = WheelModel::rigid;
  c.vehicle.position = 29.7;
  c.irregularities = {testing::flagship_dip()};
  MemoryRecorder rec;
  run(c, &rec);
  const auto x = rec.column("x_w1_m"), zw = rec.column("zw_w1_m"), zr = rec.column("zr_w1_m"),
             d = rec.column("delta_w1_m"), f = rec.column("F_w1_N");
  const CosineDip dip(0.1e-3, 0.04, 29.88);
  for (std::size_t i = 0; i < x.size(); ++i) {
    EXPECT_NEAR(d[i], zw[i] - zr[i] - dip.depth(x[i]), 1e-12);
    EXPECT_NEAR(f[i], 9.3e10 * std::pow(std::max(d[i], 0.0), 1.5), 1e-6 * 66.2e3);
  }
}

double dip_peak(double dt, int elements = 6, RailModel rail = RailModel::timoshenko) {
  CaseSpec c = diff_case(kSpeed, 0.06, dt);
  c.vehicle.position = 29.0;
  c.track.elements_per_bay = elements;
  c.track.rail_model = rail;
  c.irregularities = {testing::flagship_dip()};
  return run(c, nullptr).wheels[0].max_force;
}

TEST(MovingWheel, HalvingTheTimeStepChangesPeakForceByLessThanOnePercent) {
  const double p1 = dip_peak(2e-5), p2 = dip_peak(1e-5);
  EXPECT_LT(std::abs(p1 - p2), 0.01 * p2) << p1 << " vs " << p2;
  EXPECT_GT(p2, 1.3 * 66.2e3) << "the dip must give an impact";
}

TEST(MovingWheel, DoublingElementsPerBayChangesPeakForceByLessThanOnePercent) {
  for (RailModel rail : {RailModel::timoshenko, RailModel::euler_bernoulli}) {
    const double p1 = dip_peak(2e-5, 6, rail), p2 = dip_peak(2e-5, 12, rail);
    EXPECT_LT(std::abs(p1 - p2), 0.01 * p2) << p1 << " vs " << p2;
  }
}

TEST(MovingWheel, TimeIntegrationConvergesWithoutLaggedCoupling) {
  // Lagged coupling (contact position or irregularity taken from the previous
  // step) shifts the force by ≈ Δt·dF/dt, a first-order error. Evaluated at
  // the new time level the error is second order in Δt (Euler rail: smooth in
  // time; a Timoshenko rail crosses slope jumps at nodes) and far below that.
  auto force_at = [](double dt, double* rate) {
    CaseSpec c = diff_case(kSpeed, 0.004, dt);
    c.track.rail_model = RailModel::euler_bernoulli;
    c.vehicle.position = 29.85;
    c.irregularities = {CosineDipSpec{0.02e-3, 0.04, 29.88}};
    MemoryRecorder rec;
    run(c, &rec);
    const auto t = rec.column("t_s"), f = rec.column("F_w1_N");
    const auto k = static_cast<std::size_t>(std::lround(0.002 / dt));  // t* = 2 ms
    EXPECT_NEAR(t[k], 0.002, 1e-12);
    if (rate) *rate = std::abs(f[k + 1] - f[k - 1]) / (2 * dt);
    return f[k];
  };
  double rate = 0;
  const double f1 = force_at(4e-5, &rate), f2 = force_at(2e-5, nullptr), f3 = force_at(1e-5, nullptr);
  const double order = std::log2(std::abs(f1 - f2) / std::abs(f2 - f3));
  EXPECT_GT(order, 1.7) << "forces " << f1 << ", " << f2 << ", " << f3;
  EXPECT_LT(std::abs(f1 - f2), 0.02 * 4e-5 * rate) << "error vs one-step lag " << 4e-5 * rate << " N";
}

TEST(MovingWheel, LossOfContactGivesExactlyZeroForceAndTheRunRecovers) {
  CaseSpec c = diff_case(150 / 3.6, 0.08);
  c.vehicle.position = 29.0;
  c.vehicle.wheels[0].model = WheelModel::rigid;
  c.irregularities = {CosineDipSpec{1.0e-3, 0.05, 29.88}};
  MemoryRecorder rec;
  const RunSummary s = run(c, &rec);
  EXPECT_GT(s.wheels[0].contact_loss, 1e-4);
  EXPECT_EQ(s.wheels[0].min_force, 0.0);
  const auto f = rec.column("F_w1_N"), d = rec.column("delta_w1_m");
  long zero = 0;
  for (std::size_t i = 0; i < f.size(); ++i) {
    ASSERT_GE(f[i], 0.0);
    if (d[i] <= 0) {
      EXPECT_EQ(f[i], 0.0);
      ++zero;
    }
  }
  EXPECT_NEAR(zero * c.time.time_step, s.wheels[0].contact_loss, 1.5 * c.time.time_step);
  EXPECT_NEAR(f.back(), 66.2e3, 0.1 * 66.2e3) << "contact is regained after the dip";
}

TEST(MovingWheel, BogieWheelsBothAverageTheirStaticLoad) {
  CaseSpec c = diff_case(kSpeed, 0);
  c.vehicle.position = 24.0;
  c.vehicle.wheels = {testing::diff_wheel_b("w1", 0.0), testing::diff_wheel_b("w2", -2.9)};
  c.duration = 9 * kBay / kSpeed;
  MemoryRecorder rec;
  const RunSummary s = run(c, &rec);
  ASSERT_EQ(s.wheels.size(), 2u);
  for (const char* w : {"F_w1_N", "F_w2_N"}) {
    const auto f = rec.column(w);
    double mean = 0;
    const std::size_t first = f.size() / 3;
    for (std::size_t i = first; i < f.size(); ++i) mean += f[i];
    mean /= static_cast<double>(f.size() - first);
    EXPECT_NEAR(mean, 66.2e3, 0.005 * 66.2e3) << w;
  }
  EXPECT_NEAR(rec.column("x_w1_m").front() - rec.column("x_w2_m").front(), 2.9, 1e-12);
}

TEST(MovingWheel, RecordsEveryNthStepButTracksExtremesOverAll) {
  CaseSpec c = diff_case(kSpeed, 0.03);
  c.vehicle.position = 29.5;
  c.irregularities = {testing::flagship_dip()};
  MemoryRecorder all, some;
  const RunSummary a = run(c, &all);
  c.output.every = 7;
  const RunSummary b = run(c, &some);
  EXPECT_EQ(a.wheels[0].max_force, b.wheels[0].max_force);
  EXPECT_EQ(some.rows.size(), 1 + all.rows.size() / 7);
  EXPECT_EQ(a.wheels[0].max_force, max_of(all.column("F_w1_N")));
}

}  // namespace
}  // namespace raildyn
