// The PLOC builder (--bvh ploc; D. Meister and J. Bittner, "Parallel Locally-Ordered Clustering
// for Bounding Volume Hierarchy Construction", IEEE TVCG 2018): the GPU tree equals the CPU oracle
// (engine/reference/cpu_ploc.cpp) bit for bit on project, corpus and hard-case scenes and on
// 0, 1, 2 and odd triangle counts, is valid, is cheaper by the SAH measure than the LBVH where
// Morton order is poor, gives the brute-force hits through the stack and wide traversals, and is
// rebuilt per frame in an animated scene.
#include <gtest/gtest.h>
#include <cstdio>
#include <random>
#include "engine/frame/session.h"
#include "engine/frame/tunables.h"
#include "engine/reference/cpu_ploc.h"
#include "engine/reference/cpu_sah.h"
#include "engine/scene/generated_scene.h"
#include "engine/scene/hard_cases.h"
#include "shaders/shared/ploc_args.h"
#include "support/built_scene.h"
#include "support/bvh_compare.h"
#include "support/cluster_scenes.h"
#include "support/ray_sets.h"
#include "support/test_support.h"

using namespace canopy;
using namespace canopy::test;

namespace {

/// The tracer of `traversal` over the PLOC tree of the built scene, its build recorded and run.
std::unique_ptr<Tracer> plocTracer(BuiltScene& gpu, Traversal traversal, uint32_t maxRays = 1) {
    auto t = makeTracer(TracerInputs{gpu.ctx, &gpu.renderer, &gpu.scene, &gpu.lbvh, false}, traversal, TreeKind::Ploc);
    EXPECT_EQ(t->tree(), TreeKind::Ploc);
    FrameSettings s;
    s.traversal = traversal;
    s.tree = TreeKind::Ploc;
    t->fit(s);
    EXPECT_TRUE(t->stale()) << "the session's LBVH is not a PLOC tree";
    VkCommandBuffer cmd = beginCommands(*gpu.ctx);
    resetPassTimer(cmd, gpu.renderer.timer);
    t->recordBuild(cmd);
    submitAndWait(*gpu.ctx, cmd);
    EXPECT_FALSE(t->stale());
    FrameStats ignored;
    t->prepare(s, maxRays, ignored);
    return t;
}

/// The GPU's PLOC tree of the scene equals the oracle's bit for bit and is valid; returns it.
reference::Bvh expectGpuEqualsOracle(const Scene& scene, const std::string& what, const reference::LbvhOptions& options = {}) {
    auto gpu = buildOnGpu(scene, options);
    auto tracer = plocTracer(*gpu, Traversal::Stack);
    reference::Bvh g = readbackBuiltBvh(*gpu->ctx, gpu->builder, gpu->scene.triangleCount);
    const reference::Bvh c = reference::buildPloc(scene.triangles, options, gpu::kPlocRadius);
    expectSameBvh(g, c, what);
    EXPECT_EQ(reference::validateBvh(g, scene.triangles), "") << what;
    tracer.reset();
    gpu.reset();
    EXPECT_EQ(validationMessageCount(), 0u) << what;
    return g;
}

// --- CPU: the oracle itself ----------------------------------------------------------------------

TEST(PlocCpu, EveryIterationMergesAndTheTreeIsValid) {
    for (const Scene& scene : {soupScene(5000, 3), sliverScene(3000, 4), hard::needlesAndDegenerates(4000, 5),
                               hard::sharedCentroid(2000, glm::vec3(0.25f, -0.5f, 2.0f), 9), hard::wideExtents()}) {
        reference::PlocBuildInfo info;
        const reference::Bvh bvh = reference::buildPloc(scene.triangles, {}, gpu::kPlocRadius, &info);
        EXPECT_EQ(reference::validateBvh(bvh, scene.triangles), "") << scene.triangles.size() << " triangles";
        ASSERT_FALSE(info.clustersPerIteration.empty());
        EXPECT_EQ(info.clustersPerIteration[0], bvh.leaves.size());
        for (size_t k = 1; k < info.clustersPerIteration.size(); ++k)
            EXPECT_LT(info.clustersPerIteration[k], info.clustersPerIteration[k - 1]) << "iteration " << k;
        EXPECT_EQ(bvh.nodes.size() + 1, bvh.leaves.size());
    }
}

TEST(PlocCpu, ARadiusOfOneStillFinishes) {
    const Scene scene = soupScene(3000, 8);
    const reference::Bvh bvh = reference::buildPloc(scene.triangles, {}, 1);
    EXPECT_EQ(reference::validateBvh(bvh, scene.triangles), "");
}

// The grid iterations are recorded for 0.8 of the clusters left per iteration at most (what
// plocGridIterations assumes): the oracle's counts on soups and corpus scenes show how much margin
// that leaves (printed for docs/benchmarks.md).
TEST(PlocCpu, IterationsShrinkTheClustersAsTheBuildAssumes) {
    std::vector<std::pair<std::string, Scene>> scenes;
    scenes.emplace_back("soup 200000", soupScene(200000, 1));
    scenes.emplace_back("slivers 100000", sliverScene(100000, 2));
    for (const char* name : {"StanfordBunny", "2CylinderEngine"})
        if (std::string path = corpusScene(name); !path.empty()) scenes.emplace_back(name, loadScene(path));
    for (const auto& [name, scene] : scenes) {
        reference::PlocBuildInfo info;
        reference::buildPloc(scene.triangles, {}, gpu::kPlocRadius, &info);
        uint32_t grid = 0;
        while (grid < info.clustersPerIteration.size() && info.clustersPerIteration[grid] > gpu::kPlocTailClusters) ++grid;
        std::printf("%s: %zu iterations, %u over the grid (recorded: %u); clusters:", name.c_str(),
                    info.clustersPerIteration.size(), grid, plocGridIterations(uint32_t(scene.triangles.size())));
        for (uint32_t c : info.clustersPerIteration) std::printf(" %u", c);
        std::printf("\n");
        EXPECT_LE(grid, plocGridIterations(uint32_t(scene.triangles.size()))) << name << ": the tail would do grid work";
    }
}

// --- GPU: the build equals the oracle --------------------------------------------------------------

TEST(PlocGpu, SizesEqualTheOracle) {
    // 0, 1, 2 and odd counts; 65537 runs grid iterations before the tail (more than kPlocTailClusters).
    for (uint32_t n : {0u, 1u, 2u, 3u, 5u, 1000u, 1025u, 65537u})
        expectGpuEqualsOracle(soupScene(n, n + 7), "soup " + std::to_string(n));
    reference::LbvhOptions big;
    big.maxLeafSize = 16;
    big.leafBits = 18;
    expectGpuEqualsOracle(soupScene(20000, 12), "leaf bits 18, leaves up to 16", big);
}

// The tail finishes whatever the recorded grid iterations leave, also more clusters than its
// workgroup (its chunked loop over global memory): the grid iterations cut to 1 and to 0.
TEST(PlocGpu, TheTailFinishesWhenTheGridIterationsRunOut) {
    const Scene scene = soupScene(5000, 21);
    const reference::Bvh c = reference::buildPloc(scene.triangles, {}, gpu::kPlocRadius);
    auto gpu = buildOnGpu(scene);
    auto tracer = plocTracer(*gpu, Traversal::Stack);
    ASSERT_GT(gpu->builder.ploc.gridIterations, 1u);
    for (uint32_t iterations : {1u, 0u}) {
        gpu->builder.ploc.gridIterations = iterations; // fewer than the buffers are sized for
        VkCommandBuffer cmd = beginCommands(*gpu->ctx);
        resetPassTimer(cmd, gpu->renderer.timer);
        recordBvhBuild(*gpu->ctx, cmd, gpu->renderer.timer, gpu->builder, gpu->scene.triangles.address,
                       gpu->scene.triangleCount, TreeKind::Ploc);
        submitAndWait(*gpu->ctx, cmd);
        const reference::Bvh g = readbackBuiltBvh(*gpu->ctx, gpu->builder, gpu->scene.triangleCount);
        expectSameBvh(g, c, "grid iterations " + std::to_string(iterations));
        EXPECT_EQ(reference::validateBvh(g, scene.triangles), "");
    }
    tracer.reset();
    gpu.reset();
    EXPECT_EQ(validationMessageCount(), 0u);
}

TEST(PlocGpu, HardCasesEqualTheOracle) {
    expectGpuEqualsOracle(hard::closedSphere({148376.0, 1234.0, -223423.0}, 2.0, 5), "far_sphere");
    expectGpuEqualsOracle(hard::subdividedSquare(4096, 3), "subdivided_square");
    expectGpuEqualsOracle(hard::box({1000.25f, -3.5f, 7.0f}, {1003.0f, 2.0f, 7.125f}), "offset_box");
    expectGpuEqualsOracle(hard::needlesAndDegenerates(20000, 5), "needles_degenerate");
    expectGpuEqualsOracle(hard::sharedCentroid(3000, glm::vec3(0.25f, -0.5f, 2.0f), 9), "shared_centroid");
    expectGpuEqualsOracle(hard::groundPlaneWithTinyObject(1000.0f, 0.01f), "ground_tiny_object");
    expectGpuEqualsOracle(hard::wideExtents(), "wide_extents");
    expectGpuEqualsOracle(sliverScene(30000, 6), "slivers");
}

TEST(PlocGpu, ProjectAndCorpusScenesEqualTheOracle) {
    for (const char* name : {"cornell_box", "asset:cornell_box_glass", "asset:alpha_mask", "fixture:primitive_modes"})
        expectGpuEqualsOracle(loadScene(scenePathOf(name)), name);
    for (const char* name : {"StanfordBunny", "2CylinderEngine", "TransmissionTest"}) {
        CANOPY_SCENE(path, name);
        expectGpuEqualsOracle(loadScene(path), name);
    }
}

// --- Quality: cheaper than the LBVH where Morton order is poor ---------------------------------------

TEST(PlocGpu, SliversCostLessThanTheLbvhBySah) {
    const Scene scene = sliverScene(30000, 6);
    const reference::Bvh ploc = expectGpuEqualsOracle(scene, "slivers");
    const double plocSah = reference::bvhStats(ploc).sahCost;
    const double lbvhSah = reference::bvhStats(reference::buildLbvh(scene.triangles, {})).sahCost;
    const double binned = reference::bvhStats(reference::buildBinnedSah(scene.triangles)).sahCost;
    std::printf("slivers: SAH cost LBVH %.1f, PLOC %.1f, binned SAH %.1f\n", lbvhSah, plocSah, binned);
    EXPECT_LT(plocSah, 0.8 * lbvhSah);
}

// --- Traversals over the PLOC tree ---------------------------------------------------------------

void expectHitsMatchOracle(const Scene& scene, Traversal traversal, const std::string& what, uint32_t perKind) {
    auto gpu = buildOnGpu(scene);
    auto t = plocTracer(*gpu, traversal, perKind);
    uint32_t seed = 1, hits = 0, rays = 0;
    for (RayKind kind : {RayKind::Eye, RayKind::Random, RayKind::Inside, RayKind::AxisParallel}) {
        const std::vector<gpu::Ray> r = makeRays(scene, kind, perKind, seed++);
        const HitComparison c = compareWithOracle(scene, r, traceRays(*gpu->ctx, gpu->renderer, *t, r, false), true);
        EXPECT_EQ(c.mismatches, 0u) << what << " kind " << int(kind) << ": " << c.firstMismatch;
        hits += c.hits;
        rays += c.rays;
    }
    EXPECT_GT(hits, rays / 10) << what << ": too few rays hit anything";
    std::vector<gpu::Ray> segments = makeRays(scene, RayKind::Random, perKind, 99);
    const float diag = glm::length(scene.boundsMax - scene.boundsMin);
    for (size_t i = 0; i < segments.size(); ++i) segments[i].tmax = diag * (0.05f + 0.5f * float(i % 7) / 7.0f);
    const HitComparison a = compareWithOracle(scene, segments, traceRays(*gpu->ctx, gpu->renderer, *t, segments, true), false);
    EXPECT_EQ(a.mismatches, 0u) << what << " any hit: " << a.firstMismatch;
    EXPECT_GT(a.hits, 0u) << what;
    t.reset();
    gpu.reset();
    EXPECT_EQ(validationMessageCount(), 0u) << what;
}

TEST(PlocTraversal, StackHitsMatchTheBruteForce) {
    expectHitsMatchOracle(loadScene(scenePathOf("asset:cornell_box_glass")), Traversal::Stack, "cornell_box_glass", 3000);
    expectHitsMatchOracle(loadScene(scenePathOf("asset:alpha_mask")), Traversal::Stack, "alpha_mask", 3000);
    expectHitsMatchOracle(hard::needlesAndDegenerates(20000, 5), Traversal::Stack, "needles_degenerate", 3000);
    expectHitsMatchOracle(hard::closedSphere({148376.0, 1234.0, -223423.0}, 2.0, 5), Traversal::Stack, "far_sphere", 3000);
}

TEST(PlocTraversal, WideHitsMatchTheBruteForce) {
    expectHitsMatchOracle(loadScene(scenePathOf("asset:cornell_box_glass")), Traversal::Wide, "cornell_box_glass", 3000);
    expectHitsMatchOracle(hard::needlesAndDegenerates(20000, 5), Traversal::Wide, "needles_degenerate", 3000);
}

// (Not the slivers of SliversCostLessThanTheLbvhBySah: a ray within float error of a sliver's edge,
// relative to its width, hits it in float and misses it in double whatever the tree; there the
// LBVH's stack traversal even runs past lavapipe's step cap.)
TEST(PlocTraversal, CorpusHitsMatchTheBruteForce) {
    CANOPY_SCENE(path, "2CylinderEngine");
    const Scene scene = loadScene(path);
    expectHitsMatchOracle(scene, Traversal::Stack, "2CylinderEngine stack", 2000);
    expectHitsMatchOracle(scene, Traversal::Wide, "2CylinderEngine wide", 2000);
}

// --- The session: --bvh ploc on an animated scene, rebuilt every frame ------------------------------

TEST(PlocSession, AnAnimatedSceneRebuildsThePlocTreeEveryFrame) {
    const Scene scene = loadAnyScene("skinned:3000");
    ASSERT_TRUE(scene.animated);
    const uint32_t w = 24, h = 20;
    FrameSession session(lavapipeSession(scene, w, h), scene);
    const gpu::CameraGpu cam = sceneCamera(scene, w, h);
    for (Traversal traversal : {Traversal::Stack, Traversal::Wide}) {
        FrameSettings settings;
        settings.traversal = traversal;
        settings.tree = TreeKind::Ploc;
        std::vector<reference::Bvh> trees;
        for (double t : {0.25, 1.5}) {
            session.time = t;
            session.render(cam, settings);
            ASSERT_EQ(session.tracer()->tree(), TreeKind::Ploc);
            EXPECT_TRUE(session.tracer()->stale()) << "an animated scene builds again next frame";
            const auto triangles = readbackVector<gpu::Triangle>(session.ctx, session.scene.triangles, session.scene.triangleCount);
            const reference::Bvh g = readbackBuiltBvh(session.ctx, session.lbvh.builder, session.scene.triangleCount);
            const reference::Bvh c = reference::buildPloc(triangles, {}, gpu::kPlocRadius);
            expectSameBvh(g, c, "skinned at " + std::to_string(t));
            EXPECT_EQ(reference::validateBvh(g, triangles), "");
            trees.push_back(g);
        }
        EXPECT_FALSE(trees[0].boundsMin == trees[1].boundsMin && trees[0].boundsMax == trees[1].boundsMax &&
                     trees[0].primIndices == trees[1].primIndices)
            << "the pose did not move between the two times";
        EXPECT_EQ(session.treeJson(settings, 0)[traversal == Traversal::Wide ? "binary" : "structure"], "ploc");
    }
    EXPECT_EQ(validationMessageCount(), 0u);
}

TEST(PlocSession, TreeletsAndTheDriverRefuseIt) {
    Tunables values;
    values.settings.tree = TreeKind::Ploc;
    for (Traversal traversal : {Traversal::Treelet, Traversal::Driver}) {
        values.settings.traversal = traversal;
        try {
            checkTunables(values);
            FAIL() << "--bvh ploc with traversal " << int(traversal);
        } catch (const Error& e) {
            EXPECT_NE(std::string(e.what()).find("--bvh: ploc"), std::string::npos) << e.what();
        }
    }
    values.settings.traversal = Traversal::Wide;
    EXPECT_NO_THROW(checkTunables(values));
}

} // namespace
