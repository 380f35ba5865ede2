#version 460
// resolve: each pixel's mean radiance (accumulate's sum times 1 / its samples), then exposure, the
// tone mapping operator and the encode to 8-bit sRGB (RGBA8 packed, alpha 255). One thread per
// pixel, row-major. The operators are those of engine/image/tonemap.cpp (the CPU reference), in the
// same order of operations: Khronos PBR Neutral from its specification (KhronosGroup/ToneMapping,
// PBR_Neutral/README.md, 2024) and ACES as Narkowicz's fit of the RRT + sRGB ODT (K. Narkowicz
// 2016, "ACES Filmic Tone Mapping Curve"). One variant per operator: clamp runs no operator code.
#extension GL_GOOGLE_include_directive : require
#include "shared/compute.glsl"

layout(constant_id = 1) const uint TONEMAP = 2;      // enum class ToneMap: 0 clamp, 1 aces, 2 khr-neutral
layout(constant_id = 2) const uint LINEAR_IMAGE = 0; // also write the radiance before exposure (render -o X.hdr)

layout(push_constant, scalar) uniform Push { ResolveArgs args; };

float encodeSrgb(float c) {
    c = clamp(c, 0.0, 1.0);
    return c <= 0.0031308 ? 12.92 * c : 1.055 * pow(c, 1.0 / 2.4) - 0.055;
}

vec3 khrPbrNeutral(vec3 c) {
    const float f90 = 0.04;                   // Fresnel at normal incidence of IOR 1.5
    const float startCompression = 0.8 - f90; // Ks
    const float desaturation = 0.15;          // Kd
    float x = min(c.r, min(c.g, c.b));
    float offset = x < 2.0 * f90 ? x - 6.25 * x * x : f90; // 6.25 = 1 / (4 F90)
    c -= offset;
    float peak = max(c.r, max(c.g, c.b));
    if (peak < startCompression) return c;
    const float d = 1.0 - startCompression;
    float newPeak = 1.0 - d * d / (peak + d - startCompression);
    c *= newPeak / peak;
    float g = 1.0 - 1.0 / (desaturation * (peak - newPeak) + 1.0); // the complement of the spec's g
    return c + (vec3(newPeak) - c) * g;
}

vec3 acesNarkowicz(vec3 c) {
    const float a = 2.51, b = 0.03, cc = 2.43, d = 0.59, e = 0.14;
    return clamp((c * (a * c + b)) / (c * (cc * c + d) + e), 0.0, 1.0);
}

void main() {
    uint pixel = threadIndex();
    if (pixel >= args.pixelCount) return;
    vec3 color = args.sum.v[pixel] * args.sampleScale; // one sample: times 1, exactly the sum
    bool nan = any(isnan(color));
    if (nan) { // never expected: shown magenta (in the linear image too, never tone mapped) and counted (tests want none)
        color = vec3(1.0, 0.0, 1.0);
        atomicAdd(args.counters.c.nanPixels, 1u);
    }
    if (LINEAR_IMAGE != 0u) args.linear.v[pixel] = color;
    if (!nan) {
        color *= args.exposureScale;
        if (TONEMAP == 1u) color = acesNarkowicz(color);
        else if (TONEMAP == 2u) color = khrPbrNeutral(color);
    }
    uvec3 q = uvec3(vec3(encodeSrgb(color.r), encodeSrgb(color.g), encodeSrgb(color.b)) * 255.0 + 0.5);
    args.image.v[pixel] = q.r | (q.g << 8) | (q.b << 16) | (255u << 24);
}
