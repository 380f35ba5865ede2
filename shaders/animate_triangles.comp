#version 460
// animate.triangles: one thread per dynamic triangle: its three animated vertices written over the
// scene's triangle in the flattened order (material, mesh and flags stay), and its vertex normals
// where the scene keeps them; the LBVH build then reads the triangles as for any frame.
#extension GL_GOOGLE_include_directive : require
#include "shared/compute.glsl"
#include "shared/animate_args.h"

layout(push_constant, scalar) uniform Push { AnimateTrianglesArgs args; };

uint instanceOfTriangle(uint t) {
    uint lo = 0u, hi = args.instanceCount - 1u;
    while (lo < hi) {
        uint mid = (lo + hi + 1u) / 2u;
        if (args.instances.v[mid].dynamicTriangleBase <= t) lo = mid; else hi = mid - 1u;
    }
    return lo;
}

void main() {
    uint t = threadIndex();
    if (t >= args.triangleCount) return;
    AnimInstance inst = args.instances.v[instanceOfTriangle(t)];
    uint local = t - inst.dynamicTriangleBase;
    uint c = inst.firstCorner + 3u * local;
    uint a = inst.firstVertex + args.corners.v[c], b = inst.firstVertex + args.corners.v[c + 1u],
         d = inst.firstVertex + args.corners.v[c + 2u];
    uint prim = inst.firstTriangle + local;
    Triangle tri = args.triangles.v[prim];
    tri.v0 = args.worldPositions.v[a];
    tri.v1 = args.worldPositions.v[b];
    tri.v2 = args.worldPositions.v[d];
    args.triangles.v[prim] = tri;
    if (uint64_t(args.triangleNormals) != 0ul) {
        bool have = uint64_t(args.worldNormals) != 0ul;
        vec3 cr = cross(tri.v1 - tri.v0, tri.v2 - tri.v0);
        float len = length(cr);
        vec3 face = len > 0.0 ? cr / len : vec3(0.0, 0.0, 1.0);
        TriangleNormals tn = TriangleNormals(face, face, face);
        if (have) {
            vec3 na = args.worldNormals.v[a], nb = args.worldNormals.v[b], nd = args.worldNormals.v[d];
            tn = TriangleNormals(dot(na, na) > 0.0 ? na : face, dot(nb, nb) > 0.0 ? nb : face, dot(nd, nd) > 0.0 ? nd : face);
        }
        args.triangleNormals.v[prim] = tn;
    }
}
