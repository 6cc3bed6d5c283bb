#pragma once
// Device traversal of the SAH BVH (bvh_layout.h): any-hit for visibility (shadow) rays and closest
// hit for rendering. Stackful (a per-thread stack in local memory, which the L1 caches), nodes
// fetched as four 16-byte loads through the read-only path.
//
// The triangle test is Möller–Trumbore with inclusive edges (u, v >= 0, u + v <= 1): a ray that
// passes exactly through a shared edge or vertex hits at least one of the triangles, which is what
// occlusion needs ("watertight enough"; the cpu backend's Embree robust mode is exact).
#include <cstdint>

#include "bvh_traversal_constants.h"
#include "bvh_traversal_types.h"

namespace reconplan::cuda {


using DeviceBvh = DeviceBvhView;

struct TraversalRay {
  float ox, oy, oz;
  float dx, dy, dz;
  float t_min, t_max;
};

namespace detail {

__device__ __forceinline__ float safe_inverse(float d) {
  // A zero component would give inf * 0 = NaN in the slab test: use a tiny finite value instead,
  // which makes the slab of a parallel ray span everything or nothing, as it should.
  return 1.0f / (fabsf(d) > 1e-20f ? d : copysignf(1e-20f, d));
}

/// Slab test of both children of a node; returns entry distances (or +inf on a miss).
__device__ __forceinline__ void intersect_children(const float4 a, const float4 b, const float4 c,
                                                   float ox_i, float oy_i, float oz_i, float ix,
                                                   float iy, float iz, float t_min, float t_max,
                                                   float& t_left, float& t_right) {
  // ox_i = -origin * inverse, so that t = lo * inverse + ox_i (one FMA per slab).
  const float l0x = fmaf(a.x, ix, ox_i), l1x = fmaf(a.y, ix, ox_i);
  const float l0y = fmaf(a.z, iy, oy_i), l1y = fmaf(a.w, iy, oy_i);
  const float l0z = fmaf(c.x, iz, oz_i), l1z = fmaf(c.y, iz, oz_i);
  const float r0x = fmaf(b.x, ix, ox_i), r1x = fmaf(b.y, ix, ox_i);
  const float r0y = fmaf(b.z, iy, oy_i), r1y = fmaf(b.w, iy, oy_i);
  const float r0z = fmaf(c.z, iz, oz_i), r1z = fmaf(c.w, iz, oz_i);
  const float ln = fmaxf(fmaxf(fminf(l0x, l1x), fminf(l0y, l1y)), fmaxf(fminf(l0z, l1z), t_min));
  const float lf = fminf(fminf(fmaxf(l0x, l1x), fmaxf(l0y, l1y)), fminf(fmaxf(l0z, l1z), t_max));
  const float rn = fmaxf(fmaxf(fminf(r0x, r1x), fminf(r0y, r1y)), fmaxf(fminf(r0z, r1z), t_min));
  const float rf = fminf(fminf(fmaxf(r0x, r1x), fmaxf(r0y, r1y)), fminf(fmaxf(r0z, r1z), t_max));
  t_left = ln <= lf ? ln : __int_as_float(0x7f800000);
  t_right = rn <= rf ? rn : __int_as_float(0x7f800000);
}

/// Möller–Trumbore; returns t or a negative value on a miss.
__device__ __forceinline__ float intersect_triangle(const BvhTriangle* tri, const TraversalRay& r,
                                                    float& u_out, float& v_out) {
  const float4 p0 = __ldg(reinterpret_cast<const float4*>(tri));
  const float4 p1 = __ldg(reinterpret_cast<const float4*>(tri) + 1);
  const float4 p2 = __ldg(reinterpret_cast<const float4*>(tri) + 2);
  // p = d × e2
  const float px = r.dy * p2.z - r.dz * p2.y;
  const float py = r.dz * p2.x - r.dx * p2.z;
  const float pz = r.dx * p2.y - r.dy * p2.x;
  const float det = p1.x * px + p1.y * py + p1.z * pz;
  if (fabsf(det) < 1e-20f) return -1.0f;  // parallel or degenerate
  const float inv = 1.0f / det;
  const float sx = r.ox - p0.x, sy = r.oy - p0.y, sz = r.oz - p0.z;
  const float u = (sx * px + sy * py + sz * pz) * inv;
  if (u < 0.0f || u > 1.0f) return -1.0f;
  // q = s × e1
  const float qx = sy * p1.z - sz * p1.y;
  const float qy = sz * p1.x - sx * p1.z;
  const float qz = sx * p1.y - sy * p1.x;
  const float v = (r.dx * qx + r.dy * qy + r.dz * qz) * inv;
  if (v < 0.0f || u + v > 1.0f) return -1.0f;
  const float t = (p2.x * qx + p2.y * qy + p2.z * qz) * inv;
  u_out = u;
  v_out = v;
  return t;
}

}  // namespace detail

/// True if any triangle is hit with t in (t_min, t_max).
__device__ inline bool bvh_occluded(const DeviceBvh bvh, const TraversalRay& r) {
  const float ix = detail::safe_inverse(r.dx), iy = detail::safe_inverse(r.dy),
              iz = detail::safe_inverse(r.dz);
  const float ox_i = -r.ox * ix, oy_i = -r.oy * iy, oz_i = -r.oz * iz;
  std::int32_t stack[kTraversalStackSize];
  int sp = 0;
  std::int32_t node = 0;
  while (true) {
    const float4* n = reinterpret_cast<const float4*>(bvh.nodes + node);
    const float4 a = __ldg(n), b = __ldg(n + 1), c = __ldg(n + 2);
    const int4 d = __ldg(reinterpret_cast<const int4*>(n + 3));
    float tl, tr;
    detail::intersect_children(a, b, c, ox_i, oy_i, oz_i, ix, iy, iz, r.t_min, r.t_max, tl, tr);
    const bool hit_l = tl != __int_as_float(0x7f800000);
    const bool hit_r = tr != __int_as_float(0x7f800000);
    // Leaf children are tested right away; inner children are descended, nearer first.
    std::int32_t next[2];
    int num_next = 0;
    if (hit_l) {
      if (d.x < 0) {
        const BvhTriangle* tri = bvh.triangles + ~d.x;
        for (int k = 0; k < d.z; ++k) {
          float u, v;
          const float t = detail::intersect_triangle(tri + k, r, u, v);
          if (t > r.t_min && t < r.t_max) return true;
        }
      } else {
        next[num_next++] = d.x;
      }
    }
    if (hit_r) {
      if (d.y < 0) {
        const BvhTriangle* tri = bvh.triangles + ~d.y;
        for (int k = 0; k < d.w; ++k) {
          float u, v;
          const float t = detail::intersect_triangle(tri + k, r, u, v);
          if (t > r.t_min && t < r.t_max) return true;
        }
      } else {
        if (num_next == 1 && tr < tl) {
          next[1] = next[0];
          next[0] = d.y;
        } else {
          next[num_next] = d.y;
        }
        ++num_next;
      }
    }
    if (num_next == 0) {
      if (sp == 0) return false;
      node = stack[--sp];
    } else {
      node = next[0];
      if (num_next == 2) stack[sp++] = next[1];
    }
  }
}

struct DeviceHit {
  float t;
  std::uint32_t triangle;
  float u, v;
};

/// Closest hit with t in (t_min, t_max); t < 0 if none.
__device__ inline DeviceHit bvh_closest_hit(const DeviceBvh bvh, TraversalRay r) {
  DeviceHit hit{-1.0f, 0u, 0.0f, 0.0f};
  const float ix = detail::safe_inverse(r.dx), iy = detail::safe_inverse(r.dy),
              iz = detail::safe_inverse(r.dz);
  const float ox_i = -r.ox * ix, oy_i = -r.oy * iy, oz_i = -r.oz * iz;
  std::int32_t stack[kTraversalStackSize];
  int sp = 0;
  std::int32_t node = 0;
  while (true) {
    const float4* n = reinterpret_cast<const float4*>(bvh.nodes + node);
    const float4 a = __ldg(n), b = __ldg(n + 1), c = __ldg(n + 2);
    const int4 d = __ldg(reinterpret_cast<const int4*>(n + 3));
    float tl, tr;
    detail::intersect_children(a, b, c, ox_i, oy_i, oz_i, ix, iy, iz, r.t_min, r.t_max, tl, tr);
    const bool hit_l = tl != __int_as_float(0x7f800000);
    const bool hit_r = tr != __int_as_float(0x7f800000);
    std::int32_t next[2];
    int num_next = 0;
    const std::int32_t child[2] = {d.x, d.y};
    const std::int32_t count[2] = {d.z, d.w};
    const bool hit_child[2] = {hit_l, hit_r};
#pragma unroll
    for (int side = 0; side < 2; ++side) {
      if (!hit_child[side]) continue;
      if (child[side] < 0) {
        const BvhTriangle* tri = bvh.triangles + ~child[side];
        for (int k = 0; k < count[side]; ++k) {
          float u, v;
          const float t = detail::intersect_triangle(tri + k, r, u, v);
          if (t > r.t_min && t < r.t_max) {
            r.t_max = t;
            hit.t = t;
            hit.triangle = __ldg(&tri[k].id);
            hit.u = u;
            hit.v = v;
          }
        }
      } else {
        next[num_next++] = child[side];
      }
    }
    if (num_next == 2 && d.x >= 0 && d.y >= 0 && tr < tl) {
      const std::int32_t t = next[0];
      next[0] = next[1];
      next[1] = t;
    }
    if (num_next == 0) {
      if (sp == 0) return hit;
      node = stack[--sp];
    } else {
      node = next[0];
      if (num_next == 2) stack[sp++] = next[1];
    }
  }
}

}  // namespace reconplan::cuda
