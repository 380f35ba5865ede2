// CPU reference of the LBVH (Karras 2012, "Maximizing Parallelism in the Construction of BVHs,
// Octrees, and k-d Trees"), built exactly as the GPU build does: the same Morton codes, the same
// leaves, the same topology, the same bounds. Used as the tree of the baseline frame and as the
// oracle of the GPU build's tests.
#pragma once
#include <cstdint>
#include <string>
#include <vector>
#include "../../shaders/shared/gpu_layout.h"

namespace canopy::reference {

struct LbvhOptions {
    uint32_t mortonBits = 30;   ///< 30 (10 per axis) or 63 (21 per axis)
    uint32_t leafBits = 30;     ///< leading Morton bits that must match for primitives to share a leaf
    uint32_t maxLeafSize = 4;   ///< larger groups of equal truncated codes are split
};

struct Bvh {
    std::vector<gpu::BvhNode> nodes;      ///< internal nodes, leaves-1 of them; node 0 is the root
    std::vector<gpu::BvhLeaf> leaves;     ///< leaves in sorted (Morton) order
    std::vector<uint32_t> primIndices;    ///< triangle index per sorted position; leaves index into it
    std::vector<uint64_t> mortonCodes;    ///< code per sorted position (full width, before truncation)
    std::vector<uint32_t> leafParent;     ///< parent internal node per leaf (kInvalid when only one leaf)
    uint32_t root = gpu::kInvalid;        ///< 0 (internal), kLeafBit|0 (a single leaf) or kInvalid (empty)
    glm::vec3 boundsMin{0.0f}, boundsMax{0.0f}; ///< root bounds = bounds of all triangles
};

/// Morton code of one centroid (DESIGN of the build: centroid (v0+v1+v2)*(1/3) in float,
/// quantised against the centroid bounds; bits interleaved x highest).
uint64_t mortonCode(glm::vec3 centroid, glm::vec3 centroidMin, glm::vec3 centroidExtent, uint32_t mortonBits);

/// Builds the LBVH of the given triangles. Empty input gives an empty tree (root = kInvalid).
Bvh buildLbvh(const std::vector<gpu::Triangle>& triangles, const LbvhOptions& options);

struct BvhStats {
    uint32_t nodes = 0, leaves = 0, maxLeafSize = 0, depth = 0;
    double sahCost = 0.0; ///< (sum of internal areas + sum of leaf area * count) / root area; Ct = Ci = 1
};
BvhStats bvhStats(const Bvh& bvh);

/// Checks every invariant: every triangle in exactly one leaf, parents contain children (and the
/// triangles of each leaf), root bounds equal scene bounds, parent/child links consistent, no
/// cycles. Returns "" when valid, else the first violation found.
/// With splitReferences (the SBVH, cpu_sah.h buildSbvh): a triangle may be in several leaves (at
/// most once per leaf, a shadow-transmit one in one leaf only), a leaf's box lies within its triangles'
/// boxes, and every triangle is covered by the union of its leaves' boxes (checked at its
/// vertices, its edges' and its interior's sample points, and by their hull equal to its box).
std::string validateBvh(const Bvh& bvh, const std::vector<gpu::Triangle>& triangles, bool splitReferences = false);

} // namespace canopy::reference
