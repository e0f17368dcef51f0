// Benchmarks of the spectral analysis (never asserted: the machine is shared).
// Prints wall time per call and samples per second.
//
//   build/bench/bench_analysis_spectrum [--benchmark_repetitions=5]
#include <benchmark/benchmark.h>

#include "yardstick.hpp"

#include <random>
#include <vector>

#include "raildyn/analysis/octave.hpp"
#include "raildyn/analysis/spectrum.hpp"

namespace {

using namespace raildyn::analysis;

constexpr std::size_t kSamples = 10'000'000;
constexpr double kFs = 20000.0;  // [Hz]

const std::vector<double>& signal() {
  static const std::vector<double> x = [] {
    std::mt19937_64 rng(1);
    std::normal_distribution<double> normal(0.0, 1.0);
    std::vector<double> v(kSamples);
    for (double& s : v) s = normal(rng);
    return v;
  }();
  return x;
}

/// Welch PSD of 10^7 samples; argument 0: segment length, argument 1: detrend.
void WelchPsd1e7(benchmark::State& state) {
  const auto& x = signal();
  WelchOptions opt;
  opt.segment_length = static_cast<std::size_t>(state.range(0));
  opt.detrend = static_cast<Detrend>(state.range(1));
  Psd p;
  for (auto _ : state) {
    p = welch_psd(x, kFs, opt);
    benchmark::DoNotOptimize(p.value.data());
  }
  state.counters["segments"] = static_cast<double>(p.segments);
  state.counters["samples_per_s"] =
      benchmark::Counter(static_cast<double>(kSamples), benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(WelchPsd1e7)
    ->Args({1024, static_cast<int>(Detrend::mean)})
    ->Args({4096, static_cast<int>(Detrend::mean)})
    ->Args({4096, static_cast<int>(Detrend::linear)})
    ->Args({65536, static_cast<int>(Detrend::none)})
    ->Unit(benchmark::kMillisecond);

/// One-third-octave levels 20 Hz – 8 kHz of 10^7 samples (one 10^7-point FFT).
void ThirdOctave1e7(benchmark::State& state) {
  const auto& x = signal();
  const auto bands = third_octave_bands(20, 8000);
  for (auto _ : state) {
    BandSpectrum s = third_octave_levels(x, kFs, bands, 1e-6);
    benchmark::DoNotOptimize(s.overall_level);
  }
}
BENCHMARK(ThirdOctave1e7)->Unit(benchmark::kMillisecond);

}  // namespace

RAILDYN_BENCHMARK_MAIN()
