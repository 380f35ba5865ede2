// Generated scenes for the clustering builders' tests (cluster_scenes.h).
#include "cluster_scenes.h"
#include <random>
#include "engine/scene/hard_cases.h"

namespace canopy::test {

Scene soupScene(uint32_t n, uint32_t seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> u(-10.0f, 10.0f), e(-0.2f, 0.2f);
    Scene s;
    s.triangles.resize(n);
    for (auto& t : s.triangles) {
        glm::vec3 c(u(rng), u(rng), u(rng));
        t.v0 = c + glm::vec3(e(rng), e(rng), e(rng));
        t.v1 = c + glm::vec3(e(rng), e(rng), e(rng));
        t.v2 = c + glm::vec3(e(rng), e(rng), e(rng));
    }
    hard::finishScene(s);
    return s;
}

Scene sliverScene(uint32_t n, uint32_t seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> u(0.0f, 4.0f), len(1.0f, 4.0f);
    Scene s;
    s.triangles.resize(n);
    for (uint32_t i = 0; i < n; ++i) {
        const glm::vec3 c(u(rng), u(rng), u(rng));
        glm::vec3 axis(0.0f), side(0.0f);
        axis[i % 3] = 0.5f * len(rng);
        side[(i + 1) % 3] = 1e-3f;
        gpu::Triangle& t = s.triangles[i];
        t.v0 = c - axis;
        t.v1 = c + axis;
        t.v2 = c + side;
    }
    hard::finishScene(s);
    return s;
}

} // namespace canopy::test
