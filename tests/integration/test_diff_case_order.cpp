// Why the rough DIFF case (bench/cases/diff_case.toml) showed first order in
// Δt at its Δt = 2e-5 s while the smooth dip shows second order: the
// difference between two time steps is dominated by a ≈ 9.8 kHz component of
// the contact force (the zero crossings of the difference below), for which
// ωΔt = 1.2 at Δt = 2e-5 s — Newmark's period error (ωΔt)²/12 is 13 % there,
// so after a few periods its phase error is O(1) and the difference does not
// yet shrink as Δt². Once Δt resolves it (ωΔt ≤ 0.15, Δt ≤ 2.5 µs) halving
// Δt divides the difference by 4: second order, as for the dip. The component
// is there with the long-wavelength part of the roughness alone (λ ≥ 0.1 m,
// below 450 Hz), so it is not the roughness profile's interpolation
// (docs/performance.md §"The open question: first order in Δt").
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "../support/cases.hpp"
#include "raildyn/io/case_reader.hpp"

namespace raildyn {
namespace {

using testing::MemoryRecorder;
using testing::rms_difference;

// F_w1_N and F_w2_N every 1e-5 s over the first 1.5 m.
std::vector<std::vector<double>> run_at(double dt, const std::string& wavelength_min) {
  const int every = static_cast<int>(std::lround(1e-5 / dt));
  CaseSpec c = load_case(RAILDYN_SOURCE_DIR "/bench/cases/diff_case.toml",
                         {"solver.distance=\"1.5 m\"", fmt::format("solver.time_step=\"{} s\"", dt),
                          fmt::format("output.every={}", every),
                          fmt::format("irregularity.0.wavelength_min=\"{}\"", wavelength_min)})
                   .spec;
  MemoryRecorder rec;
  run(c, &rec);
  return {rec.column("F_w1_N"), rec.column("F_w2_N")};
}

TEST(DiffCase, TimeStepErrorIsSecondOrderOnceTheTenKilohertzComponentIsResolved) {
  const std::vector<double> dts{5e-6, 2.5e-6, 1.25e-6, 6.25e-7};
  std::vector<std::vector<std::vector<double>>> runs;
  for (double dt : dts) runs.push_back(run_at(dt, "20 mm"));
  for (int w = 0; w < 2; ++w) {
    std::vector<double> e;  // rms difference of Δt against Δt/2
    for (std::size_t k = 0; k + 1 < runs.size(); ++k) {
      ASSERT_EQ(runs[k][w].size(), runs[k + 1][w].size());
      e.push_back(rms_difference(runs[k][w], runs[k + 1][w]));
    }
    // Measured: 3.3 / 4.4 (wheel 1 / 2) from 5 to 2.5 µs, then 3.9 / 3.9.
    EXPECT_GT(e[1] / e[2], 3.5) << "wheel " << w + 1;
    EXPECT_LT(e[1] / e[2], 4.5) << "wheel " << w + 1;
    std::printf("wheel %d: rms differences %.3g %.3g %.3g N, ratios %.2f %.2f\n", w + 1, e[0], e[1], e[2], e[0] / e[1],
                e[1] / e[2]);
  }
  // The difference oscillates at ≈ 9.8 kHz (upward zero crossings per second).
  const std::vector<double>& a = runs[2][0];
  const std::vector<double>& b = runs[3][0];
  int crossings = 0;
  for (std::size_t i = 1; i < a.size(); ++i)
    if (a[i - 1] - b[i - 1] < 0 && a[i] - b[i] >= 0) ++crossings;
  const double frequency = crossings / (1e-5 * static_cast<double>(a.size()));
  EXPECT_GT(frequency, 8e3);
  EXPECT_LT(frequency, 12e3);
  // With the roughness cut at 0.1 m (nothing above 450 Hz) the difference is
  // as large: the component is not excited by the short wavelengths.
  const std::vector<double> lw1 = run_at(1.25e-6, "0.1 m")[0], lw2 = run_at(6.25e-7, "0.1 m")[0];
  const double e_lw = rms_difference(lw1, lw2), e_full = rms_difference(a, b);
  EXPECT_GT(e_lw, 0.5 * e_full);
  std::printf("%.0f Hz; rms difference 1.25 vs 0.625 us: %.3g N (to 20 mm), %.3g N (to 0.1 m)\n", frequency, e_full,
              e_lw);
}

}  // namespace
}  // namespace raildyn
