// Push constants of the morton passes (shared by C++ and GLSL).
#ifndef CANOPY_MORTON_ARGS_H
#define CANOPY_MORTON_ARGS_H
#include "gpu_layout.h"

#ifdef __cplusplus
namespace canopy::gpu {
#endif

// Centroid bounds as order-preserving uints (so atomicMin/atomicMax reduce floats exactly):
// min x, y, z then max x, y, z. Reset to {~0, ~0, ~0, 0, 0, 0} before morton_bounds.
struct MortonBoundsArgs {
    CANOPY_REF(TriangleBuffer) triangles;
    CANOPY_REF(UintBuffer) bounds;
    uint count;
    uint pad;
};

struct MortonArgs {
    CANOPY_REF(TriangleBuffer) triangles;
    CANOPY_REF(UintBuffer) bounds;
    CANOPY_REF(Uint64Buffer) codes;   // out: one code per triangle (uint32 where narrowCodes)
    CANOPY_REF(UintBuffer) prims;     // out: 0..count-1 (the sort's values)
    uint count;
    uint mortonBits;                  // 30 or 63
    uint narrowCodes;                 // 1: codes are uint32 (mortonBits <= 32, the radix sort's narrow keys)
    uint pad;
};

#ifdef __cplusplus
static_assert(sizeof(MortonBoundsArgs) == 24, "MortonBoundsArgs layout");
static_assert(sizeof(MortonArgs) == 48, "MortonArgs layout");
} // namespace canopy::gpu
#endif
#endif
