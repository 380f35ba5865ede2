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
    /// Spatial splits (SBVH, cpu_sbvh.cpp; --bvh sbvh): a triangle may be referenced by several
    /// leaves, each with its part's box, so primIndices may be longer than the triangle count.
    bool spatialSplits = false;
    float splitAlpha = 1e-5f;        ///< spatial splits are tried where the object split's children overlap by more than this share of the root's area
    float maxReferenceRatio = 1.5f;  ///< references at most this many times the triangles
    uint32_t threads = 0;            ///< the SBVH's subtrees are built on this many threads (0: the hardware's)
};

/// The binned SAH tree of the triangles (with options.spatialSplits: buildSbvh's). Empty input
/// gives an empty tree (root = kInvalid).
Bvh buildBinnedSah(const std::vector<gpu::Triangle>& triangles, const SahOptions& options = {});

/// The SBVH (Stich, Friedrich and Dietrich 2009, "Spatial Splits in Bounding Volume Hierarchies",
/// HPG): at each node the binned object split or a binned spatial split, whichever costs less.
/// Shadow-transmit triangles (gpu_layout.h kTriangleShadowTransmit) are never split (cpu_sbvh.cpp says why).
Bvh buildSbvh(const std::vector<gpu::Triangle>& triangles, const SahOptions& options = {});

/// SahOptions with spatial splits on (what --bvh sbvh builds).
SahOptions sbvhOptions();

} // namespace canopy::reference
