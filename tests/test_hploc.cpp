// The H-PLOC builder (--bvh hploc; C. Benthin, D. Meister, J. Barczak, R. Mehalwal, J. Tsakok,
// A. Kensler, "H-PLOC: Hierarchical Parallel Locally-Ordered Clustering for Bounding Volume
// Hierarchy Construction", HPG 2024): the CPU oracle (engine/reference/cpu_hploc.cpp) is valid and
// keeps its lists within a workgroup; the GPU tree equals it bit for bit on 0, 1, 2, odd and large
// counts, hard cases, project and corpus scenes and other radii; the build is one dispatch after
// the leaves (fewer than the LBVH's and far fewer than PLOC's); its SAH cost beats the LBVH's
// where Morton order is poor; the stack and wide traversals over it give the brute-force hits; an
// animated scene rebuilds it every frame.
#include <gtest/gtest.h>
#include <cstdio>
#include <cstdlib>
#include <map>
#include "engine/frame/session.h"
#include "engine/frame/tunables.h"
#include "engine/reference/cpu_hploc.h"
#include "engine/reference/cpu_ploc.h"
#include "engine/reference/cpu_sah.h"
#include "engine/scene/generated_scene.h"
#include "engine/scene/hard_cases.h"
#include "shaders/shared/hploc_args.h"
#include "support/built_scene.h"
#include "support/bvh_compare.h"
#include "support/cluster_scenes.h"
#include "support/ray_sets.h"
#include "support/test_support.h"

using namespace canopy;
using namespace canopy::test;

