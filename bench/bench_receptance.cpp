// Benchmarks of the finite-track FRFs behind `raildyn receptance` (never
// asserted in tests: the machine is shared). Seed-002 track A, 100 bays of
// 0.65 m, 6 elements per bay (1298 DOFs), 2000 frequencies 2.5 Hz … 5 kHz;
// one sparse complex LU per frequency from one symbolic analysis per thread.
//
//   build/bench/bench_receptance [--benchmark_repetitions=5]
//
// Like the raildyn CLI (app/main.cpp), main() sets glibc's mmap/trim
// thresholds high so that SparseLU's per-factorisation buffers are not
// mmapped and unmapped every time; RAILDYN_BENCH_DEFAULT_MALLOC=1 keeps the
// glibc defaults (about 3x slower per frequency).
#include <benchmark/benchmark.h>

#include "yardstick.hpp"

#include <cstdlib>
#if defined(__GLIBC__)
#include <malloc.h>
#endif

#include "../tests/support/cases.hpp"
#include "raildyn/solver/frequency_response.hpp"
#include "raildyn/track/track.hpp"

namespace {

using namespace raildyn;

std::vector<double> frequencies_2000() {
  std::vector<double> f;
  for (int i = 1; i <= 2000; ++i) f.push_back(2.5 * i);
  return f;
}

/// Seed-002 track A with a node at the mid-span point (already a node: no change of the mesh).
TrackSpec track_a(int bays, int elements_per_bay) {
  TrackSpec t = testing::diff_track_a(bays, elements_per_bay);
  t.extra_nodes = {50 * 0.65};
  return t;
}

void counters(benchmark::State& state, std::size_t n, int dofs) {
  state.counters["frequencies"] = static_cast<double>(n);
  state.counters["dofs"] = dofs;
  state.counters["us_per_frequency"] = benchmark::Counter(
      static_cast<double>(n) * 1e-6, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

/// Direct receptance above a sleeper and at mid-span plus both transfers
/// (2 excitation × 2 response points, one factorisation per frequency).
/// Argument: threads.
void FiniteTrackReceptance100Bays(benchmark::State& state) {
  const Track t(track_a(100, 6));
  const std::vector<double> f = frequencies_2000(), x = {49.5 * 0.65, 50 * 0.65};
  const int threads = static_cast<int>(state.range(0));
  for (auto _ : state) benchmark::DoNotOptimize(track_receptances(t, x, x, f, threads).data());
  counters(state, f.size(), t.dofs());
  state.counters["threads"] = threads;
}
BENCHMARK(FiniteTrackReceptance100Bays)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

/// Same with 12 elements per bay (2498 DOFs), as needed to resolve 5 kHz well.
void FiniteTrackReceptance100Bays12Elements(benchmark::State& state) {
  const Track t(track_a(100, 12));
  const std::vector<double> f = frequencies_2000(), x = {49.5 * 0.65, 50 * 0.65};
  const int threads = static_cast<int>(state.range(0));
  for (auto _ : state) benchmark::DoNotOptimize(track_receptances(t, x, x, f, threads).data());
  counters(state, f.size(), t.dofs());
  state.counters["threads"] = threads;
}
BENCHMARK(FiniteTrackReceptance100Bays12Elements)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

int main(int argc, char** argv) {
#if defined(__GLIBC__)
  const char* keep = std::getenv("RAILDYN_BENCH_DEFAULT_MALLOC");
  if (!(keep && *keep == '1')) {
    mallopt(M_MMAP_THRESHOLD, 256 << 20);
    mallopt(M_TRIM_THRESHOLD, 512 << 20);
  }
#endif
  return raildyn::bench::benchmark_main(argc, argv);
}
