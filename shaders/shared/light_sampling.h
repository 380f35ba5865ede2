// The sampled lights' arithmetic (docs/shading.md, "Sampled lights"), one definition for
// shaders/shade.comp and the CPU reference: their random numbers, the environment's
// equirectangular mapping, the cosine-weighted hemisphere and the uniform point on a triangle.
// Random numbers: Owen-scrambled Sobol points (owen_sobol.h, Burley 2020) indexed by the sample,
// seeded by Jarzynski & Olano 2020, "Hash Functions for GPU Rendering" (JCGT 9(3)), pcg4d, of
// (pixel, the slot's ray index, stream); each 32-bit word becomes a float in [0, 1) from its top
// 24 bits, exactly, so every device and the CPU draw the same numbers.
// Uniform triangle point: Shirley & Chiu / Arvo (PBRT v3, 13.6.5); basis about a normal: Duff et
// al. 2017, "Building an Orthonormal Basis, Revisited" (JCGT 6(1)).
#ifndef CANOPY_LIGHT_SAMPLING_H
#define CANOPY_LIGHT_SAMPLING_H
#include "gpu_layout.h"
#include "owen_sobol.h"

#ifdef __cplusplus
#include <cmath>
namespace canopy::gpu {
#define CANOPY_FN inline
using glm::abs;
using glm::acos;
using glm::atan;
using glm::clamp;
using glm::cross;
using glm::dot;
using glm::max;
using glm::min;
using glm::sqrt;
#else
#define CANOPY_FN
#endif

CANOPY_CONST float kSamplingPi = 3.14159265358979f;
CANOPY_CONST uint kStreamEnvironment = 0u;  // the environment ray's numbers
CANOPY_CONST uint kStreamEmissive = 1u;     // the emissive-triangle ray's numbers
CANOPY_CONST float kLightRayEnd = 0.999f;   // an emissive triangle's shadow ray ends at this fraction of the way

/// pcg4d (Jarzynski & Olano 2020): four well-mixed words from four.
CANOPY_FN uvec4 pcg4d(uvec4 v) {
    v = v * 1664525u + uvec4(1013904223u);
    v.x += v.y * v.w;
    v.y += v.z * v.x;
    v.z += v.x * v.y;
    v.w += v.y * v.z;
    v.x ^= v.x >> 16u;
    v.y ^= v.y >> 16u;
    v.z ^= v.z >> 16u;
    v.w ^= v.w >> 16u;
    v.x += v.y * v.w;
    v.y += v.z * v.x;
    v.z += v.x * v.y;
    v.w += v.y * v.z;
    return v;
}

/// Four numbers in [0, 1) of pixel (row-major index), sample s, the slot's ray `ray` (0 the eye
/// ray, then one per iteration of the ray stack) and a stream (kStream*): point s of the
/// Owen-scrambled Sobol sequence (owen_sobol.h) whose shuffle and scrambles are pcg4d hashes of
/// (pixel, ray, stream), so that a pixel's samples of one ray and stream are stratified.
CANOPY_FN vec4 lightRandoms(uint pixel, uint s, uint ray, uint stream) {
    uvec4 seeds = pcg4d(uvec4(pixel, ray, stream, 0u));
    uint shuffle = pcg4d(uvec4(pixel, ray, stream, 1u)).x;
    uvec4 h = owenSobol4(s, shuffle, seeds);
    return vec4(float(h.x >> 8u), float(h.y >> 8u), float(h.z >> 8u), float(h.w >> 8u)) * 5.9604645e-8f; // 2^-24
}

/// (cos, sin) of the angle 2 pi x, x in [0, 1], by polynomials of the same float operations on
/// every device (the shaders' sin and cos may be approximations: Vulkan allows an absolute error of
/// 2^-11, which moves sampled directions off the CPU's): the quadrant, then Taylor series of
/// a in [0, pi/2) to a^11 and a^12 (error under 4e-8).
CANOPY_FN vec2 cosSinTurn(float x) {
    float q = min(float(int(x * 4.0f)), 3.0f);
    float a = (x * 4.0f - q) * (0.5f * kSamplingPi);
    float a2 = a * a;
    float sn = a * (1.0f + a2 * (-1.0f / 6.0f + a2 * (1.0f / 120.0f + a2 * (-1.0f / 5040.0f + a2 * (1.0f / 362880.0f + a2 * (-1.0f / 39916800.0f))))));
    float cs = 1.0f + a2 * (-0.5f + a2 * (1.0f / 24.0f + a2 * (-1.0f / 720.0f + a2 * (1.0f / 40320.0f + a2 * (-1.0f / 3628800.0f + a2 * (1.0f / 479001600.0f))))));
    if (q == 1.0f) return vec2(-sn, cs);
    if (q == 2.0f) return vec2(-cs, -sn);
    if (q == 3.0f) return vec2(sn, -cs);
    return vec2(cs, sn);
}

/// The equirectangular image's (u, v) of direction d (unit): u = 0.5 + atan(d.x, -d.z) / 2pi
/// (u = 0.5 looks down -Z, u = 0.75 down +X), v = acos(d.y) / pi (row 0 is +Y).
CANOPY_FN vec2 equirectUv(vec3 d) {
    float u = 0.5f + atan(d.x, -d.z) * (0.5f / kSamplingPi);
    float v = acos(clamp(d.y, -1.0f, 1.0f)) * (1.0f / kSamplingPi);
    return vec2(u, v);
}

/// The direction of image point (u, v) and sin(theta) in w (the inverse of equirectUv).
CANOPY_FN vec4 equirectDirection(vec2 uv) {
    float turn = uv.x - 0.5f; // phi = 2 pi turn; cosSinTurn wants [0, 1)
    vec2 phi = cosSinTurn(turn < 0.0f ? turn + 1.0f : turn);
    vec2 theta = cosSinTurn(uv.y * 0.5f); // theta = pi v
    return vec4(theta.y * phi.y, theta.x, -theta.y * phi.x, theta.y);
}

/// A direction about the unit normal n, cosine weighted (pdf cos / pi), from r in [0, 1)^2.
CANOPY_FN vec3 cosineHemisphere(vec2 r, vec3 n) {
    float sgn = n.z >= 0.0f ? 1.0f : -1.0f;
    float a = -1.0f / (sgn + n.z);
    float b = n.x * n.y * a;
    vec3 t = vec3(1.0f + sgn * n.x * n.x * a, sgn * b, -sgn * n.x);
    vec3 bt = vec3(b, sgn + n.y * n.y * a, -n.y);
    float radius = sqrt(r.y);
    vec2 phi = cosSinTurn(r.x);
    float z = sqrt(max(0.0f, 1.0f - r.y));
    return t * (radius * phi.x) + bt * (radius * phi.y) + n * z;
}

/// Barycentrics (u, v) of v1 and v2 of a point uniform on a triangle, from r in [0, 1)^2.
CANOPY_FN vec2 uniformTriangleUv(vec2 r) {
    float su = sqrt(r.x);
    return vec2(su * (1.0f - r.y), su * r.y);
}

#undef CANOPY_FN
#ifdef __cplusplus
} // namespace canopy::gpu
#endif
#endif
