// Benchmarks of `raildyn hammer` (issue 18 "Performance": a 25-hit hammer
// test ≤ 10 s on one core). The seed 000 insulated-rail-joint track (1498
// DOFs), records of 0.2 s at Δt = 5 µs (40 001 Newmark steps per hit), the
// whole computation of the command without writing files (compute_hammer:
// track assembly, the hits marched together in one Newmark loop, FFTs, H1
// FRFs), on one thread. Never asserted: the machine is shared.
//
//   build/bench/bench_hammer [--benchmark_repetitions=5]
#include <benchmark/benchmark.h>

#include <string>

#include "yardstick.hpp"

#include "raildyn/commands/hammer.hpp"
#include "raildyn/io/read_hammer.hpp"

namespace {

void run_hammer(benchmark::State& state, const std::string& file) {
  const raildyn::LoadedHammerCase c = raildyn::load_hammer_case(std::string(RAILDYN_SOURCE_DIR "/") + file);
  raildyn::HammerResult r;
  for (auto _ : state) {
    r = raildyn::compute_hammer(c, 1);
    benchmark::DoNotOptimize(r.groups.data());
  }
  const double hits = static_cast<double>(c.hammer.hits.size());
  const double steps = hits * static_cast<double>(r.samples - 1);
  state.counters["hits"] = hits;
  state.counters["dofs"] = r.dofs;
  state.counters["us_per_hit_step"] =
      benchmark::Counter(steps * 1e-6, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

/// A roving hammer over 25 positions, 3 sensors (bench/cases/seed000_irj_hammer_25.toml).
void Hammer25Hits(benchmark::State& state) { run_hammer(state, "bench/cases/seed000_irj_hammer_25.toml"); }
BENCHMARK(Hammer25Hits)->Unit(benchmark::kMillisecond)->UseRealTime();

/// examples/seed000_irj_hammer.toml: 3 hit points, 5 sensors.
void HammerExample3Hits(benchmark::State& state) { run_hammer(state, "examples/seed000_irj_hammer.toml"); }
BENCHMARK(HammerExample3Hits)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

RAILDYN_BENCHMARK_MAIN()
