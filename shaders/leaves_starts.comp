#version 460
// leaves_starts: the leaf index of every sorted position is its inclusive scan of leaf-start
// flags minus one; each position that starts a leaf writes its position as that leaf's first
// primitive, and the last position writes the leaf count to the build header. Part of the leaves
// pass (report section III.B.2, seed/realtime-gpu-raytracing.md; T. Karras, "Maximizing
// Parallelism in the Construction of BVHs, Octrees, and k-d Trees", HPG 2012).
#extension GL_GOOGLE_include_directive : require
#include "shared/compute.glsl"
#include "shared/lbvh_args.h"

layout(push_constant, scalar) uniform Push { LeavesStartsArgs args; };

void main() {
    uint index = threadIndex();
    if (index >= args.count) return;
    uint leaves = args.scan.v[index];                       // leaves up to and including index
    uint before = index > 0u ? args.scan.v[index - 1u] : 0u;
    if (leaves != before) args.leaves.v[leaves - 1u].first = index;
    if (index == args.count - 1u) {
        args.header.h.leafCount = leaves;
        args.header.h.nodeCount = leaves - 1u;             // leaves >= 1 here: count >= 1
    }
}
