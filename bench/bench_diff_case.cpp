// Benchmark of the DIFF case (seed 002 §6, issue 7 target 1): vehicle D on
// DIFF track model B, 100 bays of 0.65 m, Rayleigh–Timoshenko rail, ISO 3095
// random roughness, 160 km/h, 60 bays travelled, Δt = 2e-5 s
// (bench/cases/diff_case.toml), and the same case on the 78 bays with absorbing
// ends that give it the same accuracy (diff_case_short.toml). The whole run: assembly, static equilibrium,
// all 43 875 steps and the extremes, without writing files. DIFF took 30–40 min.
// Never asserted: the machine is shared.
//
//   build/bench/bench_diff_case [--benchmark_repetitions=5]
#include <benchmark/benchmark.h>

#include <string>

#include "yardstick.hpp"

#include "raildyn/io/case_reader.hpp"
#include "raildyn/simulation/case.hpp"

namespace {

void run_case(benchmark::State& state, const char* file) {
  const raildyn::CaseSpec spec = raildyn::load_case(std::string(RAILDYN_SOURCE_DIR "/bench/cases/") + file).spec;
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

/// 100 clamped bays (bench/cases/diff_case.toml).
void DiffCase(benchmark::State& state) { run_case(state, "diff_case.toml"); }
BENCHMARK(DiffCase)->Unit(benchmark::kMillisecond)->UseRealTime();

/// The same accuracy on 78 bays with absorbing ends (bench/cases/diff_case_short.toml;
/// tests/integration/test_short_tracks.cpp).
void DiffCaseShort(benchmark::State& state) { run_case(state, "diff_case_short.toml"); }
BENCHMARK(DiffCaseShort)->Unit(benchmark::kMillisecond)->UseRealTime();

/// 66 bays with non-reflecting ends, 10× the accuracy (bench/cases/diff_case_nonreflecting.toml;
/// tests/integration/test_short_tracks.cpp): the kernel's build (≈ 8 200 continuation solves) is in the run.
void DiffCaseNonreflecting(benchmark::State& state) { run_case(state, "diff_case_nonreflecting.toml"); }
BENCHMARK(DiffCaseNonreflecting)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

RAILDYN_BENCHMARK_MAIN()
