// CPU oracle of the GPU PLOC build (D. Meister and J. Bittner, "Parallel Locally-Ordered
// Clustering for Bounding Volume Hierarchy Construction", IEEE TVCG 2018), built exactly as the
// GPU build does (engine/passes/ploc_build.h): the LBVH's Morton order and leaves, the same
// radius, the same tie-breaks, the same float arithmetic, the same node numbering. The GPU tree
// must equal this one bit for bit (tests/test_ploc.cpp).
#pragma once
#include <cstdint>
#include <vector>
#include "cpu_lbvh.h"
#include "../../shaders/shared/ploc_args.h"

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

/// One iteration (rules 3a-3c) over the clusters `c` (at least 2, in order), its nodes written into
/// bvh.nodes (sized for every leaf already); `c` becomes the survivors. nearest and next are scratch.
/// The H-PLOC oracle (cpu_hploc.cpp) runs the same iterations over each range's cluster list.
void plocIteration(Bvh& bvh, std::vector<gpu::PlocCluster>& c, uint32_t radius, std::vector<uint32_t>& nearest,
                   std::vector<gpu::PlocCluster>& next);

/// Rule 5: node r (the root) and node 0 swap places, every reference to either renamed.
void plocSwapRootToZero(Bvh& bvh, uint32_t r);

} // namespace canopy::reference
