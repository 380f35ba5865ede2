#include "support/triangle_soup.h"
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

} // namespace canopy::test
