// The GPU side of docs/shading.md on lavapipe: the frame's ray stack (shaders/shade.comp through
// engine/frame/frame.cpp renderFrame) against the CPU reference (engine/reference/cpu_render.h)
// on the analytic scenes of tests/support/shading_scenes.h and on real scenes: ray counts by
// kind equal the reference's exactly with both traversals, images match, a mirror shows what it
// mirrors, glass of IOR 1 is invisible, total internal reflection past the critical angle, the
// shade variants a scene selects, no NaN at any depth, and --depth / --min-weight on the CLI. And
// that the tests' reference settings of a frame's (cpuSettings) copy every field the reference models.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <ostream>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "engine/core/scope_exit.h"
#include "engine/frame/camera.h"
#include "engine/frame/frame.h"
#include "engine/image/image.h"
#include "engine/reference/cpu_render.h"
#include "engine/scene/scene.h"
#include "engine/reference/texture_sampling.h"
#include "support/built_scene.h"
#include "support/cli_errors.h"
#include "support/image_tolerance.h"
#include "support/reference_settings.h"
#include "support/shading_scenes.h"
#include "support/test_support.h"
#include "tools/fixtures/gltf_builder.h"

using namespace canopy;
using namespace canopy::test;
namespace ref = canopy::reference;
using glm::vec3;

