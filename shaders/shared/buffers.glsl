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
layout(buffer_reference, scalar, buffer_reference_align = 4) buffer TriangleTangentsBuffer { TriangleTangents v[]; };
layout(buffer_reference, scalar, buffer_reference_align = 4) buffer TextureBuffer { Texture v[]; };
layout(buffer_reference, scalar, buffer_reference_align = 4) buffer FloatBuffer { float v[]; };
layout(buffer_reference, scalar, buffer_reference_align = 4) buffer EmissiveTriangleBuffer { EmissiveTriangle v[]; };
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


// Whole-record access in 16-byte words. A record stored member by member through a 4-byte-aligned
// reference is eight (Ray) or twelve (PathState) 32-bit stores, each of a warp's 32 lanes in another
// sector: raygen alone took 0.46 ms at 1920x1080 on an H100 so. Every buffer of these records starts
// at a buffer's base address (aligned far beyond 16 bytes) and their sizes are multiples of 16.
layout(buffer_reference, std430, buffer_reference_align = 16) buffer Words16 { uvec4 v[]; };

void storeRay(RayBuffer b, uint i, Ray r) {
    Words16 w = Words16(uint64_t(b));
    w.v[2u * i] = uvec4(floatBitsToUint(r.origin), floatBitsToUint(r.tmin));
    w.v[2u * i + 1u] = uvec4(floatBitsToUint(r.dir), floatBitsToUint(r.tmax));
}
Ray loadRay(RayBuffer b, uint i) {
    Words16 w = Words16(uint64_t(b));
    uvec4 a = w.v[2u * i], c = w.v[2u * i + 1u];
    return Ray(uintBitsToFloat(a.xyz), uintBitsToFloat(a.w), uintBitsToFloat(c.xyz), uintBitsToFloat(c.w));
}
void storeHit(HitBuffer b, uint i, Hit h) {
    Words16(uint64_t(b)).v[i] = uvec4(floatBitsToUint(h.t), h.prim, floatBitsToUint(h.u), floatBitsToUint(h.v));
}
Hit loadHit(HitBuffer b, uint i) {
    uvec4 a = Words16(uint64_t(b)).v[i];
    return Hit(uintBitsToFloat(a.x), a.y, uintBitsToFloat(a.z), uintBitsToFloat(a.w));
}
void storeState(PathStateBuffer b, uint i, PathState s) {
    Words16 w = Words16(uint64_t(b));
    w.v[3u * i] = uvec4(floatBitsToUint(s.weight), s.depth);
    w.v[3u * i + 1u] = uvec4(floatBitsToUint(s.radiance), s.pending);
    w.v[3u * i + 2u] = uvec4(floatBitsToUint(s.coneWidth), s.pixel, s.sampleIndex, s.pad2);
}
PathState loadState(PathStateBuffer b, uint i) {
    Words16 w = Words16(uint64_t(b));
    uvec4 a = w.v[3u * i], c = w.v[3u * i + 1u], e = w.v[3u * i + 2u];
    return PathState(uintBitsToFloat(a.xyz), a.w, uintBitsToFloat(c.xyz), c.w, uintBitsToFloat(e.x), e.y, e.z, e.w);
}
