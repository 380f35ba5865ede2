#version 460
// ploc_merge: one thread per cluster (engine/reference/cpu_ploc.cpp, rule 3c): the left member
// of a mutual pair writes the pair's node (number: the right member's representative leaf - 1)
// and its children's parent links; every survivor writes its next cluster at its scanned offset
// in the other cluster buffer; the last cluster's thread writes the next live count and, while
// more than kPlocTailClusters live, the next grid iteration's count and grid (so no pass of its
// own decides whether an iteration runs). After D.
// Meister and J. Bittner, "Parallel Locally-Ordered Clustering for Bounding Volume Hierarchy
// Construction", IEEE TVCG 2018.
#extension GL_GOOGLE_include_directive : require
#include "shared/compute.glsl"
#include "shared/lbvh_args.h"
#include "shared/ploc_args.h"
#include "shared/ploc.glsl"

layout(push_constant, scalar) uniform Push { PlocMergeArgs args; };

void main() {
    uint n = args.state.v[kPlocIterationBase + args.iteration];
    uint i = threadIndex();
    if (i >= n) return;
    uint j = args.nearest.v[i];
    bool mutual = args.nearest.v[j] == i;
    uint offset = args.offsets.v[i];
    uint keep = survives(i, j, args.nearest.v[j]);
    if (i == n - 1u) {
        uint next = offset + keep;
        args.state.v[kPlocCount] = next;
        args.state.v[kPlocLive] = (args.iteration + 1u) & 1u; // the buffer this iteration writes
        if (next > kPlocTailClusters && args.iteration + 1u < args.gridIterations)
            writeGridIteration(args.state, args.grids, args.iteration + 1u, next, gl_WorkGroupSize.x);
    }
    if (keep == 0u) return;
    PlocCluster a = args.clustersIn.v[i];
    PlocCluster next;
    if (mutual) {
        PlocCluster b = args.clustersIn.v[j];
        PLOC_MERGE(a, b, next, args.nodes, args.leafParent)
    } else {
        next = a;
    }
    args.clustersOut.v[offset] = next;
}
