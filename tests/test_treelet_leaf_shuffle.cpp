// --treelet-leaf-shuffle (issue 19, point 5: the report's leaf intersections rebalanced across a
// subgroup; shaders/shared/leaf_pool.glsl), on lavapipe with the validation layer on: the hits
// of the stack traversal and the oracle on every ray kind, bit for bit those of the treelet
// traversal without the pool (closest and any hit, with the persistent grid too, and where a
// subgroup is not full), the same walk (visit counters), pooled pairs counted only with the knob,
// and the same image of a scene whose shadow rays cross glass and a BLEND pane.
#include <gtest/gtest.h>
#include <algorithm>
#include <cstdlib>
#include <cstring>
#include "engine/frame/frame.h"
#include "engine/frame/treelet_tracer.h"
#include "engine/scene/generated_scene.h"
#include "support/built_scene.h"
#include "support/ray_sets.h"
#include "support/test_support.h"

using namespace canopy;
using namespace canopy::test;

namespace {

Scene sceneOf(const std::string& name) {
    if (name.rfind("city:", 0) == 0) return *generatedScene(name);
    return loadScene(scenePathOf(name));
}

TreeletSettings shuffled(bool on, uint32_t batch, bool persistent = false) {
    TreeletSettings s{4, 8, batch, false};
    s.leafShuffle = on;
    s.persistent = persistent;
    return s;
}

/// Rays whose hit record differs in any bit (t, prim, u, v) between a and b; `first` names one.
uint32_t bitDifferences(const std::vector<gpu::Hit>& a, const std::vector<gpu::Hit>& b, std::string& first) {
    uint32_t n = 0;
    for (size_t i = 0; i < a.size(); ++i)
        if (std::memcmp(&a[i], &b[i], sizeof(gpu::Hit)) != 0 && n++ == 0)
            first = "ray " + std::to_string(i) + ": prim " + std::to_string(a[i].prim) + " t " + std::to_string(a[i].t) +
                    " against prim " + std::to_string(b[i].prim) + " t " + std::to_string(b[i].t);
    return n;
}

class TreeletLeafShuffle : public ::testing::TestWithParam<const char*> {};

TEST_P(TreeletLeafShuffle, SameHitsAsTheStackTraversalTheOracleAndThePoolOff) {
    const Scene scene = sceneOf(GetParam());
    auto gpu = buildOnGpu(scene);
    const uint32_t n = 2500, batch = 2000; // two batches per trace
    uint32_t seed = 21;
    std::vector<std::vector<gpu::Ray>> sets;
    std::vector<std::vector<gpu::Hit>> stackHits;
    for (RayKind kind : {RayKind::Eye, RayKind::Random, RayKind::Inside, RayKind::AxisParallel}) {
        sets.push_back(makeRays(scene, kind, n, seed++));
        stackHits.push_back(gpu->trace(sets.back(), false));
    }
    std::vector<gpu::Ray> segments = makeRays(scene, RayKind::Random, n / 2, seed++);
    const float diag = glm::length(scene.boundsMax - scene.boundsMin);
    for (size_t i = 0; i < segments.size(); ++i) segments[i].tmax = diag * (0.05f + 0.5f * float(i % 7) / 7.0f);

    for (bool persistent : {false, true}) {
        const std::string what = persistent ? "persistent" : "one workgroup per queue";
        gpu->useTreelets(shuffled(false, batch, persistent), batch);
        std::vector<std::vector<gpu::Hit>> offHits;
        for (const auto& rays : sets) offHits.push_back(gpu->trace(rays, false));
        const std::vector<gpu::Hit> offAny = gpu->trace(segments, true);

        gpu->useTreelets(shuffled(true, batch, persistent), batch);
        for (size_t s = 0; s < sets.size(); ++s) {
            std::vector<gpu::Hit> hits = gpu->trace(sets[s], false);
            std::string first;
            EXPECT_EQ(differencesFromStack(stackHits[s], hits, first), 0u) << what << " kind " << s << ": " << first;
            HitComparison o = compareWithOracle(scene, sets[s], hits, true);
            EXPECT_EQ(o.mismatches, 0u) << what << " kind " << s << ": " << o.firstMismatch;
            EXPECT_GT(o.hits, 0u);
            EXPECT_EQ(bitDifferences(offHits[s], hits, first), 0u) << what << " kind " << s << ", pool off against on: " << first;
        }
        std::vector<gpu::Hit> any = gpu->trace(segments, true);
        HitComparison o = compareWithOracle(scene, segments, any, false);
        EXPECT_EQ(o.mismatches, 0u) << what << " shadow: " << o.firstMismatch;
        EXPECT_GT(o.hits, 0u);
        std::string first;
        EXPECT_EQ(bitDifferences(offAny, any, first), 0u) << what << " shadow, pool off against on: " << first;
    }
    gpu.reset();
    EXPECT_EQ(validationMessageCount(), 0u);
}

INSTANTIATE_TEST_SUITE_P(Scenes, TreeletLeafShuffle, ::testing::Values("cornell_box", "fixture:spheres", "city:20000"),
                         [](const ::testing::TestParamInfo<const char*>& i) {
                             std::string s = i.param;
                             std::replace_if(s.begin(), s.end(), [](char c) { return !std::isalnum(unsigned(c)); }, '_');
                             return s;
                         });

// The knob does something, and nothing else: with it the pool's pairs are counted (at least one per
// leaf visit, at most a full leaf each, within the pool's lane slots), without it none; the walk
// itself (nodes, leaves, treelets visited) is the same either way.
TEST(TreeletLeafShuffle, PooledPairsCountedOnlyWithTheKnobAndTheWalkUnchanged) {
    const Scene scene = *generatedScene("city:20000");
    auto gpu = buildOnGpu(scene);
    for (RayKind kind : {RayKind::Eye, RayKind::Random}) {
        std::vector<gpu::Ray> rays = makeRays(scene, kind, 4096, 5);
        FrameStats off, on;
        gpu->useTreelets(shuffled(false, 0), 4096, true);
        std::vector<gpu::Hit> offHits = gpu->trace(rays, false, &off);
        gpu->useTreelets(shuffled(true, 0), 4096, true);
        std::vector<gpu::Hit> onHits = gpu->trace(rays, false, &on);
        std::string first;
        EXPECT_EQ(bitDifferences(offHits, onHits, first), 0u) << first;
        const gpu::TraversalCounters &a = off.counters, &b = on.counters;
        EXPECT_EQ(a.pooledPairs, 0u);
        EXPECT_EQ(a.pooledSlots, 0u);
        EXPECT_GT(b.pooledPairs, 0u) << "the knob pooled nothing";
        EXPECT_GE(b.pooledPairs, b.leafVisits) << "a leaf visit with no pair pooled";
        EXPECT_LE(b.pooledPairs, uint64_t(b.leafVisits) * scene.triangles.size());
        EXPECT_LE(b.pooledPairs, uint64_t(b.leafVisits) * 64u) << "more pairs than the largest leaves hold";
        EXPECT_GE(b.pooledSlots, b.pooledPairs) << "occupancy above 1";
        EXPECT_EQ(a.leafVisits, b.leafVisits);
        EXPECT_EQ(a.nodeVisits, b.nodeVisits);
        EXPECT_EQ(a.treeletVisits, b.treeletVisits);
    }
    EXPECT_EQ(validationMessageCount(), 0u);
}

// Queues of 1.5 subgroups: every workgroup's last subgroup is half full and takes the one-lane
// loop while the full one pools; the hits stay the same.
TEST(TreeletLeafShuffle, APartSubgroupTakesTheOneLaneLoop) {
    const Scene scene = *generatedScene("city:20000");
    auto gpu = buildOnGpu(scene);
    const uint32_t lanes = gpu->ctx->limits.subgroupSize;
    if (lanes < 2) GTEST_SKIP() << "a subgroup of one lane is always full";
    std::vector<gpu::Ray> rays = makeRays(scene, RayKind::Random, 3000, 9);
    std::vector<gpu::Hit> stack = gpu->trace(rays, false);
    std::vector<gpu::Hit> stackAny = gpu->trace(rays, true);
    setenv("CANOPY_TREELET_QUEUE_SIZE", std::to_string(lanes + lanes / 2).c_str(), 1);
    gpu->useTreelets(shuffled(true, 0), 3000, true);
    FrameStats stats;
    std::vector<gpu::Hit> hits = gpu->trace(rays, false, &stats);
    std::vector<gpu::Hit> any = gpu->trace(rays, true);
    const uint32_t queueSize = gpu->treelets()->queues.queueSize;
    unsetenv("CANOPY_TREELET_QUEUE_SIZE");
    EXPECT_EQ(queueSize, lanes + lanes / 2);
    std::string first;
    EXPECT_EQ(differencesFromStack(stack, hits, first), 0u) << first;
    uint32_t blockedDiffer = 0;
    for (size_t i = 0; i < any.size(); ++i) blockedDiffer += (any[i].prim == gpu::kInvalid) != (stackAny[i].prim == gpu::kInvalid);
    EXPECT_EQ(blockedDiffer, 0u);
    EXPECT_GT(stats.counters.pooledPairs, 0u) << "the full subgroups pool";
    EXPECT_EQ(validationMessageCount(), 0u);
}

// Shadow rays through the lantern's amber glass and the BLEND pane (transmissive attenuation, the
// alpha flags): the same image with the pool as without, pairs pooled.
TEST(TreeletLeafShuffle, GlassAndBlendScenesRenderTheSameImage) {
    for (const char* name : {"glass_lantern", "blend_pane"}) {
        const Scene scene = loadScene(sourcePath(std::string("assets/") + name + ".gltf"));
        const gpu::CameraGpu cam = sceneCamera(scene, 64, 64);
        auto b = buildOnGpu(scene);
        FrameSettings frame;
        frame.stats = true;
        const uint32_t batch = 64 * 64 * std::max(b->scene.lightCount, 1u);
        b->useTreelets(shuffled(false, 0), batch);
        const BuiltScene::Rendered off = b->renderFresh(cam, frame);
        b->useTreelets(shuffled(true, 0), batch);
        const BuiltScene::Rendered on = b->renderFresh(cam, frame);
        ASSERT_EQ(off.image.rgba.size(), on.image.rgba.size());
        size_t differ = 0;
        for (size_t i = 0; i < on.image.rgba.size(); ++i) differ += on.image.rgba[i] != off.image.rgba[i];
        EXPECT_EQ(differ, 0u) << name << ": bytes of the image differ with the pool";
        EXPECT_EQ(on.stats.shadowRays, off.stats.shadowRays) << name;
        EXPECT_GT(on.stats.shadowRays, 0u) << name;
        EXPECT_GT(on.stats.counters.pooledPairs, 0u) << name;
        EXPECT_EQ(off.stats.counters.pooledPairs, 0u) << name;
        uint64_t sum = 0;
        for (uint8_t p : on.image.rgba) sum += p;
        EXPECT_GT(sum, on.image.rgba.size() * 8) << name << ": the image is nearly black";
    }
    EXPECT_EQ(validationMessageCount(), 0u);
}

} // namespace
