#include "yardstick.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <string>
#include <vector>

namespace raildyn::bench {

namespace {

// The yardstick's problem, as in the tool: static arrays, the same values.
constexpr int kN = 1300, kB = 4, kSamples = 41, kSolves = 2000;
double L[kN][kB], D[kN], x[kN];

double clock_seconds(clockid_t id) {
  timespec t{};
  clock_gettime(id, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

// One sample: kSolves forward/diagonal/backward substitutions, the tool's loops.
void solves() {
  for (int rep = 0; rep < kSolves; ++rep) {
    for (int i = 0; i < kN; ++i) x[i] = 1.0 + 1e-3 * rep;
    for (int i = 1; i < kN; ++i) {
      double s = x[i];
      for (int k = 0; k < kB && k < i; ++k) s -= L[i][k] * x[i - 1 - k];
      x[i] = s;
    }
    for (int i = 0; i < kN; ++i) x[i] /= D[i];
    for (int i = kN - 2; i >= 0; --i) {
      double s = x[i];
      for (int k = 0; k < kB && i + 1 + k < kN; ++k) s -= L[i + 1 + k][k] * x[i + 1 + k];
      x[i] = s;
    }
  }
}

double median(std::vector<double> v) {
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
  return v[v.size() / 2];
}

double seconds_per(const benchmark::BenchmarkReporter::Run& run, bool cpu) {
  const double t = cpu ? run.GetAdjustedCPUTime() : run.GetAdjustedRealTime();
  switch (run.time_unit) {
    case benchmark::kNanosecond: return t * 1e-9;
    case benchmark::kMicrosecond: return t * 1e-6;
    case benchmark::kMillisecond: return t * 1e-3;
    case benchmark::kSecond: return t;
  }
  return t;
}

Yardstick g_yardstick;

/// A reporter that adds the yardstick and the ratios to every result, then
/// reports it as `Base` does.
template <class Base>
class WithYardstick final : public Base {
 public:
  explicit WithYardstick(bool label) : label_(label) {}
  void ReportRuns(const std::vector<benchmark::BenchmarkReporter::Run>& runs) override {
    std::vector<benchmark::BenchmarkReporter::Run> out = runs;
    for (auto& r : out) {
      // Not for the coefficient of variation (a percentage) or errors.
      if (r.error_occurred || r.report_big_o || r.report_rms ||
          (r.run_type == benchmark::BenchmarkReporter::Run::RT_Aggregate && r.aggregate_unit == benchmark::kPercentage))
        continue;
      const double ratio = seconds_per(r, false) / g_yardstick.wall;
      const double ratio_cpu = seconds_per(r, true) / g_yardstick.cpu;
      if (label_) {
        const std::string text =
            fmt::format("{:.4g} yardsticks ({:.4g} cpu) of {:.2f} us", ratio, ratio_cpu, g_yardstick.wall * 1e6);
        r.report_label = r.report_label.empty() ? text : r.report_label + "; " + text;
      } else {
        r.counters["yardstick_us"] = g_yardstick.wall * 1e6;
        r.counters["yardstick_cpu_us"] = g_yardstick.cpu * 1e6;
        r.counters["yardsticks"] = ratio;
        r.counters["yardsticks_cpu"] = ratio_cpu;
      }
    }
    Base::ReportRuns(out);
  }

 private:
  bool label_;
};

bool has_flag(int argc, char** argv, const char* prefix, const char* value = nullptr) {
  for (int i = 1; i < argc; ++i)
    if (std::strncmp(argv[i], prefix, std::strlen(prefix)) == 0 &&
        (value == nullptr || std::strcmp(argv[i] + std::strlen(prefix), value) == 0))
      return true;
  return false;
}

}  // namespace

Yardstick measure_yardstick() {
  // Under callgrind the yardstick's 2 × 82 000 solves cost minutes and mean
  // nothing (instruction counts need no yardstick): RAILDYN_NO_YARDSTICK skips it.
  if (std::getenv("RAILDYN_NO_YARDSTICK") != nullptr) return {1.0, 1.0};
  for (int i = 0; i < kN; ++i) {
    D[i] = 2.0 + 0.001 * (i % 7);
    for (int k = 0; k < kB; ++k) L[i][k] = 0.01 / (k + 1);
  }
  std::vector<double> wall, cpu;
  for (int r = 0; r < kSamples; ++r) {
    const double w0 = clock_seconds(CLOCK_MONOTONIC), c0 = clock_seconds(CLOCK_THREAD_CPUTIME_ID);
    solves();
    cpu.push_back((clock_seconds(CLOCK_THREAD_CPUTIME_ID) - c0) / kSolves);
    wall.push_back((clock_seconds(CLOCK_MONOTONIC) - w0) / kSolves);
  }
  benchmark::DoNotOptimize(x[kN / 2]);
  return {median(wall), median(cpu)};
}

int benchmark_main(int argc, char** argv) {
  // Which reporters Google Benchmark would make (its flags are read here
  // before Initialize removes them from argv).
  const bool json = has_flag(argc, argv, "--benchmark_format=", "json");
  const bool file = has_flag(argc, argv, "--benchmark_out=");
  const bool file_console = has_flag(argc, argv, "--benchmark_out_format=", "console");
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  g_yardstick = measure_yardstick();
  benchmark::AddCustomContext("yardstick_us", fmt::format("{:.4f}", g_yardstick.wall * 1e6));
  benchmark::AddCustomContext("yardstick_cpu_us", fmt::format("{:.4f}", g_yardstick.cpu * 1e6));
  WithYardstick<benchmark::ConsoleReporter> console(true);
  WithYardstick<benchmark::JSONReporter> json_display(false), json_file(false);
  WithYardstick<benchmark::ConsoleReporter> console_file(true);
  benchmark::BenchmarkReporter* display = json ? static_cast<benchmark::BenchmarkReporter*>(&json_display) : &console;
  benchmark::BenchmarkReporter* out = !file          ? nullptr
                                      : file_console ? static_cast<benchmark::BenchmarkReporter*>(&console_file)
                                                     : &json_file;
  if (out != nullptr)
    benchmark::RunSpecifiedBenchmarks(display, out);
  else
    benchmark::RunSpecifiedBenchmarks(display);
  const Yardstick after = measure_yardstick();
  // On stderr: stdout may be JSON.
  fmt::print(stderr, "yardstick: {:.2f} us wall ({:.2f} us cpu) before, {:.2f} us ({:.2f} us cpu) after ({:+.1f} %)\n",
             g_yardstick.wall * 1e6, g_yardstick.cpu * 1e6, after.wall * 1e6, after.cpu * 1e6,
             100 * (after.wall / g_yardstick.wall - 1));
  benchmark::Shutdown();
  return 0;
}

}  // namespace raildyn::bench