namespace {

struct GpuFrame {
    Image8 image;
    FrameStats stats;
    std::vector<gpu::Hit> hits; ///< eye hits, row-major
};

GpuFrame renderGpu(BuiltScene& b, const gpu::CameraGpu& cam, const FrameSettings& settings = {}) {
    GpuFrame f;
    BuiltScene::Rendered r = b.renderFresh(cam, settings, [&](const FrameTargets& t) { f.hits = readPrimaryHits(*b.ctx, t); });
    f.image = std::move(r.image);
    f.stats = r.stats;
    return f;
}

/// The treelet traversal with batches that hold every ray of a pass (the shadow pass: pixels x lights).
void useTreelets(BuiltScene& b, const gpu::CameraGpu& cam) {
    b.useTreelets(TreeletSettings{}, cam.width * cam.height * std::max(b.scene.shadowsPerSlot, 1u));
}

FrameSettings depthSettings(uint32_t depth) {
    FrameSettings s;
    s.depth = depth;
    return s;
}

/// The frame needs a light (its shadow buffers are per light); the importer gives a scene
/// without one a directional light, and so does this for the scenes built here without one.
Scene withLight(Scene s) {
    if (s.lights.empty()) s.lights.push_back(directional(vec3(-0.3f, -1.0f, -0.5f), kShadingPi));
    return s;
}

std::string countsText(uint64_t primary, uint64_t shadow, uint64_t reflection, uint64_t refraction) {
    std::ostringstream o;
    o << "primary " << primary << ", shadow " << shadow << ", reflection " << reflection << ", refraction " << refraction;
    return o.str();
}

void expectCountsEqual(const FrameStats& gpu, const ref::CpuRender& cpu, const std::string& what) {
    EXPECT_TRUE(gpu.primaryRays == cpu.rays.primary && gpu.shadowRays == cpu.rays.shadow &&
                gpu.reflectionRays == cpu.rays.reflection && gpu.refractionRays == cpu.rays.refraction)
        << what << ": GPU " << countsText(gpu.primaryRays, gpu.shadowRays, gpu.reflectionRays, gpu.refractionRays)
        << "; CPU reference "
        << countsText(cpu.rays.primary, cpu.rays.shadow, cpu.rays.reflection, cpu.rays.refraction);
}

// ---- the reference's settings of a frame's (tests/support/reference_settings.h) -----------------

/// A struct's fields, counted as the initialisers its aggregate initialisation takes.
struct AnyField {
    template <class T>
    operator T() const;
};
template <class T, class... Fields>
constexpr size_t fieldCount() {
    if constexpr (requires { T{Fields{}..., AnyField{}}; }) return fieldCount<T, Fields..., AnyField>();
    else return sizeof...(Fields);
}

TEST(ReferenceSettings, CpuSettingsCopiesEveryFieldTheReferenceModels) {
    // A field added to either struct fails here until cpuSettings copies it or its comment names
    // it as one the reference does not model.
    EXPECT_EQ(fieldCount<FrameSettings>(), 15u)
        << "FrameSettings gained or lost a field: copy it in tests/support/reference_settings.cpp where the CPU "
           "reference models it, and count it here";
    EXPECT_EQ(fieldCount<ref::CpuRenderSettings>(), 9u)
        << "CpuRenderSettings gained or lost a field: copy its FrameSettings equivalent in "
           "tests/support/reference_settings.cpp, and count it here";
    // Every modelled field off both defaults, so that one not copied shows.
    FrameSettings f;
    f.depth = 7;
    f.minWeight = 0.125f;
    f.ambient = 0.25f;
    f.exposure = -1.5f;
    f.toneMap = ToneMap::Aces;
    f.opaqueShadows = true;
    f.spp = 3;
    const ref::CpuRenderSettings d{};
    ASSERT_TRUE(d.depth != 7 && d.minWeight != 0.125f && d.ambient != 0.25f && d.exposure != -1.5f &&
                d.toneMap != ToneMap::Aces && !d.opaqueShadows && d.spp != 3)
        << "the values below must differ from the reference's defaults";
    const ref::CpuRenderSettings c = cpuSettings(f);
    EXPECT_EQ(c.depth, 7u);
    EXPECT_EQ(c.minWeight, 0.125f);
    EXPECT_EQ(c.ambient, 0.25f);
    EXPECT_EQ(c.exposure, -1.5f);
    EXPECT_EQ(c.toneMap, ToneMap::Aces);
    EXPECT_TRUE(c.opaqueShadows);
    EXPECT_EQ(c.spp, 3u);
    EXPECT_FALSE(c.reflection.has_value()) << "picked from the scene's features, as the frame does";
    EXPECT_FALSE(c.transmission.has_value());
    // The two structs' defaults agree: a default frame is the default reference.
    const FrameSettings g{};
    EXPECT_EQ(g.depth, d.depth);
    EXPECT_EQ(g.minWeight, d.minWeight);
    EXPECT_EQ(g.ambient, d.ambient);
    EXPECT_EQ(g.exposure, d.exposure);
    EXPECT_EQ(g.toneMap, d.toneMap);
    EXPECT_EQ(g.opaqueShadows, d.opaqueShadows);
    EXPECT_EQ(g.spp, d.spp);
}

// ---- the analytic scenes -----------------------------------------------------------------

struct AnalyticCase {
    std::string name;
    Scene scene;
    gpu::CameraGpu camera;
    uint32_t depth;
    bool sameSceneAsBefore = false; ///< the case before's scene and camera at another depth
};

std::vector<AnalyticCase> analyticCases(uint32_t w, uint32_t h) {
    std::vector<AnalyticCase> cases;
    const Scene glassMetal = glassBeforeMetalScene();
    for (uint32_t depth : {1u, 2u, 3u})
        cases.push_back({"glass before metal, depth " + std::to_string(depth), glassMetal, glassBeforeMetalCamera(w, h), depth,
                         depth > 1});
    // Centred on the critical angle: about half the pixels are past it.
    cases.push_back({"total internal reflection", withLight(tirScene()), tirCamera(41.81, 30.0f, w, h), 4});
    const MirrorScenes mirror = mirrorScenes();
    cases.push_back({"mirror", mirror.withMirror, mirror.camera(w, h), 4});
    cases.push_back({"mirrored camera, no mirror", mirror.direct, mirror.mirroredCamera(w, h), 4});
    const GlassSlabScenes slab = glassSlabScenes();
    cases.push_back({"glass slab of IOR 1", slab.slab, slab.camera(w, h), 4});
    cases.push_back({"two lights", twoLightsScene(), twoLightsCamera(w, h), 4});
    cases.push_back({"two glass panes", glassPanesScene(), glassPanesCamera(w, h), 4});
    return cases;
}

TEST(ShadingGpu, RayCountsByKindEqualTheReference) {
    const uint32_t w = 24, h = 24;
    const std::vector<AnalyticCase> cases = analyticCases(w, h);
    // The cases of one scene (glass before metal at three depths) share its build and each
    // traversal's tracer: all their stack frames, then all their treelet frames.
    for (size_t first = 0, end = 0; first < cases.size(); first = end) {
        for (end = first + 1; end < cases.size() && cases[end].sameSceneAsBefore;) ++end;
        auto b = buildOnGpu(cases[first].scene);
        std::vector<GpuFrame> stack;
        for (size_t i = first; i < end; ++i) stack.push_back(renderGpu(*b, cases[i].camera, depthSettings(cases[i].depth)));
        useTreelets(*b, cases[first].camera);
        for (size_t i = first; i < end; ++i) {
            const AnalyticCase& c = cases[i];
            SCOPED_TRACE(c.name);
            const FrameSettings settings = depthSettings(c.depth);
            const ref::CpuRender cpu = ref::renderReference(c.scene, c.camera, cpuSettings(settings));
            ASSERT_FALSE(cpu.nanFound);
            expectCountsEqual(stack[i - first].stats, cpu, c.name + ", stack traversal");
            EXPECT_EQ(stack[i - first].stats.nanPixels, 0u);
            const GpuFrame treelet = renderGpu(*b, c.camera, settings);
            expectCountsEqual(treelet.stats, cpu, c.name + ", treelet traversal");
            EXPECT_EQ(treelet.stats.nanPixels, 0u);
            EXPECT_EQ(treelet.image.rgba, stack[i - first].image.rgba) << "the two traversals find the same hits";
        }
    }
    // The glass-before-metal counts per pixel worked out by hand (test_cpu_render) hold on the GPU.
    auto b = buildOnGpu(withoutEnvironment(glassBeforeMetalScene())); // the light's shadow ray alone
    const uint64_t n = uint64_t(w) * h;
    const FrameStats d3 = renderGpu(*b, glassBeforeMetalCamera(w, h), depthSettings(3)).stats;
    EXPECT_EQ(d3.shadowRays, n);
    EXPECT_EQ(d3.reflectionRays, 4 * n);
    EXPECT_EQ(d3.refractionRays, 3 * n);
    EXPECT_EQ(validationMessageCount(), 0u);
}

TEST(ShadingGpu, AnalyticScenesMatchTheReferenceWithinOneLevel) {
    const uint32_t w = 64, h = 64;
    for (const AnalyticCase& c : analyticCases(w, h)) {
        SCOPED_TRACE(c.name);
        const FrameSettings settings = depthSettings(c.depth);
        const ref::CpuRender cpu = ref::renderReference(c.scene, c.camera, cpuSettings(settings));
        auto b = buildOnGpu(c.scene);
        const GpuFrame g = renderGpu(*b, c.camera, settings);
        const ImageMetrics m = compareImages(g.image, cpu.image, kOneLevel);
        std::printf("%-32s %s\n", c.name.c_str(), metricsText(m).c_str());
        EXPECT_LE(m.maxDiff, kOneLevel + 1e-9) << c.name << ": " << metricsText(m);
        EXPECT_EQ(g.stats.nanPixels, 0u);
        expectCountsEqual(g.stats, cpu, c.name);
    }
    EXPECT_EQ(validationMessageCount(), 0u);
}

// ---- real scenes -------------------------------------------------------------------------

struct RealCase {
    const char* name;
    bool asset; ///< assets/NAME.gltf, else a fixture ("fixture:NAME") or corpus scene (scenePathOf)
    std::string path() const { return asset ? sourcePath(std::string("assets/") + name + ".gltf") : scenePathOf(name); }
};

void PrintTo(const RealCase& c, std::ostream* os) { *os << c.name; }

class ShadingGpuScenes : public ::testing::TestWithParam<RealCase> {};

TEST_P(ShadingGpuScenes, MatchesTheReference) {
    const RealCase& c = GetParam();
    const std::string path = c.path();
    if (path.empty()) GTEST_SKIP() << corpusMissing(c.name);
    const Scene scene = loadScene(path);
    const uint32_t w = 64, h = 64;
    const gpu::CameraGpu cam = sceneCamera(scene, w, h);
    const FrameSettings settings;
    const ref::CpuRender cpu = ref::renderReference(scene, cam, cpuSettings(settings));
    auto b = buildOnGpu(scene);
    const GpuFrame g = renderGpu(*b, cam, settings);
    const ImageMetrics m = compareImages(g.image, cpu.image, kPixelThreshold);
    std::printf("%-20s %s; GPU %s; CPU %s\n", c.name, metricsText(m).c_str(),
                countsText(g.stats.primaryRays, g.stats.shadowRays, g.stats.reflectionRays, g.stats.refractionRays).c_str(),
                countsText(cpu.rays.primary, cpu.rays.shadow, cpu.rays.reflection, cpu.rays.refraction).c_str());
    const bool ok = m.fractionOver < kMaxFractionOver && m.rmse < kMaxRmse;
    if (!ok) {
        const std::string dir = binaryPath("test-output/shading_gpu");
        std::filesystem::create_directories(dir);
        writePng(dir + "/" + c.name + ".gpu.png", g.image);
        writePng(dir + "/" + c.name + ".cpu.png", cpu.image);
        writePng(dir + "/" + c.name + ".diff.png", differenceImage(g.image, cpu.image, 4.0));
    }
    EXPECT_TRUE(ok) << c.name << ": " << metricsText(m) << " (want fraction over 8/255 < " << kMaxFractionOver
                    << ", rmse < 2/255); images in build/test-output/shading_gpu";
    EXPECT_EQ(g.stats.nanPixels, 0u);
    EXPECT_FALSE(cpu.nanFound);
    EXPECT_EQ(validationMessageCount(), 0u);
}

INSTANTIATE_TEST_SUITE_P(Scenes, ShadingGpuScenes,
                         ::testing::Values(RealCase{"cornell_box_glass", true}, RealCase{"glass_prism", true},
                                           RealCase{"alpha_mask", true}, RealCase{"vertex_colors", true},
                                           RealCase{"lights_three", true}, RealCase{"fixture:textured", false},
                                           RealCase{"fixture:box", false}, RealCase{"fixture:lights", false},
                                           RealCase{"fixture:negative_scale", false}, RealCase{"fixture:normal_map", false}),
                         [](const ::testing::TestParamInfo<RealCase>& i) { return caseNameOf(i.param.name); });
INSTANTIATE_TEST_SUITE_P(Corpus, ShadingGpuScenes,
                         ::testing::Values(RealCase{"TransmissionTest", false}, RealCase{"BoxTextured", false},
                                           RealCase{"WaterBottle", false}, RealCase{"Avocado", false}),
                         [](const ::testing::TestParamInfo<RealCase>& i) { return std::string(i.param.name); });

// ---- what the shading model promises ------------------------------------------------------

TEST(ShadingGpu, MirrorShowsTheMirroredColour) {
    // Lambert shading does not depend on the view: each mirror pixel equals the pixel that the
    // camera mirrored in the mirror's plane sees directly, in the scene without the mirror. A point
    // light near the wall (beside the directional one) makes the wall's colour vary from point to
    // point, so that only the right wall point gives a mirror pixel its colour.
    const uint32_t w = 32, h = 32;
    MirrorScenes scenes = mirrorScenes();
    for (Scene* s : {&scenes.withMirror, &scenes.direct}) {
        s->lights.push_back(pointLight(vec3(3.5f, 1.0f, -4.0f), vec3(1.0f), 3.0f));
        *s = withoutEnvironment(*s); // the sampled sky's numbers differ between mirrored and direct rays
    }
    auto withMirror = buildOnGpu(scenes.withMirror);
    auto direct = buildOnGpu(scenes.direct);
    const GpuFrame a = renderGpu(*withMirror, scenes.camera(w, h));
    const GpuFrame b = renderGpu(*direct, scenes.mirroredCamera(w, h));
    uint64_t mirrorPixels = 0;
    int worst = 0, darkest = 255, brightest = 0;
    for (size_t i = 0; i < a.hits.size(); ++i) {
        const gpu::Hit& hit = a.hits[i];
        if (hit.prim == gpu::kInvalid || scenes.withMirror.triangles[hit.prim].material != scenes.mirrorMaterial) continue;
        ++mirrorPixels;
        ASSERT_NE(b.hits[i].prim, gpu::kInvalid) << "pixel " << i << ": the mirrored camera sees the wall";
        for (size_t k = 0; k < 3; ++k)
            worst = std::max(worst, std::abs(int(a.image.rgba[i * 4 + k]) - int(b.image.rgba[i * 4 + k])));
        darkest = std::min(darkest, int(a.image.rgba[i * 4]));
        brightest = std::max(brightest, int(a.image.rgba[i * 4]));
    }
    EXPECT_GE(mirrorPixels, uint64_t(w * h / 4)) << "the mirror covers a good part of the image";
    EXPECT_LE(worst, 2) << "largest difference between a mirror pixel and the mirrored camera's, in 1/255";
    EXPECT_GE(brightest - darkest, 30) << "the wall seen in the mirror varies (red " << darkest << ".." << brightest << ")";
    EXPECT_EQ(a.stats.reflectionRays, mirrorPixels) << "one reflection ray per mirror pixel";
    EXPECT_EQ(a.stats.refractionRays, 0u);
    EXPECT_EQ(a.stats.nanPixels, 0u);
    EXPECT_EQ(b.stats.nanPixels, 0u);
    EXPECT_EQ(validationMessageCount(), 0u);
}

TEST(ShadingGpu, GlassOfIorOneIsInvisible) {
    const uint32_t w = 32, h = 32;
    const GlassSlabScenes scenes = glassSlabScenes();
    auto slab = buildOnGpu(scenes.slab);
    auto sky = buildOnGpu(scenes.sky);
    const GpuFrame a = renderGpu(*slab, scenes.camera(w, h));
    const GpuFrame b = renderGpu(*sky, scenes.camera(w, h));
    const ImageMetrics m = compareImages(a.image, b.image, kOneLevel);
    EXPECT_LE(m.maxDiff, kOneLevel + 1e-9) << "with the slab against without: " << metricsText(m);
    uint64_t covered = 0;
    for (const gpu::Hit& hit : a.hits) covered += hit.prim != gpu::kInvalid;
    EXPECT_GT(covered, uint64_t(w * h / 8)) << "the slab covers part of the image";
    EXPECT_LT(covered, uint64_t(w * h));
    EXPECT_GT(a.stats.refractionRays, 0u);
    EXPECT_EQ(a.stats.refractionRays, 2 * covered) << "in and out of the slab";
    EXPECT_EQ(a.stats.reflectionRays, 0u) << "Fresnel 0: no reflection worth tracing";
    EXPECT_EQ(a.stats.nanPixels, 0u);
    EXPECT_EQ(b.stats.nanPixels, 0u);
    EXPECT_EQ(validationMessageCount(), 0u);
}

TEST(ShadingGpu, TotalInternalReflectionPastTheCriticalAngle) {
    // From inside glass of IOR 1.5 the surface y = 0 is met at theta from its normal; past
    // asin(1/1.5) = 41.81 degrees the hit reflects and refracts nothing. One pixel per frame: the
    // frame's counts are that slot's.
    const Scene scene = withLight(tirScene());
    auto b = buildOnGpu(scene);
    const FrameSettings one = depthSettings(1);
    for (double degrees : {45.0, 41.9, 41.7, 40.0, 20.0}) {
        SCOPED_TRACE(degrees);
        const bool tir = 1.5 * std::sin(degrees * 3.14159265358979323846 / 180.0) >= 1.0;
        const GpuFrame f = renderGpu(*b, tirCamera(degrees, 10.0f, 1, 1), one);
        ASSERT_NE(f.hits[0].prim, gpu::kInvalid);
        EXPECT_EQ(f.stats.reflectionRays, 1u);
        EXPECT_EQ(f.stats.refractionRays, tir ? 0u : 1u);
        EXPECT_EQ(f.stats.shadowRays, 0u) << "glass: kd = 0";
        EXPECT_EQ(f.stats.nanPixels, 0u);
    }
    // Whole images: all past the critical angle (50..70 degrees), all below it (10..30), and across it.
    const uint32_t w = 16, h = 16;
    struct View {
        double centre;
        const char* what;
    };
    for (const View& v : {View{60.0, "past"}, View{20.0, "below"}, View{41.81, "across"}}) {
        SCOPED_TRACE(v.what);
        const gpu::CameraGpu cam = tirCamera(v.centre, 20.0f, w, h);
        const GpuFrame f = renderGpu(*b, cam, one);
        const ref::CpuRender cpu = ref::renderReference(scene, cam, cpuSettings(one));
        expectCountsEqual(f.stats, cpu, v.what);
        EXPECT_EQ(f.stats.reflectionRays, uint64_t(w * h)) << "every pixel reflects";
        if (v.centre > 45.0) {
            EXPECT_EQ(f.stats.refractionRays, 0u);
        } else if (v.centre < 35.0) {
            EXPECT_EQ(f.stats.refractionRays, uint64_t(w * h));
        } else {
            EXPECT_GT(f.stats.refractionRays, uint64_t(w * h / 4));
            EXPECT_LT(f.stats.refractionRays, uint64_t(w * h * 3 / 4));
        }
        EXPECT_EQ(f.stats.nanPixels, 0u);
    }
    EXPECT_EQ(validationMessageCount(), 0u);
}

// ---- shade variants -----------------------------------------------------------------------

constexpr size_t kTransmissionConstant = 4; // ShadeVariant::constants()[4]

TEST(ShadingGpu, VariantsFollowTheSceneFeatures) {
    {
        ShadeVariant v;
        v.transmission = true;
        ASSERT_EQ(v.constants().at(kTransmissionConstant), 1u) << "index 4 of the constants is transmission";
    }
    const uint32_t w = 32, h = 32;
    // A mirror, no transmission: no transmission variant made, no refraction ray.
    {
        const MirrorScenes scenes = mirrorScenes();
        auto b = buildOnGpu(scenes.withMirror);
        EXPECT_FALSE(shadeVariant(b->scene).transmission);
        EXPECT_TRUE(shadeVariant(b->scene).reflection);
        const GpuFrame f = renderGpu(*b, scenes.camera(w, h));
        EXPECT_EQ(f.stats.refractionRays, 0u);
        EXPECT_GT(f.stats.reflectionRays, 0u);
        EXPECT_EQ(f.stats.nanPixels, 0u);
        ASSERT_FALSE(b->renderer.programs.shade.made.empty());
        for (const auto& [constants, program] : b->renderer.programs.shade.made)
            EXPECT_EQ(constants.at(kTransmissionConstant), 0u) << "a transmission variant was made for the mirror scene";
    }
    // Nothing reflective or transmissive: one shade iteration, neither variant.
    for (const char* asset : {"cornell_box", "lights_three"}) {
        SCOPED_TRACE(asset);
        const Scene scene = loadScene(sourcePath(std::string("assets/") + asset + ".gltf"));
        auto b = buildOnGpu(scene);
        ASSERT_FALSE(shadeVariant(b->scene).reflection || shadeVariant(b->scene).transmission);
        const GpuFrame f = renderGpu(*b, sceneCamera(scene, w, h));
        EXPECT_EQ(f.stats.shadeIterations, 1u);
        EXPECT_EQ(f.stats.reflectionRays, 0u);
        EXPECT_EQ(f.stats.refractionRays, 0u);
        EXPECT_EQ(f.stats.nanPixels, 0u);
        for (const auto& [constants, program] : b->renderer.programs.shade.made) {
            EXPECT_EQ(constants.at(3), 0u) << "reflection variant";
            EXPECT_EQ(constants.at(kTransmissionConstant), 0u) << "transmission variant";
        }
    }
    // A transmissive scene makes exactly the transmission variant.
    {
        const Scene scene = loadScene(sourcePath("assets/cornell_box_glass.gltf"));
        auto b = buildOnGpu(scene);
        const ShadeVariant v = shadeVariant(b->scene);
        ASSERT_TRUE(v.transmission);
        const GpuFrame f = renderGpu(*b, sceneCamera(scene, w, h));
        EXPECT_GT(f.stats.refractionRays, 0u);
        EXPECT_GT(f.stats.shadeIterations, 1u);
        EXPECT_EQ(f.stats.nanPixels, 0u);
        ASSERT_EQ(b->renderer.programs.shade.made.size(), 1u);
        EXPECT_EQ(b->renderer.programs.shade.made.begin()->first, v.constants());
        EXPECT_EQ(b->renderer.programs.shade.made.begin()->first.at(kTransmissionConstant), 1u);
    }
    EXPECT_EQ(validationMessageCount(), 0u);
}

// ---- normal, occlusion and emissive strength (the normal_map fixture, tools/make_fixtures.cpp) ----

/// The scene without its materials' normal textures (or occlusion textures), as if the file had none.
Scene without(Scene s, bool normal, bool occlusion) {
    for (gpu::Material& m : s.materials) {
        if (normal) m.normalTexture.texture = -1;
        if (occlusion) m.occlusionTexture.texture = -1;
    }
    if (normal) s.tangents.clear();
    computeFeatures(s);
    return s;
}

/// GPU against CPU at the real scenes' tolerance; returns the GPU's frame.
GpuFrame expectMatchesTheReference(const Scene& scene, const gpu::CameraGpu& cam, const FrameSettings& settings,
                                   const std::string& what) {
    const ref::CpuRender cpu = ref::renderReference(scene, cam, cpuSettings(settings));
    auto b = buildOnGpu(scene);
    GpuFrame g = renderGpu(*b, cam, settings);
    const ImageMetrics m = compareImages(g.image, cpu.image, kPixelThreshold);
    std::printf("%-28s %s\n", what.c_str(), metricsText(m).c_str());
    EXPECT_TRUE(m.fractionOver < kMaxFractionOver && m.rmse < kMaxRmse) << what << ": " << metricsText(m);
    EXPECT_EQ(g.stats.nanPixels, 0u) << what;
    EXPECT_FALSE(cpu.nanFound) << what;
    return g;
}

TEST(ShadingGpu, NormalTextureBendsTheShadingAsTheReferenceDoes) {
    const Scene scene = loadScene(fixturePath("normal_map"));
    ASSERT_TRUE(scene.features.normalTextures);
    const uint32_t w = 96, h = 96;
    const gpu::CameraGpu cam = sceneCamera(scene, w, h);
    const FrameSettings settings;
    const GpuFrame bumpy = expectMatchesTheReference(scene, cam, settings, "normal_map");
    const Scene flat = without(scene, true, false);
    ASSERT_FALSE(flat.features.normalTextures);
    const GpuFrame plain = expectMatchesTheReference(flat, cam, settings, "normal_map, no normal texture");
    // The bumps under a grazing light: lit on one side, dark on the other, the flat quad even.
    const ImageMetrics m = compareImages(bumpy.image, plain.image, kPixelThreshold);
    EXPECT_GT(m.fractionOver, 0.15) << "the normal texture changes the image clearly: " << metricsText(m);
    EXPECT_GT(m.rmse, 10.0 / 255.0) << metricsText(m);
    {
        auto b = buildOnGpu(scene);
        EXPECT_TRUE(shadeVariant(b->scene).normalTextures);
        auto f = buildOnGpu(flat);
        EXPECT_FALSE(shadeVariant(f->scene).normalTextures) << "a scene without normal textures runs no code for them";
    }
    EXPECT_EQ(validationMessageCount(), 0u);
}

TEST(ShadingGpu, OcclusionDarkensTheAmbientAndEnvironmentTermsAlone) {
    const Scene scene = loadScene(fixturePath("normal_map"));
    ASSERT_TRUE(scene.features.occlusion);
    const Scene open = without(scene, false, true);
    ASSERT_FALSE(open.features.occlusion);
    const uint32_t w = 64, h = 64;
    const gpu::CameraGpu cam = sceneCamera(scene, w, h);
    FrameSettings strong;
    strong.ambient = 0.6f;
    const GpuFrame occluded = expectMatchesTheReference(scene, cam, strong, "occlusion, ambient 0.6");
    const GpuFrame plain = expectMatchesTheReference(open, cam, strong, "no occlusion, ambient 0.6");
    uint64_t darker = 0, lighter = 0;
    for (size_t i = 0; i < occluded.image.rgba.size(); i += 4) {
        const int a = occluded.image.rgba[i], b = plain.image.rgba[i];
        darker += a + 4 < b;
        lighter += a > b + 1;
    }
    EXPECT_EQ(lighter, 0u) << "occlusion never brightens";
    EXPECT_GT(darker, uint64_t(w * h / 8)) << "the bars of occlusion 64/255 darken the ambient part";
    // Without the ambient term and the environment the occlusion texture changes nothing: lights
    // and shadows keep it.
    FrameSettings none;
    none.ambient = 0.0f;
    auto b = buildOnGpu(withoutEnvironment(scene));
    auto c = buildOnGpu(withoutEnvironment(open));
    const ImageMetrics m = compareImages(renderGpu(*b, cam, none).image, renderGpu(*c, cam, none).image, kOneLevel);
    EXPECT_LE(m.maxDiff, kOneLevel + 1e-9) << "ambient 0, no environment: " << metricsText(m);
    // With the default sky (ambient still 0) it darkens the environment's light.
    const GpuFrame skyOccluded = expectMatchesTheReference(scene, cam, none, "occlusion, sky, ambient 0");
    const GpuFrame skyPlain = expectMatchesTheReference(open, cam, none, "no occlusion, sky, ambient 0");
    uint64_t skyDarker = 0;
    for (size_t i = 0; i < skyOccluded.image.rgba.size(); i += 4) skyDarker += skyOccluded.image.rgba[i] + 4 < skyPlain.image.rgba[i];
    EXPECT_GT(skyDarker, uint64_t(w * h / 8)) << "the occlusion texture darkens the environment term";
    EXPECT_EQ(validationMessageCount(), 0u);
}

TEST(ShadingGpu, EmissiveStrengthScalesTheEmission) {
    // A black quad (kd = 0, roughness 1: nothing but its emission) of emissiveFactor (0.1, 0.05,
    // 0.02) times KHR_materials_emissive_strength, seen head-on, the clamp tone mapper: the centre
    // pixel is the sRGB encoding of factor x strength.
    const std::string dir = tempDir("shading-gpu-emissive");
    const uint32_t w = 8, h = 8;
    const gpu::CameraGpu cam = camera(vec3(0, 0, 3), vec3(0, 0, -1), vec3(0, 1, 0), vec3(1, 0, 0), 20.0f, w, h);
    FrameSettings settings;
    settings.toneMap = ToneMap::Clamp;
    const vec3 factor(0.1f, 0.05f, 0.02f);
    for (float strength : {1.0f, 4.0f, 8.0f}) {
        SCOPED_TRACE(strength);
        fixtures::GltfBuilder g;
        g.doc["extensionsUsed"] = {"KHR_materials_emissive_strength"};
        g.material({{"pbrMetallicRoughness", {{"baseColorFactor", {0, 0, 0, 1}}, {"metallicFactor", 0.0}}},
                    {"emissiveFactor", {factor.x, factor.y, factor.z}},
                    {"extensions", {{"KHR_materials_emissive_strength", {{"emissiveStrength", strength}}}}}});
        const int mesh = g.mesh({{"attributes", {{"POSITION", g.positions({{-1, -1, 0}, {1, -1, 0}, {1, 1, 0}, {-1, 1, 0}})}}},
                                 {"indices", g.indices({0, 1, 2, 0, 2, 3})}, {"material", 0}});
        g.scene({g.node({{"mesh", mesh}})});
        const Scene scene = loadScene(g.write(dir, "emissive"));
        auto b = buildOnGpu(scene);
        const GpuFrame f = renderGpu(*b, cam, settings);
        const size_t centre = (size_t(h / 2) * w + w / 2) * 4;
        for (int c = 0; c < 3; ++c) {
            const int want = int(std::lround(255.0f * ref::linearToSrgb(factor[c] * strength)));
            EXPECT_NEAR(int(f.image.rgba[centre + size_t(c)]), want, 1) << "channel " << c;
        }
    }
    EXPECT_EQ(validationMessageCount(), 0u);
}

// ---- no NaN, counts by depth ---------------------------------------------------------------

TEST(ShadingGpu, NoNanAtAnyDepthAndCountsGrowWithDepth) {
    const Scene scene = loadScene(sourcePath("assets/cornell_box_glass.gltf"));
    const uint32_t w = 32, h = 32;
    const gpu::CameraGpu cam = sceneCamera(scene, w, h);
    auto b = buildOnGpu(scene);
    FrameStats previous;
    for (uint32_t depth = 1; depth <= kMaxDepth; ++depth) {
        SCOPED_TRACE(depth);
        const FrameSettings settings = depthSettings(depth);
        const FrameStats s = renderGpu(*b, cam, settings).stats;
        EXPECT_EQ(s.nanPixels, 0u);
        const ref::CpuRender cpu = ref::renderReference(scene, cam, cpuSettings(settings));
        EXPECT_FALSE(cpu.nanFound);
        expectCountsEqual(s, cpu, "depth " + std::to_string(depth));
        if (depth > 1) {
            EXPECT_GE(s.shadowRays, previous.shadowRays);
            EXPECT_GE(s.reflectionRays, previous.reflectionRays);
            EXPECT_GE(s.refractionRays, previous.refractionRays);
            EXPECT_GE(s.shadeIterations, previous.shadeIterations);
        }
        if (depth == 2) {
            EXPECT_GT(s.reflectionRays + s.refractionRays, previous.reflectionRays + previous.refractionRays);
        }
        previous = s;
    }
    EXPECT_EQ(validationMessageCount(), 0u);
}

// ---- the CLI -----------------------------------------------------------------------------

TEST(ShadingGpuCli, DepthAndMinWeight) {
    const std::string dir = tempDir("shading-gpu-cli");
    const std::string base = "render " + sourcePath("assets/cornell_box_glass.gltf") + " -o " + dir +
                             "/x.png --device lavapipe --validate --width 24 --height 24";
    for (const auto& [args, option] : {std::pair<std::string, std::string>{" --depth 9", "--depth"},
                                       {" --min-weight 0", "--min-weight"}}) {
        SCOPED_TRACE(args);
        expectUsageError(base + args, option);
    }
    auto raysOf = [&](const std::string& args) {
        const CommandResult r = runCanopy(base + args + " --stats " + dir + "/s.json");
        EXPECT_EQ(r.exitCode, 0) << r.err;
        return readJson(dir + "/s.json").at("rays");
    };
    const nlohmann::json zero = raysOf(" --depth 0");
    EXPECT_EQ(zero.at("reflection").get<uint64_t>(), 0u) << zero.dump();
    EXPECT_EQ(zero.at("refraction").get<uint64_t>(), 0u) << zero.dump();
    EXPECT_EQ(zero.at("primary").get<uint64_t>(), 24u * 24u) << zero.dump();
    const nlohmann::json two = raysOf(" --depth 2");
    EXPECT_GT(two.at("reflection").get<uint64_t>(), 0u) << two.dump();
    EXPECT_GT(two.at("refraction").get<uint64_t>(), 0u) << two.dump();
}

} // namespace
