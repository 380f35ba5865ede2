// Samples per pixel and accumulation (docs/shading.md, "Samples per pixel"): the sequence starts
// at the pixel centre (so --spp 1 is the image without jitter, which the regression references
// hold), the GPU's --spp 4 against the CPU reference's on the Cornell box, four samples smooth its
// silhouettes and leave its flat walls, the treelet rounds trace every sample as the stack
// traversal does; FrameSession's accumulation: N frames of one sample are one frame of N samples
// bit for bit (frames in flight too), any change restarts the sum, the sum stops at its cap;
// --spp 0 is a one-line error.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "engine/core/scope_exit.h"
#include "engine/frame/camera.h"
#include "engine/frame/frame.h"
#include "engine/frame/session.h"
#include "engine/image/image.h"
#include "engine/reference/cpu_render.h"
#include "engine/scene/environment_map.h"
#include "engine/scene/scene.h"
#include "shaders/shared/sample_sequence.h"
#include "support/built_scene.h"
#include "support/cli_errors.h"
#include "support/image_tolerance.h"
#include "support/test_support.h"

using namespace canopy;
using namespace canopy::test;
namespace ref = canopy::reference;

namespace {

FrameSettings withSpp(uint32_t spp) {
    FrameSettings s;
    s.spp = spp;
    return s;
}


int channelDiff(const Image8& a, const Image8& b, size_t pixel) {
    int d = 0;
    for (size_t c = 0; c < 3; ++c) d = std::max(d, std::abs(int(a.rgba[pixel * 4 + c]) - int(b.rgba[pixel * 4 + c])));
    return d;
}

/// The largest channel difference between pixel (x, y) and its 8 neighbours (the image's border
/// pixels have fewer).
int contrast(const Image8& img, uint32_t x, uint32_t y) {
    const size_t centre = size_t(y) * img.width + x;
    int d = 0;
    for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
            const int nx = int(x) + dx, ny = int(y) + dy;
            if (nx < 0 || ny < 0 || nx >= int(img.width) || ny >= int(img.height)) continue;
            const size_t n = size_t(ny) * img.width + size_t(nx);
            for (size_t c = 0; c < 3; ++c) d = std::max(d, std::abs(int(img.rgba[centre * 4 + c]) - int(img.rgba[n * 4 + c])));
        }
    return d;
}

} // namespace

// ---- the sequence (CPU) -------------------------------------------------------------------

