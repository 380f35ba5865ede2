#version 460
// morton: one Morton code per triangle centroid (30 or 63 bits) and the identity permutation
// that the radix sort carries along as values.
#extension GL_GOOGLE_include_directive : require
#include "shared/compute.glsl"
#include "shared/morton_args.h"
#include "shared/morton.glsl"

layout(push_constant, scalar) uniform Push { MortonArgs args; };

void main() {
    uint index = threadIndex();
    if (index >= args.count) return;
    vec3 cmin = vec3(floatFromOrdered(args.bounds.v[0]), floatFromOrdered(args.bounds.v[1]),
                     floatFromOrdered(args.bounds.v[2]));
    vec3 cmax = vec3(floatFromOrdered(args.bounds.v[3]), floatFromOrdered(args.bounds.v[4]),
                     floatFromOrdered(args.bounds.v[5]));
    precise vec3 extent = cmax - cmin;
    vec3 c = centroidOf(args.triangles.v[index]);
    uint64_t code = mortonCode(c, cmin, extent, args.mortonBits);
    if (args.narrowCodes != 0u) UintBuffer(uint64_t(args.codes)).v[index] = uint(code);
    else args.codes.v[index] = code;
    args.prims.v[index] = index;
}
