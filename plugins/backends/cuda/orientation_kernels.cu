// One thread block per candidate runs engine/orientation_search.cpp's search (see that file for
// the steps) with its rules (engine/orientation_rules.h); every sum is 64-bit fixed point, so the
// result does not depend on sample order.
#include <climits>

#include "cuda_check.h"
#include "orientation_kernels.h"

namespace reconplan::cuda {
namespace {

constexpr int kThreads = 512;  // one block per candidate: few candidates per call must still finish fast
constexpr int kBatch = 8;         // grid orientations ranked per pass over the samples (16 spills: 2.8x slower on the H100)
constexpr int kMaxPeaks = 8;
constexpr unsigned kFullMask = 0xffffffffu;

using Tables = OrientationTablesView;

__device__ __forceinline__ long long to_fixed(float v) { return __double2ll_rn(double(v) * kFixedPointScale); }

/// camera_rotation of grid orientation (i, j), stored as 9 floats (rows right, down, forward).
__device__ __forceinline__ CameraRotation grid_rotation(const Tables& T, int i, int j) {
  CameraRotation out;
  const float* g = T.grid_rotation + 9 * (static_cast<std::size_t>(j) * T.grid.num_yaw + i);
#pragma unroll
  for (int k = 0; k < 3; ++k) {
    out.right[k] = __ldg(g + k);
    out.down[k] = __ldg(g + 3 + k);
    out.forward[k] = __ldg(g + 6 + k);
  }
  return out;
}

__device__ __forceinline__ bool inside(const CameraRotation& r, const float4 s, FrustumShape f) {
  return direction_in_view(r, s.x, s.y, s.z, f);
}

/// Block-wide sums of `n` values per thread (n <= kBatch); results in out[0..n) for all threads.
__device__ void block_sums(long long* acc, int n, long long* out) {
  __shared__ long long partial[kBatch][kThreads / 32];
  const int lane = threadIdx.x & 31, warp = threadIdx.x >> 5;
#pragma unroll
  for (int b = 0; b < kBatch; ++b) {
    if (b >= n) break;
    long long v = acc[b];
    for (int o = 16; o > 0; o >>= 1) v += __shfl_down_sync(kFullMask, v, o);
    if (lane == 0) partial[b][warp] = v;
  }
  __syncthreads();
  if (threadIdx.x < n) {
    long long s = 0;
    for (int w = 0; w < kThreads / 32; ++w) s += partial[threadIdx.x][w];
    out[threadIdx.x] = s;
  }
  __syncthreads();
}

__device__ void exact_sum(const CameraRotation& rot, const float4* S, std::uint32_t n, FrustumShape f, long long& gain,
                          std::uint32_t& count) {
  __shared__ unsigned long long total[2];
  if (threadIdx.x == 0) total[0] = total[1] = 0;
  __syncthreads();
  long long g = 0;
  unsigned long long c = 0;
  for (std::uint32_t i = threadIdx.x; i < n; i += blockDim.x) {
    const float4 s = S[i];
    if (inside(rot, s, f)) g += to_fixed(s.w), ++c;
  }
  for (int o = 16; o > 0; o >>= 1) {
    g += __shfl_down_sync(kFullMask, g, o);
    c += __shfl_down_sync(kFullMask, c, o);
  }
  if ((threadIdx.x & 31) == 0) {
    atomicAdd(&total[0], static_cast<unsigned long long>(g));
    atomicAdd(&total[1], c);
  }
  __syncthreads();
  gain = static_cast<long long>(total[0]);
  count = static_cast<std::uint32_t>(total[1]);
  __syncthreads();
}

struct SearchState {
  long long best_gain;
  int best_i, best_j;
};

/// The refinement window of orientation_search.cpp, written by thread 0 into list (packed i | j << 16).
__device__ int make_window(const Tables& T, int yaw0, int pitch0, int steps, int stride, std::uint32_t* list,
                           int capacity) {
  int n = 0;
  for (int dj = -steps; dj <= steps; dj += stride) {
    const int j = pitch0 + dj;
    if (j < 0 || j >= T.grid.num_pitch) continue;
    const YawSpan span = refinement_yaw_span(T.grid.num_yaw, yaw0, steps, T.pitch_cos[j]);
    for (int di = 0; di < span.count && n < capacity; di += stride) {
      const int i = T.grid.wrap_yaw(span.first + di);
      list[n++] = static_cast<std::uint32_t>(i) | (static_cast<std::uint32_t>(j) << 16);
    }
  }
  return n;
}

/// Ranks the window's unvisited orientations over the samples within their reach of `axis`.
__device__ void rank(const Tables& T, const std::uint32_t* list, int list_size, const double* axis,
                     const float4* S, std::uint32_t n, float4* W, std::uint32_t* visited, SearchState& st) {
  __shared__ double max_angle;
  __shared__ std::uint32_t subset_size;
  __shared__ CameraRotation batch_rot[kBatch];
  __shared__ std::uint32_t batch_code[kBatch];
  __shared__ int batch_size, cursor;
  __shared__ long long sums[kBatch];
  if (threadIdx.x == 0) max_angle = 0.0, subset_size = 0, cursor = 0;
  __syncthreads();
  // The largest angle between a window orientation's axis and the peak axis (as the cpu does).
  double local = 0.0;
  for (int k = threadIdx.x; k < list_size; k += blockDim.x) {
    const double* f = T.grid_forward + 3 * ((list[k] >> 16) * static_cast<std::size_t>(T.grid.num_yaw) + (list[k] & 0xffff));
    const double d = fmin(fmax(f[0] * axis[0] + f[1] * axis[1] + f[2] * axis[2], -1.0), 1.0);
    local = fmax(local, acos(d));
  }
  for (int o = 16; o > 0; o >>= 1) local = fmax(local, __shfl_down_sync(kFullMask, local, o));
  if ((threadIdx.x & 31) == 0) {
    // doubles have no atomicMax: angles are non-negative, so their bit patterns order like them
    atomicMax(reinterpret_cast<unsigned long long*>(&max_angle), static_cast<unsigned long long>(__double_as_longlong(local)));
  }
  __syncthreads();
  const double cos_limit = refinement_cos_limit(max_angle, T.half_diagonal_rad);
  for (std::uint32_t i = threadIdx.x; i < n; i += blockDim.x) {
    const float4 s = S[i];
    if (s.x * axis[0] + s.y * axis[1] + s.z * axis[2] >= cos_limit) W[atomicAdd(&subset_size, 1u)] = s;
  }
  __syncthreads();
  const std::uint32_t m = subset_size;
  for (;;) {
    if (threadIdx.x == 0) {  // next batch of unvisited orientations, in window order
      int b = 0;
      while (cursor < list_size && b < kBatch) {
        const std::uint32_t code = list[cursor++];
        const int i = code & 0xffff, j = code >> 16;
        const std::uint32_t cell = static_cast<std::uint32_t>(j) * T.grid.num_yaw + i;
        if (visited[cell >> 5] & (1u << (cell & 31))) continue;
        visited[cell >> 5] |= 1u << (cell & 31);
        batch_code[b] = code;
        batch_rot[b] = grid_rotation(T, i, j);
        ++b;
      }
      batch_size = b;
    }
    __syncthreads();
    const int b = batch_size;
    if (b == 0) break;
    long long acc[kBatch];
#pragma unroll
    for (int k = 0; k < kBatch; ++k) acc[k] = 0;
    for (std::uint32_t i = threadIdx.x; i < m; i += blockDim.x) {
      const float4 s = W[i];
      const long long g = to_fixed(s.w);
#pragma unroll
      for (int k = 0; k < kBatch; ++k) {
        if (k < b && inside(batch_rot[k], s, T.frustum)) acc[k] += g;
      }
    }
    block_sums(acc, b, sums);
    if (threadIdx.x == 0) {
      for (int k = 0; k < b; ++k) {
        if (sums[k] > st.best_gain) st.best_gain = sums[k], st.best_i = batch_code[k] & 0xffff, st.best_j = batch_code[k] >> 16;
      }
    }
    __syncthreads();
  }
}

__global__ void __launch_bounds__(kThreads) orientation_search_kernel(Tables T, const OrientationRequest* requests,
                                                                      const std::uint32_t* begin,
                                                                      const std::uint32_t* counts,
                                                                      const float4* grouped, float4* scratch,
                                                                      OrientationResult* results, int list_capacity) {
  extern __shared__ unsigned char smem[];
  const std::uint32_t k = blockIdx.x;
  const OrientationRequest req = requests[k];
  const std::uint32_t n = counts[k];
  const float4* S = grouped + begin[k];
  float4* W = scratch + begin[k];
  OrientationResult out{};
  if (!req.search) {
    exact_sum(req.rotation, S, n, T.frustum, out.gain_fixed, out.count);
    if (threadIdx.x == 0) results[k] = out;
    return;
  }
  if (n == 0 || T.num_centres == 0) {
    const CameraRotation r = grid_rotation(T, 0, 0);  // yaw 0, the first pitch of the grid
    exact_sum(r, S, n, T.frustum, out.gain_fixed, out.count);
    out.yaw_index = 0;
    out.pitch_index = 0;
    if (threadIdx.x == 0) results[k] = out;
    return;
  }
  long long* hist = reinterpret_cast<long long*>(smem);
  long long* conv = hist + T.num_bins;
  std::uint32_t* visited = reinterpret_cast<std::uint32_t*>(conv + T.num_centres);
  const int visited_words = (T.grid.num_yaw * T.grid.num_pitch + 31) / 32;
  std::uint32_t* list = visited + visited_words;

  // 1. Histogram.
  for (std::uint32_t b = threadIdx.x; b < T.num_bins; b += blockDim.x) hist[b] = 0;
  for (int w = threadIdx.x; w < visited_words; w += blockDim.x) visited[w] = 0;
  __syncthreads();
  for (std::uint32_t i = threadIdx.x; i < n; i += blockDim.x) {
    const float4 s = S[i];
    atomicAdd(reinterpret_cast<unsigned long long*>(hist + icosphere_bin(T.sphere, s.x, s.y, s.z)),
              static_cast<unsigned long long>(to_fixed(s.w)));
  }
  __syncthreads();
  // 2. Convolution with the frustum kernels.
  for (std::uint32_t c = threadIdx.x; c < T.num_centres; c += blockDim.x) {
    long long sum = 0;
    for (std::uint32_t q = __ldg(T.kernel_offset + c), e = __ldg(T.kernel_offset + c + 1); q < e; ++q)
      sum += hist[__ldg(T.kernel_bins + q)];
    conv[c] = sum;
  }
  __syncthreads();
  // 3. Peaks: repeatedly the best centre (ties: lowest index) that is neither taken nor a
  // neighbour of a taken one — the order in which the cpu's stable sort walk takes them.
  __shared__ std::uint32_t peaks[kMaxPeaks];
  __shared__ int num_peaks;
  __shared__ long long red_value[kThreads / 32];
  __shared__ int red_index[kThreads / 32];
  if (threadIdx.x == 0) num_peaks = 0;
  __syncthreads();
  const int wanted = min(T.num_peaks, kMaxPeaks);
  for (int round = 0; round < wanted; ++round) {
    long long best_v = LLONG_MIN;
    int best_c = INT_MAX;
    for (std::uint32_t c = threadIdx.x; c < T.num_centres; c += blockDim.x) {
      bool eligible = true;
      const std::uint32_t vc = __ldg(T.centre_vertex + c);
      for (int p = 0; p < num_peaks && eligible; ++p) {
        if (peaks[p] == c || icosphere_adjacent(T.sphere, __ldg(T.centre_vertex + peaks[p]), vc)) eligible = false;
      }
      if (eligible && (conv[c] > best_v || (conv[c] == best_v && static_cast<int>(c) < best_c)))
        best_v = conv[c], best_c = static_cast<int>(c);
    }
    for (int o = 16; o > 0; o >>= 1) {
      const long long ov = __shfl_down_sync(kFullMask, best_v, o);
      const int oc = __shfl_down_sync(kFullMask, best_c, o);
      if (ov > best_v || (ov == best_v && oc < best_c)) best_v = ov, best_c = oc;
    }
    if ((threadIdx.x & 31) == 0) red_value[threadIdx.x >> 5] = best_v, red_index[threadIdx.x >> 5] = best_c;
    __syncthreads();
    if (threadIdx.x == 0) {
      for (int w = 1; w < kThreads / 32; ++w) {
        if (red_value[w] > best_v || (red_value[w] == best_v && red_index[w] < best_c))
          best_v = red_value[w], best_c = red_index[w];
      }
      if (best_c != INT_MAX) peaks[num_peaks++] = static_cast<std::uint32_t>(best_c);
    }
    __syncthreads();
  }

  // 4. Refinement on the grid: coarse windows around each peak, then full resolution around the best.
  __shared__ SearchState st;
  __shared__ int list_size;
  __shared__ double axis[3];
  if (threadIdx.x == 0) st.best_gain = LLONG_MIN, st.best_i = 0, st.best_j = 0;
  const int steps = max(1, T.refine_steps);
  for (int p = 0; p < num_peaks; ++p) {
    if (threadIdx.x == 0) {
      const std::uint32_t c = peaks[p];
      const double yaw = T.centre_yaw_deg[c], pitch = T.centre_pitch_deg[c];
      list_size = make_window(T, T.grid.nearest_yaw(yaw), T.grid.nearest_pitch(pitch), steps, steps > 1 ? 2 : 1, list,
                              list_capacity);
      for (int a = 0; a < 3; ++a) axis[a] = T.centre_axis[3 * c + a];
    }
    __syncthreads();
    const double a[3] = {axis[0], axis[1], axis[2]};
    rank(T, list, list_size, a, S, n, W, visited, st);
  }
  if (steps > 1) {
    if (threadIdx.x == 0) {
      list_size = make_window(T, st.best_i, st.best_j, 1, 1, list, list_capacity);
      const double* f = T.grid_forward + 3 * (static_cast<std::size_t>(st.best_j) * T.grid.num_yaw + st.best_i);
      for (int a = 0; a < 3; ++a) axis[a] = f[a];
    }
    __syncthreads();
    const double a[3] = {axis[0], axis[1], axis[2]};
    rank(T, list, list_size, a, S, n, W, visited, st);
  }
  __syncthreads();
  const CameraRotation r = grid_rotation(T, st.best_i, st.best_j);
  exact_sum(r, S, n, T.frustum, out.gain_fixed, out.count);
  out.yaw_index = st.best_i;
  out.pitch_index = st.best_j;
  if (threadIdx.x == 0) results[k] = out;
}

int list_capacity_of(const Tables& T) { return (2 * std::max(1, T.refine_steps) + 1) * T.grid.num_yaw; }

}  // namespace

std::size_t orientation_search_shared_bytes(const OrientationTablesView& t) {
  const int visited_words = (t.grid.num_yaw * t.grid.num_pitch + 31) / 32;
  return sizeof(long long) * (t.num_bins + t.num_centres) + sizeof(std::uint32_t) * visited_words +
         sizeof(std::uint32_t) * static_cast<std::size_t>(list_capacity_of(t));
}

void launch_orientation_search(const OrientationTablesView& tables, const OrientationRequest* requests,
                               std::uint32_t num_candidates, const std::uint32_t* begin, const std::uint32_t* count,
                               const float* grouped, float* scratch, OrientationResult* results, cudaStream_t stream) {
  if (num_candidates == 0) return;
  const std::size_t shared = orientation_search_shared_bytes(tables);
  if (shared > 48 * 1024) {
    check_cuda(cudaFuncSetAttribute(orientation_search_kernel, cudaFuncAttributeMaxDynamicSharedMemorySize,
                                    static_cast<int>(shared)),
               "raising the orientation search's shared memory");
  }
  orientation_search_kernel<<<num_candidates, kThreads, shared, stream>>>(
      tables, requests, begin, count, reinterpret_cast<const float4*>(grouped),
      reinterpret_cast<float4*>(scratch), results, list_capacity_of(tables));
  check_launch("orientation_search_kernel");
}

}  // namespace reconplan::cuda