TEST(SampleSequence, StartsAtThePixelCentreAndSpreadsOverThePixel) {
    const glm::vec2 centre = gpu::samplePixelOffset(0);
    EXPECT_EQ(centre.x, 0.5f);
    EXPECT_EQ(centre.y, 0.5f);
    // Sample 0's eye ray is the pixel-centre ray as raygen computed it before samples existed.
    gpu::CameraGpu cam = cameraToGpu(CameraPose{glm::vec3(1.0f, 2.0f, 3.0f), glm::vec3(0.0f), glm::vec3(0.0f, 1.0f, 0.0f), 40.0f}, 37, 23);
    for (uint32_t y : {0u, 11u, 22u})
        for (uint32_t x : {0u, 17u, 36u}) {
            const float sx = ((float(x) + 0.5f) / float(cam.width) * 2.0f - 1.0f) * cam.tanHalfFov * cam.aspect;
            const float sy = (1.0f - (float(y) + 0.5f) / float(cam.height) * 2.0f) * cam.tanHalfFov;
            const glm::vec3 dir = glm::normalize(cam.forward + sx * cam.right + sy * cam.up);
            const gpu::Ray r = ref::eyeRay(cam, x, y, 0);
            EXPECT_EQ(std::memcmp(&r.dir, &dir, sizeof(dir)), 0) << x << "," << y;
        }
    // Every offset inside the pixel; the first 16 distinct and 3 to 5 in each quarter of it.
    int quarters[4] = {0, 0, 0, 0};
    std::vector<glm::vec2> seen;
    for (uint32_t s = 0; s < kMaxSamplesPerPixel; ++s) {
        const glm::vec2 o = gpu::samplePixelOffset(s);
        ASSERT_TRUE(o.x >= 0.0f && o.x < 1.0f && o.y >= 0.0f && o.y < 1.0f) << s;
        if (s >= 16) continue;
        for (const glm::vec2& p : seen) EXPECT_FALSE(p == o) << s;
        seen.push_back(o);
        quarters[(o.x >= 0.5f ? 1 : 0) + (o.y >= 0.5f ? 2 : 0)]++;
    }
    for (int q : quarters) EXPECT_TRUE(q >= 3 && q <= 5) << q;
    // Sobol's first points shifted by 1/2: (1/2, 1/2), (0, 0), (3/4, 1/4), (1/4, 3/4).
    EXPECT_EQ(gpu::samplePixelOffset(1), glm::vec2(0.0f, 0.0f));
    EXPECT_EQ(gpu::samplePixelOffset(2), glm::vec2(0.75f, 0.25f));
    EXPECT_EQ(gpu::samplePixelOffset(3), glm::vec2(0.25f, 0.75f));
    // The first 2^k offsets are a (0, k, 2)-net: every box of 2^j by 2^(k-j) cells holds one.
    for (uint32_t k = 1; k <= 12; ++k)
        for (uint32_t j = 0; j <= k; ++j) {
            std::vector<uint8_t> cells(size_t(1) << k, 0);
            for (uint32_t s = 0; s < (1u << k); ++s) {
                const glm::vec2 o = gpu::samplePixelOffset(s);
                cells[(uint32_t(o.x * float(1u << j)) << (k - j)) + uint32_t(o.y * float(1u << (k - j)))]++;
            }
            for (uint8_t c : cells) ASSERT_EQ(c, 1) << "2^" << k << " samples, boxes of 2^" << j << " columns";
        }
}

TEST(SampleSequence, ReferenceAveragesItsSamples) {
    const Scene scene = loadScene(cornell());
    const gpu::CameraGpu cam = sceneCamera(scene, 12, 12);
    ref::CpuRenderSettings one, four;
    four.spp = 4;
    const ref::CpuRender a = ref::renderReference(scene, cam, one);
    const ref::CpuRender b = ref::renderReference(scene, cam, four);
    EXPECT_EQ(b.rays.primary, 4 * a.rays.primary);
    const ref::CpuScene cpuScene = ref::prepareCpuScene(scene);
    for (uint32_t i : {0u, 77u, 143u}) {
        const uint32_t x = i % 12, y = i / 12;
        ref::SampleSum sum;
        for (uint32_t s = 0; s < 4; ++s) sum.add(ref::shadePixel(cpuScene, cam, four, x, y, s).radiance, s == 0);
        EXPECT_EQ(b.linear[i], sum.sum * 0.25f) << i;
        EXPECT_EQ(a.linear[i], ref::shadePixel(cpuScene, cam, one, x, y, 0).radiance) << i;
    }
    ref::CpuRenderSettings none;
    none.spp = 0;
    EXPECT_THROW(ref::renderReference(scene, cam, none), Error);
}

// ---- one frame of several samples (GPU) ---------------------------------------------------

