#version 460
// resolve: ambient + every unoccluded light contribution, a sky gradient where the eye ray
// missed, then clamp and encode to 8-bit sRGB (RGBA8 packed, alpha 255). One thread per eye
// ray; the colour goes to the ray's pixel (pixelOfRay[ray] in Z-order, else the ray's index).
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
    uint ray = threadIndex();
    if (ray >= args.pixelCount) return;
    Hit hit = args.hits.v[ray];
    vec3 color;
    if (hit.prim == kInvalid) {
        color = sky(args.rays.v[ray].dir);
    } else {
        Triangle tri = args.triangles.v[hit.prim];
        vec3 albedo = args.materials.v[tri.material].baseColor.rgb;
        color = albedo * args.ambient;
        for (uint l = 0; l < args.lightCount; ++l) {
            uint s = ray * args.lightCount + l;
            if (args.shadowHits.v[s].prim == kInvalid) color += args.shadowContribution.v[s];
        }
    }
    uvec3 q = uvec3(vec3(encodeSrgb(color.r), encodeSrgb(color.g), encodeSrgb(color.b)) * 255.0 + 0.5);
    uint pixel = uint64_t(args.pixelOfRay) != 0ul ? args.pixelOfRay.v[ray] : ray;
    args.image.v[pixel] = q.r | (q.g << 8) | (q.b << 16) | (255u << 24);
}
