#version 460
// morton_bounds: the centroid bounds of all triangles by a GPU reduction: subgroup min/max of
// order-preserving uints, then one atomic per subgroup lane 0 (exact: min/max never round).
#extension GL_GOOGLE_include_directive : require
#extension GL_KHR_shader_subgroup_arithmetic : require
#extension GL_KHR_shader_subgroup_basic : require
#include "shared/compute.glsl"
#include "shared/morton_args.h"
#include "shared/morton.glsl"

layout(push_constant, scalar) uniform Push { MortonBoundsArgs args; };

void main() {
    uint index = threadIndex();
    uvec3 lo = uvec3(0xFFFFFFFFu), hi = uvec3(0u);
    if (index < args.count) {
        vec3 c = centroidOf(args.triangles.v[index]);
        lo = uvec3(orderedFromFloat(c.x), orderedFromFloat(c.y), orderedFromFloat(c.z));
        hi = lo;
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
