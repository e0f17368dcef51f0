// The seed-000 pass-by (examples/seed000_irj_passby.toml, 6 mm IRJ gap at
// 100 km/h) with the three models of the wheel across the gap (issue 18 §2;
// docs/theory.md §2.2, §3.11; docs/validation.md "Seed 000 pass-by"): the
// distributed contact (41 springs, the example), the wheel filter over the
// deformed rail (contact_filter = "wheel") and the same filter with the
// contact point from the undeformed surface (the rigid-profile filter).

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "../support/contact_runs.hpp"
#include "raildyn/io/case_reader.hpp"

namespace raildyn {
namespace {

/// The example to 1.45 m of travel (52 ms, past P2 at 51.3 ms) at time step dt.
CaseSpec passby(bool wheel_filter, double dt) {
  std::vector<std::string> o{fmt::format("solver.time_step=\"{} s\"", dt), "solver.distance=\"1.45 m\""};
  if (wheel_filter) {
    o.emplace_back("contact.springs=1");
    o.emplace_back("contact.contact_filter=\"wheel\"");
  }
  return load_case(RAILDYN_SOURCE_DIR "/examples/seed000_irj_passby.toml", o).spec;
}

std::vector<double> forces(bool wheel_filter, double dt, bool rigid = false) {
  const CaseSpec c = passby(wheel_filter, dt);
  CoupledModel m = assemble(c);
  if (rigid) raildyn::testing::make_rigid_filter(m);
  return raildyn::testing::total_forces(c, m);
}

/// Moving average over `span` samples (centred; shorter at the ends).
std::vector<double> smoothed(const std::vector<double>& f, int span) {
  std::vector<double> c(f.size() + 1, 0.0), out(f.size());
  for (std::size_t i = 0; i < f.size(); ++i) c[i + 1] = c[i] + f[i];
  const long n = static_cast<long>(f.size());
  for (long i = 0; i < n; ++i) {
    const long a = std::max(0L, i - span / 2), b = std::min(n, i - span / 2 + span);
    out[static_cast<std::size_t>(i)] =
        (c[static_cast<std::size_t>(b)] - c[static_cast<std::size_t>(a)]) / static_cast<double>(b - a);
  }
  return out;
}

double peak(const std::vector<double>& f) { return *std::max_element(f.begin(), f.end()); }

TEST(Seed000PassBy, DeformedRailEnvelopeMovesTowardTheDistributedContact) {
  // Measured (Δt = 10 µs): P_max 100.2 kN springs, 110.8 kN deformed-rail
  // filter, 539.4 kN rigid-profile filter; the force averaged over 0.1 ms
  // (10 steps, the wheel's travel of 2.8 mm) peaks at 92.9, 100.2 and
  // 224.1 kN; the largest difference of the averaged histories to the
  // springs' is 42.7 kN (deformed; the deeper unloading after the gap) and
  // 141.5 kN (rigid), a ratio of 0.30. Tolerances: deformed within 15 % of
  // the springs (raw) and 10 % (averaged); the rigid filter > 3× the springs;
  // the ratio of the largest differences < 0.4.
  const double dt = 1e-5;
  const std::vector<double> springs = forces(false, dt), deformed = forces(true, dt), rigid = forces(true, dt, true);
  ASSERT_EQ(springs.size(), deformed.size());
  ASSERT_EQ(springs.size(), rigid.size());
  const double ps = peak(springs), pd = peak(deformed), pr = peak(rigid);
  const std::vector<double> ss = smoothed(springs, 10), sd = smoothed(deformed, 10), sr = smoothed(rigid, 10);
  const double ws = peak(ss), wd = peak(sd), wr = peak(sr);
  fmt::print(
      "P_max springs {:.1f} deformed {:.1f} rigid {:.1f} kN; 0.1 ms average {:.1f} {:.1f} {:.1f} kN; worst "
      "difference to springs (averaged) deformed {:.1f} rigid {:.1f} kN\n",
      ps / 1e3, pd / 1e3, pr / 1e3, ws / 1e3, wd / 1e3, wr / 1e3, raildyn::testing::worst_difference(sd, ss) / 1e3,
      raildyn::testing::worst_difference(sr, ss) / 1e3);
  EXPECT_NEAR(pd, ps, 0.15 * ps);
  EXPECT_NEAR(wd, ws, 0.10 * ws);
  EXPECT_GT(pr, 3 * ps);
  EXPECT_LT(raildyn::testing::worst_difference(sd, ss), 0.4 * raildyn::testing::worst_difference(sr, ss));
}

TEST(Seed000PassBy, DeformedRailEnvelopeConvergesWithTheTimeStep) {
  // The contact point is chosen over the last step's deformed rail: the lag
  // is one step. Measured: the 0.1 ms average peaks at 100.2, 99.5, 99.6 kN
  // for Δt = 10, 5, 2.5 µs (changes 0.76 %, 0.17 %); the raw P_max (110.8,
  // 110.5, 107.3 kN) is the point contact alternating between the two rail
  // ends while the wheel rests on both (docs/theory.md §3.11).
  std::vector<double> averaged, raw;
  for (double dt : {1e-5, 5e-6, 2.5e-6}) {
    const std::vector<double> f = forces(true, dt);
    raw.push_back(peak(f));
    averaged.push_back(peak(smoothed(f, static_cast<int>(std::lround(1e-4 / dt)))));
  }
  fmt::print("0.1 ms average peak {:.2f} {:.2f} {:.2f} kN, raw {:.2f} {:.2f} {:.2f} kN\n", averaged[0] / 1e3,
             averaged[1] / 1e3, averaged[2] / 1e3, raw[0] / 1e3, raw[1] / 1e3, raw[2] / 1e3);
  const double d1 = std::abs(averaged[1] - averaged[0]), d2 = std::abs(averaged[2] - averaged[1]);
  EXPECT_LT(d2, d1) << "the change falls when the step halves";
  EXPECT_LT(d2, 0.005 * averaged[2]);
  EXPECT_LT(std::abs(raw[2] - raw[1]), 0.05 * raw[2]);
}

}  // namespace
}  // namespace raildyn
