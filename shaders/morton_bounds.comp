#version 460
// morton_bounds: the centroid bounds of all triangles by a GPU reduction. A bounded grid walks
// the triangles (grid-stride), each invocation keeps its own min/max of order-preserving uints,
// subgroups reduce, and one lane per subgroup adds six atomics: exact (min/max never round) and
// with a few thousand atomics whatever the triangle count.
#extension GL_GOOGLE_include_directive : require
#extension GL_KHR_shader_subgroup_arithmetic : require
#extension GL_KHR_shader_subgroup_basic : require
#include "shared/compute.glsl"
#include "shared/morton_args.h"
#include "shared/morton.glsl"

layout(push_constant, scalar) uniform Push { MortonBoundsArgs args; };

void main() {
    uint stride = gl_NumWorkGroups.x * gl_NumWorkGroups.y * gl_WorkGroupSize.x;
    uvec3 lo = uvec3(0xFFFFFFFFu), hi = uvec3(0u);
    for (uint index = threadIndex(); index < args.count; index += stride) {
        vec3 c = centroidOf(args.triangles.v[index]);
        uvec3 o = uvec3(orderedFromFloat(c.x), orderedFromFloat(c.y), orderedFromFloat(c.z));
        lo = min(lo, o);
        hi = max(hi, o);
    }
    lo = subgroupMin(lo);
    hi = subgroupMax(hi);
    if (subgroupElect()) {
        atomicMin(args.bounds.v[0], lo.x);
        atomicMin(args.bounds.v[1], lo.y);
        atomicMin(args.bounds.v[2], lo.z);
        atomicMax(args.bounds.v[3], hi.x);
        atomicMax(args.bounds.v[4], hi.y);
        atomicMax(args.bounds.v[5], hi.z);
    }
}
