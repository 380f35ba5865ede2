// The whole GPU build (morton -> radix sort -> leaves -> hierarchy -> bounds) equals the CPU
// reference tree exactly: same codes, same order, same topology, same bounds, and it is valid.
#include <gtest/gtest.h>
#include "engine/reference/cpu_lbvh.h"
#include "support/built_scene.h"
#include "support/bvh_compare.h"
#include "support/test_support.h"
#include "support/cluster_scenes.h"

using namespace canopy;
using namespace canopy::test;

namespace {

void expectSameTree(const Scene& scene, const reference::LbvhOptions& options, const std::string& what) {
    auto gpu = buildOnGpu(scene, options);
    reference::Bvh g = readbackBuiltBvh(*gpu->ctx, gpu->builder, gpu->scene.triangleCount);
    reference::Bvh c = reference::buildLbvh(scene.triangles, options);
    ASSERT_EQ(g.mortonCodes, c.mortonCodes) << what;
    expectSameBvh(g, c, what);
    EXPECT_EQ(reference::validateBvh(g, scene.triangles), "") << what;
}

TEST(BvhBuildGpu, ProjectScenesEqualTheReference) {
    for (const char* name : {"cornell_box", "asset:cornell_box_glass", "asset:alpha_mask", "fixture:textured", "fixture:primitive_modes"})
        expectSameTree(loadScene(scenePathOf(name)), {}, name);
    EXPECT_EQ(validationMessageCount(), 0u);
}

TEST(BvhBuildGpu, RealScenesEqualTheReference) {
    for (const char* name : {"2CylinderEngine", "TransmissionTest", "StanfordBunny", "Duck"}) {
        CANOPY_SCENE(path, name);
    }
    for (const char* name : {"2CylinderEngine", "TransmissionTest", "StanfordBunny", "Duck"})
        expectSameTree(loadScene(corpusScene(name)), {}, name);
    EXPECT_EQ(validationMessageCount(), 0u);
}

TEST(BvhBuildGpu, OptionsAndSizesEqualTheReference) {
    for (uint32_t n : {0u, 1u, 2u, 3u, 1000u, 65537u}) expectSameTree(soupScene(n, n + 7), {}, "soup " + std::to_string(n));
    reference::LbvhOptions wide{63, 63, 4}, truncated{30, 18, 8}, single{30, 30, 1};
    expectSameTree(soupScene(20000, 11), wide, "63-bit codes");
    expectSameTree(soupScene(20000, 12), truncated, "leaf bits 18, leaves up to 8");
    expectSameTree(soupScene(20000, 13), single, "one triangle per leaf");
    EXPECT_EQ(validationMessageCount(), 0u);
}

TEST(BvhBuildGpu, SharedCentroidEqualsTheReference) {
    Scene s;
    s.triangles.resize(100000);
    for (size_t i = 0; i < s.triangles.size(); ++i) {
        float r = 0.001f * float(1 + i % 1000);
        s.triangles[i].v0 = {-r, -r, 0};
        s.triangles[i].v1 = {r, -r, 0};
        s.triangles[i].v2 = {0, 2 * r, 0};
    }
    expectSameTree(s, {}, "10^5 triangles sharing a centroid");
    EXPECT_EQ(validationMessageCount(), 0u);
}

} // namespace
