#include "emissive_lights.h"

#include <cmath>

#include "reference/texture_sampling.h"

namespace canopy {
namespace {

// The mean colour of a texture: its last mip level's one texel (levels are averaged in linear space).
glm::vec3 textureMean(const Scene& scene, const gpu::TextureRef& ref) {
    if (ref.texture < 0 || size_t(ref.texture) >= scene.textures.size()) return glm::vec3(1.0f);
    const gpu::Texture& t = scene.textures[size_t(ref.texture)];
    return glm::vec3(reference::fetchTexel(scene, t, t.levels - 1, 0, 0));
}

} // namespace

std::vector<gpu::EmissiveTriangle> emissiveLightTable(const Scene& scene) { return emissiveLightTable(scene, scene.triangles); }

std::vector<gpu::EmissiveTriangle> emissiveLightTable(const Scene& scene, const std::vector<gpu::Triangle>& triangles) {
    std::vector<gpu::EmissiveTriangle> table;
    std::vector<double> power;
    for (size_t i = 0; i < triangles.size(); ++i) {
        const gpu::Triangle& tri = triangles[i];
        if (tri.material >= scene.materials.size()) continue; // geometry alone (tree and traversal tests)
        const gpu::Material& m = scene.materials[tri.material];
        if (!(glm::dot(m.emissive, m.emissive) > 0.0f)) continue;
        const glm::vec3 le = m.emissive * textureMean(scene, m.emissiveTexture);
        const glm::dvec3 e1 = glm::dvec3(tri.v1) - glm::dvec3(tri.v0), e2 = glm::dvec3(tri.v2) - glm::dvec3(tri.v0);
        const double area = 0.5 * glm::length(glm::cross(e1, e2));
        const double p = (0.2126 * le.r + 0.7152 * le.g + 0.0722 * le.b) * area;
        if (!(p > 0.0) || !std::isfinite(p)) continue;
        table.push_back(gpu::EmissiveTriangle{uint32_t(i), 0.0f, 0.0f, 0});
        power.push_back(p);
    }
    double total = 0.0;
    for (double p : power) total += p;
    double run = 0.0;
    float previous = 0.0f;
    for (size_t k = 0; k < table.size(); ++k) {
        run += power[k];
        table[k].cdf = k + 1 == table.size() ? 1.0f : float(run / total);
        table[k].probability = table[k].cdf - previous;
        previous = table[k].cdf;
    }
    return table;
}

} // namespace canopy
