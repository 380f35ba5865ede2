// The material layers and transparency of docs/shading.md ("Material layers", "BLEND",
// "Shadow rays") on lavapipe: KHR_materials_specular, _volume and _clearcoat, alphaMode BLEND
// continuation rays and shadow rays through transmissive and blended surfaces, each on its
// project-made scene of assets/ (tools/make_shading_scenes.cpp): the GPU frame against the CPU
// reference (ray counts by kind exactly, images within the real scenes' tolerance, with the stack
// and the treelet traversals), and the feature's absence changing the image where it should.
#include <gtest/gtest.h>

#include <cctype>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "engine/frame/frame.h"
#include "engine/image/image.h"
#include "engine/reference/cpu_render.h"
#include "engine/scene/scene.h"
#include "support/built_scene.h"
#include "support/image_tolerance.h"
#include "support/reference_settings.h"
#include "support/shading_scenes.h"
#include "support/test_support.h"

using namespace canopy;
using namespace canopy::test;
namespace ref = canopy::reference;

namespace {

constexpr uint32_t kSize = 64;

// Shade specialization constants (shaders/shade.comp), as indices into ShadeVariant::constants().
// Indices in ShadeVariant::constants() (constant_id - 1): after the sampled lights' 10-12.
constexpr size_t kSpecularConstant = 12, kClearcoatConstant = 13, kVolumeConstant = 14, kBlendConstant = 15,
                 kShadowsConstant = 16;

Scene asset(const std::string& name) { return loadScene(sourcePath("assets/" + name + ".gltf")); }

/// The GPU frame (stack traversal, or treelets) against the CPU reference: images within the
/// tolerance, ray counts by kind equal, no NaN. Returns the GPU's image.
Image8 expectMatchesTheReference(const Scene& scene, const FrameSettings& settings, const std::string& what,
                                 bool treelets = false) {
    const gpu::CameraGpu cam = sceneCamera(scene, kSize, kSize);
    const ref::CpuRender cpu = ref::renderReference(scene, cam, cpuSettings(settings));
    auto b = buildOnGpu(scene);
    if (treelets) b->useTreelets(TreeletSettings{}, kSize * kSize * std::max(b->scene.lightCount, 1u));
    const BuiltScene::Rendered g = b->renderFresh(cam, settings);
    const ImageMetrics m = compareImages(g.image, cpu.image, kPixelThreshold);
    std::printf("%-40s %s\n", what.c_str(), metricsText(m).c_str());
    if (std::getenv("CANOPY_MATERIALS_DUMP")) {
        std::string name = what;
        for (char& ch : name) ch = std::isalnum(static_cast<unsigned char>(ch)) ? ch : '_';
        const std::string dir = binaryPath("test-output");
        writePng(dir + "/" + name + ".gpu.png", g.image);
        writePng(dir + "/" + name + ".cpu.png", cpu.image);
    }
    EXPECT_TRUE(m.fractionOver < kMaxFractionOver && m.rmse < kMaxRmse) << what << ": " << metricsText(m);
    EXPECT_EQ(g.stats.primaryRays, cpu.rays.primary) << what;
    EXPECT_EQ(g.stats.shadowRays, cpu.rays.shadow) << what;
    EXPECT_EQ(g.stats.reflectionRays, cpu.rays.reflection) << what;
    EXPECT_EQ(g.stats.refractionRays, cpu.rays.refraction) << what;
    EXPECT_EQ(g.stats.nanPixels, 0u) << what;
    EXPECT_FALSE(cpu.nanFound) << what;
    return g.image;
}

std::vector<uint32_t> variantOf(const Scene& scene) {
    auto b = buildOnGpu(scene);
    return shadeVariant(b->scene).constants();
}

/// The scene with `bit` cleared from every material (as if the file had not the extension).
Scene withoutLayer(Scene s, uint32_t bit) {
    for (gpu::Material& m : s.materials) m.layers &= ~bit;
    computeFeatures(s);
    return s;
}

double channelSum(const Image8& im, int c) {
    double sum = 0.0;
    for (size_t i = 0; i < im.rgba.size(); i += 4) sum += im.rgba[i + size_t(c)];
    return sum;
}

int materialNamed(const std::string& path, const std::string& name) {
    std::ifstream in(path);
    const nlohmann::json doc = nlohmann::json::parse(in);
    for (size_t i = 0; i < doc["materials"].size(); ++i)
        if (doc["materials"][i]["name"] == name) return int(i);
    ADD_FAILURE() << path << " has no material " << name;
    return 0;
}

TEST(MaterialsGpu, SpecularLayerScalesTheDielectricReflection) {
    const Scene scene = asset("specular_layer");
    ASSERT_TRUE(scene.features.specular);
    const int none = materialNamed(sourcePath("assets/specular_layer.gltf"), "specular_0");
    const int gold = materialNamed(sourcePath("assets/specular_layer.gltf"), "specular_gold");
    EXPECT_EQ(scene.materials[size_t(none)].specular, 0.0f);
    EXPECT_EQ(scene.materials[size_t(gold)].specularColor, glm::vec3(4.0f, 2.0f, 0.5f));
    const Image8 with = expectMatchesTheReference(scene, FrameSettings{}, "specular_layer");
    const Scene plain = withoutLayer(scene, gpu::kLayerSpecular);
    ASSERT_FALSE(plain.features.specular);
    EXPECT_EQ(variantOf(scene).at(kSpecularConstant), 1u);
    EXPECT_EQ(variantOf(plain).at(kSpecularConstant), 0u) << "a scene without the layer runs no code for it";
    const Image8 without = expectMatchesTheReference(plain, FrameSettings{}, "specular_layer, layer removed");
    // Left sphere (specularFactor 0) loses its reflection, the middle one its gold tint; the right
    // sphere (no extension) is the same in both.
    ImageMetrics m = compareImages(with, without, kPixelThreshold);
    EXPECT_GT(m.fractionOver, 0.03) << "the layer changes the spheres: " << metricsText(m);
    uint64_t rightDiffers = 0;
    for (uint32_t y = 0; y < kSize; ++y)
        for (uint32_t x = kSize * 3 / 4; x < kSize; ++x)
            for (int c = 0; c < 3; ++c) {
                const size_t i = (size_t(y) * kSize + x) * 4 + size_t(c);
                rightDiffers += std::abs(int(with.rgba[i]) - int(without.rgba[i])) > 2;
            }
    EXPECT_EQ(rightDiffers, 0u) << "the sphere without the extension is untouched";
    EXPECT_EQ(validationMessageCount(), 0u);
}

TEST(MaterialsGpu, VolumeAbsorptionTintsThickGlass) {
    const Scene scene = asset("volume_glass");
    ASSERT_TRUE(scene.features.volume);
    const gpu::Material& amber = scene.materials[size_t(materialNamed(sourcePath("assets/volume_glass.gltf"), "amber_glass"))];
    EXPECT_NEAR(amber.attenuation.b, -std::log(0.15) / 0.4, 1e-4) << "-ln(attenuationColor) / attenuationDistance";
    FrameSettings clamp; // PBR Neutral's offset lifts a channel when another one drops: compare unmapped
    clamp.toneMap = ToneMap::Clamp;
    const Image8 with = expectMatchesTheReference(scene, clamp, "volume_glass");
    expectMatchesTheReference(scene, FrameSettings{}, "volume_glass, treelets", true);
    const Scene clear = withoutLayer(scene, gpu::kLayerVolume);
    ASSERT_FALSE(clear.features.volume);
    EXPECT_EQ(variantOf(scene).at(kVolumeConstant), 1u);
    EXPECT_EQ(variantOf(clear).at(kVolumeConstant), 0u);
    const Image8 without = expectMatchesTheReference(clear, clamp, "volume_glass, no volume");
    // Absorption takes blue most and red least, and never adds light.
    uint64_t bluer = 0, lighter = 0;
    for (size_t i = 0; i < with.rgba.size(); i += 4) {
        bluer += int(with.rgba[i + 2]) + 20 < int(without.rgba[i + 2]);
        for (int c = 0; c < 3; ++c) lighter += int(with.rgba[i + size_t(c)]) > int(without.rgba[i + size_t(c)]) + 1;
    }
    EXPECT_GT(bluer, uint64_t(kSize * kSize / 20)) << "the thick block is tinted";
    EXPECT_EQ(lighter, 0u);
    EXPECT_LT(channelSum(with, 2) / channelSum(without, 2), channelSum(with, 0) / channelSum(without, 0));
    EXPECT_EQ(validationMessageCount(), 0u);
}

TEST(MaterialsGpu, ClearcoatAddsAMirrorCoat) {
    const Scene scene = asset("clearcoat_layer");
    ASSERT_TRUE(scene.features.clearcoat);
    const Image8 with = expectMatchesTheReference(scene, FrameSettings{}, "clearcoat_layer");
    Scene bare = scene;
    for (gpu::Material& m : bare.materials) m.clearcoat = 0.0f;
    // clearcoat 0 through the layer's code: the coat's weight is 0, so the image is the bare one.
    const Image8 zero = expectMatchesTheReference(bare, FrameSettings{}, "clearcoat_layer, clearcoatFactor 0");
    const Scene none = withoutLayer(scene, gpu::kLayerClearcoat);
    EXPECT_EQ(variantOf(scene).at(kClearcoatConstant), 1u);
    EXPECT_EQ(variantOf(none).at(kClearcoatConstant), 0u);
    const ImageMetrics m = compareImages(with, zero, kPixelThreshold);
    EXPECT_GT(m.fractionOver, 0.02) << "the coat mirrors the wall on the left sphere: " << metricsText(m);
    uint64_t leftDiffers = 0, rightDiffers = 0;
    for (uint32_t y = 0; y < kSize; ++y)
        for (uint32_t x = 0; x < kSize; ++x) {
            const size_t i = (size_t(y) * kSize + x) * 4;
            int d = 0;
            for (int c = 0; c < 3; ++c) d = std::max(d, std::abs(int(with.rgba[i + size_t(c)]) - int(zero.rgba[i + size_t(c)])));
            (x < kSize / 2 ? leftDiffers : rightDiffers) += d > 2;
        }
    EXPECT_GT(leftDiffers, 20u);
    EXPECT_EQ(rightDiffers, 0u) << "the bare sphere is untouched";
    EXPECT_EQ(validationMessageCount(), 0u);
}

TEST(MaterialsGpu, BlendPaneShowsTheWallBehind) {
    const Scene scene = asset("blend_pane");
    ASSERT_TRUE(scene.features.alphaBlend);
    ASSERT_TRUE(scene.features.shadowTransmit);
    for (const std::string& w : scene.warnings) EXPECT_EQ(w.find("BLEND"), std::string::npos) << w;
    EXPECT_EQ(variantOf(scene).at(kBlendConstant), 1u);
    const Image8 blended = expectMatchesTheReference(scene, FrameSettings{}, "blend_pane");
    expectMatchesTheReference(scene, FrameSettings{}, "blend_pane, treelets", true);
    FrameSettings low;
    low.minWeight = 0.5f; // the continuation (weight 0.7) is traced, a reflection of weight < 0.5 not
    expectMatchesTheReference(scene, low, "blend_pane, min-weight 0.5");
    FrameSettings flat;
    flat.depth = 0; // no continuation: the pane's 30% alone
    const Image8 shallow = expectMatchesTheReference(scene, flat, "blend_pane, depth 0");
    Scene opaque = scene;
    for (gpu::Material& m : opaque.materials)
        if (m.alphaMode == gpu::kAlphaBlend) m.alphaMode = gpu::kAlphaOpaque;
    computeFeatures(opaque);
    EXPECT_EQ(variantOf(opaque).at(kBlendConstant), 0u);
    const Image8 solid = expectMatchesTheReference(opaque, FrameSettings{}, "blend_pane as OPAQUE");
    EXPECT_GT(compareImages(blended, solid, kPixelThreshold).fractionOver, 0.05);
    EXPECT_GT(compareImages(blended, shallow, kPixelThreshold).fractionOver, 0.05);
    // alpha 0.3 in linear radiance: the pane's pixel is 0.3 x the opaque pane plus 0.7 x the wall
    // behind it (lights off, so no shadow differs; the CPU reference's linear image).
    // (The environment's sampled rays go too: their random directions see different things.)
    Scene dark = withoutEnvironment(scene), darkSolid = withoutEnvironment(opaque), darkClear = withoutEnvironment(scene);
    for (Scene* s : {&dark, &darkSolid, &darkClear})
        for (gpu::Light& l : s->lights) l.intensity = 0.0f;
    for (gpu::Material& m : darkClear.materials)
        if (m.alphaMode == gpu::kAlphaBlend) m.baseColor.a = 0.0f;
    const gpu::CameraGpu cam = sceneCamera(scene, kSize, kSize);
    ref::CpuRenderSettings bright;
    bright.ambient = 1.0f;
    const ref::CpuRender a = ref::renderReference(dark, cam, bright), s = ref::renderReference(darkSolid, cam, bright),
                         c = ref::renderReference(darkClear, cam, bright);
    size_t pane = 0;
    for (size_t i = 0; i < a.linear.size(); ++i) {
        if (glm::length(s.linear[i] - c.linear[i]) < 1e-3f) continue; // not behind the pane
        ++pane;
        const glm::vec3 expect = 0.3f * s.linear[i] + 0.7f * c.linear[i];
        for (int k = 0; k < 3; ++k) EXPECT_NEAR(a.linear[i][k], expect[k], 1e-4f + 1e-4f * expect[k]) << "pixel " << i;
    }
    EXPECT_GT(pane, size_t(kSize * kSize / 10)) << "the pane covers part of the image";
    EXPECT_EQ(validationMessageCount(), 0u);
}

TEST(MaterialsGpu, ShadowRaysCrossTransmissiveSurfaces) {
    // The lantern's light alone: the sky's light through the room's openings is not under test.
    const Scene scene = withoutEnvironment(asset("glass_lantern"));
    ASSERT_TRUE(scene.features.shadowTransmit);
    FrameSettings opaque;
    opaque.opaqueShadows = true;
    EXPECT_EQ(variantOf(scene).at(kShadowsConstant), 1u);
    const Image8 lit = expectMatchesTheReference(scene, FrameSettings{}, "glass_lantern");
    expectMatchesTheReference(scene, FrameSettings{}, "glass_lantern, treelets", true);
    const Image8 dark = expectMatchesTheReference(scene, opaque, "glass_lantern, --shadows opaque");
    expectMatchesTheReference(scene, opaque, "glass_lantern, --shadows opaque, treelets", true);
    // The room is lit through the amber glass, and only through it.
    EXPECT_GT(channelSum(lit, 0), 3.0 * channelSum(dark, 0)) << "opaque shadows leave the room to the ambient term";
    EXPECT_GT(channelSum(lit, 0), 1.3 * channelSum(lit, 2)) << "the light comes through amber glass";
    // Glass slab (ior 1, lit from the side): its shadows, too, follow the reference in both modes.
    expectMatchesTheReference(asset("glass_slab"), FrameSettings{}, "glass_slab");
    expectMatchesTheReference(asset("blend_pane"), opaque, "blend_pane, --shadows opaque");
    EXPECT_EQ(validationMessageCount(), 0u);
}

TEST(MaterialsGpu, UnmodelledFeaturesAreOneWarningEach) {
    // clearcoat_layer with a sheen, an iridescence and a clearcoat normal texture added.
    std::ifstream in(sourcePath("assets/clearcoat_layer.gltf"));
    nlohmann::json doc = nlohmann::json::parse(in);
    nlohmann::json& coated = doc["materials"][size_t(materialNamed(sourcePath("assets/clearcoat_layer.gltf"), "red_clearcoat"))];
    coated["extensions"]["KHR_materials_sheen"] = {{"sheenColorFactor", {1, 1, 1}}};
    coated["extensions"]["KHR_materials_iridescence"] = {{"iridescenceFactor", 1}};
    doc["images"] = {{{"uri", "missing_normal.png"}}};
    doc["textures"] = {{{"source", 0}}};
    coated["extensions"]["KHR_materials_clearcoat"]["clearcoatNormalTexture"] = {{"index", 0}};
    const std::string path = tempDir("materials_unmodelled") + "/clearcoat_unmodelled.gltf";
    std::ofstream(path) << doc.dump();
    const Scene s = loadScene(path);
    int sheen = 0, iridescence = 0, normal = 0;
    for (const std::string& w : s.warnings) {
        sheen += w.find("KHR_materials_sheen ignored (materials: red_clearcoat)") != std::string::npos;
        iridescence += w.find("KHR_materials_iridescence ignored (materials: red_clearcoat)") != std::string::npos;
        normal += w.find("clearcoatNormalTexture ignored (materials: red_clearcoat") != std::string::npos;
        EXPECT_EQ(w.find("KHR_materials_clearcoat ignored"), std::string::npos) << w;
    }
    EXPECT_EQ(sheen, 1);
    EXPECT_EQ(iridescence, 1);
    EXPECT_EQ(normal, 1);
    EXPECT_TRUE(s.features.clearcoat);
}

} // namespace