TEST(SamplesPerPixel, FourSamplesMatchTheReference) {
    const Scene scene = loadScene(cornell());
    const uint32_t w = 48, h = 48;
    const gpu::CameraGpu cam = sceneCamera(scene, w, h);
    ref::CpuRenderSettings cpuSettings;
    cpuSettings.spp = 4;
    const ref::CpuRender cpu = ref::renderReference(scene, cam, cpuSettings);
    auto b = buildOnGpu(scene);
    const BuiltScene::Rendered g = b->renderFresh(cam, withSpp(4));
    const ImageMetrics m = compareImages(g.image, cpu.image, kPixelThreshold);
    std::printf("cornell_box --spp 4: %s\n", metricsText(m).c_str());
    const bool ok = m.fractionOver < kMaxFractionOver && m.rmse < kMaxRmse;
    if (!ok) {
        const std::string dir = binaryPath("test-output/spp_gpu");
        std::filesystem::create_directories(dir);
        writePng(dir + "/cornell_spp4.gpu.png", g.image);
        writePng(dir + "/cornell_spp4.cpu.png", cpu.image);
        writePng(dir + "/cornell_spp4.diff.png", differenceImage(g.image, cpu.image, 4.0));
    }
    EXPECT_TRUE(ok) << metricsText(m) << "; images in build/test-output/spp_gpu";
    EXPECT_EQ(g.stats.primaryRays, cpu.rays.primary);
    EXPECT_EQ(g.stats.primaryRays, 4u * w * h);
    EXPECT_EQ(g.stats.shadowRays, cpu.rays.shadow);
    EXPECT_EQ(g.stats.samples, 4u);
    EXPECT_EQ(g.stats.nanPixels, 0u);
    EXPECT_EQ(validationMessageCount(), 0u);
}

// Anti-aliasing where it should be and nowhere else: against one sample, four change the pixels
// on the box's silhouettes (and take values between the two sides), and not its flat walls.
TEST(SamplesPerPixel, FourSamplesSmoothEdgesAndLeaveFlatWalls) {
    Scene scene = loadScene(cornell());
    setEnvironment(scene, "none"); // the box's light alone: the sampled sky's noise is no edge

    const uint32_t w = 64, h = 64;
    const gpu::CameraGpu cam = sceneCamera(scene, w, h);
    auto b = buildOnGpu(scene);
    const BuiltScene::Rendered one = b->renderFresh(cam, withSpp(1));
    const BuiltScene::Rendered four = b->renderFresh(cam, withSpp(4));
    uint32_t edges = 0, edgesChanged = 0, between = 0, flat = 0, flatChanged = 0;
    for (uint32_t y = 0; y < h; ++y)
        for (uint32_t x = 0; x < w; ++x) {
            const size_t i = size_t(y) * w + x;
            const int c = contrast(one.image, x, y), d = channelDiff(one.image, four.image, i);
            if (c > 48) {
                ++edges;
                edgesChanged += d > 4;
                // Between its darkest and brightest neighbour of one sample, and not one of them.
                int lo = 255, hi = 0;
                for (int dy = -1; dy <= 1; ++dy)
                    for (int dx = -1; dx <= 1; ++dx) {
                        const int nx = std::clamp(int(x) + dx, 0, int(w) - 1), ny = std::clamp(int(y) + dy, 0, int(h) - 1);
                        const int g = one.image.rgba[(size_t(ny) * w + size_t(nx)) * 4 + 1];
                        lo = std::min(lo, g), hi = std::max(hi, g);
                    }
                const int g4 = four.image.rgba[i * 4 + 1];
                between += d > 4 && g4 > lo + 2 && g4 < hi - 2;
            } else if (c <= 2) {
                ++flat;
                flatChanged += d > 2;
            }
        }
    std::printf("edges %u (changed %u, between %u), flat %u (changed %u)\n", edges, edgesChanged, between, flat, flatChanged);
    ASSERT_GT(edges, 50u);
    ASSERT_GT(flat, 500u);
    EXPECT_GT(double(edgesChanged) / edges, 0.3) << "four samples left the silhouettes as one sample draws them";
    EXPECT_GT(double(between) / edges, 0.2) << "few edge pixels took a value between the two sides";
    EXPECT_LE(double(flatChanged) / flat, 0.01) << "four samples changed flat walls";
    EXPECT_EQ(validationMessageCount(), 0u);
}

