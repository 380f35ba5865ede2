// --traversal driver against Canopy's own traversal and the double-precision oracle: the driver's
// hits (VK_KHR_ray_tracing_pipeline over its acceleration structure, both build flags) on seeded
// rays of every asset, fixture and corpus scene, frames shaded through it, the per-frame
// rebuild of an animated scene and the bench's sweep. ctest runs this binary on Mesa 25's lavapipe
// (tools/get_mesa25.sh, selected by VK_DRIVER_FILES; CANOPY_REQUIRE_RAY_TRACING=1 makes a device
// without ray tracing a failure, never a skip); CANOPY_TEST_DEVICE=gpu runs it on the GPU.
// The one-line error where the device has no ray tracing: test_cli (Debian 12's lavapipe).
#include <gtest/gtest.h>
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include "engine/core/scope_exit.h"
#include "engine/frame/camera.h"
#include "engine/image/image.h"
#include "support/built_scene.h"
#include "support/ray_sets.h"
#include "support/test_support.h"

using namespace canopy;
using namespace canopy::test;

namespace {

bool rayTracingRequired() {
    const char* v = std::getenv("CANOPY_REQUIRE_RAY_TRACING");
    return v && std::string(v) == "1";
}

/// The test context has the driver's ray tracing; where it may lack it (run by hand on a device
/// without), the test says so and stops.
#define REQUIRE_RAY_TRACING()                                                                              \
    do {                                                                                                   \
        if (!lavapipe().rayTracing) {                                                                      \
            if (rayTracingRequired()) FAIL() << rayTracingUnsupported(lavapipe()) << " (run tools/get_mesa25.sh)"; \
            GTEST_SKIP() << rayTracingUnsupported(lavapipe());                                            \
        }                                                                                                  \
    } while (0)

/// Rays whose hit is another triangle than the stack traversal's (each traversal's t is checked
/// against the oracle; where the triangles differ, one of them must be a tie of the oracle's).
uint32_t trianglesUnlikeTheStack(const std::vector<gpu::Hit>& stack, const std::vector<gpu::Hit>& driver) {
    uint32_t n = 0;
    for (size_t i = 0; i < stack.size(); ++i) n += stack[i].prim != driver[i].prim ? 1u : 0u;
    return n;
}

class DriverScenes : public ::testing::TestWithParam<SceneCase> {};

TEST_P(DriverScenes, HitsEqualTheStackTraversalAndTheOracle) {
    REQUIRE_RAY_TRACING();
    CANOPY_SCENE(path, GetParam().name);
    Scene scene = loadScene(path);
    auto gpu = buildOnGpu(scene);
    const uint32_t perKind = 3000;
    uint32_t seed = 11, rays = 0, hits = 0, ties = 0, stackTies = 0, originTies = 0, differ = 0;
    for (bool fastBuild : {false, true}) {
        for (RayKind kind : {RayKind::Eye, RayKind::Random, RayKind::Inside, RayKind::AxisParallel}) {
            if (fastBuild && kind != RayKind::Random) continue; // the build flag changes the tree, not the hits
            std::vector<gpu::Ray> set = makeRays(scene, kind, perKind, seed++);
            gpu->useStack();
            std::vector<gpu::Hit> stack = gpu->trace(set, false);
            gpu->useDriver(fastBuild);
            std::vector<gpu::Hit> driver = gpu->trace(set, false);
            HitComparison o = compareWithOracle(scene, set, driver, true, 1e-5, 1e-4);
            EXPECT_EQ(o.mismatches, 0u) << (fastBuild ? "fast-build" : "fast-trace") << " kind " << int(kind) << ": "
                                        << o.firstMismatch;
            HitComparison os = compareWithOracle(scene, set, stack, true, 1e-5, 1e-4);
            differ += trianglesUnlikeTheStack(stack, driver);
            rays += o.rays;
            hits += o.hits;
            ties += o.ties - o.originTies;
            stackTies += os.ties;
            originTies += o.originTies;
        }
    }
    // Shadow rays: finite segments; blocked or clear agrees with the oracle and with the stack traversal.
    std::vector<gpu::Ray> segments = makeRays(scene, RayKind::Random, perKind, seed++);
    const float diag = glm::length(scene.boundsMax - scene.boundsMin);
    for (size_t i = 0; i < segments.size(); ++i) segments[i].tmax = diag * (0.05f + 0.5f * float(i % 7) / 7.0f);
    gpu->useStack();
    std::vector<gpu::Hit> stackAny = gpu->trace(segments, true);
    gpu->useDriver();
    std::vector<gpu::Hit> driverAny = gpu->trace(segments, true);
    HitComparison s = compareWithOracle(scene, segments, driverAny, false, 1e-5, 1e-4);
    EXPECT_EQ(s.mismatches, 0u) << "shadow: " << s.firstMismatch;
    uint32_t blockedDiffer = 0;
    for (size_t i = 0; i < segments.size(); ++i) {
        blockedDiffer += (stackAny[i].prim == gpu::kInvalid) != (driverAny[i].prim == gpu::kInvalid);
        // An any-hit record is a real hit of its ray: a triangle of the scene at t within the segment.
        if (driverAny[i].prim != gpu::kInvalid) {
            ASSERT_LT(driverAny[i].prim, scene.triangles.size());
            ASSERT_LE(driverAny[i].t, segments[i].tmax);
        }
    }
    HitComparison ss = compareWithOracle(scene, segments, stackAny, false, 1e-5, 1e-4);
    EXPECT_LE(blockedDiffer, s.ties + ss.ties)
        << "shadow rays blocked for one traversal and clear for the other, beyond the oracle's ties";
    // The oracle's hits (the same on every device): a ray set that misses the scene proves nothing.
    if (!scene.triangles.empty()) {
        EXPECT_GT(hits, rays / 50) << "too few rays hit anything";
    }
    EXPECT_LE(differ, ties + originTies + stackTies) << "hits unlike the stack traversal's beyond the oracle's ties";
    // Ties at edges are rare; hits at t ~ 0 are as many as the rays that start on a surface (the
    // driver's t of such a hit is float noise around 0, Canopy's watertight test gives 0 and rejects).
    // A scene of coplanar faces (BoxAnimated) ties often for every traversal, and the driver breaks
    // such ties its own way (NVIDIA's H100: 2198 of 15000 where the stack has 1274): there the bound
    // is twice the stack's ties.
    EXPECT_LT(ties, std::max(rays / 50, 2 * stackTies) + 1) << "too many rays excused as ties at edges or depths";
    std::printf("%s: %u rays, %u hits, %u ties (stack %u), %u hits at the origin, %u triangles unlike the stack's\n",
                GetParam().name, rays, hits, ties, stackTies, originTies, differ);
    gpu.reset();
    EXPECT_EQ(validationMessageCount(), 0u);
}

INSTANTIATE_TEST_SUITE_P(
    Project, DriverScenes,
    ::testing::Values(SceneCase{"cornell_box"}, SceneCase{"asset:alpha_mask"}, SceneCase{"asset:cornell_box_glass"},
                      SceneCase{"asset:glass_prism"}, SceneCase{"asset:glass_slab"}, SceneCase{"asset:lights_three"},
                      SceneCase{"asset:vertex_colors"}, SceneCase{"asset:glass_lantern"}, SceneCase{"asset:blend_pane"},
                      SceneCase{"asset:volume_glass"}, SceneCase{"fixture:trs_animation"}, SceneCase{"fixture:skinned"},
                      SceneCase{"fixture:morph"}, SceneCase{"fixture:sparse"},
                      SceneCase{"fixture:negative_scale"}, SceneCase{"fixture:cameras"}, SceneCase{"fixture:lights"},
                      SceneCase{"fixture:box"}, SceneCase{"fixture:triangle"}, SceneCase{"fixture:textured"}),
    sceneCaseName);

INSTANTIATE_TEST_SUITE_P(
    Corpus, DriverScenes,
    ::testing::Values(SceneCase{"2CylinderEngine"}, SceneCase{"AnimatedMorphCube"},
                      SceneCase{"AnimatedTriangle"}, SceneCase{"Avocado"}, SceneCase{"Box"}, SceneCase{"BoxAnimated"},
                      SceneCase{"BoxInterleaved"}, SceneCase{"BoxTextured"}, SceneCase{"Cameras"}, SceneCase{"CesiumMan"},
                      SceneCase{"CesiumMilkTruck"}, SceneCase{"CornellBox"}, SceneCase{"Duck"},
                      SceneCase{"LightsPunctualLamp"}, SceneCase{"MeshPrimitiveModes"},
                      SceneCase{"MetalRoughSpheresNoTextures"}, SceneCase{"NegativeScaleTest"},
                      SceneCase{"OrientationTest"}, SceneCase{"RiggedSimple"}, SceneCase{"SimpleMorph"},
                      SceneCase{"SimpleSparseAccessor"}, SceneCase{"StanfordBunny"}, SceneCase{"TextureCoordinateTest"},
                      SceneCase{"TransmissionRoughnessTest"}, SceneCase{"TransmissionTest"}, SceneCase{"Triangle"},
                      SceneCase{"WaterBottle"}),
    sceneCaseName);

TEST(DriverTraversal, EmptyAndOneTriangleScenes) {
    REQUIRE_RAY_TRACING();
    Scene empty;
    auto e = buildOnGpu(empty);
    e->useDriver();
    std::vector<gpu::Ray> rays(100, gpu::Ray{glm::vec3(0.0f), 0.0f, glm::vec3(0.0f, 0.0f, 1.0f), 1e30f});
    for (auto& h : e->trace(rays, false)) EXPECT_EQ(h.prim, gpu::kInvalid);
    e.reset();

    Scene one = oneTriangleScene();
    auto g = buildOnGpu(one);
    g->useDriver();
    std::vector<gpu::Ray> q = {{glm::vec3(0, 0, 0), 0.0f, glm::vec3(0, 0, 1), 1e30f},
                               {glm::vec3(0, 0, 0), 0.0f, glm::vec3(0, 0, -1), 1e30f},
                               {glm::vec3(0, 0, 0), 0.0f, glm::vec3(0, 0, 1), 4.0f},
                               {glm::vec3(0, 0, 0), 2.0f, glm::vec3(0, 0, 1), 1.0f},  // tmax < tmin: inactive
                               {glm::vec3(0.5f, 0, 0), -0.0f, glm::vec3(0, 0, 2), 1e30f}}; // leaves a surface; dir not unit
    auto hits = g->trace(q, false);
    EXPECT_EQ(hits[0].prim, 0u);
    EXPECT_NEAR(hits[0].t, 5.0f, 1e-5f);
    // Canopy's barycentrics: u weighs v1, v weighs v2 (the point (0, 0, 5) is 0.25 v0 + 0.25 v1 + 0.5 v2).
    EXPECT_NEAR(hits[0].u, 0.25f, 1e-5f);
    EXPECT_NEAR(hits[0].v, 0.5f, 1e-5f);
    EXPECT_EQ(hits[1].prim, gpu::kInvalid);
    EXPECT_EQ(hits[1].t, gpu::kBig) << "a miss is Canopy's miss record";
    EXPECT_EQ(hits[2].prim, gpu::kInvalid) << "tmax 4 ends before the triangle at 5";
    EXPECT_EQ(hits[3].prim, gpu::kInvalid);
    EXPECT_EQ(hits[4].prim, 0u);
    EXPECT_NEAR(hits[4].t, 2.5f, 1e-5f) << "t in units of the ray's own direction";
    EXPECT_TRUE(g->trace(q, true)[0].prim == 0u);
    g.reset();
    EXPECT_EQ(validationMessageCount(), 0u);
}

// The launch over the ray list (ray i = launch id y * width + x) traces every ray once whatever its
// width: one row, a partial last row, one ray per row. Each width gets its own rays, so a ray left
// untraced cannot pass on an earlier trace's hit.
TEST(DriverTraversal, EveryLaunchWidthTracesEveryRay) {
    REQUIRE_RAY_TRACING();
    Scene scene = loadScene(scenePathOf("asset:vertex_colors"));
    auto gpu = buildOnGpu(scene);
    uint32_t seed = 40;
    for (uint32_t width : {0u, 7u, 1u, 32768u}) {
        gpu->useDriver();
        gpu->driver()->launchWidth = width;
        std::vector<gpu::Ray> rays = makeRays(scene, RayKind::Random, 1500, seed++);
        HitComparison o = compareWithOracle(scene, rays, gpu->trace(rays, false), true, 1e-5, 1e-4);
        EXPECT_EQ(o.mismatches, 0u) << "launch width " << width << ": " << o.firstMismatch;
        EXPECT_GT(o.hits, 100u);
    }
    gpu.reset();
    EXPECT_EQ(validationMessageCount(), 0u);
}

// ---- whole frames ------------------------------------------------------------------------------

void expectShadedFramesOfTheStack(const std::vector<std::string>& paths) {
    for (const std::string& name : paths) {
        Scene scene = loadScene(name);
        auto b = buildOnGpu(scene);
        const gpu::CameraGpu cam = sceneCamera(scene, 96, 72);
        FrameSettings settings;
        settings.depth = 6;
        BuiltScene::Rendered stack = b->renderFresh(cam, settings);
        b->useDriver();
        BuiltScene::Rendered driver = b->renderFresh(cam, settings);
        const ImageMetrics m = compareImages(stack.image, driver.image, 8.0 / 255.0);
        EXPECT_LT(m.fractionOver, 0.005) << name << ": max diff " << m.maxDiff * 255.0 << "/255";
        EXPECT_LT(m.rmse, 1.0 / 255.0) << name;
        // The same rays by kind, within the few that a tie at an edge may add or remove.
        auto near = [](uint64_t x, uint64_t y) { return (x > y ? x - y : y - x) <= 1 + std::max(x, y) / 200; };
        EXPECT_EQ(driver.stats.primaryRays, stack.stats.primaryRays) << name;
        EXPECT_TRUE(near(driver.stats.shadowRays, stack.stats.shadowRays)) << name;
        EXPECT_TRUE(near(driver.stats.reflectionRays, stack.stats.reflectionRays)) << name;
        EXPECT_TRUE(near(driver.stats.refractionRays, stack.stats.refractionRays)) << name;
        EXPECT_EQ(driver.stats.nanPixels, 0u);
        bool traced = false;
        for (const PassTime& p : driver.stats.passes) traced = traced || p.name == "traverse";
        EXPECT_TRUE(traced) << "the driver's trace is a timed pass named as the stack traversal's";
    }
    EXPECT_EQ(validationMessageCount(), 0u);
}

TEST(DriverTraversal, ShadedFramesEqualTheStackTraversals) {
    REQUIRE_RAY_TRACING();
    // Reflection, refraction through the ray stack, alpha mask, textures of every wrap mode, several
    // lights, BLEND continuation and shadow rays through glass and BLEND (the any-hit stage's payload).
    expectShadedFramesOfTheStack({scenePathOf("asset:cornell_box_glass"), scenePathOf("asset:alpha_mask"),
                                  scenePathOf("asset:glass_lantern"), scenePathOf("asset:blend_pane"),
                                  scenePathOf("asset:lights_three"), scenePathOf("fixture:textured"), scenePathOf("fixture:box")});
}

TEST(DriverTraversal, ShadedCorpusFramesEqualTheStackTraversals) {
    REQUIRE_RAY_TRACING();
    CANOPY_SCENE(transmission, "TransmissionTest");
    CANOPY_SCENE(textured, "BoxTextured");
    expectShadedFramesOfTheStack({transmission, textured});
}

// ---- the command line: an animated scene, the bench sweep --------------------------------------

TEST(DriverCli, AnimatedSceneIsRebuiltEveryFrame) {
    REQUIRE_RAY_TRACING();
    // The skinned fixture at two times: each driver frame equals the stack traversal's frame of
    // that time, so the driver's structure followed the animate pass.
    const std::string dir = tempDir("driver_cli");
    const std::string scene = fixturePath("skinned");
    for (const char* time : {"0.3", "1.1"}) {
        for (const char* traversal : {"stack", "driver"}) {
            CommandResult r = runCanopy("render " + scene + " --validate --width 80 --height 80 --time " + time +
                                        " --traversal " + traversal + " -o " + dir + "/" + traversal + time + ".png");
            ASSERT_EQ(r.exitCode, 0) << r.err;
        }
        const ImageMetrics m = compareImages(readPng(dir + "/stack" + time + ".png"), readPng(dir + "/driver" + time + ".png"),
                                             8.0 / 255.0);
        EXPECT_LT(m.fractionOver, 0.005) << "time " << time;
    }
    const ImageMetrics moved = compareImages(readPng(dir + "/driver0.3.png"), readPng(dir + "/driver1.1.png"), 8.0 / 255.0);
    EXPECT_GT(moved.fractionOver, 0.01) << "the two times show the same pose";
}

// The launch-width knob of measurements (CANOPY_DRIVER_LAUNCH_WIDTH) is checked like an option.
TEST(DriverCli, ALaunchWidthThatIsNoNumberIsOneLine) {
    REQUIRE_RAY_TRACING();
    const std::string dir = tempDir("driver_launch");
    const std::string args = "render " + sourcePath("assets/cornell_box.gltf") + " --validate --traversal driver --width 16 --height 16 -o " + dir;
    ScopeExit unset([] { unsetenv("CANOPY_DRIVER_LAUNCH_WIDTH"); });
    setenv("CANOPY_DRIVER_LAUNCH_WIDTH", "wide", 1);
    CommandResult bad = runCanopy(args + "/bad.png");
    EXPECT_NE(bad.exitCode, 0);
    EXPECT_NE(bad.err.find("CANOPY_DRIVER_LAUNCH_WIDTH: 'wide' is not a number"), std::string::npos) << bad.err;
    EXPECT_EQ(std::count(bad.err.begin(), bad.err.end(), '\n'), 1) << bad.err;
    setenv("CANOPY_DRIVER_LAUNCH_WIDTH", "5", 1);
    CommandResult good = runCanopy(args + "/five.png");
    EXPECT_EQ(good.exitCode, 0) << good.err;
}

TEST(DriverCli, BenchSweepsStackTreeletAndDriver) {
    REQUIRE_RAY_TRACING();
    const std::string dir = tempDir("driver_bench");
    // An animated scene: every traversal rebuilds its tree each frame; the driver's build is its
    // two levels, with either flag.
    CommandResult r = runCanopy("bench " + fixturePath("skinned") +
                                " --validate --width 16 --height 16 --frames 2 --warmup 1 --error off"
                                " --sweep traversal=stack,treelet,driver --sweep driver-build=fast-trace,fast-build --json " +
                                dir + "/bench.json");
    ASSERT_EQ(r.exitCode, 0) << r.err;
    std::ifstream f(dir + "/bench.json");
    nlohmann::json records = nlohmann::json::parse(f);
    ASSERT_EQ(records.size(), 6u);
    uint32_t driverRuns = 0;
    for (const auto& rec : records) {
        const std::string traversal = rec["config"]["traversal"];
        EXPECT_GT(rec["frame"]["build_ms"].get<double>(), 0.0) << traversal;
        EXPECT_GT(rec["rays"]["mrays_per_s"].get<double>(), 0.0) << traversal;
        bool blas = false, lbvh = false;
        for (const auto& p : rec["frame"]["passes"]) {
            blas = blas || p["name"] == "as_blas";
            lbvh = lbvh || p["name"] == "hierarchy";
        }
        if (traversal == "driver") {
            ++driverRuns;
            EXPECT_TRUE(blas && !lbvh) << "the driver's frame builds its own structure alone";
            EXPECT_EQ(rec["bvh"]["structure"], "driver");
            EXPECT_GT(rec["bvh"]["blas_bytes"].get<uint64_t>(), 0u);
            EXPECT_EQ(rec["bvh"]["build"], rec["config"]["driver_build"]);
        } else {
            EXPECT_TRUE(lbvh && !blas) << traversal;
        }
    }
    EXPECT_EQ(driverRuns, 2u);
}

} // namespace
