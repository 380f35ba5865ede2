// Exposure and tone mapping on the GPU (shaders/resolve.comp) against the CPU reference
// (engine/reference/cpu_render.h, engine/image/tonemap.h): every operator at several exposures on
// the analytic two-lights scene (tests/support/shading_scenes.h) and on the Cornell box, whose
// ceiling light is far past 1; the operator's absence changes what it should (highlights that
// clamp saturates, khr-neutral keeps below white; the F90 offset below the shoulder); clamp makes
// no operator variant; the linear image resolve writes only when asked. And the CLI: --tonemap and
// --exposure errors, render -o X.hdr read back by compare and tone mapped into the PNG's image.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "engine/core/scope_exit.h"
#include "engine/frame/frame.h"
#include "engine/image/image.h"
#include "engine/image/linear_image.h"
#include "engine/image/tonemap.h"
#include "engine/reference/cpu_render.h"
#include "engine/reference/texture_sampling.h"
#include "engine/scene/scene.h"
#include "support/built_scene.h"
#include "support/cli_errors.h"
#include "support/image_tolerance.h"
#include "support/reference_settings.h"
#include "support/shading_scenes.h"
#include "support/test_support.h"

using namespace canopy;
using namespace canopy::test;
namespace ref = canopy::reference;
using glm::vec3;