// The treelet rounds learn their rounds per trace of a sample (TraceRays::trace): every sample
// of the frame traces to the same hits as the stack traversal's.
TEST(SamplesPerPixel, TreeletRoundsTraceEverySampleAsTheStackDoes) {
    const Scene scene = loadScene(sourcePath("assets/cornell_box_glass.gltf"));
    const gpu::CameraGpu cam = sceneCamera(scene, 24, 24);
    auto b = buildOnGpu(scene);
    const BuiltScene::Rendered stack = b->renderFresh(cam, withSpp(3));
    b->useTreelets(TreeletSettings{}, cam.width * cam.height * std::max(b->scene.shadowsPerSlot, 1u));
    for (int frame = 0; frame < 2; ++frame) { // the second learns from the first
        const BuiltScene::Rendered treelet = b->renderFresh(cam, withSpp(3));
        EXPECT_TRUE(treelet.image.rgba == stack.image.rgba) << "frame " << frame;
        EXPECT_EQ(treelet.stats.refractionRays, stack.stats.refractionRays) << "frame " << frame;
    }
    EXPECT_EQ(validationMessageCount(), 0u);
}

// ---- accumulation (FrameSession) ----------------------------------------------------------

// Frame k of an accumulating session continues the sequence where frame k - 1 stopped, and the
// sums add in sample order either way: N frames of --spp S are one frame of --spp N*S, bit for bit,
// with frames in flight (each frame's image its own copy) as well as alone.
TEST(Accumulation, FramesOfFewSamplesAreOneFrameOfTheirSum) {
    const Scene scene = loadScene(cornell());
    const uint32_t w = 40, h = 32;
    const gpu::CameraGpu cam = sceneCamera(scene, w, h);
    FrameSession session(lavapipeSession(scene, w, h), scene);
    std::vector<Image8> alone;
    for (uint32_t spp : {1u, 2u, 3u, 4u, 6u}) {
        session.render(cam, withSpp(spp));
        alone.push_back(readFrameImage(session.ctx, session.targets));
    }
    EXPECT_FALSE(alone[0].rgba == alone[3].rgba);

    FrameSession acc(lavapipeSession(scene, w, h), scene);
    acc.accumulate = true;
    for (int k = 0; k < 4; ++k) acc.submit(cam, withSpp(1), true); // frames in flight, no wait between
    acc.drain();
    std::vector<FrameStats> frames = acc.finished();
    ASSERT_EQ(frames.size(), 4u);
    for (uint32_t k = 0; k < 4; ++k) {
        EXPECT_EQ(frames[k].samples, k + 1) << "frame " << k;
        EXPECT_EQ(frames[k].primaryRays, uint64_t(w) * h) << "frame " << k;
        ASSERT_TRUE(frames[k].image);
        EXPECT_TRUE(frames[k].image->rgba == alone[k].rgba) << "frame " << k << " of --spp 1 vs one frame of --spp " << k + 1;
    }
    // Frames of two samples, rendered one at a time: three of them are six.
    FrameSession pairs(lavapipeSession(scene, w, h), scene);
    pairs.accumulate = true;
    for (uint32_t k = 1; k <= 3; ++k) EXPECT_EQ(pairs.render(cam, withSpp(2)).samples, 2 * k);
    EXPECT_TRUE(readFrameImage(pairs.ctx, pairs.targets).rgba == alone[4].rgba) << "3 x 2 samples vs one frame of 6";
    EXPECT_EQ(validationMessageCount(), 0u);
}

