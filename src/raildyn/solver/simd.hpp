#pragma once
/// @file
/// Run-time choice of the vector width for the step's streaming loops (the
/// band product, the Newmark update). The build targets plain x86-64 (SSE2,
/// two doubles per instruction); where the CPU has AVX2 (four doubles, and
/// four 64-bit integers for the update's finiteness bits), these loops are
/// compiled a second time for it (`RAILDYN_AVX2_KERNEL`) and chosen at run
/// time. AVX2 only, never FMA: every row computes the same products and sums
/// in the same order in both versions, so the results are bit-identical.

#include <cstdlib>

namespace raildyn {

#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#define RAILDYN_HAVE_AVX2_KERNELS 1
/// Marks a function compiled for AVX2 (without FMA); call it only if cpu_has_avx2().
#define RAILDYN_AVX2_KERNEL [[gnu::target("avx2")]]
/// True if the CPU and the operating system support AVX2 and the environment
/// variable RAILDYN_NO_AVX2 is not set (checked once; the variable is there to
/// compare the two versions).
inline bool cpu_has_avx2() {
  static const bool avx = [] {
    __builtin_cpu_init();
    return __builtin_cpu_supports("avx2") != 0 && std::getenv("RAILDYN_NO_AVX2") == nullptr;
  }();
  return avx;
}
#else
#define RAILDYN_HAVE_AVX2_KERNELS 0
inline bool cpu_has_avx2() { return false; }
#endif

}  // namespace raildyn
