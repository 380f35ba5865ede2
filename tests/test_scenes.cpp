// `canopy render` on every static fixture and corpus scene: it succeeds, writes the image, the
// AOVs and the stats, and the depth AOV matches the double-precision oracle for eye rays built
// on the CPU by DESIGN.md's camera model from the stats' camera.
#include <gtest/gtest.h>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include "engine/frame/camera.h"
#include "engine/image/image.h"
#include "support/ray_sets.h"
#include "support/test_support.h"

using namespace canopy;
using namespace canopy::test;

namespace {

class StaticScene : public ::testing::TestWithParam<const char*> {};

glm::vec3 vec3Of(const nlohmann::json& a) { return {a[0].get<float>(), a[1].get<float>(), a[2].get<float>()}; }

TEST_P(StaticScene, RendersAndDepthMatchesTheOracle) {
    const std::string name = GetParam();
    CANOPY_SCENE(path, name);
    const uint32_t w = 48, h = 40;
    std::string dir = tempDir("scenes/" + name.substr(name.find(':') + 1));
    CommandResult r = runCanopy("render " + path + " -o " + dir + "/x.png --width 48 --height 40 --validate" +
                                " --aov depth,normal,prim --aov-prefix " + dir + "/x --stats " + dir + "/x.json");
    ASSERT_EQ(r.exitCode, 0) << r.err;
    Image8 img = readPng(dir + "/x.png");
    EXPECT_EQ(img.width, w);
    EXPECT_EQ(img.height, h);
    std::ifstream f(dir + "/x.json");
    nlohmann::json stats = nlohmann::json::parse(f);
    const nlohmann::json& cam = stats["config"]["camera"];
    CameraPose pose{vec3Of(cam["eye"]), vec3Of(cam["target"]), vec3Of(cam["up"]), cam["fov"].get<float>()};

    Scene scene = loadScene(path);
    EXPECT_EQ(stats["scene"]["triangles"].get<size_t>(), scene.triangles.size());
    gpu::CameraGpu c = cameraToGpu(pose, w, h);
    std::vector<gpu::Ray> rays(size_t(w) * h);
    for (uint32_t y = 0; y < h; ++y)
        for (uint32_t x = 0; x < w; ++x) {
            float sx = ((float(x) + 0.5f) / float(w) * 2.0f - 1.0f) * c.tanHalfFov * c.aspect;
            float sy = (1.0f - (float(y) + 0.5f) / float(h) * 2.0f) * c.tanHalfFov;
            rays[y * w + x] = {c.eye, 0.0f, glm::normalize(c.forward + sx * c.right + sy * c.up), 3.0e38f};
        }
    ImageF depth = readPfm(dir + "/x.depth.pfm");
    ASSERT_EQ(depth.data.size(), rays.size());
    std::ifstream pf(dir + "/x.prim.bin", std::ios::binary);
    std::vector<uint32_t> prim(rays.size());
    pf.read(reinterpret_cast<char*>(prim.data()), std::streamsize(prim.size() * 4));
    std::vector<gpu::Hit> hits(rays.size());
    for (size_t i = 0; i < rays.size(); ++i) hits[i] = {std::isinf(depth.data[i]) ? 3.0e38f : depth.data[i], prim[i], 0, 0};
    // The CPU's eye rays may differ from the GPU's by an ulp of direction: edge ties are judged
    // with a wider margin here than in the in-process traversal tests.
    HitComparison cmp = compareWithOracle(scene, rays, hits, true, 1e-5, 1e-4);
    EXPECT_EQ(cmp.mismatches, 0u) << cmp.firstMismatch;
    EXPECT_LT(cmp.ties, cmp.rays / 10);
    EXPECT_GT(cmp.hits, 0u) << "the default camera sees the scene";
}

// The static fixtures of tools/make_fixtures.cpp.
INSTANTIATE_TEST_SUITE_P(Fixtures, StaticScene,
                         ::testing::Values("fixture:box", "fixture:sparse", "fixture:primitive_modes", "fixture:negative_scale",
                                           "fixture:cameras", "fixture:lights", "fixture:triangle", "fixture:textured",
                                           "fixture:spheres"));

// Every corpus scene without animations.
INSTANTIATE_TEST_SUITE_P(Corpus, StaticScene,
                         ::testing::Values("2CylinderEngine", "Avocado", "Box", "BoxInterleaved", "BoxTextured",
                                           "Cameras", "CornellBox", "Duck", "LightsPunctualLamp", "MeshPrimitiveModes",
                                           "MetalRoughSpheresNoTextures", "NegativeScaleTest", "OrientationTest",
                                           "SimpleSparseAccessor", "StanfordBunny", "TextureCoordinateTest",
                                           "TransmissionRoughnessTest", "TransmissionTest", "Triangle", "WaterBottle"));

} // namespace
