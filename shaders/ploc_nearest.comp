#version 460
// ploc_nearest: one thread per cluster finds its nearest neighbour (engine/reference/cpu_ploc.cpp,
// rule 3a): the smallest merged-box area among the kPlocRadius clusters on either side, ties to
// the smallest index. The workgroup first loads the boxes of its clusters and of kPlocRadius
// more on each side into shared memory, so each box is read from memory once per workgroup.
// After D. Meister and J. Bittner, "Parallel Locally-Ordered Clustering for Bounding Volume
// Hierarchy Construction", IEEE TVCG 2018 (section 4.1, the neighbourhood in shared memory).
#extension GL_GOOGLE_include_directive : require
#include "shared/compute.glsl"
#include "shared/lbvh_args.h"
#include "shared/ploc_args.h"
#include "shared/ploc.glsl"

layout(push_constant, scalar) uniform Push { PlocNearestArgs args; };

shared vec3 windowMin[gl_WorkGroupSize.x + 2u * kPlocRadius];
shared vec3 windowMax[gl_WorkGroupSize.x + 2u * kPlocRadius];

void main() {
    uint n = args.state.v[kPlocIterationBase + args.iteration];
    uint i = threadIndex();
    uint lid = gl_LocalInvocationID.x;
    int first = int(i - lid) - int(kPlocRadius); // the window's first cluster
    for (uint k = lid; k < gl_WorkGroupSize.x + 2u * kPlocRadius; k += gl_WorkGroupSize.x) {
        int c = first + int(k);
        if (c >= 0 && c < int(n)) {
            windowMin[k] = args.clusters.v[c].bmin;
            windowMax[k] = args.clusters.v[c].bmax;
        }
    }
    barrier();
    if (i >= n) return;
    vec3 amin = windowMin[lid + kPlocRadius], amax = windowMax[lid + kPlocRadius];
    uint lo = i >= kPlocRadius ? i - kPlocRadius : 0u;
    uint hi = min(n - 1u, i + kPlocRadius);
    uint best = kInvalid;
    float bestArea = 0.0;
    for (uint j = lo; j <= hi; ++j) {
        if (j == i) continue;
        uint w = uint(int(j) - first);
        float d = mergedArea(amin, amax, windowMin[w], windowMax[w]);
        if (best == kInvalid || d < bestArea) { best = j; bestArea = d; }
    }
    args.nearest.v[i] = best;
}
