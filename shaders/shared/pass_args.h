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
CANOPY_CONST uint kErrorTreeletBounds = 4u;     // treelet rounds: an index or count out of range
CANOPY_CONST uint kErrorTreeletUnfinished = 8u; // treelet rounds: rays left after every recorded round and tail
CANOPY_CONST uint kStackSize = 64u;        // LBVH depth <= key bits + index bits (Karras), under 64 for 30-bit codes
struct FrameCounters {
    uint primaryRays;
    uint shadowRays;
    uint reflectionRays;
    uint refractionRays;
    uint errorFlags;
    uint nanPixels;               // resolve: pixels whose sum was NaN (shown magenta; tests want 0)
    uint pad1, pad2;
};

// Every scene buffer's address (0 where the scene has no such array), in one small buffer per
// scene so that a pass needs one push-constant address for all of them.
struct SceneRefs {
    CANOPY_REF(TriangleBuffer) triangles;
    CANOPY_REF(MaterialBuffer) materials;
    CANOPY_REF(LightBuffer) lights;
    CANOPY_REF(TriangleNormalsBuffer) normals;
    CANOPY_REF(TriangleUvsBuffer) uv0;
    CANOPY_REF(TriangleUvsBuffer) uv1;
    CANOPY_REF(TriangleColorsBuffer) colors;
    CANOPY_REF(TextureBuffer) textures;
    CANOPY_REF(UintBuffer) texels;
    CANOPY_REF(TriangleTangentsBuffer) tangents;
    uint triangleCount;
    uint lightCount;
    // The environment map (engine/scene/environment_map.h; 0 without --environment FILE): radiance
    // per texel (row-major, row 0 at +Y), the rows' CDF, each row's CDF over its texels.
    CANOPY_REF(Vec3Buffer) environment;
    CANOPY_REF(FloatBuffer) environmentRows;
    CANOPY_REF(FloatBuffer) environmentTexels;
    CANOPY_REF(EmissiveTriangleBuffer) emissiveTriangles; // the sampled emissive triangles (0: none)
    uint environmentWidth;
    uint environmentHeight;
    uint emissiveCount;
    uint pad;
};

// A pixel's ray slot between passes (docs/shading.md, the report's III.E ray stack). 48 bytes
struct PathState {
    vec3 weight;   uint depth;     // of the slot's current ray: bounces behind it (eye ray 0)
    vec3 radiance; uint pending;   // the pixel's sum so far; bit k: a ray of depth k+1 is stored at level k
    float coneWidth;               // ray-cone width at the current ray's origin
    uint pixel;                    // row-major pixel of the slot and the sample it traces (raygen
    uint sampleIndex;              // writes both): the sampled lights' random numbers key on them
    uint pad2;
};

// A secondary ray stored on the ray stack until its sibling's subtree is done. 48 bytes
struct PendingRay {
    Ray ray;
    vec3 weight; float coneWidth;
};

struct RaygenArgs {               // raygen: one eye ray per pixel at sample `sampleIndex`'s offset (shade's iteration 0 starts the slots)
    CameraGpu camera;
    CANOPY_REF(RayBuffer) rays;
    CANOPY_REF(UintBuffer) pixelOfRay;   // Z-order: row-major pixel of ray i; 0 (null): ray i is pixel i
    CANOPY_REF(PathStateBuffer) states;  // slot i's pixel and sample go to states[i] (PathState.pixel, .sample)
    uint sampleIndex;                    // the sample's index in the pixel's sequence (sample_sequence.h; 0: the centre)
    uint pad;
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
    CANOPY_REF(SceneRefsBuffer) scene;   // with TRIANGLE_FLAGS: what the alpha test reads
    CANOPY_REF(UintBuffer) rayIds;       // the ray stack's live slots (0: ray i is entry i)
    CANOPY_REF(UintBuffer) liveCount;    // with rayIds: the list's length, on the GPU (0: rayCount)
    uint rayCount;
    uint stepCap;
    uint raysPerId;                      // rays per list entry: 1, or a slot's shadow rays (one per light, sampled light)
    uint pad;
};

