// CPU oracle of the GPU PLOC build (D. Meister and J. Bittner, "Parallel Locally-Ordered
// Clustering for Bounding Volume Hierarchy Construction", IEEE TVCG 2018), built exactly as the
// GPU build does (engine/passes/ploc_build.h): the LBVH's Morton order and leaves, the same
// radius, the same tie-breaks, the same float arithmetic, the same node numbering. The GPU tree
// must equal this one bit for bit (tests/test_ploc.cpp).
#pragma once
#include <cstdint>
#include <vector>
#include "cpu_lbvh.h"

namespace canopy::reference {

struct PlocBuildInfo {
    std::vector<uint32_t> clustersPerIteration; ///< live clusters before each iteration (the first: the leaves)
};

/// The PLOC tree of the triangles over the LBVH's leaves (options: its Morton bits, leaf bits and
/// leaf size). `radius` >= 1 (the GPU's is gpu::kPlocRadius). Empty input gives an empty tree.
Bvh buildPloc(const std::vector<gpu::Triangle>& triangles, const LbvhOptions& options, uint32_t radius,
              PlocBuildInfo* info = nullptr);

/// The same clustering over the leaves of `leavesOf` (its nodes are replaced): the tree's
/// leaves, primIndices and codes are kept.
Bvh plocOverLeaves(Bvh leavesOf, uint32_t radius, PlocBuildInfo* info = nullptr);

} // namespace canopy::reference
