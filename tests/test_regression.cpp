// Image regression on lavapipe: scenes rendered by the real CLI and compared with committed
// references under tests/references/<device key>/ (device and driver name), by RMSE and the
// fraction of pixels off by more than 8/255. A failure leaves image, reference and difference in
// build/test-output/regression/. Regenerate every reference with:
//     CANOPY_UPDATE_REFERENCES=1 ctest --test-dir build -R Regression
#include <gtest/gtest.h>
#include <cstdlib>
#include <filesystem>
#include "engine/frame/stats_json.h"
#include "engine/image/image.h"
#include "support/test_support.h"

using namespace canopy;
using namespace canopy::test;
namespace fs = std::filesystem;

namespace {

struct Case {
    const char* name;
    const char* scene; // "asset:NAME" (assets/NAME.gltf) or a ../shared/scenes folder name
    const char* args;
};

const double kMaxRmse = 1.0 / 255.0;
const double kMaxFractionOver = 0.001;
const double kPixelThreshold = 8.0 / 255.0;

class Regression : public ::testing::TestWithParam<Case> {};

TEST_P(Regression, MatchesReference) {
    const Case& c = GetParam();
    std::string scene = std::string(c.scene).rfind("asset:", 0) == 0
                            ? sourcePath(std::string("assets/") + (c.scene + 6) + ".gltf")
                            : scenePath(c.scene);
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
    bool ok = m.rmse <= kMaxRmse && m.fractionOver <= kMaxFractionOver;
    if (!ok) {
        writePng(outDir + "/" + c.name + ".diff.png", differenceImage(got, want, 4.0));
        fs::copy_file(reference, outDir + "/" + c.name + ".reference.png", fs::copy_options::overwrite_existing);
    }
    EXPECT_TRUE(ok) << c.name << ": rmse " << m.rmse << " (max " << kMaxRmse << "), fraction over 8/255 "
                    << m.fractionOver << " (max " << kMaxFractionOver << "); see " << outDir;
}

INSTANTIATE_TEST_SUITE_P(
    Scenes, Regression,
    ::testing::Values(Case{"cornell_box", "asset:cornell_box", "--width 256 --height 256"},
                      Case{"cornell_box_framed", "asset:cornell_box", "--width 192 --height 144 --eye 278,450,-300 --target 278,200,300"},
                      Case{"duck", "Duck", "--width 160 --height 120"},
                      Case{"engine", "2CylinderEngine", "--width 192 --height 144"},
                      Case{"bunny", "StanfordBunny", "--width 160 --height 160"},
                      Case{"lamp_lights", "LightsPunctualLamp", "--width 128 --height 192"},
                      Case{"negative_scale", "NegativeScaleTest", "--width 192 --height 160"},
                      Case{"primitive_modes", "MeshPrimitiveModes", "--width 128 --height 160"}),
    [](const auto& param) { return std::string(param.param.name); });

} // namespace
