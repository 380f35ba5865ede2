#version 460
// animate: one thread per vertex of the dynamic instances (engine/scene/animation.h): morph
// targets (rest + sum of weight * delta, positions and normals), then linear blend skinning with
// up to two joint sets (sum of weight * joint matrix, the glTF spec's skinning) or the node's world
// matrix. Normals go through the cofactor of the same matrix (the inverse transpose up to a
// positive scale once signed by the determinant), so non-uniform scales keep them perpendicular.
#extension GL_GOOGLE_include_directive : require
#include "shared/compute.glsl"
#include "shared/animate_args.h"

layout(push_constant, scalar) uniform Push { AnimateArgs args; };

// The instance holding dynamic vertex `v` (instances are in vertex order).
uint instanceOfVertex(uint v) {
    uint lo = 0u, hi = args.instanceCount - 1u;
    while (lo < hi) {
        uint mid = (lo + hi + 1u) / 2u;
        if (args.instances.v[mid].firstVertex <= v) lo = mid; else hi = mid - 1u;
    }
    return lo;
}

mat3 cofactor(mat3 m) {
    return mat3(cross(m[1], m[2]), cross(m[2], m[0]), cross(m[0], m[1]));
}

void main() {
    uint v = threadIndex();
    if (v >= args.vertexCount) return;
    AnimInstance inst = args.instances.v[instanceOfVertex(v)];
    uint local = v - inst.firstVertex;
    vec3 p = args.positions.v[v];
    bool normals = uint64_t(args.worldNormals) != 0ul;
    vec3 n = normals ? args.normals.v[v] : vec3(0.0);
    for (uint t = 0u; t < inst.targetCount; ++t) {
        float w = args.weights.v[inst.weightBase + t];
        if (w == 0.0) continue;
        uint d = inst.firstDelta + t * inst.vertexCount + local;
        p += w * args.positionDeltas.v[d];
        if (normals && uint64_t(args.normalDeltas) != 0ul) n += w * args.normalDeltas.v[d];
    }
    mat4 m;
    if (inst.skinned != 0u) {
        m = mat4(0.0);
        uvec4 j = args.joints0.v[v];
        vec4 w = args.weights0.v[v];
        for (int k = 0; k < 4; ++k)
            if (w[k] != 0.0) m += w[k] * args.matrices.v[inst.matrixBase + j[k]];
        if (inst.jointSets > 1u) {
            j = args.joints1.v[v];
            w = args.weights1.v[v];
            for (int k = 0; k < 4; ++k)
                if (w[k] != 0.0) m += w[k] * args.matrices.v[inst.matrixBase + j[k]];
        }
    } else {
        m = args.matrices.v[inst.matrixBase];
    }
    args.worldPositions.v[v] = (m * vec4(p, 1.0)).xyz;
    if (normals) {
        // cofactor = det * inverse transpose: its sign follows a mirroring matrix's determinant.
        mat3 m3 = mat3(m);
        float det = dot(m3[0], cross(m3[1], m3[2]));
        vec3 wn = (det < 0.0 ? -1.0 : 1.0) * (cofactor(m3) * n);
        float len = length(wn);
        args.worldNormals.v[v] = len > 0.0 ? wn / len : vec3(0.0); // 0: none, the face normal takes over

    }
}
