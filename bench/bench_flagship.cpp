// Benchmarks of the time-domain run (never asserted in tests: the machine is
// shared). Prints wall time per run, time per step, steps per second, DOFs.
//
//   build/bench/bench_flagship [--benchmark_repetitions=5]
#include <benchmark/benchmark.h>

#include "yardstick.hpp"

#include "raildyn/io/case_reader.hpp"
#include "raildyn/simulation/case.hpp"
#include "raildyn/solver/newmark.hpp"
#include "raildyn/solver/static_equilibrium.hpp"

namespace {

const raildyn::CaseSpec& flagship() {
  static const raildyn::CaseSpec spec = raildyn::load_case(RAILDYN_SOURCE_DIR "/examples/flagship_diff_dip.toml").spec;
  return spec;
}

class NullRecorder final : public raildyn::Recorder {
 public:
  void begin(const std::vector<std::string>&) override {}
  void record(const std::vector<double>& row) override { benchmark::DoNotOptimize(row.data()); }
  void end() override {}
};

/// The whole flagship run (assembly, static equilibrium, all steps, recording).
void FlagshipRun(benchmark::State& state) {
  const raildyn::CaseSpec& spec = flagship();
  raildyn::RunSummary s;
  for (auto _ : state) {
    NullRecorder rec;
    s = raildyn::run(spec, &rec);
  }
  state.counters["steps"] = static_cast<double>(s.steps);
  state.counters["dofs"] = s.dofs;
  state.counters["us_per_step"] = benchmark::Counter(
      static_cast<double>(s.steps) * 1e-6, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
  state.counters["steps_per_s"] =
      benchmark::Counter(static_cast<double>(s.steps), benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(FlagshipRun)->Unit(benchmark::kMillisecond);

/// One Newmark step of the flagship model (assembled and started once).
void FlagshipStep(benchmark::State& state) {
  raildyn::CaseSpec spec = flagship();
  spec.track.elements_per_bay = static_cast<int>(state.range(0));
  const raildyn::CoupledModel model = raildyn::assemble(spec);
  raildyn::NewmarkSolver solver(model, spec.time);
  const raildyn::CoupledState start = raildyn::static_equilibrium(model);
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
  state.counters["dofs"] = model.track.dofs() + model.vehicle.dofs();
}
BENCHMARK(FlagshipStep)->Arg(6)->Arg(12)->Unit(benchmark::kMicrosecond);

}  // namespace

RAILDYN_BENCHMARK_MAIN()
