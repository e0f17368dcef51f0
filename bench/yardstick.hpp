#pragma once
/// @file
/// The yardstick of every benchmark (issue 23 "Timings on these machines"):
/// one plain banded LDLᵀ forward and back substitution of n = 1 300 unknowns,
/// half-bandwidth 4 (a rail track of the flagship's size), the workload of
/// /work/shared/tools/yardstick.c reproduced here: the same band values, the
/// same loops, 2 000 solves per sample, the median of 41 samples, compiled
/// with -O2 as that tool is (bench/CMakeLists.txt). A benchmark's time
/// divided by the yardstick measured in the same process run ("yardsticks")
/// does not depend on how fast the machine is; docs/performance.md §"Reading
/// the yardstick" says how to read it.

#include <benchmark/benchmark.h>

namespace raildyn::bench {

/// One yardstick measurement [s per solve]: median of 41 samples of 2 000
/// solves each, by the wall clock (CLOCK_MONOTONIC, as the tool) and by the
/// thread's CPU clock (not counting the time the thread was preempted).
struct Yardstick {
  double wall = 0;
  double cpu = 0;
};

/// Measures the yardstick now (≈ 41 × 2 000 solves: 1–10 s).
Yardstick measure_yardstick();

/// Google Benchmark's main with the yardstick: measures it before the
/// benchmarks (and prints it), adds to every result the yardstick and the
/// ratios time / yardstick (console: a label; JSON: counters yardstick_us,
/// yardsticks = real time / wall yardstick, yardsticks_cpu = CPU time / CPU
/// yardstick), and measures it again at the end to show how much the
/// machine's load drifted. Returns main's exit code.
int benchmark_main(int argc, char** argv);

}  // namespace raildyn::bench

/// Replaces BENCHMARK_MAIN() in bench/.
#define RAILDYN_BENCHMARK_MAIN() \
  int main(int argc, char** argv) { return raildyn::bench::benchmark_main(argc, argv); }
