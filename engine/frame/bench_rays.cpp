#include "bench_rays.h"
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

} // namespace canopy
