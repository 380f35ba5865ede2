// Image regression on lavapipe: scenes rendered by the real CLI and compared with committed
// references under tests/references/<device key>/ (device and driver name), by RMSE and the
// fraction of pixels off by more than 8/255. A failure leaves image, reference and difference in
// build/test-output/regression/. Regenerate every reference with:
//     CANOPY_UPDATE_REFERENCES=1 ctest --test-dir build -R Regression
#include <gtest/gtest.h>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <filesystem>
#include "engine/frame/stats_json.h"
#include "engine/image/image.h"
#include "support/image_tolerance.h"
#include "support/test_support.h"

using namespace canopy;
using namespace canopy::test;
namespace fs = std::filesystem;

namespace {

struct Case {
    const char* name;
    const char* scene; // as scenePathOf takes it: "asset:NAME", "fixture:NAME", or a corpus scene
    const char* args;
};

void PrintTo(const Case& c, std::ostream* os) { *os << c.name; }

class Regression : public ::testing::TestWithParam<Case> {};

TEST_P(Regression, MatchesReference) {
    const Case& c = GetParam();
    CANOPY_SCENE(scene, c.scene);
    std::string key = deviceKey(lavapipe());
    std::string refDir = sourcePath("tests/references/" + key);
    std::string outDir = binaryPath("test-output/regression");
    fs::create_directories(outDir);
    std::string image = outDir + "/" + c.name + ".png";
    CommandResult r = runCanopy("render " + scene + " -o " + image + " --device lavapipe --validate " + c.args);
    ASSERT_EQ(r.exitCode, 0) << r.err;
    std::string reference = refDir + "/" + c.name + ".png";
    const char* update = std::getenv("CANOPY_UPDATE_REFERENCES");
    if (update && std::string(update) == "1") {
        fs::create_directories(refDir);
        fs::copy_file(image, reference, fs::copy_options::overwrite_existing);
        std::printf("updated %s\n", reference.c_str());
        return;
    }
    ASSERT_TRUE(fs::exists(reference)) << "no reference for device '" << key << "': " << reference
                                       << " (regenerate: CANOPY_UPDATE_REFERENCES=1 ctest --test-dir build -R Regression)";
    Image8 got = readPng(image), want = readPng(reference);
    ImageMetrics m = compareImages(got, want, kPixelThreshold);
    bool ok = m.rmse <= kRegressionRmse && m.fractionOver <= kRegressionFractionOver;
    if (!ok) {
        writePng(outDir + "/" + c.name + ".diff.png", differenceImage(got, want, 4.0));
        fs::copy_file(reference, outDir + "/" + c.name + ".reference.png", fs::copy_options::overwrite_existing);
    }
    EXPECT_TRUE(ok) << c.name << ": rmse " << m.rmse << " (max " << kRegressionRmse << "), fraction over 8/255 "
                    << m.fractionOver << " (max " << kRegressionFractionOver << "); see " << outDir;
}

INSTANTIATE_TEST_SUITE_P(
    Scenes, Regression,
    ::testing::Values(Case{"cornell_box", "asset:cornell_box", "--width 256 --height 256"},
                      Case{"cornell_box_framed", "asset:cornell_box", "--width 192 --height 144 --eye 278,450,-300 --target 278,200,300"},
                      // The fixtures of tools/make_fixtures.cpp: wrap modes and a texture transform,
                      // a GLB texture, three kinds of light, mirrored instances, primitive modes, the
                      // glTF camera; and animation: STEP/LINEAR/CUBICSPLINE TRS, a skin, morph targets.
                      Case{"fixture_textured", "fixture:textured", "--width 160 --height 96"},
                      Case{"fixture_normal_map", "fixture:normal_map", "--width 192 --height 96"},
                      Case{"fixture_box", "fixture:box", "--width 128 --height 128"},
                      Case{"fixture_lights", "fixture:lights", "--width 160 --height 160"},
                      Case{"fixture_negative_scale", "fixture:negative_scale", "--width 192 --height 96"},
                      Case{"fixture_primitive_modes", "fixture:primitive_modes", "--width 192 --height 64"},
                      Case{"fixture_cameras", "fixture:cameras", "--width 96 --height 96 --camera 0"},
                      Case{"fixture_spheres", "fixture:spheres", "--width 160 --height 128"},
                      Case{"fixture_trs_t0_7", "fixture:trs_animation", "--width 160 --height 128 --time 0.7"},
                      Case{"fixture_trs_spin", "fixture:trs_animation", "--width 160 --height 128 --animation Spin --time 0.5"},
                      Case{"fixture_skinned_t1", "fixture:skinned", "--width 96 --height 128 --time 1"},
                      Case{"fixture_skinned_t1_treelets", "fixture:skinned", "--width 96 --height 128 --time 1 --traversal treelet"},
                      Case{"fixture_morph_t1_5", "fixture:morph", "--width 128 --height 128 --time 1.5"},
                      Case{"cornell_glass_treelets", "asset:cornell_box_glass", "--width 128 --height 128 --traversal treelet"},
                      Case{"lights_three", "asset:lights_three", "--width 160 --height 160"},
                      Case{"vertex_colors", "asset:vertex_colors", "--width 160 --height 160"},
                      Case{"alpha_mask", "asset:alpha_mask", "--width 160 --height 160"},
                      Case{"glass_slab", "asset:glass_slab", "--width 160 --height 160"},
                      Case{"glass_prism", "asset:glass_prism", "--width 160 --height 160"},
                      // Material layers and transparency (docs/shading.md "Material layers", "Shadow rays").
                      Case{"specular_layer", "asset:specular_layer", "--width 128 --height 128"},
                      Case{"volume_glass", "asset:volume_glass", "--width 128 --height 128"},
                      Case{"clearcoat_layer", "asset:clearcoat_layer", "--width 128 --height 128"},
                      Case{"blend_pane", "asset:blend_pane", "--width 128 --height 128"},
                      Case{"glass_lantern", "asset:glass_lantern", "--width 128 --height 128"},
                      Case{"glass_lantern_opaque", "asset:glass_lantern", "--width 128 --height 128 --shadows opaque"},
                      // Shading (docs/shading.md): mirror and glass through the ray stack at every depth.
                      Case{"cornell_glass_depth1", "asset:cornell_box_glass", "--width 128 --height 128 --depth 1"},
                      Case{"cornell_glass_depth2", "asset:cornell_box_glass", "--width 128 --height 128 --depth 2"},
                      Case{"cornell_glass_depth3", "asset:cornell_box_glass", "--width 128 --height 128 --depth 3"},
                      Case{"cornell_glass_depth4", "asset:cornell_box_glass", "--width 128 --height 128 --depth 4"},
                      Case{"cornell_glass_depth5", "asset:cornell_box_glass", "--width 128 --height 128 --depth 5"},
                      Case{"cornell_glass_depth6", "asset:cornell_box_glass", "--width 128 --height 128 --depth 6"},
                      Case{"cornell_glass_depth7", "asset:cornell_box_glass", "--width 128 --height 128 --depth 7"},
                      Case{"cornell_glass_depth8", "asset:cornell_box_glass", "--width 128 --height 128 --depth 8"}),
    [](const auto& param) { return std::string(param.param.name); });

// Real scenes of the corpus (CANOPY_SCENES).
INSTANTIATE_TEST_SUITE_P(
    Corpus, Regression,
    ::testing::Values(Case{"duck", "Duck", "--width 160 --height 120"},
                      Case{"engine", "2CylinderEngine", "--width 192 --height 144"},
                      Case{"bunny", "StanfordBunny", "--width 160 --height 160"},
                      Case{"lamp_lights", "LightsPunctualLamp", "--width 128 --height 192"},
                      Case{"negative_scale", "NegativeScaleTest", "--width 192 --height 160"},
                      Case{"primitive_modes", "MeshPrimitiveModes", "--width 128 --height 160"},
                      // Textures, transmission, metals.
                      Case{"box_textured", "BoxTextured", "--width 128 --height 128"},
                      Case{"texture_coordinates", "TextureCoordinateTest", "--width 160 --height 160"},
                      Case{"water_bottle", "WaterBottle", "--width 96 --height 160"},
                      Case{"transmission", "TransmissionTest", "--width 192 --height 144"},
                      Case{"transmission_rough", "TransmissionRoughnessTest", "--width 192 --height 144"},
                      Case{"metal_rough_spheres", "MetalRoughSpheresNoTextures", "--width 160 --height 160"},
                      // Animation (the animate pass, then the rebuild): a skinned walk at three times,
                      // a morphed cube, a TRS-animated box.
                      Case{"cesium_man_t0", "CesiumMan", "--width 128 --height 128 --time 0"},
                      Case{"cesium_man_t0_5", "CesiumMan", "--width 128 --height 128 --time 0.5"},
                      Case{"cesium_man_t1_2", "CesiumMan", "--width 128 --height 128 --time 1.2"},
                      Case{"cesium_man_t1_2_treelets", "CesiumMan", "--width 128 --height 128 --time 1.2 --traversal treelet"},
                      Case{"morph_cube_t1", "AnimatedMorphCube", "--width 128 --height 128 --time 1"},
                      Case{"box_animated_t2", "BoxAnimated", "--width 128 --height 128 --time 2"}),
    [](const auto& param) { return std::string(param.param.name); });

// The Cornell box moved far from the origin (every root node under one translated parent, the
// camera moved by the same exact amount) renders like the one at the origin, within the
// regression tolerance: ray origins offset by the hit point's error bound, never a fixed epsilon,
// so no shadow acne and no light leaks at 10^5 or 10^6 (docs/shading.md).
class FarFromTheOrigin : public ::testing::TestWithParam<std::tuple<const char*, double>> {};

TEST_P(FarFromTheOrigin, RendersLikeTheBoxAtTheOrigin) {
    const auto [asset, offset] = GetParam();
    std::string dir = tempDir(std::string("far_") + asset + "_" + std::to_string(int(std::log10(offset))));
    std::ifstream in(sourcePath(std::string("assets/") + asset + ".gltf"));
    nlohmann::json g = nlohmann::json::parse(in);
    // Double-sided everywhere: a single-sided wall culls its own back face, which would hide a
    // ray that starts behind the surface it leaves (the acne this test is for).
    for (auto& material : g["materials"]) material["doubleSided"] = true;
    std::string originGltf = dir + "/origin.gltf";
    std::ofstream(originGltf) << g.dump();
    nlohmann::json& roots = g["scenes"][0]["nodes"];
    nlohmann::json parent = {{"name", "far"}, {"translation", {offset, offset, offset}}, {"children", roots}};
    g["nodes"].push_back(parent);
    roots = nlohmann::json::array({g["nodes"].size() - 1});
    std::string moved = dir + "/moved.gltf";
    std::ofstream(moved) << g.dump();
    // The asset's camera: (278, 273, -800) looking down +z; integers stay exact in float up to 2^24.
    auto camera = [&](double o) {
        char buf[256];
        std::snprintf(buf, sizeof buf, " --eye %.1f,%.1f,%.1f --target %.1f,%.1f,%.1f --fov 39.3", 278 + o, 273 + o, -800 + o,
                      278 + o, 273 + o, o);
        return std::string(buf);
    };
    // Clamped, not tone mapped: this compares geometry, and its tolerance was measured on the
    // clamped image. PBR Neutral's offset darkens the shadows, where the sRGB encode is steepest,
    // so the few pixels whose wall edge moves with the float grid at 10^6 differ more (rmse 0.0035
    // clamped, 0.0043 with khr-neutral, against the bound of 1/255).
    // Without the sampled sky (the box's own light alone): one sky sample per pixel near a shadow's
    // edge flips with the float grid's hit points far out, noise that is no geometry error.
    const std::string common = " --device lavapipe --validate --width 128 --height 128 --tonemap clamp --environment none";
    CommandResult a = runCanopy("render " + originGltf + " -o " + dir + "/origin.png" + common + camera(0.0));
    ASSERT_EQ(a.exitCode, 0) << a.err;
    CommandResult b = runCanopy("render " + moved + " -o " + dir + "/moved.png" + common + camera(offset));
    ASSERT_EQ(b.exitCode, 0) << b.err;
    Image8 origin = readPng(dir + "/origin.png"), far = readPng(dir + "/moved.png");
    ImageMetrics m = compareImages(far, origin, kPixelThreshold);
    // The glass sphere itself changes shape far out: its vertices round to the float grid there
    // (1/128 at 10^5, 1/16 at 10^6, on a radius of 80), and refraction through a sphere magnifies
    // that into scattered pixels of its image (0.2-0.3% of the frame measured). The plain box has
    // flat walls that rounding keeps flat, and meets the regression tolerance itself.
    const bool glass = std::string(asset).find("glass") != std::string::npos;
    const double maxRmse = glass ? 3.0 * kRegressionRmse : kRegressionRmse;
    const double maxOver = glass ? 5.0 * kRegressionFractionOver : kRegressionFractionOver;
    if (!(m.rmse <= maxRmse && m.fractionOver <= maxOver)) writePng(dir + "/diff.png", differenceImage(far, origin, 4.0));
    EXPECT_LE(m.rmse, maxRmse) << asset << " at " << offset << "; see " << dir;
    EXPECT_LE(m.fractionOver, maxOver) << asset << " at " << offset << "; see " << dir;
}

INSTANTIATE_TEST_SUITE_P(CornellBox, FarFromTheOrigin,
                         ::testing::Combine(::testing::Values("cornell_box", "cornell_box_glass"),
                                            ::testing::Values(1e5, 1e6)),
                         [](const auto& p) {
                             return std::string(std::get<0>(p.param)) + "_1e" +
                                    std::to_string(int(std::log10(std::get<1>(p.param))));
                         });

} // namespace
