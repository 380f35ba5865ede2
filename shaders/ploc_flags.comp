#version 460
// ploc_flags: one thread per cluster: 1 where it survives this iteration's merges, 0 where it is
// the right member of a mutual pair (engine/reference/cpu_ploc.cpp, rule 3b); the exclusive scan
// of these flags (engine/passes/prefix_scan.h) gives every survivor its next position. After D.
// Meister and J. Bittner, "Parallel Locally-Ordered Clustering for Bounding Volume Hierarchy
// Construction", IEEE TVCG 2018.
#extension GL_GOOGLE_include_directive : require
#include "shared/compute.glsl"
#include "shared/lbvh_args.h"
#include "shared/ploc_args.h"
#include "shared/ploc.glsl"

layout(push_constant, scalar) uniform Push { PlocFlagsArgs args; };

void main() {
    uint n = args.state.v[kPlocIterationBase + args.iteration];
    uint i = threadIndex();
    if (i >= n) return;
    uint j = args.nearest.v[i];
    args.flags.v[i] = survives(i, j, args.nearest.v[j]);
}
