// The sub-pixel positions of a pixel's samples (docs/shading.md, "Samples per pixel"), one
// definition for raygen.comp and the CPU reference. Sample s sits at offset R2(s) inside the pixel:
// Roberts' R2 sequence (M. Roberts 2018, "The Unreasonable Effectiveness of Quasirandom
// Sequences"), the additive recurrence fract(0.5 + s * (1/g, 1/g^2)) with g the plastic number
// (g^3 = g + 1), its best-known low-discrepancy 2D sequence. Seeded with 0.5, sample 0 is the pixel
// centre, so one sample per pixel is the image without jitter. The recurrence runs in 32-bit fixed
// point (wrapping uint arithmetic is fract), so that every sample index gives the same offset on
// every device and on the CPU, bit for bit; the top 24 bits become the float exactly.
#ifndef CANOPY_SAMPLE_SEQUENCE_H
#define CANOPY_SAMPLE_SEQUENCE_H
#include "gpu_layout.h"

#ifdef __cplusplus
namespace canopy::gpu {
#define CANOPY_FN inline
#else
#define CANOPY_FN
#endif

CANOPY_CONST uint kR2Alpha1 = 0xC13FA9A9u; // 2^32 / g   = 2^32 * 0.75487766624669276
CANOPY_CONST uint kR2Alpha2 = 0x91E10DA6u; // 2^32 / g^2 = 2^32 * 0.56984029099805327
CANOPY_CONST uint kR2Seed = 0x80000000u;   // 0.5: sample 0 at the pixel centre

/// Sample s's offset inside its pixel, each component in [0, 1) (0.5, 0.5 for s = 0).
CANOPY_FN vec2 samplePixelOffset(uint s) {
    uint x = kR2Seed + s * kR2Alpha1;
    uint y = kR2Seed + s * kR2Alpha2;
    return vec2(float(x >> 8u), float(y >> 8u)) * 5.9604645e-8f; // 2^-24
}

#undef CANOPY_FN
#ifdef __cplusplus
static_assert(5.9604645e-8f == 1.0f / 16777216.0f, "the literal is 2^-24 exactly");
} // namespace canopy::gpu
#endif
#endif
