#version 460
// ploc_init: one thread per leaf: the LBVH's leaves become the first PLOC clusters
// (engine/reference/cpu_ploc.cpp, rules 1-2), every leaf parent starts as kInvalid, and thread 0
// starts the state (and the first grid iteration where the tail alone would not do); a one-leaf
// tree gets its root here. ploc_nearest, _flags and _merge have this pass's workgroup size. After D. Meister and J. Bittner,
// "Parallel Locally-Ordered Clustering for Bounding Volume Hierarchy Construction", IEEE TVCG 2018.
#extension GL_GOOGLE_include_directive : require
#include "shared/compute.glsl"
#include "shared/lbvh_args.h"
#include "shared/ploc_args.h"
#include "shared/ploc.glsl"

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
        if (leafCount > kPlocTailClusters && args.gridIterations > 0u)
            writeGridIteration(args.state, args.grids, 0u, leafCount, gl_WorkGroupSize.x);
        if (leafCount == 1u) {
            args.header.h.root = kLeafBit;
            args.header.h.boundsMin = l.bmin;
            args.header.h.boundsMax = l.bmax;
        }
    }
}
