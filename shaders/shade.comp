#version 460
// shade: for every primary hit and every light, the unshadowed Lambert contribution
// (albedo / pi * E * cos) and the shadow ray that decides whether it counts. KHR_lights_punctual
// falloff: inverse square with the range window, spot cones smoothed between inner and outer.
#extension GL_GOOGLE_include_directive : require
#include "shared/compute.glsl"
#include "shared/intersect.glsl"
#include "shared/offset.glsl"

layout(push_constant, scalar) uniform Push { ShadeArgs args; };

const float kPi = 3.14159265358979;

void main() {
    uint index = threadIndex();
    if (index >= args.pixelCount * args.lightCount) return;
    uint pixel = index / args.lightCount, lightIndex = index % args.lightCount;
    Hit hit = args.hits.v[pixel];
    Ray inactive = Ray(vec3(0.0), 0.0, vec3(0.0, 0.0, 1.0), -1.0);
    if (hit.prim == kInvalid) {
        args.shadowRays.v[index] = inactive;
        args.shadowContribution.v[index] = vec3(0.0);
        return;
    }
    Ray ray = args.rays.v[pixel];
    Triangle tri = args.triangles.v[hit.prim];
    vec3 p = tri.v0 * (1.0 - hit.u - hit.v) + tri.v1 * hit.u + tri.v2 * hit.v;
    vec3 n = normalize(cross(tri.v1 - tri.v0, tri.v2 - tri.v0));
    if (dot(n, ray.dir) > 0.0) n = -n;
    vec3 albedo = args.materials.v[tri.material].baseColor.rgb;

    Light light = args.lights.v[lightIndex];
    vec3 toLight;
    float dist;
    vec3 irradiance = light.color * light.intensity;
    if (light.type == kLightDirectional) {
        toLight = -normalize(light.direction);
        dist = kBig;
    } else {
        vec3 d = light.position - p;
        float d2 = max(dot(d, d), 1e-30);
        dist = sqrt(d2);
        toLight = d / dist;
        float window = 1.0;
        if (light.range > 0.0) {
            float r = dist / light.range;
            window = clamp(1.0 - r * r * r * r, 0.0, 1.0);
        }
        irradiance *= window / d2;
        if (light.type == kLightSpot) {
            float cd = dot(normalize(light.direction), -toLight);
            float s = clamp((cd - light.outerCos) / max(light.innerCos - light.outerCos, 1e-4), 0.0, 1.0);
            irradiance *= s * s;
        }
    }
    float cosine = dot(n, toLight);
    vec3 contribution = albedo / kPi * irradiance * cosine;
    if (cosine <= 0.0 || max(contribution.r, max(contribution.g, contribution.b)) <= 0.0) {
        args.shadowRays.v[index] = inactive;
        args.shadowContribution.v[index] = vec3(0.0);
        return;
    }
    args.shadowRays.v[index] = Ray(offsetRayOrigin(p, n), 0.0, toLight, dist);
    args.shadowContribution.v[index] = contribution;
    atomicAdd(args.counters.c.shadowRays, 1u);
}
