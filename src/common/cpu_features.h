#pragma once
// Processor-specific copies of hot loops, chosen at run time.
//
// The project is never built with -march: Debian's Eigen users (Ceres, PCL)
// are built without it, and Eigen's alignment of fixed-size types must agree
// across them. A function with a target attribute changes its own
// instructions, not any type, so a loop can have an AVX2/FMA copy that runs
// where the processor has both. The copies differ from the portable code by
// rounding only (fused multiply-adds); a build with -DPDLVO_PORTABLE=ON has
// no such copy and repeats a run to the bit on every x86-64 machine.

// 1 where such copies exist: x86-64 with GCC or Clang, unless the build asks
// for portable code only.
#if defined(__x86_64__) && defined(__GNUC__) && !defined(PDLVO_PORTABLE)
#define PDLVO_AVX2_COPY 1
#else
#define PDLVO_AVX2_COPY 0
#endif

namespace pdlvo {

// Four doubles as GCC and Clang lay out a vector: one AVX register where the
// function is compiled for AVX2, two SSE2 registers otherwise.
typedef double Lanes4d __attribute__((vector_size(32)));

#if PDLVO_AVX2_COPY
// True if this processor runs AVX2 and FMA instructions (asked once).
inline bool CpuHasAvx2Fma() {
  static const bool has = __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
  return has;
}
#endif

}  // namespace pdlvo
