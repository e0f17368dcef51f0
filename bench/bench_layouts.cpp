// Per-step benchmarks of the Newmark step on non-uniform track layouts
// (issue 16, never asserted: the machine is shared; the lead runs them):
//   uniform  — DIFF track A, 200 bays, 6 elements per bay, vehicle B of the
//              flagship example (examples/flagship_diff_dip.toml), Δt = 2e-5 s;
//   zones    — the same with 10 zones of 20 sleepers, each with its own pad
//              and ballast values (±20 %), so no two neighbouring zones share
//              a support model;
//   voids    — the zoned track with 5 voided sleepers (gaps 0.5–2 mm) around
//              the wheel's path: the nonlinear supports are solved with the
//              contact in every step (docs/theory.md §1.9).
//   The zoned track (and the voided one) also has the 2 rail joints
//   on the wheel's path: an elastic hinge at x = 60.45 m and the insulated
//   fishplate joint of examples/welded_and_insulated_joint.toml (5 mm gap,
//   0.6 m bar on 4 bolts) at x = 65 m, both at mid-span.
// Issue 16's targets: zones + joints ≤ 1.2 × uniform per step, voids ≤ 1.5 ×.
//
//   build/bench/bench_layouts [--benchmark_repetitions=5]
#include <benchmark/benchmark.h>

#include "yardstick.hpp"

#include <memory>

#include "raildyn/io/case_reader.hpp"
#include "raildyn/simulation/case.hpp"
#include "raildyn/solver/static_equilibrium.hpp"
#include "raildyn/solver/time_integrator.hpp"

namespace {

constexpr int kBays = 200;
constexpr double kSpacing = 0.65;

// which: 0 uniform, 1 zones + joints, 2 zones + joints + voids,
// 3 zones only, 4 zones + voids (no joints): separates what the joints cost
// (a fishplate widens the band of the whole K̂, solver/banded.hpp).
raildyn::CoupledModel layout(int which) {
  const bool joints = which == 1 || which == 2;
  const bool voids = which == 2 || which == 4;
  raildyn::CaseSpec spec = raildyn::load_case(RAILDYN_SOURCE_DIR "/examples/flagship_diff_dip.toml").spec;
  spec.irregularities.clear();
  raildyn::CoupledModel m = raildyn::assemble(spec);
  raildyn::TrackSpec t = m.track.spec();
  const raildyn::SupportSpec base = t.supports.front();
  t.length = kBays * kSpacing;
  t.supports = raildyn::uniform_supports(kBays, kSpacing, base);
  if (which >= 1)
    for (int i = 0; i < kBays; ++i) {
      const int zone = i / (kBays / 10);
      const double f = 0.8 + 0.4 * zone / 9.0 + (zone % 2 ? 0.05 : 0.0);
      t.supports[i].pad.stiffness = base.pad.stiffness * f;
      t.supports[i].ballast.stiffness = base.ballast.stiffness * (2.0 - f);
    }
  if (joints) {
    raildyn::JointSpec hinge;
    hinge.position = 93 * kSpacing;
    hinge.rotational_stiffness = 5e6;  // [N m/rad]
    hinge.shear_stiffness = 2e9;       // [N/m]
    raildyn::JointSpec fish;
    fish.type = raildyn::JointType::fishplate;
    fish.position = 100 * kSpacing;
    fish.gap = 5e-3;
    fish.rotational_stiffness = fish.shear_stiffness = 0;
    fish.bending_stiffness = 1.7e6;
    fish.mass_per_length = 32;
    fish.length = 0.6;
    fish.bolt_stiffness = 5e8;
    t.joints = {hinge, fish};
  }
  if (voids) {
    const double gaps[5] = {0.5e-3, 1e-3, 1.5e-3, 2e-3, 0.5e-3};
    for (int k = 0; k < 5; ++k) t.supports[95 + 2 * k].ballast_gap = gaps[k];
  }
  t.non_periodic.clear();
  m.track = raildyn::Track(t);
  m.start = 90 * kSpacing;
  return m;
}

void NewmarkStep(benchmark::State& state) {
  const raildyn::CoupledModel m = layout(static_cast<int>(state.range(0)));
  raildyn::IntegratorSettings s;
  s.time.time_step = 2e-5;
  const auto integ = raildyn::make_integrator(m, s);
  const raildyn::CoupledState start = raildyn::static_equilibrium(m);
  integ->start(start);
  long n = 0;
  for (auto _ : state) {
    if (++n == 20000) {  // ≈ 15 m rolled: restart before the wheel leaves the zone of interest
      state.PauseTiming();
      integ->start(start);
      n = 0;
      state.ResumeTiming();
    }
    integ->step();
    benchmark::ClobberMemory();
  }
  state.counters["dofs"] = m.track.dofs();
}
BENCHMARK(NewmarkStep)->ArgName("layout")->DenseRange(0, 4)->Unit(benchmark::kMicrosecond);

}  // namespace

RAILDYN_BENCHMARK_MAIN()