TEST(Accumulation, AnyChangeRestartsTheSum) {
    const Scene scene = loadScene(cornell());
    const uint32_t w = 16, h = 12;
    const gpu::CameraGpu cam = sceneCamera(scene, w, h);
    FrameSession session(lavapipeSession(scene, w, h), scene);
    session.accumulate = true;
    FrameSettings s = withSpp(2);
    EXPECT_EQ(session.render(cam, s).samples, 2u);
    EXPECT_EQ(session.render(cam, s).samples, 4u);
    session.time = 3.0; // a static scene looks the same at every time
    EXPECT_EQ(session.render(cam, s).samples, 6u);
    gpu::CameraGpu moved = cam;
    moved.eye.x += 1.0f;
    EXPECT_EQ(session.render(moved, s).samples, 2u) << "the camera moved";
    EXPECT_EQ(session.render(moved, s).samples, 4u);
    s.exposure = 1.0f;
    EXPECT_EQ(session.render(moved, s).samples, 2u) << "a tunable changed";
    s.spp = 1;
    EXPECT_EQ(session.render(moved, s).samples, 1u) << "--spp changed";
    EXPECT_EQ(session.render(moved, s).samples, 2u);
    session.resize(w + 2, h);
    const gpu::CameraGpu wider = sceneCamera(scene, w + 2, h);
    EXPECT_EQ(session.render(wider, s).samples, 1u) << "the size changed";
    session.accumulate = false;
    EXPECT_EQ(session.render(wider, s).samples, 1u) << "accumulation off";
    EXPECT_EQ(session.render(wider, s).samples, 1u);
    EXPECT_EQ(validationMessageCount(), 0u);
}

TEST(Accumulation, AnimatedSceneRestartsWhenTimeMoves) {
    const Scene scene = loadScene(fixturePath("trs_animation"));
    ASSERT_TRUE(scene.animated);
    const gpu::CameraGpu cam = sceneCamera(scene, 16, 12);
    FrameSession session(lavapipeSession(scene, 16, 12), scene);
    session.accumulate = true;
    EXPECT_EQ(session.render(cam, FrameSettings{}).samples, 1u);
    EXPECT_EQ(session.render(cam, FrameSettings{}).samples, 2u) << "paused: the same pose";
    session.time = 0.25;
    EXPECT_EQ(session.render(cam, FrameSettings{}).samples, 1u) << "the time moved";
    EXPECT_EQ(validationMessageCount(), 0u);
}

// kMaxAccumulatedSamples: the frame that would pass it adds what is left, later ones add nothing
// and show the same image.
TEST(Accumulation, StopsAtItsCap) {
    const Scene scene = loadScene(cornell());
    const gpu::CameraGpu cam = sceneCamera(scene, 2, 2);
    FrameSession session(lavapipeSession(scene, 2, 2), scene);
    session.accumulate = true;
    const uint32_t spp = kMaxAccumulatedSamples / 2 - 1; // two frames leave 2 samples to the cap
    EXPECT_EQ(session.render(cam, withSpp(spp)).samples, spp);
    EXPECT_EQ(session.render(cam, withSpp(spp)).samples, 2 * spp);
    const FrameStats full = session.render(cam, withSpp(spp));
    EXPECT_EQ(full.samples, kMaxAccumulatedSamples);
    EXPECT_EQ(full.primaryRays, 2u * 4u) << "two samples of 2x2 pixels were left";
    const Image8 image = readFrameImage(session.ctx, session.targets);
    const FrameStats after = session.render(cam, withSpp(spp));
    EXPECT_EQ(after.samples, kMaxAccumulatedSamples);
    EXPECT_EQ(after.primaryRays, 0u);
    EXPECT_TRUE(readFrameImage(session.ctx, session.targets).rgba == image.rgba);
    EXPECT_EQ(validationMessageCount(), 0u);
}

