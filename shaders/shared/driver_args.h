// Push constants of the driver's ray tracing pipeline (--traversal driver, shaders/driver_*.r*),
// shared by C++ and GLSL: the same rays in and hit records out as traverse_stack's.
#ifndef CANOPY_DRIVER_ARGS_H
#define CANOPY_DRIVER_ARGS_H
#include "pass_args.h"

#ifdef __cplusplus
namespace canopy::gpu {
#endif

struct DriverTraceArgs {
    CANOPY_REF(RayBuffer) rays;
    CANOPY_REF(HitBuffer) hits;
    CANOPY_REF(TriangleBuffer) triangles; // the any-hit stage's alpha test and culling read them
    CANOPY_REF(SceneRefsBuffer) scene;
    CANOPY_REF(UintBuffer) rayIds;        // the ray stack's live slots (0: ray i is entry i)
    CANOPY_REF(UintBuffer) liveCount;     // with rayIds: the list's length, on the GPU (0: rayCount)
    uint rayCount;                        // without rayIds; with them, the most rays the list holds
    uint raysPerId;                       // rays per list entry: 1, or a slot's shadow rays (one per light)
    uint anyHit;                          // shadow rays: the first hit found ends the ray
    uint cullBack;                        // every triangle single-sided, none masked: culled by ray flag
};

#ifdef __cplusplus
static_assert(sizeof(DriverTraceArgs) == 64, "DriverTraceArgs layout");
} // namespace canopy::gpu
#endif
#endif
