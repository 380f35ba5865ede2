#version 460
// ploc_init: one thread per leaf: the LBVH's leaves become the first PLOC clusters
// (engine/reference/cpu_ploc.cpp, rules 1-2), every leaf parent starts as kInvalid, and thread 0
// starts the state; a one-leaf tree gets its root here. After D. Meister and J. Bittner,
// "Parallel Locally-Ordered Clustering for Bounding Volume Hierarchy Construction", IEEE TVCG 2018.
#extension GL_GOOGLE_include_directive : require
#include "shared/compute.glsl"
#include "shared/lbvh_args.h"
#include "shared/ploc_args.h"

layout(push_constant, scalar) uniform Push { PlocInitArgs args; };

void main() {
    uint leaf = threadIndex();
    uint leafCount = args.header.h.leafCount;
    if (leaf >= leafCount || leaf >= args.count) return;
    BvhLeaf l = args.leaves.v[leaf];
    args.clusters.v[leaf] = PlocCluster(l.bmin, kLeafBit | leaf, l.bmax, leaf);
    args.leafParent.v[leaf] = kInvalid;
    if (leaf == 0u) {
        args.state.v[kPlocCount] = leafCount;
        args.state.v[kPlocLive] = 0u;
        if (leafCount == 1u) {
            args.header.h.root = kLeafBit;
            args.header.h.boundsMin = l.bmin;
            args.header.h.boundsMax = l.bmax;
        }
    }
}
