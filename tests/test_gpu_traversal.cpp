// The GPU stack traversal, over the tree built on the GPU, against the double-precision oracle on
// seeded rays, on lavapipe with the validation layer on: same triangle and t within 1e-5 relative (ties excepted), and
// shadow any-hit agreeing with brute force.
#include <gtest/gtest.h>
#include "engine/frame/frame.h"
#include "support/built_scene.h"
#include "support/ray_sets.h"
#include "support/test_support.h"

using namespace canopy;
using namespace canopy::test;

namespace {

class StackTraversal : public ::testing::TestWithParam<SceneCase> {};

TEST_P(StackTraversal, ClosestAndAnyHitMatchTheOracle) {
    CANOPY_SCENE(path, GetParam().name);
    Scene scene = loadScene(path);
    auto gpu = buildOnGpu(scene); // the tree the frame traverses: built on the GPU

    const uint32_t perKind = 25000; // 4 kinds: 10^5 closest-hit rays per scene
    uint32_t seed = 1;
    uint32_t totalHits = 0, totalRays = 0, totalTies = 0;
    for (RayKind kind : {RayKind::Eye, RayKind::Random, RayKind::Inside, RayKind::AxisParallel}) {
        std::vector<gpu::Ray> rays = makeRays(scene, kind, perKind, seed++);
        std::vector<gpu::Hit> hits = gpu->trace(rays, false);
        HitComparison c = compareWithOracle(scene, rays, hits, true);
        EXPECT_EQ(c.mismatches, 0u) << "kind " << int(kind) << ": " << c.firstMismatch;
        totalHits += c.hits;
        totalRays += c.rays;
        totalTies += c.ties;
    }
    // The rays must exercise the tree: a traversal that always misses would pass otherwise.
    EXPECT_GT(totalHits, totalRays / 10) << "too few rays hit anything";
    EXPECT_LT(totalTies, totalRays / 100) << "more than 1% of rays excused as ties";

    // Shadow rays: finite segments; any-hit must agree on blocked or clear.
    std::vector<gpu::Ray> segments = makeRays(scene, RayKind::Random, perKind, 99);
    float diag = glm::length(scene.boundsMax - scene.boundsMin);
    for (size_t i = 0; i < segments.size(); ++i) segments[i].tmax = diag * (0.05f + 0.5f * float(i % 7) / 7.0f);
    std::vector<gpu::Hit> any = gpu->trace(segments, true);
    HitComparison s = compareWithOracle(scene, segments, any, false);
    EXPECT_EQ(s.mismatches, 0u) << s.firstMismatch;
    EXPECT_GT(s.hits, 0u);
    gpu.reset();
    EXPECT_EQ(validationMessageCount(), 0u);
}

INSTANTIATE_TEST_SUITE_P(Scenes, StackTraversal,
                         ::testing::Values(SceneCase{"cornell_box"}, SceneCase{"fixture:box"}, SceneCase{"fixture:spheres"},
                                           SceneCase{"fixture:negative_scale"}),
                         sceneCaseName);
INSTANTIATE_TEST_SUITE_P(Corpus, StackTraversal,
                         ::testing::Values(SceneCase{"Box"}, SceneCase{"Duck"}, SceneCase{"StanfordBunny"},
                                           SceneCase{"2CylinderEngine"}, SceneCase{"NegativeScaleTest"}),
                         sceneCaseName);

TEST(StackTraversal, EmptySceneMissesEverything) {
    Scene scene;
    auto gpu = buildOnGpu(scene);
    std::vector<gpu::Ray> rays(100, gpu::Ray{glm::vec3(0.0f), 0.0f, glm::vec3(0.0f, 0.0f, 1.0f), 1e30f});
    auto hits = gpu->trace(rays, false);
    for (auto& h : hits) EXPECT_EQ(h.prim, gpu::kInvalid);
    gpu.reset();
    EXPECT_EQ(validationMessageCount(), 0u);
}

TEST(StackTraversal, SingleTriangleIsHitAtTheExpectedDistance) {
    Scene scene = oneTriangleScene();
    auto gpu = buildOnGpu(scene);
    std::vector<gpu::Ray> rays = {{glm::vec3(0, 0, 0), 0.0f, glm::vec3(0, 0, 1), 1e30f},
                                  {glm::vec3(0, 0, 0), 0.0f, glm::vec3(0, 0, -1), 1e30f},
                                  {glm::vec3(0, 0, 0), 0.0f, glm::vec3(0, 0, 1), 4.0f}};
    auto hits = gpu->trace(rays, false);
    EXPECT_EQ(hits[0].prim, 0u);
    EXPECT_NEAR(hits[0].t, 5.0f, 1e-6f);
    // p = (0,0,5) = (1-u-v) v0 + u v1 + v v2 gives u = 0.25, v = 0.5.
    EXPECT_NEAR(hits[0].u, 0.25f, 1e-6f);
    EXPECT_NEAR(hits[0].v, 0.5f, 1e-6f);
    EXPECT_EQ(hits[1].prim, gpu::kInvalid);
    EXPECT_EQ(hits[2].prim, gpu::kInvalid) << "tmax 4 ends before the triangle at 5";
    gpu.reset();
    EXPECT_EQ(validationMessageCount(), 0u);
}

} // namespace
