// A binned SAH builder on the CPU (Wald, "On fast Construction of SAH-based Bounding Volume
// Hierarchies", IEEE RT 2007): the quality reference beside the LBVH, and the tree of static
// scenes with --bvh sah (built once, uploaded, traced by the stack traversal). Same layout as the
// LBVH (reference::Bvh: node 0 the root, leaves in order over primIndices), without Morton codes.
#pragma once
#include <cstdint>
#include <vector>
#include "cpu_lbvh.h"

namespace canopy::reference {

struct SahOptions {
    uint32_t bins = 16;          ///< split candidates per axis are the bin borders (Wald: 16 suffice)
    uint32_t maxLeafSize = 4;    ///< a leaf holds at most this many triangles
    float traversalCost = 1.0f;  ///< a node's cost against a triangle test's (1: bvhStats' SAH cost)
};

/// The binned SAH tree of the triangles. Empty input gives an empty tree (root = kInvalid).
Bvh buildBinnedSah(const std::vector<gpu::Triangle>& triangles, const SahOptions& options = {});

} // namespace canopy::reference
