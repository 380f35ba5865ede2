// CPU reference of the 8-wide compressed BVH (Ylitie, Karras & Laine 2017, "Efficient Incoherent
// Ray Traversal on GPUs Through Compressed Wide BVHs"; layout in shaders/shared/wide_bvh.h): the
// collapse of a binary tree (the LBVH or the binned SAH tree) exactly as wide_collapse.comp does
// it, the oracle of that GPU pass, and the validity checker of any wide tree (the GPU's read back).
//
// The collapse, per wide node (top-down, level by level): start from the binary node's two
// children; while fewer than 8, open the child of largest surface area that can be opened (a
// binary internal node, or a range of more than 3 triangles, cut in halves); then give each child
// a slot by octant (slot s holds the child nearest along octant s's direction, greedily by the
// smallest dot(child centre - node centre, direction)), and quantize the child boxes
// conservatively (dequantized as the traversal does, every plane lies on or outside the child).
#pragma once
#include <cstdint>
#include <string>
#include <vector>
#include "cpu_lbvh.h"
#include "../../shaders/shared/wide_bvh.h"

namespace canopy::reference {

struct WideBvh {
    std::vector<gpu::WideNode> nodes;          ///< node 0 the root
    std::vector<gpu::WideTriangle> triangles;  ///< in leaf order
    uint32_t root = gpu::kInvalid;             ///< 0, or kInvalid for an empty tree
    uint32_t depth = 0;                        ///< levels of nodes
};

/// The wide tree of a binary tree over `triangles` (the scene's, flattened order).
WideBvh collapseWide(const Bvh& binary, const std::vector<gpu::Triangle>& triangles);

/// A child plane as the traversal dequantizes it: origin + q * 2^(e - 127), no fused multiply-add.
float wideDequantize(float origin, uint32_t q, uint32_t biasedExponent);

/// Checks every invariant of a wide tree over `triangles` (scene order): every triangle exactly
/// once in leaf order with its vertices, prim and flags; every child box, dequantized, contains its
/// subtree; metas, masks, counts, offsets and child indices in range; every node reached once.
/// Returns "" when valid, else the first violation found.
std::string validateWideBvh(const WideBvh& wide, const std::vector<gpu::Triangle>& triangles);

/// Compares two wide trees node by node from their roots (children in slot order), ignoring where
/// each stores its nodes and triangles (the GPU allocates them in any order): "" when they hold the
/// same nodes, boxes and leaves, else the first difference.
std::string compareWideBvh(const WideBvh& a, const WideBvh& b);

struct WideStats {
    uint32_t nodes = 0, leaves = 0, depth = 0;
    double childrenPerNode = 0.0, trianglesPerLeaf = 0.0;
};
WideStats wideStats(const WideBvh& wide);

} // namespace canopy::reference
