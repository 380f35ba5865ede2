#include "bench_rays.h"
#include <algorithm>
#include <cmath>
#include <random>
#include "shaders/shared/camera_ray.h"

namespace canopy {

std::vector<gpu::Ray> eyeRays(const gpu::CameraGpu& c) {
    std::vector<gpu::Ray> rays(size_t(c.width) * c.height);
    for (uint32_t y = 0; y < c.height; ++y)
        for (uint32_t x = 0; x < c.width; ++x) rays[size_t(y) * c.width + x] = gpu::cameraRay(c, x, y, glm::vec2(0.5f));
    return rays;
}

std::vector<gpu::Ray> incoherentRays(glm::vec3 lo, glm::vec3 hi, uint32_t count, uint32_t seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> unit(0.0f, 1.0f);
    std::vector<gpu::Ray> rays(count);
    for (auto& r : rays) {
        glm::vec3 o = lo + (hi - lo) * glm::vec3(unit(rng), unit(rng), unit(rng));
        float z = 2.0f * unit(rng) - 1.0f, phi = 6.2831853f * unit(rng), s = std::sqrt(std::max(0.0f, 1.0f - z * z));
        r = gpu::Ray{o, 0.0f, glm::vec3(s * std::cos(phi), s * std::sin(phi), z), 3.0e38f};
    }
    return rays;
}

std::vector<gpu::Ray> diffuseRays(const std::vector<gpu::Ray>& from, const std::vector<gpu::Hit>& hits,
                                  const std::vector<gpu::Triangle>& triangles, uint32_t seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> unit(0.0f, 1.0f);
    std::vector<gpu::Ray> rays;
    for (size_t i = 0; i < std::min(from.size(), hits.size()); ++i) {
        const gpu::Hit& h = hits[i];
        if (h.prim == gpu::kInvalid || h.prim >= triangles.size()) continue;
        const gpu::Triangle& t = triangles[h.prim];
        glm::vec3 n = glm::cross(t.v1 - t.v0, t.v2 - t.v0);
        if (!(glm::length(n) > 0.0f)) continue; // degenerate: no normal to bounce about
        n = glm::normalize(n);
        if (glm::dot(n, from[i].dir) > 0.0f) n = -n; // the side the ray came from
        const glm::vec3 p = from[i].origin + h.t * from[i].dir;
        const float scale = std::max({std::abs(p.x), std::abs(p.y), std::abs(p.z), 1.0f});
        // Cosine-distributed about n (Malley: a uniform disc lifted onto the hemisphere).
        const float r = std::sqrt(unit(rng)), phi = 6.2831853f * unit(rng);
        const glm::vec3 a = std::abs(n.x) > 0.9f ? glm::vec3(0, 1, 0) : glm::vec3(1, 0, 0);
        const glm::vec3 tx = glm::normalize(glm::cross(a, n)), ty = glm::cross(n, tx);
        const glm::vec3 d = glm::normalize(tx * (r * std::cos(phi)) + ty * (r * std::sin(phi)) +
                                           n * std::sqrt(std::max(0.0f, 1.0f - r * r)));
        rays.push_back(gpu::Ray{p + n * (1e-5f * scale), -0.0f, d, 3.0e38f});
    }
    return rays;
}

} // namespace canopy
