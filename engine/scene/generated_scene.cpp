#include "generated_scene.h"
#include <random>
#include "core/error.h"
#include "core/parse_unsigned.h"

namespace canopy {

std::optional<Scene> generatedScene(const std::string& name) {
    if (name.rfind("skinned:", 0) == 0) {
        std::optional<uint64_t> n = parseUnsigned(name.substr(8), 1ull << 25);
        if (!n) throw Error(name + ": expected skinned:N with N in [0, 2^25]");
        return skinnedScene(name, *n);
    }
    if (name.rfind("city:", 0) == 0) {
        std::optional<uint64_t> n = parseUnsigned(name.substr(5), 1ull << 26);
        if (!n) throw Error(name + ": expected city:N with N in [0, 2^26]");
        return cityScene(name, *n);
    }
    if (name.rfind("soup:", 0) != 0) return std::nullopt;
    std::optional<uint64_t> count = parseUnsigned(name.substr(5), 1ull << 26);
    if (!count) throw Error(name + ": expected soup:N with N in [0, 2^26]");
    const uint64_t n = *count;
    Scene s;
    s.path = name;
    s.triangles.resize(size_t(n));
    // Triangles of edge ~ cube / cbrt(N), so the soup's density stays the same at every size.
    std::mt19937 rng(12345u);
    std::uniform_real_distribution<float> u(0.0f, 1.0f), e(-1.0f, 1.0f);
    float size = 2.0f / std::cbrt(float(std::max<unsigned long long>(n, 1)));
    for (auto& t : s.triangles) {
        glm::vec3 c(u(rng), u(rng), u(rng));
        t.v0 = c + size * glm::vec3(e(rng), e(rng), e(rng));
        t.v1 = c + size * glm::vec3(e(rng), e(rng), e(rng));
        t.v2 = c + size * glm::vec3(e(rng), e(rng), e(rng));
        t.material = 0;
    }
    gpu::Material grey{glm::vec4(0.8f, 0.8f, 0.8f, 1.0f)};
    grey.doubleSided = 1; // a soup has no outside: both faces are hit
    s.materials.push_back(grey);
    s.meshCount = 1;
    finishGeneratedScene(s);
    return s;
}

void finishGeneratedScene(Scene& s) {
    s.lights.push_back(defaultSunLight());
    s.defaultLight = true;
    if (!s.triangles.empty()) {
        s.boundsMin = s.boundsMax = s.triangles[0].v0;
        for (auto& t : s.triangles)
            for (const glm::vec3& v : {t.v0, t.v1, t.v2}) {
                s.boundsMin = glm::min(s.boundsMin, v);
                s.boundsMax = glm::max(s.boundsMax, v);
            }
    }
    computeFeatures(s);
}

Scene loadAnyScene(const std::string& name) {
    if (auto g = generatedScene(name)) return std::move(*g);
    return loadScene(name);
}

} // namespace canopy
