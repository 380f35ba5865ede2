#version 460
// leaves_bounds: one thread per leaf (the report's section III.B.2, seed/realtime-gpu-raytracing.md:
// "each thread take one leaf-node"): its primitive count from the next leaf's start, its box as
// the float min/max of its triangles' vertices in cpu_lbvh.cpp's order (rule 5), and its key
// (the truncated code of its first primitive) for the hierarchy (Karras 2012, "Maximizing
// Parallelism in the Construction of BVHs, Octrees, and k-d Trees").
#extension GL_GOOGLE_include_directive : require
#include "shared/compute.glsl"
#include "shared/lbvh_args.h"

layout(push_constant, scalar) uniform Push { LeavesBoundsArgs args; };

// b < a ? b : a, as the CPU reference writes it (no dependence on a min() NaN/zero policy).
vec3 minOf(vec3 a, vec3 b) { return vec3(b.x < a.x ? b.x : a.x, b.y < a.y ? b.y : a.y, b.z < a.z ? b.z : a.z); }
vec3 maxOf(vec3 a, vec3 b) { return vec3(b.x > a.x ? b.x : a.x, b.y > a.y ? b.y : a.y, b.z > a.z ? b.z : a.z); }

void main() {
    uint leaf = threadIndex();
    uint leafCount = args.header.h.leafCount;
    if (leaf >= leafCount || leaf >= args.count) return;
    uint first = args.leaves.v[leaf].first;
    uint end = leaf + 1u < leafCount ? args.leaves.v[leaf + 1u].first : args.count;
    vec3 bmin = args.triangles.v[args.prims.v[first]].v0;
    vec3 bmax = bmin;
    for (uint p = first; p < end; ++p) {
        Triangle t = args.triangles.v[args.prims.v[p]];
        bmin = minOf(bmin, t.v0); bmax = maxOf(bmax, t.v0);
        bmin = minOf(bmin, t.v1); bmax = maxOf(bmax, t.v1);
        bmin = minOf(bmin, t.v2); bmax = maxOf(bmax, t.v2);
    }
    // .first stays as leaves_starts wrote it: the thread of the leaf before reads it meanwhile.
    args.leaves.v[leaf].bmin = bmin;
    args.leaves.v[leaf].bmax = bmax;
    args.leaves.v[leaf].count = end - first;
    uint64_t code = args.narrowCodes != 0u ? uint64_t(UintBuffer(uint64_t(args.codes)).v[first]) : args.codes.v[first];
    args.leafKeys.v[leaf] = code >> args.shift;
}
