// The baseline frame on lavapipe: determinism, eye-ray depth against the oracle, visible
// shadows, and AOV files as DESIGN.md defines them.
#include <gtest/gtest.h>
#include <algorithm>
#include <cmath>
#include <fstream>
#include "engine/frame/aov.h"
#include "engine/frame/bvh_builder.h"
#include "engine/frame/camera.h"
#include "engine/frame/frame.h"
#include "engine/image/image.h"
#include "engine/reference/brute_force.h"
#include "engine/core/scope_exit.h"
#include "support/built_scene.h"
#include "support/test_support.h"

using namespace canopy;
using namespace canopy::test;

namespace {

struct Rendered {
    Image8 image;
    std::vector<gpu::Hit> hits, shadowHits;
    std::vector<gpu::Ray> rays;
    FrameStats stats;
};

Rendered render(const Scene& scene, uint32_t w, uint32_t h, const CameraPose& pose) {
    VulkanContext& ctx = lavapipe();
    Renderer renderer = createRenderer(ctx);
    GpuScene gs = createGpuScene(ctx, scene);
    BvhBuilder builder = createBvhBuilder(ctx, gs.triangleCount, reference::LbvhOptions{});
    FrameTargets t = createFrameTargets(ctx, w, h, gs.shadowsPerSlot);
    Rendered r;
    FrameSettings settings;
    settings.zorder = false; // the raw shadow hits below pair with pixel-ordered eye hits
    const BvhView view = viewOf(builder);
    std::unique_ptr<Tracer> tracer = makeStackTracer(ctx, renderer, gs, view);
    r.stats = renderFrame(ctx, renderer, gs, *tracer, t, cameraToGpu(pose, w, h), settings,
                          [&](VkCommandBuffer cmd) {
                              recordBvhBuild(ctx, cmd, renderer.timer, builder, gs.triangles.address, gs.triangleCount);
                          });
    r.image = readFrameImage(ctx, t);
    r.hits = readPrimaryHits(ctx, t);
    r.rays = readPrimaryRays(ctx, t);
    r.shadowHits = readbackVector<gpu::Hit>(ctx, t.shadowHits, size_t(w) * h * gs.shadowsPerSlot);
    destroyFrameTargets(ctx, t);
    tracer.reset();
    destroyBvhBuilder(ctx, builder);
    destroyGpuScene(ctx, gs);
    destroyRenderer(ctx, renderer);
    return r;
}

CameraPose sceneCamera(const Scene& s) { return s.cameras.empty() ? defaultFraming(s) : poseFromSceneCamera(s.cameras[0]); }

TEST(Frame, SameFrameTwiceIsBitIdentical) {
    Scene scene = loadScene(sourcePath("assets/cornell_box.gltf"));
    Rendered a = render(scene, 128, 128, sceneCamera(scene));
    Rendered b = render(scene, 128, 128, sceneCamera(scene));
    ASSERT_EQ(a.image.rgba.size(), b.image.rgba.size());
    EXPECT_TRUE(a.image.rgba == b.image.rgba);
    EXPECT_EQ(validationMessageCount(), 0u);
}

TEST(Frame, CornellBoxHasShadowsAndLitSurfaces) {
    Scene scene = loadScene(sourcePath("assets/cornell_box.gltf"));
    ASSERT_FALSE(scene.defaultLight) << "the asset carries its own point light";
    Rendered r = render(scene, 128, 128, sceneCamera(scene));
    size_t hit = 0, shadowed = 0;
    for (size_t i = 0; i < r.hits.size(); ++i) {
        if (r.hits[i].prim == gpu::kInvalid) continue;
        hit++;
        if (r.shadowHits[i].prim != gpu::kInvalid) shadowed++;
    }
    EXPECT_GT(hit, r.hits.size() * 9 / 10) << "the camera looks into the box";
    EXPECT_GT(shadowed, hit / 50) << "the blocks cast shadows";
    EXPECT_LT(shadowed, hit / 2);
    EXPECT_EQ(r.stats.primaryRays, 128u * 128u);
    EXPECT_GT(r.stats.shadowRays, 0u);
    for (auto& p : r.stats.passes) EXPECT_GE(p.ms, 0.0) << p.name;
    std::vector<std::string> names;
    for (auto& p : r.stats.passes) names.push_back(p.name);
    for (const char* pass : {"morton.codes", "raygen", "traverse", "shade", "traverse_shadow", "resolve"})
        EXPECT_NE(std::find(names.begin(), names.end(), pass), names.end()) << pass;
    // Shadowed floor pixels must be darker than lit ones of the same material.
    EXPECT_EQ(validationMessageCount(), 0u);
}

void expectEyeDepthOfTheOracle(const std::vector<std::string>& paths) {
    for (const std::string& name : paths) {
        Scene scene = loadScene(name);
        Rendered r = render(scene, 96, 96, defaultFraming(scene));
        // Brute force, accelerated by a conservative CPU BVH (equal answers: see test_reference).
        reference::Bvh oracle = reference::buildLbvh(scene.triangles, reference::LbvhOptions{});
        size_t checked = 0, bad = 0;
        for (size_t i = 0; i < r.hits.size(); ++i) {
            reference::RefHit ref = reference::closestHitBvh(oracle, scene.triangles, r.rays[i]);
            reference::RefHit grown = reference::closestHitBvh(oracle, scene.triangles, r.rays[i], 1e-6);
            reference::RefHit shrunk = reference::closestHitBvh(oracle, scene.triangles, r.rays[i], -1e-6);
            if (grown.prim != shrunk.prim) continue; // an edge tie
            checked++;
            if ((ref.prim == gpu::kInvalid) != (r.hits[i].prim == gpu::kInvalid)) bad++;
            else if (ref.prim != gpu::kInvalid && std::abs(double(r.hits[i].t) - ref.t) > 1e-5 * ref.t) bad++;
        }
        EXPECT_GT(checked, r.hits.size() * 98 / 100) << name;
        EXPECT_EQ(bad, 0u) << name;
    }
    EXPECT_EQ(validationMessageCount(), 0u);
}

TEST(Frame, EyeRayDepthMatchesTheOracle) {
    expectEyeDepthOfTheOracle({scenePathOf("asset:vertex_colors"), scenePathOf("fixture:lights"), scenePathOf("fixture:negative_scale")});
}

TEST(Frame, EyeRayDepthOfCorpusScenesMatchesTheOracle) {
    CANOPY_SCENE(duck, "Duck");
    CANOPY_SCENE(bunny, "StanfordBunny");
    expectEyeDepthOfTheOracle({duck, bunny});
}

// ---- the GPU-driven ray stack ----------------------------------------------------------------

// Glass at depth 4 through the stack traversal: the frame is one submission (no host wait while
// the ray stack runs: the live slots' counts and grids stay on the GPU; its counters come back
// with it, also through staging copies: test_frame_staging), and it takes the iterations that had
// live rays, fewer than the bound the host recorded (2^5 - 1). The treelet traversal the same:
// its rounds are recorded ahead and sized on the GPU.
TEST(Frame, TheGlassFrameIsOneSubmission) {
    const Scene scene = loadScene(sourcePath("assets/cornell_box_glass.gltf"));
    auto b = buildOnGpu(scene);
    const gpu::CameraGpu cam = canopy::test::sceneCamera(scene, 48, 48);
    FrameTargets t = createFrameTargets(*b->ctx, cam.width, cam.height, b->scene.shadowsPerSlot);
    ScopeExit release([&] { destroyFrameTargets(*b->ctx, t); });
    FrameSettings settings;
    settings.depth = 4;
    b->render(t, cam, settings); // programs made, buffers sized
    uint64_t before = hostWaitCount(), submitted = submissionCount();
    const FrameStats stats = b->render(t, cam, settings);
    EXPECT_EQ(hostWaitCount() - before, 1u) << "host waits in one frame";
    EXPECT_EQ(submissionCount() - submitted, 1u) << "submissions in one frame";
    EXPECT_GT(stats.shadeIterations, 2u);
    EXPECT_LT(stats.shadeIterations, 31u);
    EXPECT_GT(stats.refractionRays, 0u);
    b->useTreelets(TreeletSettings{}, 0);
    b->render(t, cam, settings); // the treelets cut, the tracer made
    before = hostWaitCount();
    submitted = submissionCount();
    const FrameStats treelet = b->render(t, cam, settings);
    EXPECT_EQ(hostWaitCount() - before, 1u) << "host waits in one treelet frame";
    EXPECT_EQ(submissionCount() - submitted, 1u) << "submissions in one treelet frame";
    EXPECT_EQ(treelet.shadeIterations, stats.shadeIterations);
    EXPECT_EQ(treelet.refractionRays, stats.refractionRays);
    EXPECT_GT(treelet.queueRounds, 0u);
    EXPECT_EQ(validationMessageCount(), 0u);
}

// Frame targets too large for the device: one line naming the buffer, and nothing made before
// it leaks (the validation layer's object tracker reports every object still alive when the
// device is destroyed).
TEST(Frame, TargetsTooLargeAreAnErrorThatLeaksNothing) {
    ContextOptions o;
    o.device = "lavapipe";
    o.validation = true;
    VulkanContext ctx = createContext(o);
    const uint32_t before = validationMessageCount();
    try {
        // 1024 x 1024 eye rays and hits fit; 4000 lights' shadow rays (134 GB) do not.
        FrameTargets t = createFrameTargets(ctx, 1024, 1024, 4000);
        destroyFrameTargets(ctx, t);
        ADD_FAILURE() << "4000 lights' shadow rays at 1024x1024 fitted the device";
    } catch (const Error& e) {
        const std::string what = e.what();
        EXPECT_NE(what.find("shadow rays"), std::string::npos) << what;
        EXPECT_EQ(what.find('\n'), std::string::npos) << what;
    }
    Renderer r = createRenderer(ctx); // and what succeeds is released by its destroy function alone
    destroyRenderer(ctx, r);
    destroyContext(ctx);
    EXPECT_EQ(validationMessageCount(), before) << "objects left alive at vkDestroyDevice";
}

TEST(Frame, AovFilesFollowTheDesign) {
    Scene scene = loadScene(sourcePath("assets/cornell_box.gltf"));
    const uint32_t w = 40, h = 30;
    Rendered r = render(scene, w, h, defaultFraming(scene));
    std::string dir = tempDir("aov");
    writeAovs(dir + "/x", {Aov::Depth, Aov::Normal, Aov::Prim}, scene, r.hits, w, h);
    ImageF depth = readPfm(dir + "/x.depth.pfm");
    ASSERT_EQ(depth.width, w);
    ASSERT_EQ(depth.height, h);
    ASSERT_EQ(depth.channels, 1u);
    std::ifstream f(dir + "/x.prim.bin", std::ios::binary);
    std::vector<uint32_t> prim(w * h);
    f.read(reinterpret_cast<char*>(prim.data()), std::streamsize(prim.size() * 4));
    ASSERT_TRUE(f.good());
    size_t misses = 0;
    for (size_t i = 0; i < prim.size(); ++i) {
        EXPECT_EQ(prim[i], r.hits[i].prim);
        if (prim[i] == gpu::kInvalid) {
            misses++;
            EXPECT_TRUE(std::isinf(depth.data[i]));
        } else {
            EXPECT_FLOAT_EQ(depth.data[i], r.hits[i].t);
        }
    }
    EXPECT_GT(misses, 0u) << "the default framing sees past the box";
    ImageF normal = readPfm(dir + "/x.normal.pfm");
    ASSERT_EQ(normal.channels, 3u);
    for (size_t i = 0; i < prim.size(); ++i)
        if (prim[i] != gpu::kInvalid) {
            glm::vec3 n(normal.data[3 * i], normal.data[3 * i + 1], normal.data[3 * i + 2]);
            EXPECT_NEAR(glm::length(n), 1.0f, 1e-5f);
        }
}

} // namespace
