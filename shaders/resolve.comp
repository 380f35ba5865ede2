#version 460
// resolve: ambient + every unoccluded light contribution, a sky gradient where the eye ray
// missed, then clamp and encode to 8-bit sRGB (RGBA8 packed, alpha 255).
#extension GL_GOOGLE_include_directive : require
#include "shared/compute.glsl"
#include "shared/intersect.glsl"

layout(push_constant, scalar) uniform Push { ResolveArgs args; };

vec3 sky(vec3 dir) {
    float up = clamp(dir.y * 0.5 + 0.5, 0.0, 1.0);
    return mix(vec3(0.28, 0.30, 0.34), vec3(0.52, 0.62, 0.78), up);
}

float encodeSrgb(float c) {
    c = clamp(c, 0.0, 1.0);
    return c <= 0.0031308 ? 12.92 * c : 1.055 * pow(c, 1.0 / 2.4) - 0.055;
}

void main() {
    uint pixel = threadIndex();
    if (pixel >= args.pixelCount) return;
    Hit hit = args.hits.v[pixel];
    vec3 color;
    if (hit.prim == kInvalid) {
        color = sky(args.rays.v[pixel].dir);
    } else {
        Triangle tri = args.triangles.v[hit.prim];
        vec3 albedo = args.materials.v[tri.material].baseColor.rgb;
        color = albedo * args.ambient;
        for (uint l = 0; l < args.lightCount; ++l) {
            uint s = pixel * args.lightCount + l;
            if (args.shadowHits.v[s].prim == kInvalid) color += args.shadowContribution.v[s];
        }
    }
    uvec3 q = uvec3(vec3(encodeSrgb(color.r), encodeSrgb(color.g), encodeSrgb(color.b)) * 255.0 + 0.5);
    args.image.v[pixel] = q.r | (q.g << 8) | (q.b << 16) | (255u << 24);
}
