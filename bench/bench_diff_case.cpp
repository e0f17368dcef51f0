// Benchmark of the DIFF case (seed 002 §6, issue 7 target 1): vehicle D on
// DIFF track model B, 100 bays of 0.65 m, Rayleigh–Timoshenko rail, ISO 3095
// random roughness, 160 km/h, 60 bays travelled, Δt = 2e-5 s
// (bench/cases/diff_case.toml). The whole run: assembly, static equilibrium,
// all 43 875 steps and the extremes, without writing files. DIFF took 30–40 min.
// Never asserted: the machine is shared.
//
//   build/bench/bench_diff_case [--benchmark_repetitions=5]
#include <benchmark/benchmark.h>

#include "yardstick.hpp"

#include "raildyn/io/case_reader.hpp"
#include "raildyn/simulation/case.hpp"

namespace {

void DiffCase(benchmark::State& state) {
  const raildyn::CaseSpec spec = raildyn::load_case(RAILDYN_SOURCE_DIR "/bench/cases/diff_case.toml").spec;
  raildyn::RunSummary s;
  for (auto _ : state) {
    s = raildyn::run(spec, nullptr);
    benchmark::DoNotOptimize(s.wheels.data());
  }
  state.counters["steps"] = static_cast<double>(s.steps);
  state.counters["dofs"] = s.dofs;
  state.counters["steps_per_s"] =
      benchmark::Counter(static_cast<double>(s.steps), benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(DiffCase)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

RAILDYN_BENCHMARK_MAIN()
