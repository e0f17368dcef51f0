// The DIFF benchmark case (bench/cases/diff_case.toml: vehicle D on DIFF
// track B, ISO 3095 roughness to 20 mm, 160 km/h) is converged in the time
// step at its Δt = 2e-5 s to the stated tolerance: the contact force
// histories at 4e-5, 2e-5 and 1e-5 s are compared on the common time grid.
//
// The first 8 m of the 39 m run: the time-step error is a property of the
// frequency content (roughness bands to 2.2 kHz, the wheel–track resonances),
// which is the same on every stretch of the statistically uniform roughness,
// so a shorter stretch tests the same thing (it contains ≥ 20 wavelengths of
// the longest band, 0.4 m, and both wheels see the roughness from the start).
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "../support/cases.hpp"
#include "raildyn/io/case_reader.hpp"

namespace raildyn {
namespace {

using testing::MemoryRecorder;
using testing::rms_difference;

struct Histories {
  std::vector<double> w1, w2;  // F_w1_N, F_w2_N at t = n · 4e-5 s
};

constexpr double kDt = 2e-5;  // the case's time step [s]

Histories run_at(double dt) {
  const int every = static_cast<int>(std::lround(2 * kDt / dt));
  CaseSpec c = load_case(RAILDYN_SOURCE_DIR "/bench/cases/diff_case.toml",
                         {"solver.distance=\"8 m\"", fmt::format("solver.time_step=\"{} s\"", dt),
                          fmt::format("output.every={}", every)})
                   .spec;
  MemoryRecorder rec;
  run(c, &rec);
  return {rec.column("F_w1_N"), rec.column("F_w2_N")};
}

double rms_dynamic(const std::vector<double>& a) {
  double mean = 0;
  for (double v : a) mean += v;
  mean /= static_cast<double>(a.size());
  double s = 0;
  for (double v : a) s += (v - mean) * (v - mean);
  return std::sqrt(s / static_cast<double>(a.size()));
}

TEST(DiffCase, ContactForceIsConvergedInTheTimeStep) {
  const Histories coarse = run_at(2 * kDt), mid = run_at(kDt), fine = run_at(kDt / 2);
  ASSERT_EQ(mid.w1.size(), fine.w1.size());
  ASSERT_EQ(coarse.w1.size(), fine.w1.size());
  for (int w = 0; w < 2; ++w) {
    const auto& c = w == 0 ? coarse.w1 : coarse.w2;
    const auto& m = w == 0 ? mid.w1 : mid.w2;
    const auto& f = w == 0 ? fine.w1 : fine.w2;
    const double dyn = rms_dynamic(f);
    EXPECT_GT(dyn, 1e3) << "the roughness must excite a dynamic force of some kN";
    const double e_mid = rms_difference(m, f), e_coarse = rms_difference(c, m);
    const double pmax_m = *std::max_element(m.begin(), m.end()), pmax_f = *std::max_element(f.begin(), f.end());
    // Δt = 2e-5 s: the force history differs from Δt/2 by < 4 % of its dynamic
    // rms (measured 3.0 % and 2.9 %), the maximum by < 1 % (0.4 %, 0.06 %).
    EXPECT_LT(e_mid, 0.04 * dyn) << "wheel " << w + 1;
    EXPECT_LT(std::abs(pmax_m - pmax_f), 0.01 * pmax_f) << "wheel " << w + 1;
    // Converging: halving Δt divides the difference by ≈ 2 here (measured 1.8
    // and 2.2, 2.0 one halving further): the pre-asymptotic range of a ≈ 9.8
    // kHz component (ωΔt = 1.2 at 2e-5 s); from Δt = 2.5 µs on the ratio is 4,
    // second order (test_diff_case_order.cpp, docs/performance.md).
    // Asserted: the ratio exceeds 1.5.
    EXPECT_GT(e_coarse / e_mid, 1.5) << "wheel " << w + 1;
    std::printf(
        "wheel %d: dynamic rms %.1f N, rms diff (dt vs dt/2) %.2f N = %.3f %%, ratio %.2f, Pmax %.1f vs %.1f N\n",
        w + 1, dyn, e_mid, 100 * e_mid / dyn, e_coarse / e_mid, pmax_m, pmax_f);
  }
}

}  // namespace
}  // namespace raildyn
