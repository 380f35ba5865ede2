// Buffer reference types over the shared layouts, for every stage (compute passes through
// compute.glsl, the driver's ray tracing stages directly). Needs GL_GOOGLE_include_directive.
#extension GL_EXT_buffer_reference : require
#extension GL_EXT_scalar_block_layout : require
#extension GL_EXT_shader_explicit_arithmetic_types_int64 : require

#include "gpu_layout.h"

layout(buffer_reference, scalar, buffer_reference_align = 4) buffer RayBuffer { Ray v[]; };
layout(buffer_reference, scalar, buffer_reference_align = 4) buffer HitBuffer { Hit v[]; };
layout(buffer_reference, scalar, buffer_reference_align = 4) buffer NodeBuffer { BvhNode v[]; };
layout(buffer_reference, scalar, buffer_reference_align = 4) buffer LeafBuffer { BvhLeaf v[]; };
layout(buffer_reference, scalar, buffer_reference_align = 4) buffer UintBuffer { uint v[]; };
layout(buffer_reference, scalar, buffer_reference_align = 8) buffer Uint64Buffer { uint64_t v[]; };
layout(buffer_reference, scalar, buffer_reference_align = 4) buffer TriangleBuffer { Triangle v[]; };
layout(buffer_reference, scalar, buffer_reference_align = 4) buffer MaterialBuffer { Material v[]; };
layout(buffer_reference, scalar, buffer_reference_align = 4) buffer LightBuffer { Light v[]; };
layout(buffer_reference, scalar, buffer_reference_align = 4) buffer Vec3Buffer { vec3 v[]; };
layout(buffer_reference, scalar, buffer_reference_align = 4) buffer TriangleNormalsBuffer { TriangleNormals v[]; };
layout(buffer_reference, scalar, buffer_reference_align = 4) buffer TriangleUvsBuffer { TriangleUvs v[]; };
layout(buffer_reference, scalar, buffer_reference_align = 4) buffer TriangleColorsBuffer { TriangleColors v[]; };
layout(buffer_reference, scalar, buffer_reference_align = 4) buffer TextureBuffer { Texture v[]; };
layout(buffer_reference) buffer CounterBuffer; // defined below, after FrameCounters
layout(buffer_reference) buffer SceneRefsBuffer;
layout(buffer_reference) buffer PathStateBuffer;
layout(buffer_reference) buffer PendingRayBuffer;
layout(buffer_reference) buffer LbvhHeaderBuffer; // defined in lbvh_args.h

#include "pass_args.h"

layout(buffer_reference, scalar, buffer_reference_align = 4) buffer CounterBuffer { FrameCounters c; };
layout(buffer_reference, scalar, buffer_reference_align = 8) buffer SceneRefsBuffer { SceneRefs s; };
layout(buffer_reference, scalar, buffer_reference_align = 4) buffer PathStateBuffer { PathState v[]; };
layout(buffer_reference, scalar, buffer_reference_align = 4) buffer PendingRayBuffer { PendingRay v[]; };

