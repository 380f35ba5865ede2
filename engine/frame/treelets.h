// Treelets (the report's III.C and IV.C; after Aila & Karras 2010, "Architecture Considerations for
// Tracing Incoherent Rays"): the LBVH cut into subtrees that each fit one workgroup's shared
// memory. "Root nodes are statically defined by a depth divisor, where every Nth depth is a root
// node. Additionally, in order to avoid small treelets, a minimum treelet size is specified which
// allows smaller treelets to be merged into the level above them."
//
// THE RULES (the GPU traversal and the tests rely on every one of them):
// 1. Depth of an internal node: the LBVH root is 0, a child one more than its parent. Candidate
//    roots: internal nodes with depth % N == 0 (N = --treelet-depth). Each internal node belongs to
//    the candidate treelet of its nearest ancestor-or-self candidate root.
// 2. Merging: candidate roots in order of decreasing depth, ties by increasing LBVH node index. A
//    candidate treelet other than the root's whose node count (its own nodes plus those already
//    merged into it) is < minNodes merges into the treelet holding its root's parent when the sum
//    stays <= capacity; otherwise it stays. (The treelet above is always a candidate not processed
//    yet, so a count, once final, never grows again.)
// 3. Numbering: treelet 0 holds the LBVH root; then breadth first over the tree of treelets,
//    children in the order their roots are met in the parent's depth-first preorder.
// 4. Inside a treelet: nodes in depth-first preorder from its root (local 0), left before right;
//    leaf table entries in the order met in that preorder. Child words: kChildInner|local node,
//    kChildLeaf|local leaf, kChildTreelet|treelet id. A one-leaf tree is one treelet of 0 nodes
//    and 1 leaf; an empty tree has no treelet.
#pragma once
#include <cstdint>
#include <string>
#include <vector>
#include "reference/cpu_lbvh.h"

namespace canopy {

/// The treelet tunables (DESIGN.md: --treelet-depth, --treelet-min) and the device's budget.
struct TreeletOptions {
    uint32_t depth = 4;           ///< a candidate root every `depth` levels (1..maxTreeletDepth)
    uint32_t minNodes = 8;        ///< smaller treelets merge into the one above (0: never merge)
    uint32_t sharedBytes = 32768; ///< the device's shared memory per workgroup
};

/// Bytes of shared memory the traversal kernel keeps for its own variables (beside the treelet).
inline constexpr uint32_t kTreeletKernelSharedBytes = 264;
/// The deepest LBVH the 64-bit trail of the stackless traversal can hold (levels of internal nodes).
inline constexpr uint32_t kMaxTrailLevels = 64;

struct TreeletLayout {
    std::vector<gpu::Treelet> treelets;      ///< treelet 0 holds the LBVH root
    std::vector<gpu::TreeletNode> nodes;     ///< every treelet's nodes, contiguous, in treelet order
    std::vector<gpu::TreeletLeaf> leaves;    ///< every treelet's leaf table, contiguous, in treelet order
    std::vector<uint32_t> treeletOfNode;     ///< treelet id per LBVH internal node
    uint32_t capacity = 0;                   ///< treeletCapacity(sharedBytes)
    uint32_t maxNodeCount = 0;               ///< largest nodeCount of any treelet (the GPU sizes its
    uint32_t maxLeafCount = 0;               ///< largest leafCount     shared arrays by these two)
    uint32_t bvhDepth = 0;                   ///< levels of internal nodes: deepest internal node's
                                             ///< depth + 1 (0 for an empty or one-leaf tree)
};

/// Most internal nodes one treelet may hold: a treelet of n nodes has at most n+1 leaves, so it
/// needs 64 n + 8 (n+1) bytes beside the kernel's 264: floor((sharedBytes - 272) / 72), 0 when
/// that is negative. (451 for 32 KiB, 678 for 48 KiB.)
uint32_t treeletCapacity(uint32_t sharedBytes);

/// Largest N with 2^N - 1 <= treeletCapacity(sharedBytes): the deepest full treelet that fits
/// (8 for 32 KiB, 9 for 48 KiB).
uint32_t maxTreeletDepth(uint32_t sharedBytes);

/// Cuts the tree into treelets by the rules above. Throws canopy::Error for a depth outside
/// 1..maxTreeletDepth (naming --treelet-depth) and for a tree deeper than kMaxTrailLevels levels
/// of internal nodes (naming --traversal stack).
TreeletLayout buildTreelets(const reference::Bvh& bvh, const TreeletOptions& options);

/// Checks the layout against the tree and every rule above that can be checked from the result:
/// "" when valid, else the first violation.
std::string validateTreelets(const TreeletLayout& layout, const reference::Bvh& bvh, const TreeletOptions& options);

} // namespace canopy
