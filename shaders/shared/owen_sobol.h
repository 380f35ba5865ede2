// The sampled lights' numbers across a pixel's samples (docs/shading.md, "Sampled lights"), one
// definition for shaders/shade.comp and the CPU reference: Owen-scrambled Sobol points,
//   B. Burley 2020, "Practical Hash-based Owen Scrambling", JCGT 9(4),
// the first four dimensions of Sobol's sequence (I. M. Sobol 1967; the direction numbers of
// S. Joe and F. Y. Kuo 2008, "Constructing Sobol sequences with better two-dimensional
// projections": dimension 0 the van der Corput sequence, then the primitive polynomials x + 1,
// x^2 + x + 1 and x^3 + x + 1 with m = (1), (1, 3), (1, 3, 1)), the sample index shuffled and each
// dimension scrambled by nested uniform scrambling (the Laine-Karras hash on the reversed bits),
// seeded by a hash of the point's key. So the first 2^k samples of one key (a pixel's, for one ray
// index and stream) fall one into each of the 2^k equal intervals of every dimension, and dimensions
// 0 and 1 form a (0, k, 2)-net: a pixel's samples cover the hemisphere (or the light) evenly, where
// independent numbers clump, and the accumulated mean converges faster than 1 / sqrt(N). Each point
// alone is uniform in [0, 1)^4 (the scrambling is random per key), so every estimate stays unbiased.
// Integer arithmetic only (32-bit wrapping), the same bits on every device and the CPU.
#ifndef CANOPY_OWEN_SOBOL_H
#define CANOPY_OWEN_SOBOL_H
#include "gpu_layout.h"

#ifdef __cplusplus
namespace canopy::gpu {
#define CANOPY_FN inline
#else
#define CANOPY_FN
#endif

/// The 32 bits of x in reverse order (GLSL's bitfieldReverse, written out for the CPU).
CANOPY_FN uint reverseBits32(uint x) {
    x = ((x >> 1u) & 0x55555555u) | ((x & 0x55555555u) << 1u);
    x = ((x >> 2u) & 0x33333333u) | ((x & 0x33333333u) << 2u);
    x = ((x >> 4u) & 0x0F0F0F0Fu) | ((x & 0x0F0F0F0Fu) << 4u);
    x = ((x >> 8u) & 0x00FF00FFu) | ((x & 0x00FF00FFu) << 8u);
    return (x >> 16u) | (x << 16u);
}

/// Nested uniform scrambling of the 32-bit fraction x (Burley 2020, Listing 3: the Laine-Karras
/// hash with his constants on the reversed bits, so each bit flips by a hash of the bits above it).
CANOPY_FN uint owenScramble(uint x, uint seed) {
    x = reverseBits32(x);
    x += seed;
    x ^= x * 0x6c50b47cu;
    x ^= x * 0xb82f1e52u;
    x ^= x * 0xc7afe638u;
    x ^= x * 0x8d22f6e6u;
    return reverseBits32(x);
}

/// Sobol point `index` in its first four dimensions, as 32-bit fractions. The direction numbers
/// v_i (the bit of index i toggles v_i) follow the polynomials' recurrences as the bits go by.
CANOPY_FN uvec4 sobol4(uint index) {
    uvec4 x = uvec4(0u);
    uint v0 = 0x80000000u, v1 = 0x80000000u;
    uint v2a = 0u, v2b = 0u;           // dimension 2: v_{i-1}, v_{i-2}
    uint v3a = 0u, v3b = 0u, v3c = 0u; // dimension 3: v_{i-1}, v_{i-2}, v_{i-3}
    for (uint i = 0u; i < 32u; ++i) {
        uint v2 = i == 0u ? 0x80000000u : (i == 1u ? 0xC0000000u : (v2a ^ v2b ^ (v2b >> 2u)));
        uint v3 = i == 0u ? 0x80000000u : (i == 1u ? 0xC0000000u : (i == 2u ? 0x20000000u : (v3b ^ v3c ^ (v3c >> 3u))));
        if (((index >> i) & 1u) != 0u) x ^= uvec4(v0, v1, v2, v3);
        v0 >>= 1u;
        v1 ^= v1 >> 1u;
        v2b = v2a;
        v2a = v2;
        v3c = v3b;
        v3b = v3a;
        v3a = v3;
    }
    return x;
}

/// Sobol point `index` in its first two dimensions alone (sobol4's x and y): the van der Corput
/// sequence is the reversed bits; x + 1's direction numbers run only over the index's set bits.
CANOPY_FN uvec2 sobol2(uint index) {
    uint y = 0u, v = 0x80000000u;
    for (uint rest = index; rest != 0u; rest >>= 1u) {
        if ((rest & 1u) != 0u) y ^= v;
        v ^= v >> 1u;
    }
    return uvec2(reverseBits32(index), y);
}

/// Point `index` of the shuffled, scrambled sequence of the key whose seeds are `shuffle` (the
/// index's) and `seeds` (one per dimension), as 32-bit fractions (Burley 2020, Listing 5).
CANOPY_FN uvec4 owenSobol4(uint index, uint shuffle, uvec4 seeds) {
    uvec4 x = sobol4(owenScramble(index, shuffle));
    return uvec4(owenScramble(x.x, seeds.x), owenScramble(x.y, seeds.y), owenScramble(x.z, seeds.z),
                 owenScramble(x.w, seeds.w));
}

#undef CANOPY_FN
#ifdef __cplusplus
} // namespace canopy::gpu
#endif
#endif