namespace {

const char* const kOperatorNames[] = {"clamp", "aces", "khr-neutral"}; // enum class ToneMap

struct GpuFrame {
    Image8 image;
    ImageF linear;
    FrameStats stats;
};

GpuFrame renderGpu(BuiltScene& b, const gpu::CameraGpu& cam, const FrameSettings& settings) {
    GpuFrame f;
    BuiltScene::Rendered r = b.renderFresh(cam, settings, [&](const FrameTargets& t) {
        if (settings.linearImage) f.linear = readFrameLinear(*b.ctx, t);
        else EXPECT_EQ(t.linear.buffer, VkBuffer(VK_NULL_HANDLE)) << "no linear image unless asked";
    });
    f.image = std::move(r.image);
    f.stats = r.stats;
    return f;
}

FrameSettings settingsOf(ToneMap op, float ev) {
    FrameSettings s;
    s.toneMap = op;
    s.exposure = ev;
    return s;
}

float peakOf(vec3 c) { return std::max(c.r, std::max(c.g, c.b)); }

TEST(ToneMapGpu, EveryOperatorAndExposureMatchesTheReferenceWithinOneLevel) {
    const Scene scene = twoLightsScene();
    const gpu::CameraGpu cam = twoLightsCamera(48, 48);
    auto b = buildOnGpu(scene);
    for (ToneMap op : {ToneMap::Clamp, ToneMap::Aces, ToneMap::KhrNeutral})
        for (float ev : {0.0f, 1.5f, -1.0f, 4.0f}) {
            char what[48];
            std::snprintf(what, sizeof what, "%s at %+.1f EV", kOperatorNames[int(op)], double(ev));
            SCOPED_TRACE(what);
            const FrameSettings settings = settingsOf(op, ev);
            const ref::CpuRender cpu = ref::renderReference(scene, cam, cpuSettings(settings));
            const GpuFrame g = renderGpu(*b, cam, settings);
            const ImageMetrics m = compareImages(g.image, cpu.image, kOneLevel);
            std::printf("%-24s %s\n", what, metricsText(m).c_str());
            EXPECT_LE(m.maxDiff, kOneLevel + 1e-9) << metricsText(m);
            EXPECT_EQ(g.stats.nanPixels, 0u);
        }
    EXPECT_EQ(validationMessageCount(), 0u);
}

TEST(ToneMapGpu, CornellBoxLightMatchesTheReference) {
    // The ceiling light's radiance is far past 1: the shoulder of both curves, at two exposures.
    const Scene scene = loadScene(sourcePath("assets/cornell_box.gltf"));
    const gpu::CameraGpu cam = sceneCamera(scene, 64, 64);
    auto b = buildOnGpu(scene);
    for (ToneMap op : {ToneMap::Aces, ToneMap::KhrNeutral})
        for (float ev : {0.0f, 0.75f}) {
            SCOPED_TRACE(std::string(kOperatorNames[int(op)]) + (ev == 0.0f ? " at 0 EV" : " at +0.75 EV"));
            const FrameSettings settings = settingsOf(op, ev);
            const ref::CpuRender cpu = ref::renderReference(scene, cam, cpuSettings(settings));
            size_t hot = 0;
            for (const vec3& c : cpu.linear) hot += peakOf(c) > 2.0f;
            EXPECT_GT(hot, 16u) << "the light is in view";
            const GpuFrame g = renderGpu(*b, cam, settings);
            const ImageMetrics m = compareImages(g.image, cpu.image, kPixelThreshold);
            EXPECT_LT(m.fractionOver, kMaxFractionOver) << metricsText(m);
            EXPECT_LT(m.rmse, kMaxRmse) << metricsText(m);
        }
    EXPECT_EQ(validationMessageCount(), 0u);
}

TEST(ToneMapGpu, TheOperatorChangesHighlightsAndTheOffsetOnly) {
    const Scene scene = twoLightsScene();
    const gpu::CameraGpu cam = twoLightsCamera(48, 48);
    auto b = buildOnGpu(scene);
    const float ev = 1.5f;
    const ref::CpuRender cpu = ref::renderReference(scene, cam, cpuSettings(settingsOf(ToneMap::Clamp, ev)));
    const GpuFrame clamp = renderGpu(*b, cam, settingsOf(ToneMap::Clamp, ev));
    const GpuFrame neutral = renderGpu(*b, cam, settingsOf(ToneMap::KhrNeutral, ev));
    const float scale = exposureScale(ev);
    size_t highlights = 0, shoulderFree = 0;
    for (size_t i = 0; i < cpu.linear.size(); ++i) {
        const vec3 c = cpu.linear[i] * scale;
        const uint8_t* a = &clamp.image.rgba[i * 4];
        const uint8_t* n = &neutral.image.rgba[i * 4];
        const int clampMax = std::max({a[0], a[1], a[2]}), neutralMax = std::max({n[0], n[1], n[2]});
        if (peakOf(c) > 1.05f && peakOf(c) < 4.0f) {
            // Clamp saturates a channel; PBR Neutral keeps the highlight below white (a peak of 4
            // maps to 1 - 0.0576 / 3.44 = 0.983, 253 once encoded).
            ++highlights;
            EXPECT_EQ(clampMax, 255) << "pixel " << i;
            EXPECT_LE(neutralMax, 253) << "pixel " << i;
        } else if (peakOf(c) < 0.7f && std::min(c.r, std::min(c.g, c.b)) > 0.1f) {
            // Below the shoulder: PBR Neutral is the clamp image of c - F90, within a level.
            ++shoulderFree;
            for (int k = 0; k < 3; ++k) {
                const int want = int(ref::linearToSrgb(c[k] - 0.04f) * 255.0f + 0.5f);
                EXPECT_NEAR(int(n[k]), want, 1) << "pixel " << i << ", channel " << k;
                EXPECT_GT(int(a[k]), int(n[k])) << "the offset darkens, pixel " << i;
            }
        }
    }
    EXPECT_GT(highlights, size_t(48 * 48 / 10)) << "highlights past 1 at +1.5 EV";
    EXPECT_GT(shoulderFree, size_t(20)) << "pixels below the shoulder";
    EXPECT_EQ(validationMessageCount(), 0u);
}

TEST(ToneMapGpu, ClampMakesNoOperatorVariantAndTheLinearImageIsTheReferences) {
    const Scene scene = twoLightsScene();
    const gpu::CameraGpu cam = twoLightsCamera(32, 32);
    auto b = buildOnGpu(scene);
    FrameSettings settings = settingsOf(ToneMap::Clamp, 2.0f);
    renderGpu(*b, cam, settings);
    ASSERT_EQ(b->renderer.programs.resolve.made.size(), 1u);
    EXPECT_EQ(b->renderer.programs.resolve.made.begin()->first, (std::vector<uint32_t>{0u, 0u}))
        << "clamp and no linear image: the variant with neither";
    settings.linearImage = true;
    const GpuFrame g = renderGpu(*b, cam, settings);
    const ref::CpuRender cpu = ref::renderReference(scene, cam, cpuSettings(settings));
    ASSERT_EQ(g.linear.data.size(), cpu.linear.size() * 3);
    ImageF want{cam.width, cam.height, 3, std::vector<float>(cpu.linear.size() * 3)};
    for (size_t i = 0; i < cpu.linear.size(); ++i)
        for (int k = 0; k < 3; ++k) want.data[i * 3 + size_t(k)] = cpu.linear[i][k];
    const LinearMetrics m = compareLinear(want, g.linear, 0.01);
    EXPECT_LT(m.maxRelative, 0.01) << "the radiance before exposure, as the reference's";
    EXPECT_EQ(m.fractionOver, 0.0);
    EXPECT_EQ(b->renderer.programs.resolve.made.count({0u, 1u}), 1u) << "the linear image's own variant";
    EXPECT_EQ(validationMessageCount(), 0u);
}

// ---- the CLI -----------------------------------------------------------------------------

TEST(ToneMapCli, ErrorsAreOneLine) {
    const std::string dir = tempDir("tonemap-cli-errors");
    const std::string render = "render " + sourcePath("assets/cornell_box.gltf") + " --device lavapipe -o " + dir;
    expectUsageError(render + "/x.png --tonemap bogus", "--tonemap");
    expectUsageError(render + "/x.png --tonemap bogus", "khr-neutral");
    expectUsageError(render + "/x.png --exposure 21", "--exposure");
    expectUsageError(render + "/x.png --exposure one", "--exposure");
    expectUsageError(render + "/x.exr", ".hdr");
    expectUsageError("compare " + dir + "/a.hdr " + dir + "/b.png", "one kind");
    expectOneLineError("compare " + dir + "/a.hdr " + dir + "/b.hdr", dir + "/a.hdr", 1); // no such file
    EXPECT_FALSE(std::filesystem::exists(dir + "/x.png"));
    EXPECT_FALSE(std::filesystem::exists(dir + "/x.exr"));
}

TEST(ToneMapCli, HdrIsTheLinearImageThatThePngToneMaps) {
    const std::string dir = tempDir("tonemap-cli-hdr");
    const std::string render = "render " + sourcePath("assets/cornell_box.gltf") +
                               " --device lavapipe --validate --width 48 --height 48 -o " + dir;
    for (const std::string& args : {std::string("/c.png --exposure 0.5"), std::string("/c.hdr --exposure 0.5"),
                                    std::string("/c.pfm"), std::string("/d.hdr --exposure -3 --tonemap aces")}) {
        const CommandResult r = runCanopy(render + args);
        ASSERT_EQ(r.exitCode, 0) << args << ": " << r.err;
    }
    // compare reads them: the RGBE file against the float one within RGBE's precision, and the
    // linear image is the same whatever the exposure and operator.
    const CommandResult near = runCanopy("compare " + dir + "/c.pfm " + dir + "/c.hdr --tolerance 0.01");
    EXPECT_EQ(near.exitCode, 0) << near.out << near.err;
    EXPECT_NE(near.out.find("relative rmse"), std::string::npos) << near.out;
    const CommandResult same = runCanopy("compare " + dir + "/c.hdr " + dir + "/d.hdr --json");
    EXPECT_EQ(same.exitCode, 0) << same.err;
    EXPECT_NE(same.out.find("\"identical\": true"), std::string::npos) << same.out;
    // The PNG is the linear image exposed, tone mapped and encoded: to within a level from the
    // PFM's floats; from the RGBE file within its precision, which the encode's steep start
    // magnifies in the small channels of saturated colours (a step of 1/128 of the red wall's red
    // is several levels of its blue).
    const Image8 png = readPng(dir + "/c.png");
    auto shownFrom = [&](const std::string& file) {
        const ImageF linear = readLinearImage(file);
        EXPECT_EQ(linear.width, png.width);
        EXPECT_EQ(linear.height, png.height);
        Image8 shown = png;
        for (size_t p = 0; p < size_t(png.width) * png.height && p * 3 < linear.data.size(); ++p) {
            const vec3 c(linear.data[p * 3], linear.data[p * 3 + 1], linear.data[p * 3 + 2]);
            const vec3 t = khrPbrNeutral(c * exposureScale(0.5f));
            for (int k = 0; k < 3; ++k) shown.rgba[p * 4 + size_t(k)] = uint8_t(ref::linearToSrgb(t[k]) * 255.0f + 0.5f);
        }
        return shown;
    };
    const ImageMetrics exact = compareImages(shownFrom(dir + "/c.pfm"), png, kOneLevel);
    EXPECT_LE(exact.maxDiff, kOneLevel + 1e-9) << "from the PFM: " << metricsText(exact);
    const ImageMetrics rgbe = compareImages(shownFrom(dir + "/c.hdr"), png, 2.0 / 255.0);
    EXPECT_LT(rgbe.rmse, 1.0 / 255.0) << "from the HDR: " << metricsText(rgbe);
    EXPECT_LT(rgbe.fractionOver, 0.05) << "from the HDR: " << metricsText(rgbe);
    EXPECT_LE(rgbe.maxDiff, 8.0 / 255.0) << "from the HDR: " << metricsText(rgbe);
}

} // namespace
