// The wheel's contact over the rail surface (issue 18 §2; docs/theory.md
// §2.2, §3.11): contact_filter = "wheel" and the distributed contact
// (springs across the patch) in runs, against the point contact, each other,
// and the Hertz law they must reproduce on a uniform contact.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "../support/cases.hpp"
#include "../support/contact_runs.hpp"
#include "raildyn/contact/hertz.hpp"
#include "raildyn/core/error.hpp"
#include "raildyn/simulation/contact_model.hpp"

namespace raildyn {
namespace {

constexpr double kRadius = 0.46;  // wheel radius [m]
constexpr double kSpeed = 100 / 3.6;

struct Series {
  std::vector<double> t, force;
  testing::MemoryRecorder rec;
};

/// Track A, vehicle B at 100 km/h from 29.7 m for 8 ms (over the flagship dip).
CaseSpec dip_case() {
  CaseSpec c = testing::diff_case(kSpeed, 0.008, 1e-5);
  c.vehicle.position = 29.7;
  c.contact.wheel_radius = kRadius;
  return c;
}

Series run_case(const CaseSpec& c, int springs = 1) {
  Series s;
  run(c, &s.rec);
  s.t = s.rec.column("t_s");
  if (springs == 1) {
    s.force = s.rec.column("F_w1_N");
  } else {
    s.force.assign(s.t.size(), 0.0);
    for (int k = 1; k <= springs; ++k) {
      const std::vector<double> f = s.rec.column("F_w1." + std::to_string(k) + "_N");
      EXPECT_EQ(f.size(), s.t.size());
      for (std::size_t i = 0; i < f.size(); ++i) s.force[i] += f[i];
    }
  }
  return s;
}

double static_load() { return testing::diff_case(kSpeed, 0.01).vehicle.wheels.front().static_load; }

TEST(DistributedContact, UniformContactGivesTheHertzLaw) {
  // Σ k_s (δ − ξ_k²/ρ)₊ → C_H δ^{3/2}: within 1 % for 0.5 … 2.5 times the
  // static compression with 41 springs over twice the patch, and the error
  // falls at least 3× when the spacing halves (second order).
  const CaseSpec c = dip_case();
  const double w = static_load(), patch = contact_patch_length(c.contact, w);
  const double ch = c.contact.coefficient, d0 = hertz_compression(ch, w);
  auto worst = [&](int n) {
    const DistributedContact d = distributed_contact(ch, patch, w, n, 2 * patch);
    double e = 0;
    for (double f = 0.5; f <= 2.5; f += 0.01) {
      const double delta = f * d0, hertz = ch * std::pow(delta, 1.5);
      e = std::max(e, std::abs(distributed_force(d, delta) - hertz) / hertz);
    }
    return e;
  };
  const double e41 = worst(41), e81 = worst(81);
  EXPECT_LT(e41, 0.01) << e41;
  EXPECT_LT(e81, e41 / 3) << e81 << " vs " << e41;
  // The loaded length at the static load is Hertz's 2a (ρ = a₀²/δ₀).
  const DistributedContact d = distributed_contact(ch, patch, w, 41, 2 * patch);
  EXPECT_NEAR(2 * std::sqrt(d.curvature_radius * d0), patch, 1e-12);
}

TEST(DistributedContact, BadParametersAreInputErrors) {
  EXPECT_THROW(distributed_contact(9.3e10, 0.012, 66e3, 4, 0.024), InputError);
  EXPECT_THROW(distributed_contact(9.3e10, 0.012, 66e3, 1, 0.024), InputError);
  EXPECT_THROW(distributed_contact(9.3e10, 0.012, 66e3, 41, 0.0), InputError);
  EXPECT_THROW(distributed_contact(0.0, 0.012, 66e3, 41, 0.024), InputError);
}

TEST(WheelFilterRun, OnSmoothRailItIsThePointContact) {
  // The envelope of a flat surface is the surface, touching under the centre:
  // the run is the point contact's, bit for bit.
  CaseSpec point = dip_case();
  point.duration = 0.003;
  CaseSpec wheel = point;
  wheel.contact.wheel_filter = true;
  const Series a = run_case(point), b = run_case(wheel);
  ASSERT_EQ(a.force.size(), b.force.size());
  for (std::size_t i = 0; i < a.force.size(); ++i) EXPECT_EQ(a.force[i], b.force[i]) << i;
}

TEST(DistributedContactRun, CarriesTheStaticLoad) {
  // The springs' static forces add up to the wheel load; the outer ones
  // carry nothing.
  CaseSpec c = dip_case();
  c.duration = 1e-5;
  c.contact.springs = 41;
  const Series s = run_case(c, 41);
  EXPECT_NEAR(s.force.front(), static_load(), 1e-9 * static_load());
  EXPECT_EQ(s.rec.column("F_w1.1_N").front(), 0.0);
  EXPECT_GT(s.rec.column("F_w1.21_N").front(), 0.0);
}

/// The largest difference of the two contact models' force histories and of
/// their peaks [N], and the force range of the wheel filter's [N], on a cosine
/// dip of depth A and length L centred at x = 29.9 m.
struct Comparison {
  double worst, peak_difference, range;
};
Comparison compare_on_dip(double depth, double length) {
  CaseSpec wheel = dip_case();
  wheel.vehicle.position = 29.9 - 0.5 * length - 0.2;
  wheel.irregularities = {CosineDipSpec{depth, length, 29.9 - 0.5 * length}};
  wheel.contact.wheel_filter = true;
  CaseSpec spread = wheel;
  spread.contact.wheel_filter = false;
  spread.contact.springs = 41;
  const Series a = run_case(wheel), b = run_case(spread, 41);
  EXPECT_EQ(a.force.size(), b.force.size());
  const auto [lo, hi] = std::minmax_element(a.force.begin(), a.force.end());
  double worst = 0;
  for (std::size_t i = 0; i < a.force.size(); ++i) worst = std::max(worst, std::abs(a.force[i] - b.force[i]));
  const double peak_b = *std::max_element(b.force.begin(), b.force.end());
  return {worst, std::abs(peak_b - *hi), *hi - *lo};
}

TEST(DistributedContactRun, AgreesWithTheWheelFilterOnAShortDip) {
  // Both apply on a dip the wheel can follow (curvature 2π²A/L² < 1/R) on
  // continuous rail. The filter's point contact sees the profile at one
  // point, the distributed contact averages it over the patch (2a = 10.8 mm
  // here): they agree as the dip grows long against the patch. Measured (100
  // km/h, track A, vehicle B): the peaks agree within 0.2 % on the flagship
  // 0.1 mm × 40 mm dip and on a 0.2 mm × 80 mm one (110 and 112 N of 94 kN);
  // the force histories differ by up to 27 % of the force range at 40 mm
  // (3.7 patch lengths) and 6.3 % at 80 mm (7.4), 4.3× less, as a patch
  // average differs from the point value by O((a/L)²). Tolerances: peaks 1 %,
  // history at 80 mm 8 % of the range, the ratio > 3.
  const Comparison s = compare_on_dip(0.1e-3, 0.04), l = compare_on_dip(0.2e-3, 0.08);
  const double w = static_load();
  EXPECT_GT(l.range, 0.2 * w);  // the dips are seen
  EXPECT_GT(s.range, 0.2 * w);
  EXPECT_LT(s.peak_difference, 0.01 * (w + s.range)) << "40 mm: peaks differ by " << s.peak_difference << " N";
  EXPECT_LT(l.peak_difference, 0.01 * (w + l.range)) << "80 mm: peaks differ by " << l.peak_difference << " N";
  EXPECT_LT(l.worst, 0.08 * l.range) << "80 mm: worst " << l.worst << " N of range " << l.range << " N";
  EXPECT_GT(s.worst / s.range, 3 * l.worst / l.range)
      << "40 mm: " << s.worst << " N of " << s.range << " N; 80 mm: " << l.worst << " N of " << l.range << " N";
}

/// Track A cut at mid-span x = 30.3 m by a free joint (no springs, a
/// fishplate of 2 × 2 bolts) with a gap g; the wheel starts 0.2 m before it.
CaseSpec gap_case(double gap) {
  CaseSpec c = dip_case();
  c.vehicle.position = 30.1;
  c.duration = 0.012;
  JointSpec j;
  j.position = 30.3;
  j.gap = gap;
  j.type = JointType::fishplate;
  j.rotational_stiffness = 0;
  j.shear_stiffness = 0;
  j.bending_stiffness = 2 * 210e9 * 4.4e-6;  // two bars of I = 4.4e-6 m^4
  j.mass_per_length = 2 * 18.0;
  j.length = 0.48;
  j.bolt_stiffness = 500e6;
  j.bolts_per_side = 2;
  c.track.joints = {j};
  return c;
}

TEST(DistributedContactRun, SpringsOverTheGapCarryNothing) {
  const double g = 6e-3;
  CaseSpec c = gap_case(g);
  c.contact.springs = 41;
  const Series s = run_case(c, 41);
  const DistributedContact d =
      distributed_contact(c.contact.coefficient, contact_patch_length(c.contact, static_load()), static_load(), 41,
                          2 * contact_patch_length(c.contact, static_load()));
  int seen = 0;
  for (int k = 0; k < 41; ++k) {
    const std::vector<double> f = s.rec.column("F_w1." + std::to_string(k + 1) + "_N");
    for (std::size_t i = 0; i < s.t.size(); ++i) {
      const double x = c.vehicle.position + kSpeed * s.t[i] + d.position[k];
      if (x > 30.3 - 0.5 * g + 1e-9 && x < 30.3 + 0.5 * g - 1e-9) {
        EXPECT_EQ(f[i], 0.0) << "spring " << k + 1 << " at x = " << x;
        ++seen;
      }
    }
  }
  EXPECT_GT(seen, 100);
  // The wheel stays on the rail and is struck at the far rail end.
  const double pmax = *std::max_element(s.force.begin(), s.force.end());
  EXPECT_GT(pmax, 1.1 * static_load());
}

TEST(WheelFilterRun, CrossesAGapWiderThanThePatch) {
  // 10 mm > 2a: refused for the point contact by the reader; with the wheel
  // filter the wheel bridges it (touching an edge) and is struck at the far end.
  CaseSpec c = gap_case(10e-3);
  c.contact.wheel_filter = true;
  const Series s = run_case(c);
  const double pmax = *std::max_element(s.force.begin(), s.force.end());
  const double pmin = *std::min_element(s.force.begin(), s.force.end());
  EXPECT_TRUE(std::isfinite(pmax));
  EXPECT_GT(pmax, 1.1 * static_load());
  EXPECT_GE(pmin, 0.0);
}

TEST(WheelFilterRun, OverTheDeformedRailItIsTheRigidFilterUntilAGapIsInTheWindow) {
  // A 0.1 mm × 40 mm dip before a 6 mm gap: until the gap enters the ±20 mm
  // search (the wheel centre 20 mm before the left rail end, t = 6.4 ms) the
  // contact over the deformed rail is the rigid-profile filter's bit for bit;
  // over the gap the deformed rail decides on which rail end the wheel rests
  // (here: the far end, higher than the pressed near one, before mid-gap).
  CaseSpec c = gap_case(6e-3);
  c.irregularities = {CosineDipSpec{0.1e-3, 0.04, 30.15}};
  c.contact.wheel_filter = true;
  c.duration = 0.006;
  CoupledModel deformed = assemble(c), rigid = assemble(c);
  raildyn::testing::make_rigid_filter(rigid);
  const std::vector<double> a = raildyn::testing::total_forces(c, deformed),
                            b = raildyn::testing::total_forces(c, rigid);
  ASSERT_EQ(a.size(), b.size());
  const auto [lo, hi] = std::minmax_element(a.begin(), a.end());
  EXPECT_GT(*hi - *lo, 0.2 * static_load()) << "the dip is seen";
  for (std::size_t i = 0; i < a.size(); ++i) ASSERT_EQ(a[i], b[i]) << i;
  c.duration = 0.012;
  const std::vector<double> over = raildyn::testing::total_forces(c, deformed),
                            rigid_over = raildyn::testing::total_forces(c, rigid);
  EXPECT_GT(raildyn::testing::worst_difference(over, rigid_over), 0.1 * static_load()) << "over the gap they differ";
}

}  // namespace
}  // namespace raildyn
