// The GPU PLOC build's shared layouts (C++ and GLSL): its clusters, its state words and the push
// constants of its passes, with the few functions that the GPU passes and the CPU oracle
// (engine/reference/cpu_ploc.cpp) must compute alike. Based on D. Meister and J. Bittner,
// "Parallel Locally-Ordered Clustering for Bounding Volume Hierarchy Construction", IEEE TVCG 2018.
#ifndef CANOPY_PLOC_ARGS_H
#define CANOPY_PLOC_ARGS_H
#include "gpu_layout.h"

#ifdef __cplusplus
namespace canopy::gpu {
#define CANOPY_FN inline
#define CANOPY_PRECISE
#else
#define CANOPY_FN
#define CANOPY_PRECISE precise
#endif

// The search radius r: a cluster looks for its nearest neighbour among the r clusters before and
// the r after it in the (Morton) cluster order. Meister and Bittner find r = 16 near the best
// trade-off between tree quality and build time (their Fig. 6).
CANOPY_CONST uint kPlocRadius = 16u;
// Iterations over the whole grid run while more clusters than this remain; one workgroup of
// kPlocTailWorkgroup invocations then finishes the tree (ploc_tail.comp), whatever is left: with
// at most one cluster per invocation, all of it in shared memory.
CANOPY_CONST uint kPlocTailClusters = 256u;
CANOPY_CONST uint kPlocTailWorkgroup = 256u;
// PlocState words (a uint array, zeroed when a build starts): the live cluster count, which
// cluster buffer holds the live clusters (0 or 1), then one word per grid iteration: its cluster
// count, 0 when it does not run.
CANOPY_CONST uint kPlocCount = 0u;
CANOPY_CONST uint kPlocLive = 1u;
CANOPY_CONST uint kPlocIterationBase = 2u;

// One cluster: its box, the node it stands for (kLeafBit | leaf, or an internal node) and its
// representative leaf (the first leaf of its leftmost descendant chain, see cpu_ploc.cpp).
// total: 32 bytes
struct PlocCluster {
    vec3 bmin; uint id;
    vec3 bmax; uint rep;
};

// The distance of two clusters: half the surface area of their merged box, computed in this order
// in float (precise: no fused multiply-add, so that the GPU and the CPU agree bit for bit).
CANOPY_FN float plocArea(vec3 lo, vec3 hi) {
    CANOPY_PRECISE vec3 d = hi - lo;
    CANOPY_PRECISE float a = d.x * d.y + d.y * d.z + d.z * d.x;
    return a;
}

#ifndef __cplusplus
layout(buffer_reference, scalar, buffer_reference_align = 4) buffer PlocClusterBuffer { PlocCluster v[]; };
// The tail hands clusters, neighbours and offsets between the invocations of its workgroup.
layout(buffer_reference, scalar, buffer_reference_align = 4) coherent buffer CoherentPlocClusterBuffer { PlocCluster v[]; };
layout(buffer_reference, scalar, buffer_reference_align = 4) coherent buffer CoherentUintBuffer { uint v[]; };
layout(buffer_reference, scalar, buffer_reference_align = 4) coherent buffer CoherentBvhNodeBuffer { BvhNode v[]; };
#endif

// ploc_init: one thread per leaf: the leaves (written by the LBVH's leaves pass) as the first
// clusters; the state and the first grid iteration's grid; the root of a one-leaf tree.
struct PlocInitArgs {
    CANOPY_REF(LeafBuffer) leaves;
    CANOPY_REF(PlocClusterBuffer) clusters;   // out: clusters[0]
    CANOPY_REF(UintBuffer) leafParent;        // out: kInvalid (merges overwrite it)
    CANOPY_REF(LbvhHeaderBuffer) header;
    CANOPY_REF(UintBuffer) state;
    CANOPY_REF(UintBuffer) grids;             // VkDispatchIndirectCommand per grid iteration (zeroed first)
    uint count;                               // N primitives: threads dispatched
    uint gridIterations;                      // recorded grid iterations
};

// ploc_nearest: one thread per cluster: the index of its nearest neighbour within the radius.
struct PlocNearestArgs {
    CANOPY_REF(PlocClusterBuffer) clusters;
    CANOPY_REF(UintBuffer) nearest;           // out
    CANOPY_REF(UintBuffer) state;
    uint iteration;
    uint pad;
};

// ploc_flags: one thread per cluster: 1 where it survives the merge (it is not the right member
// of a mutual pair), for the exclusive scan that gives each survivor its next position.
struct PlocFlagsArgs {
    CANOPY_REF(UintBuffer) nearest;
    CANOPY_REF(UintBuffer) flags;             // out (scanned in place afterwards)
    CANOPY_REF(UintBuffer) state;
    uint iteration;
    uint pad;
};

// ploc_merge: one thread per cluster: a mutual pair's left member makes their node; every
// survivor goes to its scanned position in the other cluster buffer; the last thread writes the
// live count and, while more than kPlocTailClusters live, the next iteration's count and grid.
struct PlocMergeArgs {
    CANOPY_REF(PlocClusterBuffer) clustersIn;
    CANOPY_REF(PlocClusterBuffer) clustersOut;
    CANOPY_REF(UintBuffer) nearest;
    CANOPY_REF(UintBuffer) offsets;           // exclusive scan of the flags
    CANOPY_REF(NodeBuffer) nodes;
    CANOPY_REF(UintBuffer) leafParent;
    CANOPY_REF(UintBuffer) state;
    CANOPY_REF(UintBuffer) grids;
    uint iteration;
    uint gridIterations;
};

// ploc_tail: one workgroup runs the iterations left until one cluster remains, then moves the
// root to node 0 and writes it to the header.
struct PlocTailArgs {
    CANOPY_REF(CoherentPlocClusterBuffer) clusters0;
    CANOPY_REF(CoherentPlocClusterBuffer) clusters1;
    CANOPY_REF(CoherentUintBuffer) nearest;
    CANOPY_REF(CoherentUintBuffer) offsets;
    CANOPY_REF(CoherentBvhNodeBuffer) nodes;
    CANOPY_REF(CoherentUintBuffer) leafParent;
    CANOPY_REF(UintBuffer) state;
    CANOPY_REF(LbvhHeaderBuffer) header;
};

#undef CANOPY_FN
#undef CANOPY_PRECISE
#ifdef __cplusplus
static_assert(sizeof(PlocCluster) == 32, "PlocCluster layout");
static_assert(sizeof(PlocInitArgs) == 56, "PlocInitArgs layout");
static_assert(sizeof(PlocNearestArgs) == 32, "PlocNearestArgs layout");
static_assert(sizeof(PlocFlagsArgs) == 32, "PlocFlagsArgs layout");
static_assert(sizeof(PlocMergeArgs) == 72, "PlocMergeArgs layout");
static_assert(sizeof(PlocTailArgs) == 64, "PlocTailArgs layout");
} // namespace canopy::gpu
#endif
#endif
