// The 8-wide compressed BVH (issue 19, point 3; Ylitie, Karras & Laine 2017): the CPU collapse and
// the wide-node checker (engine/reference/wide_bvh.h), the GPU collapse (shaders/wide_collapse.comp)
// against the CPU one node for node and through the checker, the wide traversal
// (shaders/traverse_wide.comp) against the double-precision oracle over both binary trees (LBVH,
// SAH), on the project's scenes, the corpus and the hard cases, and whole frames against the stack
// traversal's. Lavapipe, validation on.
#include <gtest/gtest.h>
#include <cmath>
#include <cstring>
#include "engine/frame/frame.h"
#include "engine/frame/wide_tracer.h"
#include "engine/passes/wide_collapse.h"
#include "engine/reference/cpu_sah.h"
#include "engine/reference/wide_bvh.h"
#include "engine/scene/hard_cases.h"
#include "support/built_scene.h"
#include "support/ray_sets.h"
#include "support/test_support.h"

using namespace canopy;
using namespace canopy::test;
using reference::WideBvh;

namespace {

reference::Bvh binaryTree(const Scene& scene, TreeKind tree, uint32_t maxLeafSize = 4) {
    if (tree == TreeKind::Sah) return reference::buildBinnedSah(scene.triangles, {16, maxLeafSize, 1.0f});
    reference::LbvhOptions o;
    o.maxLeafSize = maxLeafSize;
    return reference::buildLbvh(scene.triangles, o);
}


/// The wide tracer over `tree` on the built scene (its LBVH already built there), collapsed.
std::unique_ptr<Tracer> wideTracer(BuiltScene& gpu, TreeKind tree, uint32_t levels = 0) {
    auto t = makeTracer(TracerInputs{gpu.ctx, &gpu.renderer, &gpu.scene, &gpu.lbvh, false}, Traversal::Wide, tree);
    setWideCollapseLevels(*t, levels);
    FrameSettings s;
    s.traversal = Traversal::Wide;
    s.tree = tree;
    t->fit(s);
    EXPECT_TRUE(t->stale());
    VkCommandBuffer cmd = beginCommands(*gpu.ctx);
    resetPassTimer(cmd, gpu.renderer.timer);
    t->recordBuild(cmd);
    submitAndWait(*gpu.ctx, cmd);
    EXPECT_FALSE(t->stale());
    FrameStats ignored;
    t->prepare(s, 1, ignored);
    return t;
}

// --- CPU: the collapse is valid and the checker catches what it must ---------------------------

std::vector<Scene> smallScenes() {
    std::vector<Scene> out;
    for (uint32_t n : {4u, 5u, 9u, 25u, 200u}) out.push_back(hard::subdividedSquare(n, 7));
    out.push_back(hard::closedSphere({0.5, -2.0, 3.0}, 1.5, 3));
    Scene one = oneTriangleScene(), two = oneTriangleScene();
    two.triangles.push_back(two.triangles[0]);
    two.triangles.back().v0.z += 1.0f;
    out.push_back(one);
    out.push_back(two);
    out.push_back(hard::needlesAndDegenerates(3000, 5));
    out.push_back(hard::sharedCentroid(2000, glm::vec3(0.25f, -0.5f, 2.0f), 9));
    out.push_back(hard::wideExtents());
    return out;
}

TEST(WideCollapseCpu, EveryTreeOfEveryScenePassesTheChecker) {
    uint32_t trees = 0;
    for (const Scene& scene : smallScenes())
        for (TreeKind tree : {TreeKind::Lbvh, TreeKind::Sah})
            for (uint32_t leaf : {1u, 4u, 16u}) {
                const reference::Bvh bvh = binaryTree(scene, tree, leaf);
                const WideBvh w = reference::collapseWide(bvh, scene.triangles);
                EXPECT_EQ(reference::validateWideBvh(w, scene.triangles), "")
                    << treeName(tree) << " leaves " << leaf << ", " << scene.triangles.size() << " triangles";
                EXPECT_EQ(w.triangles.size(), scene.triangles.size());
                ++trees;
            }
    EXPECT_EQ(trees, smallScenes().size() * 6);
}

TEST(WideCollapseCpu, FillsItsNodesAndCutsTheTree) {
    const Scene scene = hard::closedSphere({0.0, 0.0, 0.0}, 1.0, 5); // 20480 triangles
    for (TreeKind tree : {TreeKind::Lbvh, TreeKind::Sah}) {
        const reference::Bvh bvh = binaryTree(scene, tree);
        const reference::WideStats s = reference::wideStats(reference::collapseWide(bvh, scene.triangles));
        const reference::BvhStats b = reference::bvhStats(bvh);
        // Measured: LBVH 4.3 children and 2.2 triangles per leaf, 2815 nodes for 20479; SAH 3.2, 2.5.
        EXPECT_GT(s.childrenPerNode, 3.0) << treeName(tree);
        EXPECT_GT(s.trianglesPerLeaf, 2.0) << treeName(tree) << ": subtrees of up to 3 triangles become one leaf";
        EXPECT_LT(s.depth, b.depth / 2) << treeName(tree) << ": a wide level should take more than two binary levels";
        EXPECT_LE(s.nodes, b.nodes / 3) << treeName(tree);
    }
}

TEST(WideCollapseCpu, TheCheckerCatchesBrokenTrees) {
    const Scene scene = hard::closedSphere({0.0, 0.0, 0.0}, 1.0, 3);
    const WideBvh good = reference::collapseWide(binaryTree(scene, TreeKind::Lbvh), scene.triangles);
    ASSERT_EQ(reference::validateWideBvh(good, scene.triangles), "");
    auto broken = [&](auto&& change) {
        WideBvh w = good;
        change(w);
        return reference::validateWideBvh(w, scene.triangles);
    };
    // A child box one step smaller on every plane of every slot of a node with leaves.
    EXPECT_NE(broken([](WideBvh& w) { w.nodes.back().qx = {0u, 0u, 0u, 0u}; }), "");
    EXPECT_NE(broken([](WideBvh& w) { w.nodes[0].origin.y += 0.25f; }), "");
    EXPECT_NE(broken([](WideBvh& w) { w.triangles[3].prim = w.triangles[4].prim; }), "");
    EXPECT_NE(broken([](WideBvh& w) { w.triangles[5].v1.x += 1e-3f; }), "");
    EXPECT_NE(broken([](WideBvh& w) { w.triangles[5].flags ^= 1u; }), "");
    EXPECT_NE(broken([](WideBvh& w) { w.nodes[0].childBase += 1; }), "");
    EXPECT_NE(broken([](WideBvh& w) { w.nodes.back().triangleBase = uint32_t(w.triangles.size()); }), "");
    EXPECT_NE(broken([](WideBvh& w) { w.nodes[0].exponents ^= 1u << 24; }), ""); // the mask of slot 0
    EXPECT_NE(broken([](WideBvh& w) { w.nodes[0].meta = {0u, 0u}; }), "");
    EXPECT_NE(broken([](WideBvh& w) { w.triangles.pop_back(); }), "");
    EXPECT_NE(broken([](WideBvh& w) { w.depth += 1; }), "");
    // compareWideBvh sees one byte of one box.
    WideBvh other = good;
    other.nodes.back().qy[2] ^= 0x100u;
    EXPECT_NE(reference::compareWideBvh(good, other), "");
    EXPECT_EQ(reference::compareWideBvh(good, good), "");
}

// --- GPU collapse against the CPU's ------------------------------------------------------------

void expectGpuCollapseMatches(const Scene& scene, const std::string& name, const reference::LbvhOptions& lbvh = {}) {
    auto gpu = buildOnGpu(scene, lbvh);
    for (TreeKind tree : {TreeKind::Lbvh, TreeKind::Sah})
        for (uint32_t levels : {0u, 1u, 2u}) { // the tracer's own choice, everything in the tail, a mix
            auto t = wideTracer(*gpu, tree, levels);
            const WideBvh g = readbackWide(*gpu->ctx, *wideCollapseOf(*t));
            const reference::Bvh binary =
                tree == TreeKind::Sah ? reference::buildBinnedSah(scene.triangles, wideSahOptions())
                                      : readbackBuiltBvh(*gpu->ctx, gpu->builder, gpu->scene.triangleCount);
            const WideBvh c = reference::collapseWide(binary, scene.triangles);
            EXPECT_EQ(reference::validateWideBvh(g, scene.triangles), "") << name << " " << treeName(tree) << " levels " << levels;
            EXPECT_EQ(reference::compareWideBvh(g, c), "") << name << " " << treeName(tree) << " levels " << levels;
        }
    gpu.reset();
    EXPECT_EQ(validationMessageCount(), 0u);
}

TEST(WideCollapseGpu, EqualsTheCpuCollapseAndPassesTheChecker) {
    expectGpuCollapseMatches(loadScene(scenePathOf("cornell_box")), "cornell_box");
    expectGpuCollapseMatches(oneTriangleScene(), "one_triangle");
    expectGpuCollapseMatches(hard::closedSphere({148376.0, 1234.0, -223423.0}, 2.0, 4), "far_sphere");
    expectGpuCollapseMatches(hard::needlesAndDegenerates(3000, 5), "needles");
    expectGpuCollapseMatches(hard::wideExtents(), "wide_extents");
    reference::LbvhOptions big;
    big.maxLeafSize = 16; // leaves larger than the wide layout's 3 triangles are cut
    expectGpuCollapseMatches(hard::sharedCentroid(5000, glm::vec3(0.25f, -0.5f, 2.0f), 9), "shared_centroid_leaf16", big);
}

TEST(WideCollapseGpu, EmptySceneHasNoRoot) {
    Scene scene;
    auto gpu = buildOnGpu(scene);
    auto t = wideTracer(*gpu, TreeKind::Lbvh);
    const WideBvh g = readbackWide(*gpu->ctx, *wideCollapseOf(*t));
    EXPECT_EQ(g.root, gpu::kInvalid);
    EXPECT_EQ(reference::validateWideBvh(g, scene.triangles), "");
    std::vector<gpu::Ray> rays(64, gpu::Ray{glm::vec3(0.0f), 0.0f, glm::vec3(0.0f, 0.0f, 1.0f), 1e30f});
    for (const gpu::Hit& h : traceRays(*gpu->ctx, gpu->renderer, *t, rays, false)) EXPECT_EQ(h.prim, gpu::kInvalid);
    t.reset();
    gpu.reset();
    EXPECT_EQ(validationMessageCount(), 0u);
}

// --- The wide traversal against the oracle -----------------------------------------------------

void expectWideHitsMatchOracle(const Scene& scene, const std::string& name, uint32_t perKind,
                               const reference::LbvhOptions& lbvh = {}) {
    auto gpu = buildOnGpu(scene, lbvh);
    for (TreeKind tree : {TreeKind::Lbvh, TreeKind::Sah}) {
        auto t = wideTracer(*gpu, tree);
        FrameSettings s;
        FrameStats ignored;
        t->prepare(s, perKind, ignored);
        uint32_t seed = 1, hits = 0, rays = 0, ties = 0;
        for (RayKind kind : {RayKind::Eye, RayKind::Random, RayKind::Inside, RayKind::AxisParallel}) {
            const std::vector<gpu::Ray> r = makeRays(scene, kind, perKind, seed++);
            const HitComparison c = compareWithOracle(scene, r, traceRays(*gpu->ctx, gpu->renderer, *t, r, false), true);
            EXPECT_EQ(c.mismatches, 0u) << name << " " << treeName(tree) << " kind " << int(kind) << ": " << c.firstMismatch;
            hits += c.hits;
            rays += c.rays;
            ties += c.ties;
        }
        EXPECT_GT(hits, rays / 10) << name << ": too few rays hit anything";
        EXPECT_LT(ties, rays / 50) << name << ": more than 2% of rays excused as ties";
        std::vector<gpu::Ray> segments = makeRays(scene, RayKind::Random, perKind, 99);
        const float diag = glm::length(scene.boundsMax - scene.boundsMin);
        for (size_t i = 0; i < segments.size(); ++i) segments[i].tmax = diag * (0.05f + 0.5f * float(i % 7) / 7.0f);
        const HitComparison a = compareWithOracle(scene, segments, traceRays(*gpu->ctx, gpu->renderer, *t, segments, true), false);
        EXPECT_EQ(a.mismatches, 0u) << name << " " << treeName(tree) << " any hit: " << a.firstMismatch;
        EXPECT_GT(a.hits, 0u) << name;
    }
    gpu.reset();
    EXPECT_EQ(validationMessageCount(), 0u);
}

class WideTraversal : public ::testing::TestWithParam<SceneCase> {};

TEST_P(WideTraversal, ClosestAndAnyHitMatchTheOracle) {
    CANOPY_SCENE(path, GetParam().name);
    expectWideHitsMatchOracle(loadScene(path), GetParam().name, 10000);
}

// The stack traversal's scenes (test_gpu_traversal.cpp), the alpha-mask and glass assets, and the
// corpus scenes of the measurements.
INSTANTIATE_TEST_SUITE_P(Scenes, WideTraversal,
                         ::testing::Values(SceneCase{"cornell_box"}, SceneCase{"fixture:box"}, SceneCase{"fixture:spheres"},
                                           SceneCase{"fixture:negative_scale"}, SceneCase{"asset:alpha_mask"},
                                           SceneCase{"asset:cornell_box_glass"}),
                         sceneCaseName);
INSTANTIATE_TEST_SUITE_P(Corpus, WideTraversal,
                         ::testing::Values(SceneCase{"Box"}, SceneCase{"Duck"}, SceneCase{"StanfordBunny"},
                                           SceneCase{"2CylinderEngine"}, SceneCase{"NegativeScaleTest"},
                                           SceneCase{"TransmissionTest"}, SceneCase{"MetalRoughSpheresNoTextures"}),
                         sceneCaseName);

// The hard cases of test_watertight.cpp, on the same generators.
TEST(WideTraversalHard, HardCasesMatchTheOracle) {
    expectWideHitsMatchOracle(hard::closedSphere({148376.0, 1234.0, -223423.0}, 2.0, 5), "far_sphere", 4000);
    expectWideHitsMatchOracle(hard::subdividedSquare(4096, 3), "subdivided_square", 4000);
    expectWideHitsMatchOracle(hard::box({1000.25f, -3.5f, 7.0f}, {1003.0f, 2.0f, 7.125f}), "offset_box", 4000);
    expectWideHitsMatchOracle(hard::needlesAndDegenerates(20000, 5), "needles_degenerate", 4000);
    expectWideHitsMatchOracle(hard::wideExtents(), "wide_extents", 4000);
    reference::LbvhOptions big;
    big.maxLeafSize = 16;
    expectWideHitsMatchOracle(hard::sharedCentroid(3000, glm::vec3(0.25f, -0.5f, 2.0f), 9), "shared_centroid_leaf16", 1000, big);
}

// test_watertight.cpp's 10^5 triangles sharing a centroid: rays from inside the cluster test most
// of them. Where the driver has a shader loop limit (lavapipe) the wide traversal's step cap stays
// below it and the trace reports an error naming it, never a farther hit; elsewhere the hits are
// the oracle's.
TEST(WideTraversalHard, HundredThousandTrianglesSharingACentroid) {
    const Scene scene = hard::sharedCentroid(100000, glm::vec3(0.25f, -0.5f, 2.0f), 9);
    auto gpu = buildOnGpu(scene);
    auto t = wideTracer(*gpu, TreeKind::Lbvh);
    const std::vector<gpu::Ray> rays = makeRays(scene, RayKind::Inside, 500, 23);
    if (gpu->ctx->limits.shaderLoopLimit == 0) {
        const HitComparison c = compareWithOracle(scene, rays, traceRays(*gpu->ctx, gpu->renderer, *t, rays, false), true);
        EXPECT_EQ(c.mismatches, 0u) << c.firstMismatch;
    } else {
        try {
            traceRays(*gpu->ctx, gpu->renderer, *t, rays, false);
            ADD_FAILURE() << "rays inside the cluster need more loop iterations than " << gpu->ctx->deviceName
                          << " runs; the traversal must say so";
        } catch (const Error& e) {
            EXPECT_NE(std::string(e.what()).find("loop limit"), std::string::npos) << e.what();
        }
    }
    t.reset();
    gpu.reset();
    EXPECT_EQ(validationMessageCount(), 0u);
}

// Rays from inside a closed sphere never leak through the wide tree (Embree's watertight test).
TEST(WideTraversalHard, NoRayFromInsideAClosedSphereLeaks) {
    const glm::dvec3 centre(148376.0, 1234.0, -223423.0);
    const Scene scene = hard::closedSphere(centre, 2.0, 6);
    auto gpu = buildOnGpu(scene);
    std::vector<gpu::Ray> rays = makeRays(scene, RayKind::Random, 40000, 5);
    for (gpu::Ray& r : rays) {
        r.origin = glm::vec3(centre) + 0.5f * (r.origin - glm::vec3(centre)) / std::max(1.0f, glm::length(r.origin - glm::vec3(centre)));
        r.tmax = 1e30f;
    }
    for (TreeKind tree : {TreeKind::Lbvh, TreeKind::Sah}) {
        auto t = wideTracer(*gpu, tree);
        uint32_t leaks = 0;
        for (const gpu::Hit& h : traceRays(*gpu->ctx, gpu->renderer, *t, rays, false)) leaks += h.prim == gpu::kInvalid;
        EXPECT_EQ(leaks, 0u) << treeName(tree);
    }
    gpu.reset();
    EXPECT_EQ(validationMessageCount(), 0u);
}

// --- Frames: the wide traversal's images are the stack traversal's ------------------------------

void expectFramesEqualStack(const std::string& sceneName, uint32_t width, uint32_t height) {
    const Scene scene = loadScene(scenePathOf(sceneName));
    auto gpu = buildOnGpu(scene);
    const gpu::CameraGpu camera = sceneCamera(scene, width, height);
    FrameSettings frame;
    const Image8 stack = gpu->renderFresh(camera, frame).image;
    for (TreeKind tree : {TreeKind::Lbvh, TreeKind::Sah}) {
        gpu->tracer = wideTracer(*gpu, tree);
        gpu->settings.traversal = Traversal::Wide;
        ASSERT_EQ(gpu->tracer->traversal(), Traversal::Wide);
        const BuiltScene::Rendered wide = gpu->renderFresh(camera, frame);
        ASSERT_EQ(wide.image.rgba.size(), stack.rgba.size());
        size_t differing = 0;
        for (size_t i = 0; i < stack.rgba.size(); i += 4)
            differing += std::memcmp(&wide.image.rgba[i], &stack.rgba[i], 4) != 0;
        // Ties between triangles at equal t may break otherwise in another tree: a handful of pixels.
        EXPECT_LE(differing, stack.rgba.size() / 4 / 500) << sceneName << " " << treeName(tree);
        EXPECT_GT(wide.stats.primaryRays, 0u);
    }
    gpu->useStack();
    gpu.reset();
    EXPECT_EQ(validationMessageCount(), 0u);
}

TEST(WideFrames, ImagesEqualTheStackTraversals) {
    for (const char* name : {"cornell_box", "asset:alpha_mask", "asset:cornell_box_glass", "asset:lights_three"})
        expectFramesEqualStack(name, 96, 72);
}

// An animated scene through the session: the LBVH is rebuilt and collapsed again every frame, so
// every time's image is the stack traversal's at that time (a wide tree left from the first frame
// would show the pose of t = 0).
TEST(WideFrames, AnimatedSceneCollapsesEveryFrame) {
    const Scene scene = loadScene(fixturePath("skinned"));
    ASSERT_TRUE(scene.animated);
    const gpu::CameraGpu camera = sceneCamera(scene, 64, 48);
    auto images = [&](Traversal traversal) {
        FrameSettings settings;
        settings.traversal = traversal;
        FrameSession session(lavapipeSession(scene, 64, 48), scene);
        std::vector<Image8> out;
        for (double t : {0.0, 0.4, 0.8, 1.2}) {
            session.time = t;
            const FrameStats stats = session.render(camera, settings);
            if (traversal == Traversal::Wide) {
                bool collapsed = false;
                for (const PassTime& p : stats.passes) collapsed = collapsed || p.name == "wide_collapse";
                EXPECT_TRUE(collapsed) << "time " << t << ": no collapse in the frame";
            }
            out.push_back(readFrameImage(session.ctx, session.targets));
        }
        return out;
    };
    const std::vector<Image8> stack = images(Traversal::Stack), wide = images(Traversal::Wide);
    ASSERT_EQ(stack.size(), wide.size());
    for (size_t i = 0; i < stack.size(); ++i) EXPECT_EQ(stack[i].rgba, wide[i].rgba) << "frame " << i;
    EXPECT_NE(stack.front().rgba, stack.back().rgba) << "the scene should move between the frames";
    EXPECT_EQ(validationMessageCount(), 0u);
}

class WideCorpusFrames : public ::testing::TestWithParam<SceneCase> {};

TEST_P(WideCorpusFrames, ImagesEqualTheStackTraversals) {
    CANOPY_SCENE(path, GetParam().name);
    expectFramesEqualStack(GetParam().name, 64, 48);
}

// The scenes of tools/gpu_bench_wide.sh.
INSTANTIATE_TEST_SUITE_P(Corpus, WideCorpusFrames,
                         ::testing::Values(SceneCase{"StanfordBunny"}, SceneCase{"2CylinderEngine"},
                                           SceneCase{"TransmissionTest"}, SceneCase{"MetalRoughSpheresNoTextures"}),
                         sceneCaseName);

// --- Every scene the driver's sweep covers (test_driver_gpu.cpp): the wide traversal over both
// trees against the oracle, its ties bounded by the stack traversal's on the same rays -----------

class WideSweep : public ::testing::TestWithParam<SceneCase> {};

TEST_P(WideSweep, HitsMatchTheOracle) {
    CANOPY_SCENE(path, GetParam().name);
    const Scene scene = loadScene(path);
    auto gpu = buildOnGpu(scene);
    std::vector<gpu::Ray> rays;
    uint32_t seed = 31;
    for (RayKind kind : {RayKind::Eye, RayKind::Random, RayKind::Inside, RayKind::AxisParallel}) {
        std::vector<gpu::Ray> r = makeRays(scene, kind, 2000, seed++);
        rays.insert(rays.end(), r.begin(), r.end());
    }
    std::vector<gpu::Ray> segments = makeRays(scene, RayKind::Random, 2000, 77);
    const float diag = glm::length(scene.boundsMax - scene.boundsMin);
    for (size_t i = 0; i < segments.size(); ++i) segments[i].tmax = diag * (0.05f + 0.5f * float(i % 7) / 7.0f);
    const HitComparison stack = compareWithOracle(scene, rays, gpu->trace(rays, false), true);
    for (TreeKind tree : {TreeKind::Lbvh, TreeKind::Sah}) {
        auto t = wideTracer(*gpu, tree);
        FrameSettings s;
        FrameStats ignored;
        t->prepare(s, uint32_t(rays.size()), ignored);
        const HitComparison c = compareWithOracle(scene, rays, traceRays(*gpu->ctx, gpu->renderer, *t, rays, false), true);
        EXPECT_EQ(c.mismatches, 0u) << treeName(tree) << ": " << c.firstMismatch;
        EXPECT_LE(c.ties, 2 * stack.ties + c.rays / 100) << treeName(tree) << ": ties beyond the stack traversal's";
        if (!scene.triangles.empty()) {
            EXPECT_GT(c.hits, c.rays / 50) << "too few rays hit anything";
        }
        const HitComparison a = compareWithOracle(scene, segments, traceRays(*gpu->ctx, gpu->renderer, *t, segments, true), false);
        EXPECT_EQ(a.mismatches, 0u) << treeName(tree) << " any hit: " << a.firstMismatch;
        EXPECT_EQ(reference::validateWideBvh(readbackWide(*gpu->ctx, *wideCollapseOf(*t)), scene.triangles), "") << treeName(tree);
    }
    gpu.reset();
    EXPECT_EQ(validationMessageCount(), 0u);
}

INSTANTIATE_TEST_SUITE_P(
    Project, WideSweep,
    ::testing::Values(SceneCase{"cornell_box"}, SceneCase{"asset:alpha_mask"}, SceneCase{"asset:cornell_box_glass"},
                      SceneCase{"asset:glass_prism"}, SceneCase{"asset:glass_slab"}, SceneCase{"asset:lights_three"},
                      SceneCase{"asset:vertex_colors"}, SceneCase{"fixture:trs_animation"}, SceneCase{"fixture:skinned"},
                      SceneCase{"fixture:morph"}, SceneCase{"fixture:sparse"}, SceneCase{"fixture:negative_scale"},
                      SceneCase{"fixture:cameras"}, SceneCase{"fixture:lights"}, SceneCase{"fixture:box"},
                      SceneCase{"fixture:triangle"}, SceneCase{"fixture:textured"}, SceneCase{"fixture:spheres"}),
    sceneCaseName);

INSTANTIATE_TEST_SUITE_P(
    Corpus, WideSweep,
    ::testing::Values(SceneCase{"2CylinderEngine"}, SceneCase{"AnimatedMorphCube"}, SceneCase{"AnimatedTriangle"},
                      SceneCase{"Avocado"}, SceneCase{"Box"}, SceneCase{"BoxAnimated"}, SceneCase{"BoxInterleaved"},
                      SceneCase{"BoxTextured"}, SceneCase{"Cameras"}, SceneCase{"CesiumMan"}, SceneCase{"CesiumMilkTruck"},
                      SceneCase{"CornellBox"}, SceneCase{"Duck"}, SceneCase{"LightsPunctualLamp"},
                      SceneCase{"MeshPrimitiveModes"}, SceneCase{"MetalRoughSpheresNoTextures"},
                      SceneCase{"NegativeScaleTest"}, SceneCase{"OrientationTest"}, SceneCase{"RiggedSimple"},
                      SceneCase{"SimpleMorph"}, SceneCase{"SimpleSparseAccessor"}, SceneCase{"StanfordBunny"},
                      SceneCase{"TextureCoordinateTest"}, SceneCase{"TransmissionRoughnessTest"},
                      SceneCase{"TransmissionTest"}, SceneCase{"Triangle"}, SceneCase{"WaterBottle"}),
    sceneCaseName);

} // namespace