struct ShadeArgs {                // shade: one hit per ray slot -> light, shadow rays, the next ray of the stack
    CANOPY_REF(SceneRefsBuffer) scene;
    CANOPY_REF(RayBuffer) rays;          // the slots' current rays (the eye rays on iteration 0, kept for AOVs)
    CANOPY_REF(HitBuffer) hits;
    CANOPY_REF(RayBuffer) nextRays;      // where the next ray of each slot goes (0: no variant spawns rays)
    CANOPY_REF(PathStateBuffer) states;
    CANOPY_REF(PendingRayBuffer) pending;  // level k of slot i at k * slotCount + i (0 without transmission)
    CANOPY_REF(RayBuffer) shadowRays;    // slot i, entry l at i * shadows + l (the lights, then the sampled environment and emissive rays)
    CANOPY_REF(HitBuffer) shadowHits;    // the previous iteration's, folded in first when foldShadows
    CANOPY_REF(Vec3Buffer) shadowContribution;
    CANOPY_REF(CounterBuffer) counters;
    CANOPY_REF(UintBuffer) live;         // live[iteration]: slots that have a next ray
    CANOPY_REF(UintBuffer) slotLists;    // two lists of live slots (0: every slot is shaded, no list):
                                         // iteration k shades list (k-1)&1 (k > 0), appends to list k&1
    uint slotCount;
    uint iteration;
    uint maxDepth;                // --depth: a ray of depth k spawns rays only when k < maxDepth
    uint foldShadows;             // 0 on the first iteration (no shadow rays traced yet)
    float minWeight;              // rays (and shadow contributions) below this are never traced
    float ambient;                // fraction of the albedo that stands for indirect light
    float coneSpread;             // ray-cone spread angle per unit distance (texture level of detail)
    uint pad;
};

// uint32 words of live_dispatch's grids per iteration: 2 workgroup grids, 2 launch sizes.
CANOPY_CONST uint kLiveGridWords = 12u;

struct LiveDispatchArgs {         // live_dispatch: the next iteration's grids from its live count
    CANOPY_REF(UintBuffer) live;         // live[iteration]: the slots of iteration + 1
    CANOPY_REF(UintBuffer) grids;        // per iteration k (kLiveGridWords): the slots' grid, their shadow
                                         // rays' grid, then the same two as ray launch sizes (driver traversal)
    uint iteration;
    uint lightCount;
    uint localSize;
    uint launchWidth;                    // a launch's widest row (the device's limit)
};

struct AccumulateArgs {           // accumulate: one sample's slots, their last shadows folded in, added to the pixels' sums
    CANOPY_REF(PathStateBuffer) states;
    CANOPY_REF(HitBuffer) shadowHits;
    CANOPY_REF(Vec3Buffer) shadowContribution;
    CANOPY_REF(UintBuffer) pixelOfRay;   // raygen's table (0: ray i is pixel i); slots and shadows per ray
    CANOPY_REF(Vec3Buffer) sum;          // row-major: the radiance summed over the samples since the sum restarted; then slotCount compensations
    uint slotCount;
    uint lightCount;                     // shadow entries per slot (ShadeVariant::shadowsPerSlot)
    uint restart;                        // 1: this sample starts the sum (written, not added)
    uint shadows;                        // the shadow fold (surface.glsl's unblockedShadow): 0 plain, 1 transmittance, 2 opaque
};

struct ResolveArgs {              // resolve: the pixels' mean radiance, exposure, tone map, sRGB to RGBA8
    CANOPY_REF(Vec3Buffer) sum;          // accumulate's sums, row-major
    CANOPY_REF(UintBuffer) image;        // row-major pixels
    CANOPY_REF(CounterBuffer) counters;
    CANOPY_REF(Vec3Buffer) linear;       // with LINEAR_IMAGE: row-major radiance before exposure (0 without)
    uint pixelCount;
    float sampleScale;                   // 1 / the samples in the sum, computed on the host (as the CPU reference)
    float exposureScale;                 // 2^--exposure, computed on the host (exposureScale, as the CPU reference)
    uint pad;
};

#ifdef __cplusplus
static_assert(sizeof(FrameCounters) == 32, "FrameCounters layout");
static_assert(sizeof(SceneRefs) == 136, "SceneRefs layout");
static_assert(sizeof(PathState) == 48, "PathState layout");
static_assert(sizeof(PendingRay) == 48, "PendingRay layout");
static_assert(sizeof(RaygenArgs) == 128, "RaygenArgs layout");
static_assert(sizeof(TraverseArgs) == 112, "TraverseArgs layout");
static_assert(sizeof(ShadeArgs) == 128, "ShadeArgs layout");
static_assert(sizeof(LiveDispatchArgs) == 32, "LiveDispatchArgs layout");
static_assert(sizeof(AccumulateArgs) == 56, "AccumulateArgs layout");
static_assert(sizeof(ResolveArgs) == 48, "ResolveArgs layout");
} // namespace canopy::gpu
#endif
#endif
