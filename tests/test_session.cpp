// The engine's frame session with frames in flight (FrameSession::submit): a pipelined frame is
// the frame rendered alone, bit for bit, also when the scene animates (the pose of frame k+1 is
// recorded while frame k runs); and in steady state a frame is one submission with no host wait
// inside it (the host waits only for the oldest frame, to reuse its slot).
#include <gtest/gtest.h>
#include "engine/core/vk_context.h"
#include "engine/frame/frame.h"
#include "engine/frame/session.h"
#include "engine/scene/scene.h"
#include "support/built_scene.h"
#include "support/test_support.h"

using namespace canopy;
using namespace canopy::test;

namespace {

// Frames at times 0, 1/30, 2/30 s submitted back to back, against each rendered alone.
void expectPipelinedEqualsAlone(const Scene& scene, const FrameSettings& settings) {
    const uint32_t w = 40, h = 32;
    const gpu::CameraGpu cam = sceneCamera(scene, w, h);
    const double times[] = {0.0, 1.0 / 30.0, 2.0 / 30.0};
    std::vector<FrameStats> alone;
    Image8 lastAlone;
    {
        FrameSession session(lavapipeSession(scene, w, h), scene);
        for (double t : times) {
            session.time = t;
            alone.push_back(session.render(cam, settings));
        }
        lastAlone = readFrameImage(session.ctx, session.targets);
    }
    FrameSession session(lavapipeSession(scene, w, h), scene);
    for (double t : times) {
        session.time = t;
        session.submit(cam, settings);
    }
    session.drain();
    const std::vector<FrameStats> pipelined = session.finished();
    ASSERT_EQ(pipelined.size(), alone.size());
    for (size_t i = 0; i < alone.size(); ++i) {
        EXPECT_EQ(pipelined[i].shadowRays, alone[i].shadowRays) << "frame " << i;
        EXPECT_EQ(pipelined[i].reflectionRays, alone[i].reflectionRays) << "frame " << i;
        EXPECT_EQ(pipelined[i].refractionRays, alone[i].refractionRays) << "frame " << i;
        EXPECT_EQ(pipelined[i].shadeIterations, alone[i].shadeIterations) << "frame " << i;
    }
    const Image8 last = readFrameImage(session.ctx, session.targets);
    EXPECT_TRUE(last.rgba == lastAlone.rgba) << "the last pipelined frame differs from the same frame rendered alone";
    EXPECT_EQ(validationMessageCount(), 0u);
}

} // namespace

TEST(FramesInFlight, GlassFramesPipelinedAreTheFramesRenderedAlone) {
    FrameSettings settings;
    settings.depth = 4;
    expectPipelinedEqualsAlone(loadScene(sourcePath("assets/cornell_box_glass.gltf")), settings);
}

TEST(FramesInFlight, SkinnedFramesPipelinedAreTheFramesRenderedAlone) {
    const Scene scene = loadScene(fixturePath("skinned"));
    ASSERT_TRUE(scene.animated);
    expectPipelinedEqualsAlone(scene, FrameSettings{});
}

// Three slots: three frames submitted without one host wait (none inside a frame, none for a
// slot), one submission each; then every frame waits once, for the oldest frame's slot.
TEST(FramesInFlight, SteadyStateIsOneSubmissionAndNoWaitInsideTheFrame) {
    const Scene scene = loadScene(sourcePath("assets/cornell_box_glass.gltf"));
    const gpu::CameraGpu cam = sceneCamera(scene, 40, 32);
    FrameSettings settings;
    settings.depth = 4;
    settings.framesInFlight = 3;
    FrameSession session(lavapipeSession(scene, 40, 32), scene);
    session.render(cam, settings); // programs made, the tree built, the ray stack sized
    const uint64_t waits = hostWaitCount(), submissions = submissionCount();
    for (int i = 0; i < 3; ++i) session.submit(cam, settings);
    EXPECT_EQ(submissionCount() - submissions, 3u);
    EXPECT_EQ(hostWaitCount() - waits, 0u) << "host waits while three frames were recorded and submitted";
    for (int i = 0; i < 3; ++i) {
        const uint64_t w = hostWaitCount(), s = submissionCount();
        session.submit(cam, settings);
        EXPECT_EQ(submissionCount() - s, 1u);
        EXPECT_EQ(hostWaitCount() - w, 1u) << "the oldest frame's, for its slot";
    }
    session.drain();
    const std::vector<FrameStats> done = session.finished();
    ASSERT_EQ(done.size(), 6u);
    for (const FrameStats& f : done) EXPECT_GT(f.refractionRays, 0u);
    EXPECT_EQ(validationMessageCount(), 0u);
}