namespace {

/// The tracer of `traversal` over the H-PLOC tree of the built scene, its build recorded and run.
std::unique_ptr<Tracer> hplocTracer(BuiltScene& gpu, Traversal traversal, uint32_t maxRays = 1) {
    auto t = makeTracer(TracerInputs{gpu.ctx, &gpu.renderer, &gpu.scene, &gpu.lbvh, false}, traversal, TreeKind::Hploc);
    EXPECT_EQ(t->tree(), TreeKind::Hploc);
    FrameSettings s;
    s.traversal = traversal;
    s.tree = TreeKind::Hploc;
    t->fit(s);
    EXPECT_TRUE(t->stale()) << "the session's LBVH is not an H-PLOC tree";
    VkCommandBuffer cmd = beginCommands(*gpu.ctx);
    resetPassTimer(cmd, gpu.renderer.timer);
    t->recordBuild(cmd);
    submitAndWait(*gpu.ctx, cmd);
    EXPECT_FALSE(t->stale());
    FrameStats ignored;
    t->prepare(s, maxRays, ignored);
    return t;
}

/// The GPU's H-PLOC tree of the scene equals the oracle's bit for bit and is valid; returns it.
reference::Bvh expectGpuEqualsOracle(const Scene& scene, const std::string& what, const reference::LbvhOptions& options = {},
                                     uint32_t radius = gpu::kHplocRadius) {
    auto gpu = buildOnGpu(scene, options);
    gpu->builder.hploc = createGpuHploc(*gpu->ctx, gpu->builder.maxTriangles);
    gpu->builder.hploc.radius = radius;
    auto tracer = hplocTracer(*gpu, Traversal::Stack);
    reference::Bvh g = readbackBuiltBvh(*gpu->ctx, gpu->builder, gpu->scene.triangleCount);
    const reference::Bvh c = reference::buildHploc(scene.triangles, options, radius);
    expectSameBvh(g, c, what);
    EXPECT_EQ(reference::validateBvh(g, scene.triangles), "") << what;
    tracer.reset();
    gpu.reset();
    EXPECT_EQ(validationMessageCount(), 0u) << what;
    return g;
}

// --- CPU: the oracle itself ----------------------------------------------------------------------

TEST(HplocCpu, TheTreeIsValidAndEveryListFitsTheWorkgroup) {
    for (const Scene& scene : {soupScene(5000, 3), sliverScene(3000, 4), hard::needlesAndDegenerates(4000, 5),
                               hard::sharedCentroid(2000, glm::vec3(0.25f, -0.5f, 2.0f), 9), hard::wideExtents(),
                               soupScene(17, 2), soupScene(33, 3)}) {
        for (uint32_t radius : {1u, 8u, gpu::kHplocRadius}) {
            reference::HplocBuildInfo info;
            const reference::Bvh bvh = reference::buildHploc(scene.triangles, {}, radius, &info);
            const std::string what = std::to_string(scene.triangles.size()) + " triangles, radius " + std::to_string(radius);
            EXPECT_EQ(reference::validateBvh(bvh, scene.triangles), "") << what;
            EXPECT_EQ(bvh.nodes.size() + 1, bvh.leaves.size()) << what;
            EXPECT_LE(info.maxList, gpu::kHplocCapacity) << what;
            EXPECT_GE(info.merges, 1u) << what; // at least the root's
        }
    }
}

// The same leaves give the same tree whatever the leaf options, and a tree from other leaf
// options is valid too (the keys' shift is the leaves pass's).
TEST(HplocCpu, LeafOptionsGiveValidTrees) {
    const Scene scene = soupScene(20000, 12);
    for (uint32_t leafBits : {18u, 30u})
        for (uint32_t leafSize : {1u, 4u, 16u}) {
            reference::LbvhOptions o;
            o.leafBits = leafBits;
            o.maxLeafSize = leafSize;
            EXPECT_EQ(reference::validateBvh(reference::buildHploc(scene.triangles, o, gpu::kHplocRadius), scene.triangles), "")
                << "leaf bits " << leafBits << ", leaf size " << leafSize;
        }
}

// The SAH cost table of docs/benchmarks.md (Ct = Ci = 1): LBVH, PLOC, H-PLOC and the CPU binned
// SAH. H-PLOC must keep most of PLOC's gain over the LBVH on each scene (the asserted bound:
// at most a quarter of PLOC's gain lost, and never worse than the LBVH).
TEST(HplocCpu, SahCostTable) {
    std::vector<std::pair<std::string, Scene>> scenes;
    scenes.emplace_back("slivers 30000", sliverScene(30000, 6));
    for (const char* name : {"StanfordBunny", "2CylinderEngine", "TransmissionTest", "MetalRoughSpheresNoTextures"})
        if (std::string path = corpusScene(name); !path.empty()) scenes.emplace_back(name, loadScene(path));
    // The 10^6-triangle scenes of the table (about a minute on two cores): CANOPY_SAH_TABLE_BIG=1.
    if (std::getenv("CANOPY_SAH_TABLE_BIG"))
        for (const char* name : {"soup:1000000", "skinned:1000000"}) scenes.emplace_back(name, loadAnyScene(name));
    std::printf("| scene | triangles | LBVH | PLOC | H-PLOC | CPU binned SAH |\n|---|---:|---:|---:|---:|---:|\n");
    for (const auto& [name, scene] : scenes) {
        const double lbvh = reference::bvhStats(reference::buildLbvh(scene.triangles, {})).sahCost;
        const double ploc = reference::bvhStats(reference::buildPloc(scene.triangles, {}, gpu::kPlocRadius)).sahCost;
        const reference::Bvh h = reference::buildHploc(scene.triangles, {}, gpu::kHplocRadius);
        const double hploc = reference::bvhStats(h).sahCost;
        const double sah = reference::bvhStats(reference::buildBinnedSah(scene.triangles)).sahCost;
        std::printf("| %s | %zu | %.1f | %.1f | %.1f | %.1f |\n", name.c_str(), scene.triangles.size(), lbvh, ploc, hploc, sah);
        EXPECT_EQ(reference::validateBvh(h, scene.triangles), "") << name;
        EXPECT_LE(hploc, lbvh) << name;
        if (ploc < lbvh) {
            EXPECT_LE(hploc - ploc, 0.25 * (lbvh - ploc)) << name << ": H-PLOC lost most of PLOC's gain";
        }
    }
}

// --- GPU: the build equals the oracle --------------------------------------------------------------

TEST(HplocGpu, SizesEqualTheOracle) {
    // 0, 1, 2, odd counts; 17 and 33 leaves cross the threshold once and twice; 65537 needs a
    // second row of workgroups' worth of climbing.
    for (uint32_t n : {0u, 1u, 2u, 3u, 5u, 17u, 33u, 1000u, 1025u, 65537u})
        expectGpuEqualsOracle(soupScene(n, n + 7), "soup " + std::to_string(n));
    reference::LbvhOptions big;
    big.maxLeafSize = 16;
    big.leafBits = 18;
    expectGpuEqualsOracle(soupScene(20000, 12), "leaf bits 18, leaves up to 16", big);
    reference::LbvhOptions single;
    single.maxLeafSize = 1;
    expectGpuEqualsOracle(soupScene(5000, 13), "one triangle per leaf", single);
}

TEST(HplocGpu, OtherRadiiEqualTheOracle) {
    const Scene scene = sliverScene(8000, 14);
    for (uint32_t radius : {1u, 3u, 8u}) expectGpuEqualsOracle(scene, "radius " + std::to_string(radius), {}, radius);
}

TEST(HplocGpu, HardCasesEqualTheOracle) {
    expectGpuEqualsOracle(hard::closedSphere({148376.0, 1234.0, -223423.0}, 2.0, 5), "far_sphere");
    expectGpuEqualsOracle(hard::subdividedSquare(4096, 3), "subdivided_square");
    expectGpuEqualsOracle(hard::box({1000.25f, -3.5f, 7.0f}, {1003.0f, 2.0f, 7.125f}), "offset_box");
    expectGpuEqualsOracle(hard::needlesAndDegenerates(20000, 5), "needles_degenerate");
    expectGpuEqualsOracle(hard::sharedCentroid(3000, glm::vec3(0.25f, -0.5f, 2.0f), 9), "shared_centroid");
    expectGpuEqualsOracle(hard::groundPlaneWithTinyObject(1000.0f, 0.01f), "ground_tiny_object");
    expectGpuEqualsOracle(hard::wideExtents(), "wide_extents");
    expectGpuEqualsOracle(sliverScene(30000, 6), "slivers");
}

TEST(HplocGpu, ProjectAndCorpusScenesEqualTheOracle) {
    for (const char* name : {"cornell_box", "asset:cornell_box_glass", "asset:alpha_mask", "fixture:primitive_modes"})
        expectGpuEqualsOracle(loadScene(scenePathOf(name)), name);
    for (const char* name : {"StanfordBunny", "2CylinderEngine", "TransmissionTest"}) {
        CANOPY_SCENE(path, name);
        expectGpuEqualsOracle(loadScene(path), name);
    }
}

// The build's dispatches as recorded (the pass timer's count per pass): H-PLOC is the leaves
// passes plus one, fewer than the LBVH's (its hierarchy and bounds passes) and far fewer than
// PLOC's recorded iterations.
TEST(HplocGpu, OneDispatchAfterTheLeaves) {
    const Scene scene = soupScene(65537, 31);
    auto gpu = buildOnGpu(scene);
    std::map<TreeKind, uint32_t> dispatches;
    for (TreeKind tree : {TreeKind::Lbvh, TreeKind::Ploc, TreeKind::Hploc}) {
        VkCommandBuffer cmd = beginCommands(*gpu->ctx);
        resetPassTimer(cmd, gpu->renderer.timer);
        recordBvhBuild(*gpu->ctx, cmd, gpu->renderer.timer, gpu->builder, gpu->scene.triangles.address,
                       gpu->scene.triangleCount, tree);
        submitAndWait(*gpu->ctx, cmd);
        uint32_t total = 0, named = 0;
        for (size_t i = 0; i < gpu->renderer.timer.used; ++i) {
            total += gpu->renderer.timer.dispatches[i];
            if (gpu->renderer.timer.names[i] == "hploc") named += gpu->renderer.timer.dispatches[i];
        }
        dispatches[tree] = total;
        if (tree == TreeKind::Hploc) {
            EXPECT_EQ(named, 1u) << "H-PLOC's own passes";
        }
        std::printf("%s: %u dispatches for 65537 triangles\n", treeName(tree), total);
    }
    EXPECT_EQ(dispatches[TreeKind::Hploc] + 1, dispatches[TreeKind::Lbvh]) << "the leaves passes + 1 against + hierarchy + bounds";
    EXPECT_LT(10 * dispatches[TreeKind::Hploc], dispatches[TreeKind::Ploc]);
    const reference::Bvh g = readbackBuiltBvh(*gpu->ctx, gpu->builder, gpu->scene.triangleCount);
    expectSameBvh(g, reference::buildHploc(scene.triangles, {}, gpu::kHplocRadius), "after the other builds");
    gpu.reset();
    EXPECT_EQ(validationMessageCount(), 0u);
}

// --- Quality: cheaper than the LBVH where Morton order is poor ---------------------------------------

TEST(HplocGpu, SliversCostLessThanTheLbvhBySah) {
    const Scene scene = sliverScene(30000, 6);
    const reference::Bvh h = expectGpuEqualsOracle(scene, "slivers");
    const double hplocSah = reference::bvhStats(h).sahCost;
    const double lbvhSah = reference::bvhStats(reference::buildLbvh(scene.triangles, {})).sahCost;
    std::printf("slivers: SAH cost LBVH %.1f, H-PLOC %.1f\n", lbvhSah, hplocSah);
    EXPECT_LT(hplocSah, 0.8 * lbvhSah);
}

// --- Traversals over the H-PLOC tree ---------------------------------------------------------------

void expectHitsMatchOracle(const Scene& scene, Traversal traversal, const std::string& what, uint32_t perKind) {
    auto gpu = buildOnGpu(scene);
    auto t = hplocTracer(*gpu, traversal, perKind);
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

TEST(HplocTraversal, StackHitsMatchTheBruteForce) {
    expectHitsMatchOracle(loadScene(scenePathOf("asset:cornell_box_glass")), Traversal::Stack, "cornell_box_glass", 3000);
    expectHitsMatchOracle(loadScene(scenePathOf("asset:alpha_mask")), Traversal::Stack, "alpha_mask", 3000);
    expectHitsMatchOracle(hard::needlesAndDegenerates(20000, 5), Traversal::Stack, "needles_degenerate", 3000);
    expectHitsMatchOracle(hard::closedSphere({148376.0, 1234.0, -223423.0}, 2.0, 5), Traversal::Stack, "far_sphere", 3000);
    expectHitsMatchOracle(hard::groundPlaneWithTinyObject(1000.0f, 0.01f), Traversal::Stack, "ground_tiny_object", 3000);
}

TEST(HplocTraversal, WideHitsMatchTheBruteForce) {
    expectHitsMatchOracle(loadScene(scenePathOf("asset:cornell_box_glass")), Traversal::Wide, "cornell_box_glass", 3000);
    expectHitsMatchOracle(hard::needlesAndDegenerates(20000, 5), Traversal::Wide, "needles_degenerate", 3000);
}

TEST(HplocTraversal, CorpusHitsMatchTheBruteForce) {
    CANOPY_SCENE(path, "2CylinderEngine");
    const Scene scene = loadScene(path);
    expectHitsMatchOracle(scene, Traversal::Stack, "2CylinderEngine stack", 2000);
    expectHitsMatchOracle(scene, Traversal::Wide, "2CylinderEngine wide", 2000);
}

// --- The session: --bvh hploc on an animated scene, rebuilt every frame ------------------------------

TEST(HplocSession, AnAnimatedSceneRebuildsTheTreeEveryFrame) {
    const Scene scene = loadAnyScene("skinned:3000");
    ASSERT_TRUE(scene.animated);
    const uint32_t w = 24, h = 20;
    FrameSession session(lavapipeSession(scene, w, h), scene);
    const gpu::CameraGpu cam = sceneCamera(scene, w, h);
    for (Traversal traversal : {Traversal::Stack, Traversal::Wide}) {
        FrameSettings settings;
        settings.traversal = traversal;
        settings.tree = TreeKind::Hploc;
        std::vector<reference::Bvh> trees;
        for (double t : {0.25, 1.5}) {
            session.time = t;
            session.render(cam, settings);
            ASSERT_EQ(session.tracer()->tree(), TreeKind::Hploc);
            EXPECT_TRUE(session.tracer()->stale()) << "an animated scene builds again next frame";
            const auto triangles = readbackVector<gpu::Triangle>(session.ctx, session.scene.triangles, session.scene.triangleCount);
            const reference::Bvh g = readbackBuiltBvh(session.ctx, session.lbvh.builder, session.scene.triangleCount);
            expectSameBvh(g, reference::buildHploc(triangles, {}, gpu::kHplocRadius), "skinned at " + std::to_string(t));
            EXPECT_EQ(reference::validateBvh(g, triangles), "");
            trees.push_back(g);
        }
        EXPECT_FALSE(trees[0].boundsMin == trees[1].boundsMin && trees[0].boundsMax == trees[1].boundsMax &&
                     trees[0].primIndices == trees[1].primIndices)
            << "the pose did not move between the two times";
        EXPECT_EQ(session.treeJson(settings, 0)[traversal == Traversal::Wide ? "binary" : "structure"], "hploc");
    }
    EXPECT_EQ(validationMessageCount(), 0u);
}

TEST(HplocSession, TreeletsAndTheDriverRefuseIt) {
    Tunables values;
    values.settings.tree = TreeKind::Hploc;
    for (Traversal traversal : {Traversal::Treelet, Traversal::Driver}) {
        values.settings.traversal = traversal;
        try {
            checkTunables(values);
            FAIL() << "--bvh hploc with traversal " << int(traversal);
        } catch (const Error& e) {
            EXPECT_NE(std::string(e.what()).find("--bvh: hploc"), std::string::npos) << e.what();
        }
    }
    values.settings.traversal = Traversal::Wide;
    EXPECT_NO_THROW(checkTunables(values));
}

} // namespace
