// The SBVH (--bvh sbvh; Stich, Friedrich and Dietrich 2009, "Spatial Splits in Bounding Volume
// Hierarchies"; engine/reference/cpu_sbvh.cpp): valid with triangles shared by leaves (every
// triangle covered by its leaves' boxes), shadow-transmit triangles never split, cheaper by the SAH
// measure than the binned SAH tree on slivers and on 2CylinderEngine, the brute force's hits
// through the CPU and the GPU stack traversals, transmissive shadows as the CPU reference renders
// them, and the combinations it cannot be traced by refused with one line.
#include <gtest/gtest.h>
#include <cstdio>
#include <random>
#include "engine/core/error.h"
#include "engine/frame/session.h"
#include "engine/frame/tunables.h"
#include "engine/reference/brute_force.h"
#include "engine/reference/cpu_render.h"
#include "engine/reference/cpu_sah.h"
#include "engine/scene/hard_cases.h"
#include "support/built_scene.h"
#include "support/cluster_scenes.h"
#include "support/image_tolerance.h"
#include "support/ray_sets.h"
#include "support/reference_settings.h"
#include "support/shading_scenes.h"
#include "support/test_support.h"

using namespace canopy;
using namespace canopy::test;
namespace ref = canopy::reference;

namespace {


std::vector<std::pair<std::string, Scene>> hardScenes() {
    std::vector<std::pair<std::string, Scene>> s;
    s.emplace_back("subdivided_square", hard::subdividedSquare(4096, 3));
    s.emplace_back("offset_box", hard::box({1000.25f, -3.5f, 7.0f}, {1003.0f, 2.0f, 7.125f}));
    s.emplace_back("needles_degenerate", hard::needlesAndDegenerates(6000, 5));
    s.emplace_back("shared_centroid", hard::sharedCentroid(3000, glm::vec3(0.25f, -0.5f, 2.0f), 9));
    s.emplace_back("ground_tiny_object", hard::groundPlaneWithTinyObject(1000.0f, 0.01f));
    s.emplace_back("wide_extents", hard::wideExtents());
    s.emplace_back("far_sphere", hard::closedSphere({148376.0, 1234.0, -223423.0}, 2.0, 5));
    s.emplace_back("slivers", sliverScene(8000, 6));
    return s;
}

/// How many times each triangle is referenced.
std::vector<uint32_t> referenceCounts(const ref::Bvh& bvh, size_t triangles) {
    std::vector<uint32_t> c(triangles, 0);
    for (uint32_t p : bvh.primIndices) ++c.at(p);
    return c;
}

// --- the tree -----------------------------------------------------------------------------------

TEST(Sbvh, ValidTreesWithSharedTrianglesWithinTheReferenceBudget) {
    for (const auto& [name, scene] : hardScenes())
        for (uint32_t leaf : {1u, 4u}) {
            SCOPED_TRACE(name + " leaf " + std::to_string(leaf));
            ref::SahOptions o = ref::sbvhOptions();
            o.maxLeafSize = leaf;
            const ref::Bvh bvh = ref::buildSbvh(scene.triangles, o);
            ASSERT_EQ(ref::validateBvh(bvh, scene.triangles, true), "");
            const size_t n = scene.triangles.size();
            EXPECT_LE(bvh.primIndices.size(), size_t(double(n) * o.maxReferenceRatio) + 1);
            EXPECT_LE(ref::bvhStats(bvh).maxLeafSize, leaf);
            EXPECT_LT(ref::bvhStats(bvh).depth, gpu::kStackSize);
            for (uint32_t c : referenceCounts(bvh, n)) ASSERT_GE(c, 1u);
        }
    // The slivers are split: more references than triangles, and the plain validator says so.
    const Scene slivers = sliverScene(8000, 6);
    const ref::Bvh bvh = ref::buildSbvh(slivers.triangles, ref::sbvhOptions());
    EXPECT_GT(bvh.primIndices.size(), slivers.triangles.size() * 11 / 10);
    EXPECT_NE(ref::validateBvh(bvh, slivers.triangles), "");
    // Without spatial splits the builder is the binned SAH tree, reference for reference.
    ref::SahOptions off = ref::sbvhOptions();
    off.maxReferenceRatio = 1.0f;
    const ref::Bvh none = ref::buildSbvh(slivers.triangles, off);
    EXPECT_EQ(none.primIndices.size(), slivers.triangles.size());
    EXPECT_EQ(ref::validateBvh(none, slivers.triangles), "");
    EXPECT_EQ(ref::buildSbvh({}).root, gpu::kInvalid);
}

// The subtrees built on threads and stitched give the one thread's tree: the same leaves in the
// same order over the same references.
TEST(Sbvh, ThreadsBuildTheOneThreadsTree) {
    const Scene slivers = sliverScene(40000, 12);
    ref::SahOptions one = ref::sbvhOptions(), four = ref::sbvhOptions();
    one.threads = 1;
    four.threads = 4;
    const ref::Bvh a = ref::buildSbvh(slivers.triangles, one), b = ref::buildSbvh(slivers.triangles, four);
    ASSERT_EQ(ref::validateBvh(b, slivers.triangles, true), "");
    ASSERT_GT(a.primIndices.size(), slivers.triangles.size());
    EXPECT_EQ(a.primIndices, b.primIndices);
    ASSERT_EQ(a.leaves.size(), b.leaves.size());
    for (size_t k = 0; k < a.leaves.size(); ++k) {
        ASSERT_EQ(a.leaves[k].first, b.leaves[k].first) << k;
        ASSERT_EQ(a.leaves[k].count, b.leaves[k].count) << k;
        ASSERT_TRUE(a.leaves[k].bmin == b.leaves[k].bmin && a.leaves[k].bmax == b.leaves[k].bmax) << k;
    }
    EXPECT_NEAR(ref::bvhStats(a).sahCost, ref::bvhStats(b).sahCost, 1e-9 * ref::bvhStats(a).sahCost); // summed in another node order
    EXPECT_EQ(ref::bvhStats(a).depth, ref::bvhStats(b).depth);
}

TEST(Sbvh, TheValidatorFindsAnUncoveredTriangle) {
    const Scene slivers = sliverScene(2000, 3);
    ref::Bvh bvh = ref::buildSbvh(slivers.triangles, ref::sbvhOptions());
    ASSERT_EQ(ref::validateBvh(bvh, slivers.triangles, true), "");
    // Shrink one leaf that shares a triangle with another leaf (and its parent's box with it):
    // the part of the shared triangle it held is now in no leaf's box.
    const std::vector<uint32_t> counts = referenceCounts(bvh, slivers.triangles.size());
    size_t k = 0;
    while (k < bvh.leaves.size() && counts[bvh.primIndices[bvh.leaves[k].first]] < 2) ++k;
    ASSERT_LT(k, bvh.leaves.size()) << "no leaf shares a triangle";
    gpu::BvhLeaf& leaf = bvh.leaves[k];
    const glm::vec3 mid = (leaf.bmin + leaf.bmax) * 0.5f;
    leaf.bmin = leaf.bmax = mid;
    const uint32_t parent = bvh.leafParent[k];
    if (parent != gpu::kInvalid) {
        gpu::BvhNode& p = bvh.nodes[parent];
        if (p.left == (gpu::kLeafBit | k)) p.lmin = p.lmax = mid;
        else p.rmin = p.rmax = mid;
    }
    EXPECT_NE(ref::validateBvh(bvh, slivers.triangles, true), "");
}

// Shadow-transmit triangles are in one leaf each; alpha-masked and single-sided ones are split
// like the rest (meeting one twice changes nothing: cpu_sbvh.cpp).
TEST(Sbvh, ShadowTransmitTrianglesAreNeverSplit) {
    Scene slivers = sliverScene(6000, 8);
    for (size_t i = 0; i < slivers.triangles.size(); i += 2)
        slivers.triangles[i].flags = i % 3 == 0 ? gpu::kTriangleShadowTransmit : i % 3 == 1 ? gpu::kTriangleAlphaMask : gpu::kTriangleCullBack;
    const ref::Bvh bvh = ref::buildSbvh(slivers.triangles, ref::sbvhOptions());
    ASSERT_EQ(ref::validateBvh(bvh, slivers.triangles, true), "");
    const std::vector<uint32_t> counts = referenceCounts(bvh, slivers.triangles.size());
    uint32_t split = 0, maskedSplit = 0;
    for (size_t i = 0; i < counts.size(); ++i) {
        if (slivers.triangles[i].flags & gpu::kTriangleShadowTransmit) {
            ASSERT_EQ(counts[i], 1u) << "shadow-transmit triangle " << i;
        }
        split += counts[i] > 1;
        maskedSplit += counts[i] > 1 && (slivers.triangles[i].flags & (gpu::kTriangleAlphaMask | gpu::kTriangleCullBack));
    }
    EXPECT_GT(split, 100u) << "the slivers are split";
    EXPECT_GT(maskedSplit, 30u) << "alpha-masked and single-sided slivers are split too";
}

TEST(Sbvh, CheaperThanTheBinnedSahTreeOnSlivers) {
    const Scene slivers = sliverScene(30000, 6);
    const double binned = ref::bvhStats(ref::buildBinnedSah(slivers.triangles)).sahCost;
    const ref::Bvh sbvh = ref::buildSbvh(slivers.triangles, ref::sbvhOptions());
    const double split = ref::bvhStats(sbvh).sahCost;
    std::printf("slivers: SAH cost binned %.1f, SBVH %.1f (%zu references, %zu triangles)\n", binned, split,
                sbvh.primIndices.size(), slivers.triangles.size());
    EXPECT_LT(split, 0.8 * binned);
}

TEST(Sbvh, CheaperThanTheBinnedSahTreeOn2CylinderEngine) {
    CANOPY_SCENE(path, "2CylinderEngine");
    const Scene scene = loadScene(path);
    const double binned = ref::bvhStats(ref::buildBinnedSah(scene.triangles)).sahCost;
    const ref::Bvh sbvh = ref::buildSbvh(scene.triangles, ref::sbvhOptions());
    ASSERT_EQ(ref::validateBvh(sbvh, scene.triangles, true), "");
    const double split = ref::bvhStats(sbvh).sahCost;
    std::printf("2CylinderEngine: SAH cost binned %.1f, SBVH %.1f (%zu references, %zu triangles)\n", binned, split,
                sbvh.primIndices.size(), scene.triangles.size());
    EXPECT_LT(split, 0.9 * binned);
}

TEST(Sbvh, CpuTraversalGivesTheBruteForceHits) {
    for (const auto& [name, scene] : hardScenes()) {
        const ref::Bvh bvh = ref::buildSbvh(scene.triangles, ref::sbvhOptions());
        uint32_t seed = 1;
        for (RayKind kind : {RayKind::Eye, RayKind::Random, RayKind::Inside, RayKind::AxisParallel})
            for (const gpu::Ray& r : makeRays(scene, kind, 400, seed++)) {
                const ref::RefHit a = ref::closestHitBvh(bvh, scene.triangles, r), b = ref::closestHit(scene.triangles, r);
                ASSERT_EQ(a.prim, b.prim) << name << " kind " << int(kind);
                if (b.prim != gpu::kInvalid) {
                    ASSERT_EQ(a.t, b.t) << name;
                }
                ASSERT_EQ(ref::anyHitBvh(bvh, scene.triangles, r), ref::anyHit(scene.triangles, r)) << name;
            }
    }
}

// --- the GPU stack traversal over the SBVH ---------------------------------------------------------

std::unique_ptr<Tracer> sbvhTracer(BuiltScene& gpu, uint32_t maxRays) {
    auto t = makeTracer(TracerInputs{gpu.ctx, &gpu.renderer, &gpu.scene, &gpu.lbvh, false}, Traversal::Stack, TreeKind::Sbvh);
    EXPECT_EQ(t->tree(), TreeKind::Sbvh);
    FrameSettings s;
    s.tree = TreeKind::Sbvh;
    t->fit(s);
    FrameStats ignored;
    t->prepare(s, maxRays, ignored);
    return t;
}

TEST(SbvhGpu, StackHitsMatchTheBruteForce) {
    for (const auto& [name, scene] : hardScenes()) {
        SCOPED_TRACE(name);
        auto gpu = buildOnGpu(scene);
        const uint32_t perKind = 1500;
        auto t = sbvhTracer(*gpu, perKind);
        const nlohmann::json tree = t->treeJson(0);
        EXPECT_EQ(tree["structure"], "sbvh");
        if (name == "slivers") {
            EXPECT_GT(tree["references"].get<size_t>(), scene.triangles.size()) << "spatial splits made";
        }
        uint32_t seed = 1, hits = 0, rays = 0;
        for (RayKind kind : {RayKind::Eye, RayKind::Random, RayKind::Inside, RayKind::AxisParallel}) {
            const std::vector<gpu::Ray> r = makeRays(scene, kind, perKind, seed++);
            const HitComparison c = compareWithOracle(scene, r, traceRays(*gpu->ctx, gpu->renderer, *t, r, false), true);
            EXPECT_EQ(c.mismatches, 0u) << "kind " << int(kind) << ": " << c.firstMismatch;
            hits += c.hits;
            rays += c.rays;
        }
        EXPECT_GT(hits, rays / (name == "slivers" ? 50 : 10)) << "too few rays hit anything"; // slivers are 10^-3 wide
        std::vector<gpu::Ray> segments = makeRays(scene, RayKind::Random, perKind, 99);
        const float diag = glm::length(scene.boundsMax - scene.boundsMin);
        for (size_t i = 0; i < segments.size(); ++i) segments[i].tmax = diag * (0.05f + 0.5f * float(i % 7) / 7.0f);
        const HitComparison a = compareWithOracle(scene, segments, traceRays(*gpu->ctx, gpu->renderer, *t, segments, true), false);
        EXPECT_EQ(a.mismatches, 0u) << "any hit: " << a.firstMismatch;
        t.reset();
        gpu.reset();
        EXPECT_EQ(validationMessageCount(), 0u);
    }
}

// Shadow rays multiply the transmittance of every transmissive hit in one traversal: over the
// SBVH (its glass never split, the rest split where it pays) the image is the CPU reference's, and
// the binned SAH tree's. Returns the SBVH's references.
size_t expectShadowsMatchTheReference(const Scene& scene, const std::string& what) {
    EXPECT_TRUE(scene.features.shadowTransmit) << what;
    const uint32_t w = 64, h = 64;
    const gpu::CameraGpu cam = sceneCamera(scene, w, h);
    FrameSettings sbvh;
    sbvh.tree = TreeKind::Sbvh;
    const ref::CpuRender cpu = ref::renderReference(scene, cam, cpuSettings(sbvh));
    FrameSession session(lavapipeSession(scene, w, h), scene);
    const FrameStats stats = session.render(cam, sbvh);
    const Image8 image = readFrameImage(session.ctx, session.targets);
    EXPECT_EQ(session.tracer()->tree(), TreeKind::Sbvh) << what;
    const nlohmann::json tree = session.treeJson(sbvh, 0);
    EXPECT_EQ(tree["structure"], "sbvh") << what;
    const ImageMetrics m = compareImages(image, cpu.image, kPixelThreshold);
    const size_t refs = tree["references"].get<size_t>();
    std::printf("%s over the SBVH (%zu references, %zu triangles): %s\n", what.c_str(), refs, scene.triangles.size(),
                metricsText(m).c_str());
    EXPECT_TRUE(m.fractionOver < kMaxFractionOver && m.rmse < kMaxRmse) << what << ": " << metricsText(m);
    EXPECT_EQ(stats.shadowRays, cpu.rays.shadow) << what;
    FrameSettings sah;
    sah.tree = TreeKind::Sah;
    session.render(cam, sah);
    expectSameImage(image, readFrameImage(session.ctx, session.targets), what + ", SBVH against binned SAH");
    if (std::getenv("CANOPY_SBVH_DUMP")) writePng(binaryPath("test-output") + "/sbvh_" + what + ".png", image);
    EXPECT_EQ(validationMessageCount(), 0u) << what;
    return refs;
}

TEST(SbvhGpu, TransmissiveShadowsMatchTheReference) {
    expectShadowsMatchTheReference(withoutEnvironment(loadScene(sourcePath("assets/glass_lantern.gltf"))), "glass_lantern");
}

// TransmissionTest: glass spheres on a split-worthy base (its SBVH has more references than triangles).
TEST(SbvhGpu, TransmissiveShadowsMatchTheReferenceOnTransmissionTest) {
    CANOPY_SCENE(path, "TransmissionTest");
    const Scene scene = loadScene(path);
    EXPECT_GT(expectShadowsMatchTheReference(scene, "TransmissionTest"), scene.triangles.size()) << "spatial splits made";
}

TEST(SbvhGpu, OtherTraversalsAndAnimatedScenesAreOneLineErrors) {
    for (Traversal t : {Traversal::Wide, Traversal::Treelet, Traversal::Driver}) {
        Tunables v;
        v.settings.tree = TreeKind::Sbvh;
        v.settings.traversal = t;
        try {
            checkTunables(v);
            FAIL() << "--bvh sbvh with traversal " << int(t);
        } catch (const Error& e) {
            const std::string what = e.what();
            EXPECT_NE(what.find("--bvh: sbvh is traced by --traversal stack only"), std::string::npos) << what;
            EXPECT_EQ(what.find('\n'), std::string::npos) << what;
        }
    }
    const Scene scene = loadScene(fixturePath("skinned"));
    ASSERT_TRUE(scene.animated);
    FrameSession session(lavapipeSession(scene, 16, 16), scene);
    FrameSettings s;
    s.tree = TreeKind::Sbvh;
    try {
        session.render(sceneCamera(scene, 16, 16), s);
        FAIL() << "an animated scene traced through a tree built once";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("--bvh sbvh: the SAH tree is built once on the CPU, for static scenes"),
                  std::string::npos)
            << e.what();
    }
}

} // namespace
