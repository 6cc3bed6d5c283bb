#pragma once
// RECONPLAN_HD marks functions compiled for both host and device (as PBRT-v4's PBRT_CPU_GPU), so
// that a heuristic's math is written once and runs in the cpu and cuda backends unchanged.
#if defined(__CUDACC__)
#define RECONPLAN_HD __host__ __device__ __forceinline__
#else
#define RECONPLAN_HD inline
#endif

namespace reconplan {

// Products and sums rounded one at a time (never fused into a multiply-add), so that the host and
// the device compute the same bits where it matters: rays are quantized (1/32767 steps), and a
// one-ulp difference could otherwise move a ray by a whole step on one backend only; a sample on
// the border of d_max must be decided alike. (The host build targets baseline x86-64, which has no
// FMA to contract into.)
RECONPLAN_HD float mul_rn(float a, float b) {
#ifdef __CUDA_ARCH__
  return __fmul_rn(a, b);
#else
  return a * b;
#endif
}
RECONPLAN_HD float add_rn(float a, float b) {
#ifdef __CUDA_ARCH__
  return __fadd_rn(a, b);
#else
  return a + b;
#endif
}
RECONPLAN_HD float sub_rn(float a, float b) {
#ifdef __CUDA_ARCH__
  return __fsub_rn(a, b);
#else
  return a - b;
#endif
}
RECONPLAN_HD float dot3_rn(float a0, float a1, float a2, float b0, float b1, float b2) {
  return add_rn(add_rn(mul_rn(a0, b0), mul_rn(a1, b1)), mul_rn(a2, b2));
}

}  // namespace reconplan
