// Benchmark of `raildyn study`: the seed-001 sensitivity study
// (examples/seed001_sensitivity.toml, 21 cases of 432 steps) run with
// run_cases() at 1 and 2 worker threads, without writing files. Reports wall
// time per study and cases per second (never asserted: the machine is shared).
//
//   build/bench/bench_study [--benchmark_repetitions=5]
#include <benchmark/benchmark.h>

#include "yardstick.hpp"

#include "raildyn/io/study_reader.hpp"
#include "raildyn/simulation/study.hpp"

namespace {

const raildyn::StudySpec& sensitivity() {
  static const raildyn::StudySpec study = raildyn::load_study(RAILDYN_SOURCE_DIR "/examples/seed001_sensitivity.toml");
  return study;
}

/// The whole study: every case assembled, in static equilibrium and stepped
/// (no recorder: the time series are not written).
void SensitivityStudy(benchmark::State& state) {
  const raildyn::StudySpec& study = sensitivity();
  std::vector<const raildyn::CaseSpec*> specs;
  for (const auto& c : study.cases) specs.push_back(&c.loaded.spec);
  const int threads = static_cast<int>(state.range(0));
  long steps = 0;
  for (auto _ : state) {
    const auto results = raildyn::run_cases(specs, threads);
    steps = 0;
    for (const auto& r : results) steps += r.summary.steps;
    benchmark::DoNotOptimize(steps);
  }
  state.counters["cases"] = static_cast<double>(specs.size());
  state.counters["threads"] = threads;
  state.counters["cases_per_s"] =
      benchmark::Counter(static_cast<double>(specs.size()), benchmark::Counter::kIsIterationInvariantRate);
  state.counters["steps_per_s"] =
      benchmark::Counter(static_cast<double>(steps), benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(SensitivityStudy)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

RAILDYN_BENCHMARK_MAIN()
