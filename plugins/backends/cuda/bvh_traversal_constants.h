#pragma once

namespace reconplan::cuda {

/// Deepest BVH the kernels can traverse (their per-thread stack); setup rejects deeper trees
/// (binned SAH on real meshes stays far below).
constexpr int kTraversalStackSize = 64;

}  // namespace reconplan::cuda
