// Push-constant blocks of every pass, shared by C++ and GLSL. Buffers travel as device
// addresses: CANOPY_REF(T) is a buffer_reference of type T in GLSL and a uint64_t in C++.
// Every block stays within the 128 bytes that Vulkan guarantees.
#ifndef CANOPY_PASS_ARGS_H
#define CANOPY_PASS_ARGS_H
#include "gpu_layout.h"

#ifdef __cplusplus
namespace canopy::gpu {
#endif

// Workgroup sizes (specialization constant 0 of each program).
CANOPY_CONST uint kWorkgroupSize = 64u;

// Frame counters and error flags, one small buffer per frame.
CANOPY_CONST uint kErrorStepCap = 1u;      // a traversal ran past its step cap
CANOPY_CONST uint kErrorStackOverflow = 2u;// a traversal stack overflowed
CANOPY_CONST uint kStackSize = 64u;        // LBVH depth <= key bits + index bits (Karras), under 64 for 30-bit codes
struct FrameCounters {
    uint primaryRays;
    uint shadowRays;
    uint reflectionRays;
    uint refractionRays;
    uint errorFlags;
    uint pad0, pad1, pad2;
};

struct RaygenArgs {               // raygen: one eye ray per pixel, pixel centre
    CameraGpu camera;
    CANOPY_REF(RayBuffer) rays;
    CANOPY_REF(UintBuffer) pixelOfRay;   // Z-order: row-major pixel of ray i; 0 (null): ray i is pixel i
};

struct TraverseArgs {             // traverse_stack: closest hit or any hit per ray
    CANOPY_REF(RayBuffer) rays;
    CANOPY_REF(HitBuffer) hits;
    CANOPY_REF(NodeBuffer) nodes;
    CANOPY_REF(LeafBuffer) leaves;
    CANOPY_REF(UintBuffer) prims;
    CANOPY_REF(TriangleBuffer) triangles;
    CANOPY_REF(CounterBuffer) counters;
    CANOPY_REF(LbvhHeaderBuffer) header; // the root comes from the GPU build, never from the CPU
    CANOPY_REF(UintBuffer) stats;        // with STATS: leaf visits, leaf slots, node visits (TraversalCounters order)
    uint rayCount;
    uint stepCap;
};

struct ShadeArgs {                // shade: Lambert + one shadow ray per light
    CANOPY_REF(RayBuffer) rays;
    CANOPY_REF(HitBuffer) hits;
    CANOPY_REF(TriangleBuffer) triangles;
    CANOPY_REF(MaterialBuffer) materials;
    CANOPY_REF(LightBuffer) lights;
    CANOPY_REF(RayBuffer) shadowRays;
    CANOPY_REF(Vec3Buffer) shadowContribution;
    CANOPY_REF(CounterBuffer) counters;
    uint pixelCount;
    uint lightCount;
    uint pad0, pad1;
};

struct ResolveArgs {              // resolve: sum lit contributions, sky on a miss, sRGB to RGBA8
    CANOPY_REF(RayBuffer) rays;
    CANOPY_REF(HitBuffer) hits;
    CANOPY_REF(TriangleBuffer) triangles;
    CANOPY_REF(MaterialBuffer) materials;
    CANOPY_REF(HitBuffer) shadowHits;
    CANOPY_REF(Vec3Buffer) shadowContribution;
    CANOPY_REF(UintBuffer) image;        // row-major pixels
    CANOPY_REF(UintBuffer) pixelOfRay;   // raygen's table (0: ray i is pixel i); rays, hits, shadows per ray
    uint pixelCount;
    uint lightCount;
    float ambient;                // fraction of the albedo that stands for indirect light
    uint pad;
};

#ifdef __cplusplus
static_assert(sizeof(FrameCounters) == 32, "FrameCounters layout");
static_assert(sizeof(RaygenArgs) == 80, "RaygenArgs layout");
static_assert(sizeof(TraverseArgs) == 80, "TraverseArgs layout");
static_assert(sizeof(ShadeArgs) == 80, "ShadeArgs layout");
static_assert(sizeof(ResolveArgs) == 80, "ResolveArgs layout");
} // namespace canopy::gpu
#endif
#endif
