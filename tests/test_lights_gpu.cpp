// The sampled lights of docs/shading.md on lavapipe: the environment (the default sky, an HDR map
// made here, --environment none) and emissive triangles as lights, the GPU frame against the CPU
// reference with the same random numbers; what each one's absence changes; the measured Cornell box
// (corpus) lit by its ceiling alone, converged; and a missing or unreadable .hdr on the CLI.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "engine/frame/frame.h"
#include "engine/image/image.h"
#include "engine/reference/cpu_render.h"
#include "engine/scene/emissive_lights.h"
#include "engine/scene/environment_map.h"
#include "engine/scene/scene.h"
#include "support/built_scene.h"
#include "support/image_tolerance.h"
#include "support/reference_settings.h"
#include "support/shading_scenes.h"
#include "support/test_support.h"

using namespace canopy;
using namespace canopy::test;
namespace ref = canopy::reference;
using glm::vec3;

namespace {

FrameSettings withSpp(uint32_t spp) {
    FrameSettings s;
    s.spp = spp;
    return s;
}

std::string outDir() {
    const std::string dir = binaryPath("test-output/lights_gpu");
    std::filesystem::create_directories(dir);
    return dir;
}

struct Compared {
    ImageMetrics metrics;
    BuiltScene::Rendered gpu;
    ref::CpuRender cpu;
};

// The GPU frame and the CPU reference of one view; both images are left in test-output.
Compared renderBoth(const Scene& scene, const gpu::CameraGpu& cam, const FrameSettings& settings, const std::string& name) {
    Compared c;
    c.cpu = ref::renderReference(scene, cam, cpuSettings(settings));
    auto b = buildOnGpu(scene);
    c.gpu = b->renderFresh(cam, settings);
    c.metrics = compareImages(c.gpu.image, c.cpu.image, kPixelThreshold);
    writePng(outDir() + "/" + name + ".gpu.png", c.gpu.image);
    writePng(outDir() + "/" + name + ".cpu.png", c.cpu.image);
    std::printf("%-24s rmse %.3f/255, fraction over 8/255 %.4f; shadow rays GPU %llu CPU %llu\n", name.c_str(),
                c.metrics.rmse * 255.0, c.metrics.fractionOver, (unsigned long long)c.gpu.stats.shadowRays,
                (unsigned long long)c.cpu.rays.shadow);
    return c;
}

void expectMatch(const Compared& c, const std::string& name, double maxRmse = kMaxRmse, double maxFraction = kMaxFractionOver) {
    EXPECT_LT(c.metrics.rmse, maxRmse) << name << " (images in build/test-output/lights_gpu)";
    EXPECT_LT(c.metrics.fractionOver, maxFraction) << name;
    EXPECT_EQ(c.gpu.stats.nanPixels, 0u) << name;
    EXPECT_FALSE(c.cpu.nanFound) << name;
    // The sampled rays are the same on both sides, up to the odd direction that float rounding
    // puts on the other side of a facing test or a minimum weight.
    const double shadowGpu = double(c.gpu.stats.shadowRays), shadowCpu = double(c.cpu.rays.shadow);
    EXPECT_NEAR(shadowGpu, shadowCpu, 0.002 * shadowCpu + 2.0) << name << ": shadow rays (lights and sampled)";
}

/// The mean linear colour of a pixel block (8-bit sRGB decoded roughly as luminance of its bytes).
double blockMean(const Image8& im, uint32_t x0, uint32_t y0, uint32_t x1, uint32_t y1) {
    double sum = 0.0;
    for (uint32_t y = y0; y < y1; ++y)
        for (uint32_t x = x0; x < x1; ++x) {
            const uint8_t* p = &im.rgba[(size_t(y) * im.width + x) * 4];
            sum += (0.2126 * p[0] + 0.7152 * p[1] + 0.0722 * p[2]) / 255.0;
        }
    return sum / double((x1 - x0) * (y1 - y0));
}

// A floor and a box lit by a directional light that comes from +x (the box's -x face is away from
// it), seen from the -x side.
Scene boxOnFloor() {
    Scene s;
    const uint32_t floor = addMaterial(s, diffuse(vec3(0.7f, 0.7f, 0.7f)));
    const uint32_t block = addMaterial(s, diffuse(vec3(0.6f, 0.5f, 0.4f)));
    addQuad(s, vec3(-6, 0, 6), vec3(6, 0, 6), vec3(6, 0, -6), vec3(-6, 0, -6), floor);
    addBox(s, vec3(0, 1, 0), vec3(1, 1, 1), glm::mat3(1.0f), block);
    s.lights.push_back(directional(vec3(-1.0f, -0.6f, 0.2f), 3.0f));
    finish(s);
    return s;
}

gpu::CameraGpu boxCamera(uint32_t w, uint32_t h) {
    const vec3 eye(-6.0f, 2.5f, 0.8f), target(0.0f, 0.9f, 0.0f);
    const vec3 forward = glm::normalize(target - eye), right = glm::normalize(glm::cross(forward, vec3(0, 1, 0)));
    return camera(eye, forward, glm::cross(right, forward), right, 40.0f, w, h);
}

// A closed room (-1..1 x 0..2 x -1..1) of inward-facing walls, red left and green right, with an
// emissive panel under its ceiling and no other light; the camera inside.
Scene emissiveRoom() {
    Scene s;
    const uint32_t white = addMaterial(s, diffuse(vec3(0.75f)));
    const uint32_t red = addMaterial(s, diffuse(vec3(0.7f, 0.1f, 0.1f)));
    const uint32_t green = addMaterial(s, diffuse(vec3(0.1f, 0.7f, 0.1f)));
    gpu::Material lamp = diffuse(vec3(0.8f));
    lamp.emissive = vec3(12.0f, 11.0f, 9.0f);
    const uint32_t light = addMaterial(s, lamp);
    addQuad(s, vec3(-1, 0, -1), vec3(-1, 0, 1), vec3(1, 0, 1), vec3(1, 0, -1), white);   // floor, faces +y
    addQuad(s, vec3(-1, 2, -1), vec3(1, 2, -1), vec3(1, 2, 1), vec3(-1, 2, 1), white);   // ceiling, faces -y
    addQuad(s, vec3(-1, 0, -1), vec3(1, 0, -1), vec3(1, 2, -1), vec3(-1, 2, -1), white); // back, faces +z
    addQuad(s, vec3(-1, 0, 1), vec3(-1, 2, 1), vec3(1, 2, 1), vec3(1, 0, 1), white);     // front, faces -z
    addQuad(s, vec3(-1, 0, -1), vec3(-1, 2, -1), vec3(-1, 2, 1), vec3(-1, 0, 1), red);   // left, faces +x
    addQuad(s, vec3(1, 0, -1), vec3(1, 0, 1), vec3(1, 2, 1), vec3(1, 2, -1), green);     // right, faces -x
    addQuad(s, vec3(-0.3f, 1.98f, -0.3f), vec3(0.3f, 1.98f, -0.3f), vec3(0.3f, 1.98f, 0.3f), vec3(-0.3f, 1.98f, 0.3f), light);
    finish(s);
    return s;
}

gpu::CameraGpu roomCamera(uint32_t w, uint32_t h) {
    const vec3 eye(0.0f, 1.0f, 0.95f), target(0.0f, 0.9f, -1.0f);
    const vec3 forward = glm::normalize(target - eye), right = glm::normalize(glm::cross(forward, vec3(0, 1, 0)));
    return camera(eye, forward, glm::cross(right, forward), right, 70.0f, w, h);
}

/// An equirectangular HDR, dim blue-grey with a bright sun patch up and toward -x, written here.
std::string writeSunHdr() {
    ImageF im;
    im.width = 64;
    im.height = 32;
    im.channels = 3;
    im.data.assign(size_t(im.width) * im.height * 3, 0.0f);
    for (uint32_t y = 0; y < im.height; ++y)
        for (uint32_t x = 0; x < im.width; ++x) {
            float* t = &im.data[(size_t(y) * im.width + x) * 3];
            const float up = 1.0f - float(y) / float(im.height);
            t[0] = 0.05f + 0.1f * up;
            t[1] = 0.06f + 0.12f * up;
            t[2] = 0.08f + 0.2f * up;
            // u = 0.25 looks down -x; v ~ 0.2 is 36 degrees from the zenith.
            if (x >= 14 && x < 18 && y >= 5 && y < 8) t[0] = 400.0f, t[1] = 380.0f, t[2] = 330.0f;
        }
    const std::string path = outDir() + "/sun.hdr";
    writeHdr(path, im);
    return path;
}

TEST(LightsGpu, DefaultSkyMatchesTheReferenceAndLightsTheSideAwayFromTheLight) {
    const uint32_t w = 64, h = 48;
    Scene sky = boxOnFloor();
    const Compared c = renderBoth(sky, boxCamera(w, h), withSpp(2), "sky");
    expectMatch(c, "default sky");
    Scene none = boxOnFloor();
    setEnvironment(none, "none");
    const Compared n = renderBoth(none, boxCamera(w, h), withSpp(2), "none");
    expectMatch(n, "--environment none");
    // The box's -x face fills the image's middle: lit by the sky alone, near-black without it.
    const double faceSky = blockMean(c.gpu.image, w / 2 - 4, h / 2 - 2, w / 2 + 4, h / 2 + 4);
    const double faceNone = blockMean(n.gpu.image, w / 2 - 4, h / 2 - 2, w / 2 + 4, h / 2 + 4);
    std::printf("face away from the light: sky %.3f, none %.3f\n", faceSky, faceNone);
    EXPECT_GT(faceSky, 0.25) << "the default sky makes the side away from the light readable";
    EXPECT_LT(faceNone, 0.6 * faceSky) << "--environment none leaves it to the ambient term";
    // The sky is seen as the background: the top row; none leaves it black.
    EXPECT_GT(blockMean(c.gpu.image, 0, 0, w, 2), 0.3);
    EXPECT_EQ(blockMean(n.gpu.image, 0, 0, w, 2), 0.0);
    // None traces no environment ray: one shadow ray per pixel and sample at most (the one light).
    EXPECT_LE(n.gpu.stats.shadowRays, uint64_t(w) * h * 2);
    EXPECT_GT(c.gpu.stats.shadowRays, n.gpu.stats.shadowRays + uint64_t(w) * h);
    EXPECT_EQ(validationMessageCount(), 0u);
}

TEST(LightsGpu, EnvironmentMapMatchesTheReferenceAndLightsFromItsSun) {
    const uint32_t w = 64, h = 48;
    Scene s = boxOnFloor();
    s.lights.clear(); // the map's sun alone
    setEnvironment(s, writeSunHdr());
    ASSERT_EQ(s.environment.kind, EnvironmentKind::Map);
    ASSERT_EQ(s.environment.width, 64u);
    const Compared c = renderBoth(s, boxCamera(w, h), withSpp(8), "map");
    expectMatch(c, "environment map");
    // The sun is up toward -x: the box's -x face (the middle) faces it, far brighter than the dim
    // map alone would make it.
    const double face = blockMean(c.gpu.image, w / 2 - 4, h / 2 - 2, w / 2 + 4, h / 2 + 4);
    std::printf("face toward the map's sun %.3f\n", face);
    EXPECT_GT(face, 0.5);
    // The sampled directions follow the sun: its texels hold nearly all of the map's weight.
    EXPECT_GT(s.environment.rowCdf[7] - s.environment.rowCdf[4], 0.9f);
    EXPECT_EQ(validationMessageCount(), 0u);
}

TEST(LightsGpu, EmissivePanelLightsAClosedRoom) {
    const uint32_t w = 48, h = 48;
    Scene s = emissiveRoom();
    setEnvironment(s, "none");
    ASSERT_TRUE(s.lights.empty());
    ASSERT_EQ(emissiveLightTable(s).size(), 2u) << "the panel's two triangles";
    const Compared c = renderBoth(s, roomCamera(w, h), withSpp(8), "room");
    expectMatch(c, "emissive room");
    // Lit by the panel: the back wall's top is brighter than its foot, the red and the green walls
    // differ, and none of it is the ambient term's flat value.
    const double top = blockMean(c.gpu.image, w / 2 - 3, h / 4, w / 2 + 3, h / 4 + 3);
    const double foot = blockMean(c.gpu.image, w / 2 - 3, h - 8, w / 2 + 3, h - 5);
    const uint8_t* left = &c.gpu.image.rgba[(size_t(h / 2) * w + 2) * 4];
    const uint8_t* right = &c.gpu.image.rgba[(size_t(h / 2) * w + w - 3) * 4];
    std::printf("back wall top %.3f, floor %.3f; left (%d %d %d), right (%d %d %d)\n", top, foot, left[0], left[1], left[2],
                right[0], right[1], right[2]);
    EXPECT_GT(left[0], 3 * left[1]) << "the red wall";
    EXPECT_GT(right[1], 3 * right[0]) << "the green wall";
    EXPECT_GT(top, 0.2);
    EXPECT_NE(top, foot);
    // Without the emissive triangles' rays (the ambient term alone) the room is the flat ambient value.
    Scene flat = s;
    for (gpu::Material& m : flat.materials) m.emissive = vec3(0.0f);
    computeFeatures(flat);
    auto b = buildOnGpu(flat);
    const BuiltScene::Rendered dark = b->renderFresh(roomCamera(w, h), withSpp(1));
    EXPECT_LT(blockMean(dark.image, w / 2 - 3, h / 4, w / 2 + 3, h / 4 + 3), 0.5 * top);
    EXPECT_EQ(validationMessageCount(), 0u);
}

// The measured Cornell box of the corpus with --environment none: its ceiling is the only light
// (the default sun belongs to the default sky). Converged (64 samples) GPU image against the CPU
// reference within the regression tolerance.
TEST(LightsGpu, MeasuredCornellBoxIsLitByItsCeiling) {
    CANOPY_SCENE(path, "CornellBox");
    Scene s = loadScene(path);
    setEnvironment(s, "none");
    ASSERT_TRUE(s.lights.empty());
    ASSERT_FALSE(emissiveLightTable(s).empty());
    const uint32_t w = 40, h = 40;
    const Compared c = renderBoth(s, sceneCamera(s, w, h), withSpp(64), "cornell_ceiling");
    expectMatch(c, "measured Cornell box, ceiling light", kRegressionRmse, kRegressionFractionOver);
    // The walls are lit unevenly (no longer all the ambient term's one value).
    std::vector<uint8_t> values;
    for (uint32_t y = h / 4; y < 3 * h / 4; y += 4) values.push_back(c.gpu.image.rgba[(size_t(y) * w + w / 2) * 4]);
    bool allSame = true;
    for (uint8_t v : values) allSame = allSame && v == values[0];
    EXPECT_FALSE(allSame);
    EXPECT_EQ(validationMessageCount(), 0u);
}

TEST(LightsGpu, MissingOrUnreadableEnvironmentIsOneLineNamingTheFile) {
    const std::string missing = outDir() + "/no_such.hdr";
    CommandResult r = runCanopy("render " + scenePathOf("asset:cornell_box") + " -o " + outDir() + "/x.png --device lavapipe --width 8 --height 8 --environment " + missing);
    EXPECT_NE(r.exitCode, 0);
    EXPECT_NE(r.err.find("--environment"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find(missing), std::string::npos) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    const std::string garbage = outDir() + "/garbage.hdr";
    std::ofstream(garbage) << "not an image";
    r = runCanopy("render " + scenePathOf("asset:cornell_box") + " -o " + outDir() + "/x.png --device lavapipe --width 8 --height 8 --environment " + garbage);
    EXPECT_NE(r.exitCode, 0);
    EXPECT_NE(r.err.find(garbage), std::string::npos) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
}

} // namespace
