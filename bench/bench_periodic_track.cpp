// Benchmarks of the infinite periodic track (never asserted in tests: the
// machine is shared). 2000 frequencies 2.5 Hz … 5 kHz, seed-002 track A.
//
//   build/bench/bench_periodic_track [--benchmark_repetitions=5]
#include <benchmark/benchmark.h>

#include "yardstick.hpp"

#include "../tests/support/cases.hpp"
#include "raildyn/solver/frequency_response.hpp"
#include "raildyn/solver/periodic_track.hpp"
#include "raildyn/track/track.hpp"

namespace {

using namespace raildyn;

std::vector<double> frequencies() {
  std::vector<double> f;
  for (int i = 1; i <= 2000; ++i) f.push_back(2.5 * i);
  return f;
}

/// Seed-002 track A (tests/support/cases.hpp).
TrackSpec track_a(int bays, int elements_per_bay) { return testing::diff_track_a(bays, elements_per_bay); }

void counters(benchmark::State& state, std::size_t n) {
  state.counters["frequencies"] = static_cast<double>(n);
  state.counters["us_per_frequency"] = benchmark::Counter(
      static_cast<double>(n) * 1e-6, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

/// Direct receptance above a sleeper of the infinite track (cell, Floquet
/// split, 4-cell region solve per frequency). Argument: elements per bay.
void InfiniteTrackReceptance(benchmark::State& state) {
  const PeriodicTrack t(periodic_cell(track_a(10, static_cast<int>(state.range(0)))));
  const std::vector<double> f = frequencies();
  for (auto _ : state) benchmark::DoNotOptimize(t.receptance(0.0, 0.0, f).data());
  counters(state, f.size());
}
BENCHMARK(InfiniteTrackReceptance)->Arg(6)->Arg(12)->Unit(benchmark::kMillisecond);

/// Direct and 1.8 m transfer receptance from one solve per frequency.
void InfiniteTrackDirectAndTransfer(benchmark::State& state) {
  const PeriodicTrack t(periodic_cell(track_a(10, 6)));
  const std::vector<double> f = frequencies();
  for (auto _ : state) benchmark::DoNotOptimize(t.receptances(0.0, {0.0, 1.8}, f).data());
  counters(state, f.size());
}
BENCHMARK(InfiniteTrackDirectAndTransfer)->Unit(benchmark::kMillisecond);

/// Propagation constants only.
void PropagationConstantsOfTheCell(benchmark::State& state) {
  const PeriodicTrack t(periodic_cell(track_a(10, 6)));
  const std::vector<double> f = frequencies();
  for (auto _ : state) benchmark::DoNotOptimize(t.propagation_constants(f).mu.data());
  counters(state, f.size());
}
BENCHMARK(PropagationConstantsOfTheCell)->Unit(benchmark::kMillisecond);

/// For comparison: the finite track of `bays` bays (clamped ends), sparse LU per frequency.
void FiniteTrackReceptance(benchmark::State& state) {
  const int bays = static_cast<int>(state.range(0));
  const Track t(track_a(bays, 6));
  const double x = bays / 2 * 0.65 + 0.325;
  const std::vector<double> f = frequencies();
  for (auto _ : state) benchmark::DoNotOptimize(track_receptance(t, x, x, f).data());
  counters(state, f.size());
  state.counters["dofs"] = t.dofs();
}
BENCHMARK(FiniteTrackReceptance)->Arg(100)->Arg(400)->Unit(benchmark::kMillisecond);

}  // namespace

RAILDYN_BENCHMARK_MAIN()
