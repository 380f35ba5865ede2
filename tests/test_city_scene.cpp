// city:N (engine/scene/city_scene.cpp): exactly N triangles at every N, the same triangles every
// time, the structure it promises (many meshes, towers among low blocks, a ground under them),
// and a render on lavapipe that matches the CPU reference; canopy info and bad names on the CLI.
#include <gtest/gtest.h>
#include <algorithm>
#include <cmath>
#include <cstring>
#include "engine/image/image.h"
#include "engine/reference/cpu_render.h"
#include "engine/scene/generated_scene.h"
#include "support/built_scene.h"
#include "support/test_support.h"

using namespace canopy;
using namespace canopy::test;
namespace ref = canopy::reference;

namespace {

TEST(CityScene, HasExactlyNTriangles) {
    for (uint64_t n : {0ull, 1ull, 2ull, 3ull, 7ull, 599ull, 600ull, 1001ull, 20000ull, 123457ull, 250000ull}) {
        Scene s = *generatedScene("city:" + std::to_string(n));
        ASSERT_EQ(s.triangles.size(), n) << "city:" << n;
        for (const gpu::Triangle& t : s.triangles) {
            ASSERT_LT(t.material, s.materials.size()) << "city:" << n;
            for (const glm::vec3& v : {t.v0, t.v1, t.v2}) {
                ASSERT_TRUE(std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z)) << "city:" << n;
                ASSERT_TRUE(glm::all(glm::greaterThanEqual(v, s.boundsMin)) && glm::all(glm::lessThanEqual(v, s.boundsMax)));
                ASSERT_GE(v.y, 0.0f) << "nothing below the ground";
            }
        }
        EXPECT_EQ(s.lights.size(), 1u);
    }
}

TEST(CityScene, IsDeterministicAndDependsOnN) {
    Scene a = *generatedScene("city:60000"), b = *generatedScene("city:60000"), c = *generatedScene("city:60001");
    ASSERT_EQ(a.triangles.size(), b.triangles.size());
    EXPECT_EQ(std::memcmp(a.triangles.data(), b.triangles.data(), a.triangles.size() * sizeof(gpu::Triangle)), 0);
    EXPECT_EQ(a.meshCount, b.meshCount);
    EXPECT_EQ(c.triangles.size(), 60001u);
}

TEST(CityScene, HasTheStructureItPromises) {
    Scene s = *generatedScene("city:200000");
    EXPECT_GT(s.meshCount, 200u) << "about one mesh per 600 triangles";
    // Towers downtown among low blocks: the tallest well above the typical height of a vertex.
    std::vector<float> heights;
    uint64_t ground = 0, vertical = 0;
    for (const gpu::Triangle& t : s.triangles) {
        heights.push_back(std::max({t.v0.y, t.v1.y, t.v2.y}));
        glm::vec3 n = glm::cross(t.v1 - t.v0, t.v2 - t.v0);
        if (t.v0.y == 0.0f && t.v1.y == 0.0f && t.v2.y == 0.0f) ++ground;
        if (glm::length(n) > 0.0f && std::abs(glm::normalize(n).y) < 1e-3f) ++vertical;
    }
    std::nth_element(heights.begin(), heights.begin() + heights.size() / 2, heights.end());
    const float median = heights[heights.size() / 2];
    EXPECT_GT(s.boundsMax.y, 3.0f * median) << "towers over the blocks";
    EXPECT_GT(ground, 1000u) << "a ground plane";
    EXPECT_LT(ground, s.triangles.size() / 20) << "the ground is not most of the scene";
    EXPECT_GT(vertical, s.triangles.size() / 3) << "facades";
    // Distinct materials are used (buildings, trees, ground).
    std::vector<bool> used(s.materials.size());
    for (const gpu::Triangle& t : s.triangles) used[t.material] = true;
    EXPECT_EQ(std::count(used.begin(), used.end(), true), long(s.materials.size()));
    EXPECT_FALSE(s.features.reflection) << "diffuse: no reflection rays";
}

TEST(CityScene, RendersAsTheCpuReferenceDoes) {
    const Scene scene = *generatedScene("city:30000");
    const uint32_t w = 64, h = 48;
    const gpu::CameraGpu cam = sceneCamera(scene, w, h);
    const ref::CpuRender cpu = ref::renderReference(scene, cam, ref::CpuRenderSettings{});
    auto b = buildOnGpu(scene);
    BuiltScene::Rendered g = b->renderFresh(cam, FrameSettings{});
    const ImageMetrics m = compareImages(g.image, cpu.image, 8.0 / 255.0);
    EXPECT_LT(m.fractionOver, 0.01) << "rmse " << m.rmse * 255.0;
    EXPECT_LT(m.rmse, 2.0 / 255.0);
    // Not a blank frame: the view holds the city (pixels differ from the corner's sky).
    uint32_t differ = 0;
    for (size_t i = 0; i < g.image.rgba.size(); i += 4) differ += g.image.rgba[i] != g.image.rgba[0];
    EXPECT_GT(differ, w * h / 10);
    EXPECT_EQ(validationMessageCount(), 0u);
}

TEST(CityScene, OnTheCommandLine) {
    CommandResult info = runCanopy("info city:5000");
    EXPECT_EQ(info.exitCode, 0) << info.err;
    EXPECT_NE(info.out.find("triangles: 5,000"), std::string::npos) << info.out;
    CommandResult bad = runCanopy("info city:12x");
    EXPECT_EQ(bad.exitCode, 1);
    EXPECT_NE(bad.err.find("city:12x: expected city:N"), std::string::npos) << bad.err;
}

} // namespace
