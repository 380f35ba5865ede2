#version 460
// resolve: the last iteration's unblocked shadow rays folded into each slot's sum, then clamp and
// encode to 8-bit sRGB (RGBA8 packed, alpha 255). One thread per ray slot; the colour goes to
// the slot's pixel (pixelOfRay[slot] in Z-order, else the slot's index).
#extension GL_GOOGLE_include_directive : require
#include "shared/compute.glsl"

layout(push_constant, scalar) uniform Push { ResolveArgs args; };

float encodeSrgb(float c) {
    c = clamp(c, 0.0, 1.0);
    return c <= 0.0031308 ? 12.92 * c : 1.055 * pow(c, 1.0 / 2.4) - 0.055;
}

void main() {
    uint slot = threadIndex();
    if (slot >= args.slotCount) return;
    vec3 color = args.states.v[slot].radiance;
    for (uint l = 0u; l < args.lightCount; ++l) {
        uint s = slot * args.lightCount + l;
        if (args.shadowHits.v[s].prim == kInvalid) color += args.shadowContribution.v[s];
    }
    if (any(isnan(color))) { // never expected: shown magenta and counted (tests want none)
        color = vec3(1.0, 0.0, 1.0);
        atomicAdd(args.counters.c.nanPixels, 1u);
    }
    uvec3 q = uvec3(vec3(encodeSrgb(color.r), encodeSrgb(color.g), encodeSrgb(color.b)) * 255.0 + 0.5);
    uint pixel = uint64_t(args.pixelOfRay) != 0ul ? args.pixelOfRay.v[slot] : slot;
    args.image.v[pixel] = q.r | (q.g << 8) | (q.b << 16) | (255u << 24);
}
