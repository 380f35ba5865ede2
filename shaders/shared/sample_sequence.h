// The sub-pixel positions of a pixel's samples (docs/shading.md, "Samples per pixel"), one
// definition for raygen.comp and the CPU reference. Sample s sits at offset Sobol(s) XOR 1/2 inside
// the pixel: the first two dimensions of Sobol's sequence (owen_sobol.h's sobol2: the van der
// Corput sequence and that of x + 1), a (0, 2)-sequence, so that the first 2^k samples are a
// (0, k, 2)-net (every dyadic box of area 2^-k of the pixel holds one); the XOR of the top bit (a
// shift by 1/2 that keeps every dyadic box a dyadic box) puts sample 0 at the pixel centre, so one
// sample per pixel is the image without jitter. The same offsets in every pixel. Integer arithmetic
// on 32-bit fractions, so that every sample index gives the same offset on every device and on the
// CPU, bit for bit; the top 24 bits become the float exactly.
#ifndef CANOPY_SAMPLE_SEQUENCE_H
#define CANOPY_SAMPLE_SEQUENCE_H
#include "gpu_layout.h"
#include "owen_sobol.h"

#ifdef __cplusplus
namespace canopy::gpu {
#define CANOPY_FN inline
#else
#define CANOPY_FN
#endif

/// Sample s's offset inside its pixel, each component in [0, 1) (0.5, 0.5 for s = 0).
CANOPY_FN vec2 samplePixelOffset(uint s) {
    uvec2 x = sobol2(s);
    return vec2(float((x.x ^ 0x80000000u) >> 8u), float((x.y ^ 0x80000000u) >> 8u)) * 5.9604645e-8f; // 2^-24
}

#undef CANOPY_FN
#ifdef __cplusplus
static_assert(5.9604645e-8f == 1.0f / 16777216.0f, "the literal is 2^-24 exactly");
} // namespace canopy::gpu
#endif
#endif
