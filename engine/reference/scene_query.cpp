// Scene queries of the CPU reference: the double-precision oracle (Moller & Trumbore 1997 over a
// Karras 2012 LBVH, brute_force.cpp) with the flag checks of docs/shading.md "Alpha mask and
// single-sided triangles" applied to every candidate, in single precision as the GPU applies them.
#include "scene_query.h"
#include "scene/emissive_lights.h"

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

bool anyHitScene(const CpuScene& s, const gpu::Ray& ray) {
    return anyHitBvh(s.bvh, s.scene->triangles, ray, filterFor(*s.scene, ray));
}

} // namespace canopy::reference
