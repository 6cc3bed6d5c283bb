#pragma once
// RECONPLAN_HD marks functions compiled for both host and device (as PBRT-v4's PBRT_CPU_GPU), so
// that a heuristic's math is written once and runs in the cpu and cuda backends unchanged.
#if defined(__CUDACC__)
#define RECONPLAN_HD __host__ __device__ __forceinline__
#else
#define RECONPLAN_HD inline
#endif
