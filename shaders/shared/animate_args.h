// The animate pass's shared layouts (C++ and GLSL): glTF morph targets, then linear blend
// skinning or the node transform (glTF 2.0 spec 3.7.2.2 and 3.7.3), on the dynamic instances of
// engine/scene/animation.h. The pose (matrices, weights) comes from the CPU each frame; geometry
// never goes back.
#ifndef CANOPY_ANIMATE_ARGS_H
#define CANOPY_ANIMATE_ARGS_H
#include "gpu_layout.h"

#ifdef __cplusplus
namespace canopy::gpu {
using mat4 = glm::mat4;
#endif

// A dynamic instance as the GPU reads it. total: 48 bytes
struct AnimInstance {
    uint firstVertex; uint vertexCount; uint firstTriangle; uint triangleCount;
    uint firstCorner; uint targetCount; uint firstDelta; uint jointSets;
    uint matrixBase;     // pose.matrices: the node's world matrix, or the skin's first joint matrix
    uint weightBase;     // pose.weights: this instance's morph weights
    uint skinned;        // 1: positions from the joints, the node's matrix ignored
    uint dynamicTriangleBase; // triangles of the instances before this one (the triangle pass's index space)
};

#ifndef __cplusplus
layout(buffer_reference, scalar, buffer_reference_align = 4) buffer AnimInstanceBuffer { AnimInstance v[]; };
layout(buffer_reference, scalar, buffer_reference_align = 4) buffer Mat4Buffer { mat4 v[]; };
layout(buffer_reference, scalar, buffer_reference_align = 4) buffer UVec4Buffer { uvec4 v[]; };
layout(buffer_reference, scalar, buffer_reference_align = 4) buffer Vec4Buffer { vec4 v[]; };
#endif

struct AnimateArgs {              // animate: one thread per dynamic vertex
    CANOPY_REF(AnimInstanceBuffer) instances;
    CANOPY_REF(Vec3Buffer) positions;        // rest, object space
    CANOPY_REF(Vec3Buffer) normals;          // rest normals (0: none)
    CANOPY_REF(Vec3Buffer) positionDeltas;   // morph targets (0: none)
    CANOPY_REF(Vec3Buffer) normalDeltas;
    CANOPY_REF(UVec4Buffer) joints0;
    CANOPY_REF(Vec4Buffer) weights0;
    CANOPY_REF(UVec4Buffer) joints1;
    CANOPY_REF(Vec4Buffer) weights1;
    CANOPY_REF(Mat4Buffer) matrices;         // the pose
    CANOPY_REF(FloatBuffer) weights;
    CANOPY_REF(Vec3Buffer) worldPositions;   // out, per dynamic vertex
    CANOPY_REF(Vec3Buffer) worldNormals;     // out (0: no normals)
    uint vertexCount;
    uint instanceCount;
};

struct AnimateTrianglesArgs {     // animate.triangles: one thread per dynamic triangle
    CANOPY_REF(AnimInstanceBuffer) instances;
    CANOPY_REF(UintBuffer) corners;
    CANOPY_REF(Vec3Buffer) worldPositions;
    CANOPY_REF(Vec3Buffer) worldNormals;     // 0: the scene has no normals array
    CANOPY_REF(TriangleBuffer) triangles;    // the scene's: positions rewritten in place
    CANOPY_REF(TriangleNormalsBuffer) triangleNormals; // 0: none
    uint triangleCount;                      // dynamic triangles
    uint instanceCount;
};

#ifdef __cplusplus
static_assert(sizeof(AnimInstance) == 48, "AnimInstance layout");
static_assert(sizeof(AnimateArgs) == 112, "AnimateArgs layout");
static_assert(sizeof(AnimateTrianglesArgs) == 56, "AnimateTrianglesArgs layout");
} // namespace canopy::gpu
#endif
#endif
