// Benchmarks of the continuous wavelet transform (never asserted: the machine is
// shared). 10^6 samples at fs = 10 kHz (100 s of a wheel–rail force-like signal),
// 100 log-spaced frequencies 10 Hz … 2 kHz (the range of seed 001, Fig. 4).
// Each benchmark runs 5 repetitions of one iteration and prints mean/median/stddev.
//
//   build/bench/bench_analysis_wavelet [--benchmark_filter=PowerOnly]
#include <benchmark/benchmark.h>

#include "yardstick.hpp"

#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include "raildyn/analysis/wavelet.hpp"

namespace {

namespace an = raildyn::analysis;
constexpr double kFs = 10000.0;  // [Hz]

/// Static load + sleeper-passing ripple + decaying impacts (45, 260, 810 Hz) + noise [N].
std::vector<double> make_signal(std::size_t n) {
  std::vector<double> x(n);
  {
    std::mt19937 gen(1);
    std::normal_distribution<double> noise(0.0, 200.0);
    const double pi = std::numbers::pi;
    for (std::size_t i = 0; i < n; ++i) {
      const double t = static_cast<double>(i) / kFs;
      const double tau = std::fmod(t, 1.0);  // one impact per second
      x[i] = 1.0e5 + 900.0 * std::sin(2 * pi * 42.7 * t) + noise(gen) +
             std::exp(-tau / 0.01) * (3e4 * std::sin(2 * pi * 810.0 * tau) + 1e4 * std::sin(2 * pi * 260.0 * tau)) +
             5e3 * std::exp(-tau / 0.05) * std::sin(2 * pi * 45.0 * tau);
    }
  }
  return x;
}

const std::vector<double>& signal(std::size_t n) {
  static const std::vector<double> x6 = make_signal(1000000), x5 = make_signal(100000);
  return n == 100000 ? x5 : x6;
}

const std::vector<double>& frequencies() {
  static const std::vector<double> f = an::log_spaced_frequencies(10.0, 2000.0, 100);
  return f;
}

void set_counters(benchmark::State& state, const an::CwtResult& r) {
  state.counters["N_pad"] = static_cast<double>(r.padded_length);
  state.counters["stored_MB"] =
      static_cast<double>(r.power.size() * sizeof(double) + r.coefficients.size() * sizeof(std::complex<double>)) / 1e6;
}

/// 10^6 × 100, power only, every sample kept: 800 MB of double power.
void CwtPowerOnly(benchmark::State& state) {
  const auto& x = signal(1000000);
  an::CwtResult r;
  for (auto _ : state) {
    r = an::CwtResult{};  // free the previous 800 MB before the next run
    r = an::cwt(x, kFs, frequencies(), {.output = an::CwtOutput::power_only});
    benchmark::DoNotOptimize(r.power.data());
  }
  set_counters(state, r);
}
BENCHMARK(CwtPowerOnly)->Unit(benchmark::kMillisecond)->Iterations(1)->Repetitions(5);

/// Same, decimated in time by m = state.range(0) (exact sub-sampling; cost and memory / m).
void CwtPowerOnlyDecimated(benchmark::State& state) {
  const auto& x = signal(1000000);
  const auto m = static_cast<std::size_t>(state.range(0));
  an::CwtResult r;
  for (auto _ : state) {
    r = an::cwt(x, kFs, frequencies(), {.decimation = m, .output = an::CwtOutput::power_only});
    benchmark::DoNotOptimize(r.power.data());
  }
  set_counters(state, r);
}
BENCHMARK(CwtPowerOnlyDecimated)->Arg(4)->Arg(10)->Unit(benchmark::kMillisecond)->Iterations(1)->Repetitions(5);

/// Streaming global wavelet spectrum (nothing N_f × N stored).
void CwtVisitGlobalSpectrum(benchmark::State& state) {
  const auto& x = signal(1000000);
  std::vector<double> global(frequencies().size());
  for (auto _ : state) {
    an::cwt_visit(x, kFs, frequencies(), {}, [&](std::size_t j, std::span<const std::complex<double>> w) {
      double sum = 0;
      for (const auto& c : w) sum += std::norm(c);
      global[j] = sum / static_cast<double>(w.size());
    });
    benchmark::DoNotOptimize(global.data());
  }
}
BENCHMARK(CwtVisitGlobalSpectrum)->Unit(benchmark::kMillisecond)->Iterations(1)->Repetitions(5);

/// Complex coefficients and power of 10^5 samples (0.1 × the record: 240 MB for 10^6).
void CwtCoefficients1e5(benchmark::State& state) {
  const auto& x = signal(100000);
  an::CwtResult r;
  for (auto _ : state) {
    r = an::cwt(x, kFs, frequencies());
    benchmark::DoNotOptimize(r.coefficients.data());
  }
  set_counters(state, r);
}
BENCHMARK(CwtCoefficients1e5)->Unit(benchmark::kMillisecond)->Iterations(1)->Repetitions(5);

}  // namespace

RAILDYN_BENCHMARK_MAIN()