// --bvh sah: the stack traversal over the CPU-built SAH tree finds the same surfaces as over the
// GPU's LBVH (the same image, up to ties between coincident triangles), counts the same rays, and
// its tree is cheaper by the SAH measure; on an animated scene it is a one-line error.
TEST(SahTree, RendersTheImageOfTheLbvhWithACheaperTree) {
    const Scene scene = loadScene(sourcePath("assets/cornell_box_glass.gltf"));
    const uint32_t w = 48, h = 40;
    const gpu::CameraGpu cam = sceneCamera(scene, w, h);
    FrameSession session(lavapipeSession(scene, w, h), scene);
    FrameSettings lbvh;
    lbvh.tree = TreeKind::Lbvh;
    const FrameStats a = session.render(cam, lbvh);
    const Image8 lbvhImage = readFrameImage(session.ctx, session.targets);
    const double lbvhSah = session.treeJson(lbvh, 0)["sah_cost"].get<double>();
    FrameSettings sah;
    sah.tree = TreeKind::Sah;
    const FrameStats b = session.render(cam, sah);
    const Image8 sahImage = readFrameImage(session.ctx, session.targets);
    EXPECT_EQ(session.tracer()->tree(), TreeKind::Sah);
    const nlohmann::json tree = session.treeJson(sah, 0);
    EXPECT_EQ(tree["structure"], "sah");
    EXPECT_LT(tree["sah_cost"].get<double>(), lbvhSah);
    EXPECT_EQ(a.refractionRays, b.refractionRays);
    EXPECT_EQ(a.shadowRays, b.shadowRays);
    size_t differ = 0;
    for (size_t i = 0; i < lbvhImage.rgba.size(); ++i) differ += std::abs(int(lbvhImage.rgba[i]) - int(sahImage.rgba[i])) > 2;
    EXPECT_LE(differ, lbvhImage.rgba.size() / 200) << "channels more than 2/255 apart";
    FrameSettings automatic;
    automatic.tree = TreeKind::Auto;
    session.render(cam, automatic);
    EXPECT_EQ(session.tracer()->tree(), TreeKind::Sbvh) << "--bvh auto on a static scene: the SBVH (measured fastest)";
    automatic.traversal = Traversal::Wide;
    session.render(cam, automatic);
    EXPECT_EQ(session.tracer()->tree(), TreeKind::Sah) << "--bvh auto with the wide traversal (it stores each triangle once)";
    automatic.traversal = Traversal::Treelet;
    session.render(cam, automatic);
    EXPECT_EQ(session.tracer()->tree(), TreeKind::Lbvh) << "--bvh auto with the treelet traversal";
    EXPECT_EQ(validationMessageCount(), 0u);
}

TEST(SahTree, AnAnimatedSceneIsAnError) {
    const Scene scene = loadScene(fixturePath("skinned"));
    ASSERT_TRUE(scene.animated);
    FrameSession session(lavapipeSession(scene, 16, 16), scene);
    FrameSettings sah;
    sah.tree = TreeKind::Sah;
    try {
        session.render(sceneCamera(scene, 16, 16), sah);
        FAIL() << "an animated scene traced through a tree built once";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("static scenes"), std::string::npos) << e.what();
    }
    FrameSettings automatic;
    automatic.tree = TreeKind::Auto;
    session.render(sceneCamera(scene, 16, 16), automatic);
    EXPECT_EQ(session.tracer()->tree(), TreeKind::Lbvh) << "--bvh auto on an animated scene";
}
