// The GPU LBVH build's shared layouts (C++ and GLSL): the build header and the push constants of
// the leaves, hierarchy and bounds passes. Based on T. Karras, "Maximizing Parallelism in the
// Construction of BVHs, Octrees, and k-d Trees" (HPG 2012), and the report
// seed/realtime-gpu-raytracing.md, section III.B (leaves from truncated codes + a scan, bottom-up
// bounds with one atomic flag per internal node).
#ifndef CANOPY_LBVH_ARGS_H
#define CANOPY_LBVH_ARGS_H
#include "gpu_layout.h"

#ifdef __cplusplus
namespace canopy::gpu {
#endif

// What the build knows only on the GPU, written by its passes (no CPU round trip).
// total: 48 bytes
struct LbvhHeader {
    uint leafCount;   // L (leaves pass)
    uint nodeCount;   // L - 1, or 0 when L <= 1 (leaves pass)
    uint root;        // 0, kLeafBit | 0 (one leaf) or kInvalid (empty) (hierarchy pass)
    uint primCount;   // N (set when the build is recorded)
    vec3 boundsMin; uint pad0;  // root box = bounds of every triangle (bounds pass; 0 when empty)
    vec3 boundsMax; uint pad1;
};

#ifndef __cplusplus
layout(buffer_reference, scalar, buffer_reference_align = 4) buffer LbvhHeaderBuffer { LbvhHeader h; };
// The bounds pass hands child boxes between invocations: coherent, so that no stale cached copy
// is read after the atomic flag says the sibling's box is there.
layout(buffer_reference, scalar, buffer_reference_align = 4) coherent buffer CoherentNodeBuffer { BvhNode v[]; };
#endif

// leaves_flags: 1 where a sorted position starts a leaf, else 0 (then scanned inclusively).
struct LeavesFlagsArgs {
    CANOPY_REF(Uint64Buffer) codes;     // sorted full-width Morton codes (uint32 where narrowCodes)
    CANOPY_REF(UintBuffer) flags;       // out
    uint count;
    uint shift;                         // mortonBits - leafBits: key = code >> shift
    uint maxLeafSize;                   // >= 1
    uint narrowCodes;                   // 1: codes are uint32
};

// leaves_starts: leaf index per sorted position = inclusive scan - 1; each leaf's start position
// into leaves[].first; leafCount and nodeCount into the header.
struct LeavesStartsArgs {
    CANOPY_REF(UintBuffer) scan;        // inclusive scan of the flags
    CANOPY_REF(LeafBuffer) leaves;
    CANOPY_REF(LbvhHeaderBuffer) header;
    uint count;
    uint pad;
};

// leaves_bounds: one thread per leaf: count, float box of its triangles' vertices, its key.
struct LeavesBoundsArgs {
    CANOPY_REF(Uint64Buffer) codes;
    CANOPY_REF(UintBuffer) prims;
    CANOPY_REF(TriangleBuffer) triangles;
    CANOPY_REF(LeafBuffer) leaves;
    CANOPY_REF(Uint64Buffer) leafKeys;  // out: truncated code of each leaf's first primitive
    CANOPY_REF(LbvhHeaderBuffer) header;
    uint count;
    uint shift;
    uint narrowCodes;                   // 1: codes are uint32
    uint pad;
};

// hierarchy: one thread per internal node (Karras 2012), children and parent links; clears the
// node's arrival flag for the bounds pass; thread 0 writes the root.
struct HierarchyArgs {
    CANOPY_REF(Uint64Buffer) leafKeys;
    CANOPY_REF(NodeBuffer) nodes;
    CANOPY_REF(UintBuffer) leafParent;
    CANOPY_REF(UintBuffer) arrivals;    // out: 0 per internal node, for the bounds pass
    CANOPY_REF(LbvhHeaderBuffer) header;
    uint count;                         // N: threads dispatched (leafCount <= N comes from the header)
    uint leafBits;
};

// bounds: one thread per leaf climbs towards the root; the second arrival at a node unites its
// two child boxes and carries on (the report's Fig. 3).
struct BoundsArgs {
    CANOPY_REF(LeafBuffer) leaves;
    CANOPY_REF(CoherentNodeBuffer) nodes;
    CANOPY_REF(UintBuffer) leafParent;
    CANOPY_REF(UintBuffer) arrivals;    // arrival count per internal node, 0 at the start
    CANOPY_REF(LbvhHeaderBuffer) header;
    uint count;
    uint pad;
};

#ifdef __cplusplus
static_assert(sizeof(LbvhHeader) == 48, "LbvhHeader layout");
static_assert(sizeof(LeavesFlagsArgs) == 32, "LeavesFlagsArgs layout");
static_assert(sizeof(LeavesStartsArgs) == 32, "LeavesStartsArgs layout");
static_assert(sizeof(LeavesBoundsArgs) == 64, "LeavesBoundsArgs layout");
static_assert(sizeof(HierarchyArgs) == 48, "HierarchyArgs layout");
static_assert(sizeof(BoundsArgs) == 48, "BoundsArgs layout");
} // namespace canopy::gpu
#endif
#endif
