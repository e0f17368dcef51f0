// Complex modal superposition (ModalSolver) vs direct Newmark (NewmarkSolver)
// on the flagship (seed-002 track A, 100 bays, vehicle B): cost of one time
// step, and of the mode computation. Never asserted in tests (shared machine).
//
//   build/bench/bench_modal [--benchmark_repetitions=5]
#include <benchmark/benchmark.h>

#include "yardstick.hpp"

#include "raildyn/io/case_reader.hpp"
#include "raildyn/simulation/case.hpp"
#include "raildyn/solver/modal_solver.hpp"
#include "raildyn/solver/static_equilibrium.hpp"

namespace {

const raildyn::CaseSpec& flagship() {
  static const raildyn::CaseSpec spec = raildyn::load_case(RAILDYN_SOURCE_DIR "/examples/flagship_diff_dip.toml").spec;
  return spec;
}

const raildyn::CoupledModel& flagship_model() {
  static const raildyn::CoupledModel m = raildyn::assemble(flagship());
  return m;
}

raildyn::ModalSettings settings(double cutoff) {
  raildyn::ModalSettings s;
  s.time = flagship().time;
  s.cutoff = cutoff;
  return s;
}

/// The flagship's modes up to 5 kHz, computed once.
const raildyn::ComplexModes& flagship_modes() {
  static const raildyn::ComplexModes m = raildyn::ModalSolver::track_modes(flagship_model().track, settings(5000));
  return m;
}

template <class Solver>
void steps(benchmark::State& state, Solver& solver) {
  const raildyn::CoupledState start = raildyn::static_equilibrium(flagship_model());
  solver.start(start);
  long n = 0;
  for (auto _ : state) {
    if (++n == 8000) {  // stay on the track
      state.PauseTiming();
      solver.start(start);
      n = 0;
      state.ResumeTiming();
    }
    solver.step();
  }
  state.counters["dofs"] = flagship_model().track.dofs() + flagship_model().vehicle.dofs();
}

/// One Newmark step of the flagship (the reference).
void NewmarkStep(benchmark::State& state) {
  raildyn::NewmarkSolver solver(flagship_model(), flagship().time);
  steps(state, solver);
}
BENCHMARK(NewmarkStep)->Unit(benchmark::kMicrosecond);

/// One modal step, cut-off state.range(0) Hz; output DOFs: the flagship's two
/// probes (range(1) = 1) or none but the wheel's element (0).
void ModalStep(benchmark::State& state) {
  const raildyn::CoupledModel& m = flagship_model();
  raildyn::ModalSolver solver(m, settings(static_cast<double>(state.range(0))), flagship_modes());
  std::vector<int> dofs{0};
  if (state.range(1)) {
    for (int d : m.track.rail_at(29.9).dofs)
      if (d >= 0) dofs.push_back(d);
    dofs.push_back(m.track.sleeper_dof(m.track.nearest_support(30.225)));
  }
  solver.set_output_dofs(dofs);
  state.counters["modes"] = static_cast<double>(solver.modes().size());
  steps(state, solver);
}
BENCHMARK(ModalStep)->Args({1000, 1})->Args({2000, 1})->Args({5000, 1})->Args({5000, 0})->Unit(benchmark::kMicrosecond);

/// The complex modes of the flagship track up to the cut-off (once per run).
void ModalModes(benchmark::State& state) {
  raildyn::ComplexModes cm;
  for (auto _ : state)
    cm = raildyn::ModalSolver::track_modes(flagship_model().track, settings(static_cast<double>(state.range(0))));
  state.counters["modes"] = static_cast<double>(cm.pairs.size() + cm.real.size());
}
BENCHMARK(ModalModes)->Arg(2000)->Arg(5000)->Unit(benchmark::kMillisecond)->Iterations(1);

}  // namespace

RAILDYN_BENCHMARK_MAIN()
