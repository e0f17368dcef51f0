// Per-step cost of two rails on shared sleepers (issue 17; never asserted: the
// machine is shared; the lead runs them). DIFF track A's rail, pads and
// ballast (examples/flagship_diff_dip.toml) over 100 bays, Newmark, Δt = 2e-5 s:
//   layout 0 — one rail on half sleepers, one rigid wheel (900 kg, 100 kN);
//   layout 1 — two rails on rigid sleepers (250 kg, roll inertia 95 kg m²), a
//              rigid wheelset (1 800 kg, roll inertia 700 kg m²) with a wheel
//              on each rail;
//   layout 2 — two rails on beam sleepers of 10 elements (2.6 m, EI 6.3 MN m²,
//              κGA 670 MN, 108 kg/m), the same wheelset;
//   layout 3 — as 2 with the ballast distributed under the sleeper;
//   layout 4, 5 — as 2, 3 with each sleeper reduced (Craig–Bampton,
//              reduction_frequency = 6 kHz: seats, centre and the interior
//              modes below 6 kHz, 4 × 1.5 kHz; at 12 kHz every interior mode
//              of this 10-element sleeper is kept, i.e. the full beam).
// Issue 17's target: layout 2 (or its reduced form 4) ≤ 3 × layout 0 per step.
//
//   build/bench/bench_two_rails [--benchmark_repetitions=5]
#include <benchmark/benchmark.h>

#include "yardstick.hpp"

#include "raildyn/io/case_reader.hpp"
#include "raildyn/simulation/case.hpp"
#include "raildyn/solver/static_equilibrium.hpp"
#include "raildyn/solver/time_integrator.hpp"

namespace {

constexpr int kBays = 100;
constexpr double kSpacing = 0.65, kSeat = 1.5, kLoad = 100e3, kWheel = 900.0;

raildyn::CoupledModel layout(int which) {
  using namespace raildyn;
  CaseSpec spec = load_case(RAILDYN_SOURCE_DIR "/examples/flagship_diff_dip.toml").spec;
  spec.irregularities.clear();
  TrackSpec t = assemble(spec).track.spec();
  const SupportSpec base = t.supports.front();
  t.length = kBays * kSpacing;
  t.supports = uniform_supports(kBays, kSpacing, base);
  t.non_periodic.clear();
  VehicleBuilder b;
  if (which == 0) {
    const int w = b.add_mass("w1", kWheel, kLoad - kWheel * kGravity);
    b.add_wheel("w1", 0.0, w, w);
  } else {
    t.rails = 2;
    t.rail_seat_spacing = kSeat;
    for (SupportSpec& s : t.supports) s.sleeper_mass *= 2;
    t.sleeper.roll_inertia = 95.0;
    if (which >= 2) {
      t.sleeper.model = SleeperModel::beam;
      t.sleeper.length = 2.6;
      t.sleeper.bending_stiffness = 6.3e6;
      t.sleeper.shear_stiffness = 670e6;
      t.sleeper.mass_per_length = 108;
      t.sleeper.rotary_inertia = 0.4;
      t.sleeper.elements = 10;
    }
    if (which == 4 || which == 5) t.sleeper.reduction_frequency = 6000;
    if (which == 3 || which == 5) {
      t.sleeper.distributed_ballast = true;
      t.sleeper.foundation = {75e6, 60e3};
      for (SupportSpec& s : t.supports) s.ballast = Kelvin{};
    }
    const BodyDofs ws = b.add_body("ws", 2 * kWheel, 700.0, 2 * (kLoad - kWheel * kGravity));
    b.add_wheel("w1_left", 0.0, {{ws.bounce, 1.0}, {ws.pitch, -0.5 * kSeat}}, ws.bounce);
    b.add_wheel("w1_right", 0.0, {{ws.bounce, 1.0}, {ws.pitch, 0.5 * kSeat}}, ws.bounce);
  }
  Vehicle v = b.build();
  if (which > 0) v.wheels[1].rail = 1;
  CoupledModel m{Track(t), std::move(v), {}, {}, 30.0, 20 * kSpacing};
  m.hertz_coefficient.assign(m.wheels(), 9.3e10);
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
    if (++n == 40000) {  // 24 m rolled: restart before the wheels reach the end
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
BENCHMARK(NewmarkStep)->ArgName("layout")->DenseRange(0, 5)->Unit(benchmark::kMicrosecond);

}  // namespace

RAILDYN_BENCHMARK_MAIN()
