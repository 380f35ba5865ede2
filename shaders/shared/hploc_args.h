// The GPU H-PLOC build's shared constants and push constants (C++ and GLSL), after C. Benthin,
// D. Meister, J. Barczak, R. Mehalwal, J. Tsakok, A. Kensler, "H-PLOC: Hierarchical Parallel
// Locally-Ordered Clustering for Bounding Volume Hierarchy Construction", HPG 2024. The rules are
// engine/reference/cpu_hploc.cpp's; the clusters are ploc_args.h's PlocCluster.
#ifndef CANOPY_HPLOC_ARGS_H
#define CANOPY_HPLOC_ARGS_H
#include "gpu_layout.h"
#include "ploc_args.h"

#ifdef __cplusplus
namespace canopy::gpu {
#endif

// A range of more than kHplocThreshold leaves is clustered down to at most kHplocThreshold
// clusters when it is formed (the root down to one), so a merge works on at most
// kHplocCapacity = 2 * kHplocThreshold clusters: one per invocation of hploc.comp's workgroup
// (the paper's subgroup of 32, here a workgroup so that every device, lavapipe's 8 lanes
// included, runs the same rules).
CANOPY_CONST uint kHplocThreshold = 16u;
CANOPY_CONST uint kHplocCapacity = 32u;
// The search radius within a merge's cluster list (the lists are at most 32 long). 16 by the CPU
// oracle's SAH costs (docs/benchmarks.md): r = 8 costs skinned:1000000 10% more (58.8 against
// 53.6, PLOC's own), r = 31 (the whole list) no less; 16 also needs the fewest iterations there.
CANOPY_CONST uint kHplocRadius = 16u;

#ifndef __cplusplus
layout(buffer_reference, scalar, buffer_reference_align = 4) coherent buffer HplocClusterBuffer { PlocCluster v[]; };
layout(buffer_reference, scalar, buffer_reference_align = 4) coherent buffer HplocUintBuffer { uint v[]; };
layout(buffer_reference, scalar, buffer_reference_align = 4) coherent buffer HplocNodeBuffer { BvhNode v[]; };
#endif

// hploc: one thread per leaf climbs the Morton order's radix tree bottom-up (Apetrei's rule, see
// cpu_hploc.cpp); the second arrival at a node merges its two ranges' cluster lists.
struct HplocArgs {
    CANOPY_REF(Uint64Buffer) leafKeys;        // truncated code of each leaf (the leaves pass)
    CANOPY_REF(LeafBuffer) leaves;
    CANOPY_REF(HplocClusterBuffer) clusters;  // N: a range [lo, hi]'s clusters at lo..
    CANOPY_REF(HplocUintBuffer) counts;       // N: a merged range's cluster count at its lo
    CANOPY_REF(UintBuffer) slots;             // N: per boundary, the first arrival's far end (kInvalid at the start)
    CANOPY_REF(HplocNodeBuffer) nodes;
    CANOPY_REF(HplocUintBuffer) leafParent;
    CANOPY_REF(LbvhHeaderBuffer) header;
    uint count;                               // N primitives: threads dispatched
    uint radius;                              // the search radius (kHplocRadius; tests vary it)
};

#ifdef __cplusplus
static_assert(sizeof(HplocArgs) == 72, "HplocArgs layout");
} // namespace canopy::gpu
#endif
#endif
