#pragma once
// The device view of the BVH that host code passes to launchers (no CUDA types needed).
#include "bvh_layout.h"

namespace reconplan::cuda {

struct DeviceBvhView {
  const BvhNode* nodes = nullptr;
  const BvhTriangle* triangles = nullptr;
};

}  // namespace reconplan::cuda