// accumulate.comp sums with Kahan's compensation (SampleSum on the CPU): n equal samples mean
// that sample within a float's rounding. A plain float sum of 16384 equal samples is 1.4e-4 to
// 1.6e-4 of itself off (enough to move a converged image's 8-bit codes: the bench's ladder past
// 4096 samples); the compensated one stays within 2^-23.
TEST(Accumulation, ALongSumOfEqualSamplesKeepsItsMean) {
    const glm::vec3 value(0.7f, 0.123f, 0.31f);
    ref::SampleSum cpu;
    glm::vec3 plain(0.0f);
    for (uint32_t s = 0; s < 16384; ++s) {
        cpu.add(value, s == 0);
        plain = s == 0 ? value : plain + value;
    }
    for (int c = 0; c < 3; ++c) {
        EXPECT_NEAR(cpu.sum[c] / 16384.0f, value[c], value[c] * 1.2e-7f) << c;
        EXPECT_GT(std::abs(plain[c] / 16384.0f - value[c]), value[c] * 1e-4f) << c << ": the plain sum drifts";
    }

    // The GPU: a view of a constant environment alone (the camera looks away from the box), every
    // sample of every pixel the same radiance, 8192 samples in two frames past the viewer's cap.
    Scene scene = loadScene(cornell());
    ImageF sky;
    sky.width = sky.height = 1;
    sky.channels = 3;
    sky.data = {value.r, value.g, value.b};
    scene.environment = environmentFromImage(sky, "constant sky");
    CameraPose pose;
    pose.eye = glm::dvec3(0.0, 0.0, 1e3);
    pose.target = glm::dvec3(0.0, 0.0, 2e3);
    const gpu::CameraGpu cam = cameraToGpu(pose, 2, 2);
    FrameSession session(lavapipeSession(scene, 2, 2), scene);
    session.accumulate = true;
    session.accumulationCap = 8192;
    FrameSettings settings = withSpp(4096);
    settings.linearImage = true;
    session.render(cam, settings);
    EXPECT_EQ(session.render(cam, settings).samples, 8192u);
    const ImageF linear = readFrameLinear(session.ctx, session.targets);
    ASSERT_EQ(linear.data.size(), 12u);
    for (size_t i = 0; i < 12; ++i) EXPECT_NEAR(linear.data[i], value[i % 3], value[i % 3] * 2.5e-7f) << i;
    EXPECT_EQ(validationMessageCount(), 0u);
}

// ---- the command line ---------------------------------------------------------------------

TEST(SamplesPerPixel, CliTakesSppAndRefusesZero) {
    const std::string dir = tempDir("spp-cli");
    for (const char* bad : {"0", "4097", "two"}) {
        CommandResult r = runCanopy("render " + cornell() + " --width 8 --height 8 --spp " + bad + " -o " + dir + "/x.png", 60);
        EXPECT_NE(r.exitCode, 0) << bad;
        EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
        EXPECT_NE(r.err.find("--spp"), std::string::npos) << r.err;
        EXPECT_FALSE(std::filesystem::exists(dir + "/x.png")) << bad;
    }
    CommandResult ok = runCanopy("render " + cornell() + " --width 8 --height 8 --spp 4 -o " + dir + "/four.png --stats " +
                                 dir + "/four.json", 60);
    EXPECT_EQ(ok.exitCode, 0) << ok.err;
    EXPECT_TRUE(std::filesystem::exists(dir + "/four.png"));
}

TEST(SamplesPerPixel, AovsComeFromThePixelCentresSample) {
    // DESIGN.md's AOVs are those of the eye ray through the pixel centre (sample 0): with more
    // samples they stay those of one sample, not of the last (jittered) sample.
    const std::string dir = tempDir("spp-aov");
    auto readAll = [](const std::string& path) {
        std::ifstream f(path, std::ios::binary);
        return std::string(std::istreambuf_iterator<char>(f), {});
    };
    for (const char* spp : {"1", "4"}) {
        CommandResult r = runCanopy("render " + cornell() + " --width 24 --height 16 --spp " + std::string(spp) + " -o " + dir +
                                        "/s" + spp + ".png --aov depth,normal,prim --aov-prefix " + dir + "/s" + spp,
                                    60);
        ASSERT_EQ(r.exitCode, 0) << r.err;
    }
    EXPECT_NE(readAll(dir + "/s1.png"), readAll(dir + "/s4.png")) << "four samples smooth the edges";
    for (const char* aov : {".depth.pfm", ".normal.pfm", ".prim.bin"}) {
        std::string one = readAll(dir + "/s1" + aov), four = readAll(dir + "/s4" + aov);
        ASSERT_FALSE(one.empty()) << aov;
        EXPECT_EQ(one, four) << aov << " of four samples is not that of the pixel centre";
    }
}
