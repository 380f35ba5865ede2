// Scene queries of the CPU reference: the double-precision oracle (Moller & Trumbore 1997 over a
// Karras 2012 LBVH, brute_force.cpp) with the flag checks of docs/shading.md "Alpha mask and
// single-sided triangles" applied to every candidate, in single precision as the GPU applies them.
#include "scene_query.h"
#include "scene/emissive_lights.h"

#include <algorithm>
#include <cmath>
#include "reference/hit_shading.h"
#include "reference/texture_sampling.h"

namespace canopy::reference {

CpuScene prepareCpuScene(const Scene& scene) {
    CpuScene s;
    s.scene = &scene;
    s.bvh = buildLbvh(scene.triangles, LbvhOptions{});
    s.emissive = emissiveLightTable(scene);
    return s;
}

glm::vec2 hitUv(const Scene& scene, uint32_t texCoord, uint32_t prim, float u, float v) {
    const std::vector<gpu::TriangleUvs>& set = texCoord == 1 ? scene.uv1 : scene.uv0;
    if (prim >= set.size()) return glm::vec2(0.0f);
    const gpu::TriangleUvs& t = set[prim];
    return t.a * (1.0f - u - v) + t.b * u + t.c * v;
}

glm::vec4 hitColor(const Scene& scene, uint32_t prim, float u, float v) {
    if (prim >= scene.colors.size()) return glm::vec4(1.0f);
    const gpu::TriangleColors& t = scene.colors[prim];
    return t.a * (1.0f - u - v) + t.b * u + t.c * v;
}

float maskAlpha(const Scene& scene, uint32_t prim, float u, float v) {
    const gpu::Material& m = scene.materials.at(scene.triangles[prim].material);
    float a = m.baseColor.a;
    if (m.baseColorTexture.texture >= 0)
        a *= sampleTexture(scene, m.baseColorTexture, hitUv(scene, m.baseColorTexture.texCoord, prim, u, v), 0.0f).a;
    return a * hitColor(scene, prim, u, v).a;
}

bool acceptsHit(const Scene& scene, uint32_t prim, glm::vec3 dir, float u, float v) {
    const gpu::Triangle& tri = scene.triangles[prim];
    if ((tri.flags & gpu::kTriangleCullBack) != 0 && glm::dot(glm::cross(tri.v1 - tri.v0, tri.v2 - tri.v0), dir) >= 0.0f)
        return false;
    if ((tri.flags & gpu::kTriangleAlphaMask) != 0 &&
        maskAlpha(scene, prim, u, v) < scene.materials.at(tri.material).alphaCutoff)
        return false;
    return true;
}

namespace {

// The filter for one ray: flagged triangles only (most have flags 0 and pass at once).
HitFilter filterFor(const Scene& scene, const gpu::Ray& ray) {
    return [&scene, dir = ray.dir](uint32_t prim, const RefHit& h) {
        return scene.triangles[prim].flags == 0 || acceptsHit(scene, prim, dir, float(h.u), float(h.v));
    };
}

} // namespace

gpu::Hit closestHitScene(const CpuScene& s, const gpu::Ray& ray) {
    const RefHit h = closestHitBvh(s.bvh, s.scene->triangles, ray, filterFor(*s.scene, ray));
    if (h.prim == gpu::kInvalid) return gpu::Hit{0.0f, gpu::kInvalid, 0.0f, 0.0f};
    return gpu::Hit{float(h.t), h.prim, float(h.u), float(h.v)};
}

glm::vec3 surfaceTransmittance(const Scene& scene, uint32_t prim, glm::vec3 dir, float u, float v) {
    const gpu::Triangle& tri = scene.triangles[prim];
    const gpu::Material& m = scene.materials.at(tri.material);
    glm::vec4 base = m.baseColor;
    float metallic = m.metallic;
    if (m.baseColorTexture.texture >= 0)
        base *= sampleTexture(scene, m.baseColorTexture, hitUv(scene, m.baseColorTexture.texCoord, prim, u, v), 0.0f);
    if (m.metallicRoughnessTexture.texture >= 0)
        metallic *= sampleTexture(scene, m.metallicRoughnessTexture, hitUv(scene, m.metallicRoughnessTexture.texCoord, prim, u, v), 0.0f).b;
    base *= hitColor(scene, prim, u, v);
    const float a = m.alphaMode == gpu::kAlphaBlend ? std::clamp(base.a, 0.0f, 1.0f) : 1.0f;
    glm::vec3 through(0.0f);
    const float t = m.transmission * (1.0f - metallic);
    if (t > 0.0f) {
        const float cosi = std::abs(glm::dot(glm::normalize(glm::cross(tri.v1 - tri.v0, tri.v2 - tri.v0)), glm::normalize(dir)));
        float cost = 0.0f;
        bool tir = false;
        through = t * (1.0f - dielectricFresnel(cosi, 1.0f / m.ior, cost, tir)) * glm::vec3(base);
    }
    return (1.0f - a) + a * through;
}

namespace {

constexpr float kOpacityScale = 2097151.0f; // 2^21 - 1, as surface.glsl

// surface.glsl's attenuateShadow: the product, its opacity rounded to 21 bits per channel.
glm::vec3 attenuated(glm::vec3 transmittance, glm::vec3 tau) {
    const glm::vec3 q = glm::floor((1.0f - glm::clamp(transmittance * tau, 0.0f, 1.0f)) * kOpacityScale + 0.5f);
    return 1.0f - q / kOpacityScale;
}

} // namespace

ShadowTrace traceShadow(const CpuScene& s, const gpu::Ray& ray) {
    const Scene& scene = *s.scene;
    ShadowTrace out;
    const HitFilter filter = [&](uint32_t prim, const RefHit& h) {
        const gpu::Triangle& tri = scene.triangles[prim];
        if (tri.flags == 0) return true;
        if (!acceptsHit(scene, prim, ray.dir, float(h.u), float(h.v))) return false;
        if ((tri.flags & gpu::kTriangleShadowTransmit) == 0) return true;
        const glm::vec3 tau = surfaceTransmittance(scene, prim, ray.dir, float(h.u), float(h.v));
        if (!(std::max(tau.r, std::max(tau.g, tau.b)) > 0.0f)) return true;
        out.transmittance = attenuated(out.transmittance, tau);
        out.crossed = true;
        return false;
    };
    out.blocked = anyHitBvh(s.bvh, scene.triangles, ray, filter);
    return out;
}

bool anyHitScene(const CpuScene& s, const gpu::Ray& ray) { return traceShadow(s, ray).blocked; }

} // namespace canopy::reference
