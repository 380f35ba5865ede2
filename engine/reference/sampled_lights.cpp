// The sampled lights of docs/shading.md on the CPU: the same arithmetic as the shaders (the shared
// shaders/shared/light_sampling.h for the random numbers and mappings), in float.
#include "sampled_lights.h"

#include <algorithm>
#include <cmath>

#include "reference/texture_sampling.h"
#include "shaders/shared/light_sampling.h"

namespace canopy::reference {
namespace {

glm::vec3 mapTexel(const EnvironmentMap& m, uint32_t x, uint32_t y) { return m.radiance[size_t(y) * m.width + x]; }

// The first of n CDF entries above x (the last is 1).
uint32_t searchCdf(const float* cdf, uint32_t n, float x) {
    uint32_t lo = 0, hi = n - 1;
    while (lo < hi) {
        const uint32_t mid = (lo + hi) >> 1;
        if (cdf[mid] > x) hi = mid;
        else lo = mid + 1;
    }
    return lo;
}

} // namespace

glm::vec3 environmentRadiance(const Scene& scene, glm::vec3 dir) {
    const EnvironmentMap& m = scene.environment;
    switch (m.kind) {
    case EnvironmentKind::None: return glm::vec3(0.0f);
    case EnvironmentKind::Sky: return skyColor(dir);
    case EnvironmentKind::Map: break;
    }
    const glm::vec2 uv = gpu::equirectUv(dir);
    const uint32_t x = std::min(uint32_t(std::max(uv.x * float(m.width), 0.0f)), m.width - 1);
    const uint32_t y = std::min(uint32_t(std::max(uv.y * float(m.height), 0.0f)), m.height - 1);
    return mapTexel(m, x, y);
}

SampledShadow environmentShadow(const Scene& scene, const HitShading& h, glm::vec3 weight, SampleKey key) {
    SampledShadow s;
    const EnvironmentMap& m = scene.environment;
    if (m.kind == EnvironmentKind::None) return s;
    const glm::vec4 r = gpu::lightRandoms(key.pixel, key.sample, key.ray, gpu::kStreamEnvironment);
    glm::vec3 dir, f;
    if (m.kind == EnvironmentKind::Sky) {
        dir = gpu::cosineHemisphere(glm::vec2(r.x, r.y), h.ns);
        f = skyColor(dir);
        s.facing = glm::dot(h.ns, dir) > 0.0f && glm::dot(h.ng, dir) > 0.0f;
    } else {
        const uint32_t w = m.width, hgt = m.height;
        const uint32_t row = searchCdf(m.rowCdf.data(), hgt, r.x);
        const uint32_t col = searchCdf(&m.texelCdf[size_t(row) * w], w, r.y);
        const float pRow = m.rowCdf[row] - (row > 0 ? m.rowCdf[row - 1] : 0.0f);
        const float* rowCdf = &m.texelCdf[size_t(row) * w];
        const float pCol = rowCdf[col] - (col > 0 ? rowCdf[col - 1] : 0.0f);
        const glm::vec4 ds = gpu::equirectDirection(glm::vec2((float(col) + r.z) / float(w), (float(row) + r.w) / float(hgt)));
        dir = glm::vec3(ds);
        const float pdf = pRow * pCol * float(w) * float(hgt) / (2.0f * gpu::kSamplingPi * gpu::kSamplingPi * ds.w);
        const float cosl = glm::dot(h.ns, dir);
        s.facing = cosl > 0.0f && glm::dot(h.ng, dir) > 0.0f && ds.w > 0.0f && pdf > 0.0f;
        f = s.facing ? mapTexel(m, col, row) * (cosl / (gpu::kSamplingPi * pdf)) : glm::vec3(0.0f);
    }
    if (s.facing) s.contribution = weight * h.kd * h.occlusion * f;
    s.ray = gpu::Ray{h.originAbove, 0.0f, dir, kBigDistance};
    return s;
}

SampledShadow emissiveShadow(const CpuScene& cpuScene, const HitShading& h, glm::vec3 weight, SampleKey key) {
    SampledShadow s;
    if (cpuScene.emissive.empty()) return s;
    const Scene& scene = *cpuScene.scene;
    const glm::vec4 r = gpu::lightRandoms(key.pixel, key.sample, key.ray, gpu::kStreamEmissive);
    uint32_t lo = 0, hi = uint32_t(cpuScene.emissive.size()) - 1;
    while (lo < hi) {
        const uint32_t mid = (lo + hi) >> 1;
        if (cpuScene.emissive[mid].cdf > r.z) hi = mid;
        else lo = mid + 1;
    }
    const gpu::EmissiveTriangle& e = cpuScene.emissive[lo];
    const gpu::Triangle& lt = scene.triangles[e.prim];
    const glm::vec2 b = gpu::uniformTriangleUv(glm::vec2(r.x, r.y));
    const glm::vec3 q = lt.v0 * (1.0f - b.x - b.y) + lt.v1 * b.x + lt.v2 * b.y;
    const glm::vec3 c = glm::cross(lt.v1 - lt.v0, lt.v2 - lt.v0);
    const float len = glm::length(c);
    const glm::vec3 nl = c / len;
    const glm::vec3 w = q - h.p;
    const float d2 = glm::dot(w, w);
    const glm::vec3 l = w / std::sqrt(d2);
    const float cosS = glm::dot(h.ns, l);
    float cosL = -glm::dot(nl, l);
    if ((lt.flags & gpu::kTriangleCullBack) == 0) cosL = std::abs(cosL);
    if (!(cosS > 0.0f) || !(glm::dot(h.ng, l) > 0.0f) || !(cosL > 0.0f) || !(len > 0.0f) || !(d2 > 0.0f)) return s;
    const gpu::Material& m = scene.materials.at(lt.material);
    glm::vec3 le = m.emissive;
    if (m.emissiveTexture.texture >= 0)
        le *= glm::vec3(sampleTexture(scene, m.emissiveTexture, hitUv(scene, m.emissiveTexture.texCoord, e.prim, b.x, b.y), 0.0f));
    const glm::vec3 toQ = q - h.originAbove;
    const float tq = glm::length(toQ);
    s.facing = true;
    s.ray = gpu::Ray{h.originAbove, 0.0f, toQ / tq, tq * gpu::kLightRayEnd};
    const glm::vec3 f = le * (cosS * cosL * (0.5f * len) / (gpu::kSamplingPi * d2 * e.probability));
    s.contribution = weight * h.kd * f;
    return s;
}

} // namespace canopy::reference
