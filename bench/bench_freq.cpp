// Benchmarks of the moving-irregularity model (raildyn freq; never asserted in
// tests: the machine is shared). Two rigid 750 kg wheels 1.8 m apart at
// 120 km/h (seed 004) on DIFF track A with 0.6 m bays, 2000 frequencies
// 1 Hz … 2 kHz, on the finite 100-bay track and on the infinite periodic track.
//
//   build/bench/bench_freq [--benchmark_repetitions=5 --benchmark_report_aggregates_only=true]
#include <benchmark/benchmark.h>

#include "yardstick.hpp"

#include "../tests/support/cases.hpp"
#include "raildyn/contact/hertz.hpp"
#include "raildyn/solver/moving_irregularity.hpp"

namespace {

using namespace raildyn;

TrackSpec seed004_track() {
  TrackSpec t;
  t.section = raildyn::testing::uic60_timoshenko();
  t.length = 100 * 0.6;
  t.supports = uniform_supports(100, 0.6, raildyn::testing::diff_support_a());
  t.elements_per_bay = 6;
  return t;
}

void TwoWheels(benchmark::State& state) {
  const auto rail = state.range(0) == 0 ? RailRepresentation::finite : RailRepresentation::infinite;
  const int threads = static_cast<int>(state.range(1));
  const TrackSpec track = seed004_track();
  std::vector<double> f;
  for (int i = 1; i <= 2000; ++i) f.push_back(1.0 * i);
  MovingIrregularitySpec s;
  s.x = {30.0, 28.2};
  s.speed = 120 / 3.6;
  const double kh = hertz_linear_stiffness(9.3e10, 98.1e3);
  s.hertz_stiffness = {kh, kh};
  s.rail = rail;
  auto gw = [](double w) { return rigid_wheel_receptance({750, 750}, w); };
  for (auto _ : state) benchmark::DoNotOptimize(moving_irregularity(track, s, gw, f, threads).force.data());
  state.counters["frequencies"] = static_cast<double>(f.size());
  state.counters["us_per_frequency"] =
      benchmark::Counter(static_cast<double>(f.size()) * 1e-6,
                         benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}
// Arguments: rail (0 finite 100 bays, 1 infinite), threads.
BENCHMARK(TwoWheels)
    ->ArgNames({"infinite", "threads"})
    ->Args({0, 1})
    ->Args({0, 2})
    ->Args({1, 1})
    ->Args({1, 2})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace

RAILDYN_BENCHMARK_MAIN()
