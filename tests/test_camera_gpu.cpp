// Cameras and lights that move with their glTF nodes, orthographic cameras, and precision far from
// the world origin, through `canopy render` (lavapipe, validation on) against the CPU reference of
// engine/reference/ and against poses worked out by hand from the moving_camera fixture
// (tools/make_fixtures.cpp): animation 'Fly' (2 s, LINEAR) turns CameraRig 0 -> 60 degrees about
// +Y, moves Camera (pitched -15 degrees) from (0, 2, 6) to (0, 2.5, 5) and SpotRig (whose child
// Spot sits at (0, 3, 0) pointing down) from x = -2 to x = 2.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <glm/gtc/quaternion.hpp>
#include <nlohmann/json.hpp>

#include "engine/frame/camera.h"
#include "engine/image/image.h"
#include "engine/reference/cpu_render.h"
#include "engine/scene/scene.h"
#include "support/image_tolerance.h"
#include "support/shading_scenes.h"
#include "support/test_support.h"

using namespace canopy;
using namespace canopy::test;
namespace ref = canopy::reference;

namespace {

constexpr uint32_t kW = 96, kH = 72;
const std::string kCommon = " --device lavapipe --validate --width 96 --height 72";

glm::dquat turn(glm::dvec3 axis, double degrees) { return glm::angleAxis(glm::radians(degrees), glm::normalize(axis)); }

// Camera 0's world pose at time t, by hand: CameraRig's rotation (slerp about one axis is linear in
// the angle) times Camera's translation and pitch.
CameraPose flyCameraAt(double t) {
    const double s = std::min(std::max(t / 2.0, 0.0), 1.0);
    const glm::dquat rig = turn({0, 1, 0}, 60.0 * s), pitch = turn({1, 0, 0}, -15.0);
    const glm::dvec3 local = glm::mix(glm::dvec3(0, 2, 6), glm::dvec3(0, 2.5, 5), s);
    CameraPose p;
    p.eye = rig * local;
    const glm::dvec3 forward = rig * (pitch * glm::dvec3(0, 0, -1));
    p.target = p.eye + forward;
    p.up = glm::vec3(rig * (pitch * glm::dvec3(0, 1, 0)));
    p.fovDegrees = float(glm::degrees(0.8));
    return p;
}

// The scene with its spot light where SpotRig puts it at time t (by hand), relative to the origin.
Scene withSpotAt(Scene scene, double t) {
    const double s = std::min(std::max(t / 2.0, 0.0), 1.0);
    EXPECT_EQ(scene.lights.size(), 1u);
    scene.lights[0].position = glm::vec3(glm::dvec3(-2.0 + 4.0 * s, 3.0, 0.0) - scene.origin);
    scene.lights[0].direction = glm::vec3(0, -1, 0);
    return scene;
}

Image8 renderCli(const std::string& scene, const std::string& args, const std::string& out) {
    CommandResult r = runCanopy("render " + scene + " -o " + out + kCommon + args);
    EXPECT_EQ(r.exitCode, 0) << r.err;
    return readPng(out);
}

void expectMatches(const Image8& gpu, const Image8& cpu, const std::string& what, const std::string& dir) {
    const ImageMetrics m = compareImages(gpu, cpu, kPixelThreshold);
    const bool ok = m.fractionOver < kMaxFractionOver && m.rmse < kMaxRmse;
    if (!ok) {
        writePng(dir + "/" + what + "_cpu.png", cpu);
        writePng(dir + "/" + what + "_diff.png", differenceImage(gpu, cpu, 4.0));
    }
    EXPECT_TRUE(ok) << what << ": " << metricsText(m) << "; see " << dir;
}

// Mean of the red, green and blue of the 5x5 pixels around (x, y).
double brightness(const Image8& im, int x, int y) {
    double sum = 0.0;
    int n = 0;
    for (int dy = -2; dy <= 2; ++dy)
        for (int dx = -2; dx <= 2; ++dx) {
            const int px = std::clamp(x + dx, 0, int(im.width) - 1), py = std::clamp(y + dy, 0, int(im.height) - 1);
            for (int c = 0; c < 3; ++c) sum += im.rgba[(size_t(py) * im.width + size_t(px)) * 4 + size_t(c)];
            n += 3;
        }
    return sum / n / 255.0;
}

// The pixel a world point projects to through a perspective pose (DESIGN.md's camera model).
glm::ivec2 project(const CameraPose& pose, glm::dvec3 p) {
    const glm::dvec3 f = glm::normalize(pose.target - pose.eye);
    const glm::dvec3 r = glm::normalize(glm::cross(f, glm::dvec3(pose.up))), u = glm::cross(r, f);
    const glm::dvec3 d = p - pose.eye;
    const double th = std::tan(glm::radians(double(pose.fovDegrees)) * 0.5), z = glm::dot(d, f);
    const double sx = glm::dot(d, r) / z / (th * double(kW) / double(kH)), sy = glm::dot(d, u) / z / th;
    return {int((sx + 1.0) * 0.5 * kW), int((1.0 - sy) * 0.5 * kH)};
}

TEST(AnimatedCamera, TwoTimesGiveTheCpuImagesOfTheHandPosesAndDiffer) {
    const std::string path = fixturePath("moving_camera"), dir = tempDir("camera_animated");
    const Scene scene = loadScene(path);
    ASSERT_EQ(scene.cameras.size(), 2u);
    EXPECT_TRUE(scene.cameras[0].animated);
    EXPECT_FALSE(scene.cameras[1].animated);
    EXPECT_FALSE(scene.animated) << "no triangle moves";
    std::vector<Image8> gpu;
    for (double t : {0.5, 1.5}) {
        char args[64];
        std::snprintf(args, sizeof args, " --camera 0 --time %g", t);
        gpu.push_back(renderCli(path, args, dir + "/t" + std::to_string(int(t * 10)) + ".png"));
        const ref::CpuRender cpu = ref::renderReference(withSpotAt(scene, t), cameraToGpu(flyCameraAt(t), kW, kH, scene.origin));
        expectMatches(gpu.back(), cpu.image, "t" + std::to_string(int(t * 10)), dir);
    }
    const ImageMetrics m = compareImages(gpu[0], gpu[1], kPixelThreshold);
    EXPECT_GT(m.fractionOver, 0.2) << "the camera flies: the two times must look different; " << metricsText(m);
    // The rest pose (what Canopy drew before cameras followed their nodes) is not the image at 1.5 s.
    const ref::CpuRender rest = ref::renderReference(withSpotAt(scene, 1.5), cameraToGpu(poseFromSceneCamera(scene.cameras[0]), kW, kH, scene.origin));
    EXPECT_GT(compareImages(gpu[1], rest.image, kPixelThreshold).fractionOver, 0.2);
}

TEST(AnimatedLight, MovesTheLitSpotWithItsNode) {
    const std::string path = fixturePath("moving_camera"), dir = tempDir("camera_light");
    const Scene scene = loadScene(path);
    EXPECT_TRUE(scene.animatedLights);
    CameraPose pose; // fixed, so that only the light moves
    pose.eye = {0.0, 6.0, 7.0};
    pose.target = {0.0, 0.0, 0.0};
    pose.fovDegrees = 50.0f;
    // The spot alone (no sky light), so that its pool of light stands out.
    const std::string view = " --eye 0,6,7 --target 0,0,0 --fov 50 --environment none";
    const Image8 early = renderCli(path, view + " --time 0", dir + "/t0.png");
    const Image8 late = renderCli(path, view + " --time 2", dir + "/t2.png");
    expectMatches(early, ref::renderReference(withoutEnvironment(withSpotAt(scene, 0.0)), cameraToGpu(pose, kW, kH, scene.origin)).image, "t0", dir);
    expectMatches(late, ref::renderReference(withoutEnvironment(withSpotAt(scene, 2.0)), cameraToGpu(pose, kW, kH, scene.origin)).image, "t2", dir);
    // The pool of light under the spot: at x = -2 at 0 s, at x = 2 at 2 s (the floor at y = 0).
    const glm::ivec2 left = project(pose, {-2, 0, 0}), right = project(pose, {2, 0, 0});
    EXPECT_GT(brightness(early, left.x, left.y), brightness(early, right.x, right.y) + 0.3);
    EXPECT_GT(brightness(late, right.x, right.y), brightness(late, left.x, left.y) + 0.3);
}

TEST(AnimatedCamera, RecordFollowsTheCameraFrameByFrame) {
    const std::string path = fixturePath("moving_camera"), dir = tempDir("camera_record");
    CommandResult r = runCanopy("record " + path + " --frames 2 --fps 1 --time 0.5 -o " + dir + "/rec/" + kCommon);
    ASSERT_EQ(r.exitCode, 0) << r.err;
    const Image8 frame1 = readPng(dir + "/rec/frame_00001.png");
    const Image8 render = renderCli(path, " --time 1.5", dir + "/t15.png");
    EXPECT_EQ(compareImages(frame1, render, 0.0).maxDiff, 0.0) << "frame 1 is canopy render --time 1.5, camera included";
    EXPECT_GT(compareImages(readPng(dir + "/rec/frame_00000.png"), frame1, kPixelThreshold).fractionOver, 0.2);
}

TEST(AnimatedCamera, InfoCountsCameraAndLightAnimations) {
    CommandResult moving = runCanopy("info " + fixturePath("moving_camera"));
    ASSERT_EQ(moving.exitCode, 0) << moving.err;
    EXPECT_NE(moving.out.find("animated: yes (1 camera, 1 light)\n"), std::string::npos) << moving.out;
    CommandResult still = runCanopy("info " + fixturePath("lights"));
    ASSERT_EQ(still.exitCode, 0) << still.err;
    EXPECT_NE(still.out.find("animated: no\n"), std::string::npos) << still.out;
    CommandResult trs = runCanopy("info " + fixturePath("trs_animation"));
    EXPECT_NE(trs.out.find("animated: yes (triangles)\n"), std::string::npos) << trs.out;
}

TEST(OrthographicCamera, ImageAndDepthMatchTheCpuReferenceAndTheParallelRayRule) {
    const std::string path = fixturePath("moving_camera"), dir = tempDir("camera_ortho");
    const Scene scene = loadScene(path);
    const SceneCamera& cam = scene.cameras.at(1);
    ASSERT_TRUE(cam.orthographic);
    EXPECT_EQ(cam.xmag, 4.0f);
    EXPECT_EQ(cam.ymag, 3.0f);
    EXPECT_EQ(cam.znear, 0.5f);
    CommandResult r = runCanopy("render " + path + " -o " + dir + "/ortho.png --camera 1 --aov depth,prim --aov-prefix " + dir +
                                "/ortho" + kCommon);
    ASSERT_EQ(r.exitCode, 0) << r.err;
    const gpu::CameraGpu gc = cameraToGpu(poseFromSceneCamera(cam), kW, kH, scene.origin);
    const ref::CpuRender cpu = ref::renderReference(withSpotAt(scene, 0.0), gc);
    expectMatches(readPng(dir + "/ortho.png"), cpu.image, "ortho", dir);
    const ImageF depth = readPfm(dir + "/ortho.depth.pfm");
    ASSERT_EQ(depth.width, kW);
    ASSERT_EQ(depth.height, kH);
    const ref::CpuScene cs = ref::prepareCpuScene(scene);
    // The rule by hand: parallel rays along the view direction from the near plane, xmag and ymag
    // the half-extents of the view, depth measured from the near plane.
    const glm::dvec3 eye = cam.eye, f = glm::dvec3(cam.forward), up = glm::dvec3(cam.up), right = glm::normalize(glm::cross(f, up));
    uint32_t floorPixels = 0, misses = 0;
    for (uint32_t y = 0; y < kH; ++y)
        for (uint32_t x = 0; x < kW; ++x) {
            const float got = depth.data[size_t(y) * kW + x];
            const gpu::Hit h = ref::closestHitScene(cs, ref::eyeRay(gc, x, y));
            if (h.prim == gpu::kInvalid) {
                EXPECT_TRUE(std::isinf(got)) << "pixel " << x << "," << y << ": the CPU ray misses";
                ++misses;
                continue;
            }
            ASSERT_TRUE(std::isfinite(got)) << "pixel " << x << "," << y << ": the CPU ray hits at " << h.t;
            EXPECT_NEAR(got, h.t, 1e-5 * h.t) << "pixel " << x << "," << y;
            if (h.prim < 2) { // the floor (y = 0): t from the near-plane point by hand
                const double px = (x + 0.5) / kW * 2.0 - 1.0, py = 1.0 - (y + 0.5) / kH * 2.0;
                const glm::dvec3 o = eye + px * 4.0 * right + py * 3.0 * up + 0.5 * f;
                EXPECT_NEAR(got, -o.y / f.y, 1e-4) << "pixel " << x << "," << y;
                ++floorPixels;
            }
        }
    EXPECT_GT(floorPixels, kW * kH / 4);
    EXPECT_GT(misses, 0u) << "the view is wider than the floor at its corners";
}

// The corpus' Cameras.gltf (a unit square tilted 45 degrees about X; both cameras at
// (0.5, 0.5, 3)): its orthographic camera (xmag = ymag = 1) draws the square as a rectangle, every
// row of it the same pixels wide (parallel rays), 1 wide and cos 45 high in view units; the
// perspective camera draws a trapezoid. Both against the CPU reference.
TEST(OrthographicCamera, CorpusCamerasDrawsTheTiltedSquareAsARectangle) {
    CANOPY_SCENE(path, "Cameras");
    const std::string dir = tempDir("camera_corpus");
    const Scene scene = loadScene(path);
    ASSERT_EQ(scene.cameras.size(), 2u);
    const uint32_t n = 64;
    std::vector<std::vector<int>> spans(2);
    for (int c = 0; c < 2; ++c) {
        const std::string out = dir + "/camera" + std::to_string(c);
        CommandResult r = runCanopy("render " + path + " -o " + out + ".png --camera " + std::to_string(c) +
                                    " --aov prim --aov-prefix " + out + " --device lavapipe --validate --width 64 --height 64");
        ASSERT_EQ(r.exitCode, 0) << r.err;
        const gpu::CameraGpu cam = cameraToGpu(poseFromSceneCamera(scene.cameras[size_t(c)]), n, n, scene.origin);
        expectMatches(readPng(out + ".png"), ref::renderReference(scene, cam).image, "camera" + std::to_string(c), dir);
        std::ifstream in(out + ".prim.bin", std::ios::binary);
        std::vector<uint32_t> prim(n * n);
        in.read(reinterpret_cast<char*>(prim.data()), std::streamsize(prim.size() * 4));
        ASSERT_TRUE(in.good());
        for (uint32_t y = 0; y < n; ++y) {
            int width = 0;
            for (uint32_t x = 0; x < n; ++x) width += prim[y * n + x] != gpu::kInvalid ? 1 : 0;
            if (width) spans[size_t(c)].push_back(width);
        }
    }
    // Orthographic: the view is 2 x 2 units over 64 pixels, so 32 pixels wide, 32 cos 45 = 22.6 rows.
    ASSERT_FALSE(spans[1].empty());
    for (int w : spans[1]) EXPECT_EQ(w, 32);
    EXPECT_NEAR(double(spans[1].size()), 32.0 * std::cos(glm::radians(45.0)), 1.0);
    // Perspective: the far (upper) edge narrower than the near one.
    ASSERT_GT(spans[0].size(), 2u);
    EXPECT_LT(spans[0].front() + 2, spans[0].back());
}

// The moving_camera scene under a parent translated by `offset` (on no axis), rendered from the
// same relative camera with its depth AOV.
struct FarRender {
    Image8 image;
    ImageF depth;
};
FarRender renderMoved(const std::string& dir, const glm::dvec3& offset, const std::string& name) {
    std::ifstream in(fixturePath("moving_camera"));
    nlohmann::json g = nlohmann::json::parse(in);
    nlohmann::json& roots = g["scenes"][0]["nodes"];
    g["nodes"].push_back({{"name", "far"}, {"translation", {offset.x, offset.y, offset.z}}, {"children", roots}});
    roots = nlohmann::json::array({g["nodes"].size() - 1});
    const std::string file = dir + "/" + name + ".gltf";
    std::ofstream(file) << g.dump();
    std::filesystem::copy_file(std::filesystem::path(fixturePath("moving_camera")).replace_extension(".bin"),
                               dir + "/moving_camera.bin", std::filesystem::copy_options::overwrite_existing);
    char cam[256];
    const glm::dvec3 eye = offset + glm::dvec3(3.0, 2.5, 5.0), target = offset + glm::dvec3(0.0, 0.5, 0.0);
    std::snprintf(cam, sizeof cam, " --eye %.17g,%.17g,%.17g --target %.17g,%.17g,%.17g --fov 50", eye.x, eye.y, eye.z, target.x,
                  target.y, target.z);
    CommandResult r = runCanopy("render " + file + " -o " + dir + "/" + name + ".png --aov depth --aov-prefix " + dir + "/" + name +
                                cam + kCommon);
    EXPECT_EQ(r.exitCode, 0) << r.err;
    return {readPng(dir + "/" + name + ".png"), readPfm(dir + "/" + name + ".depth.pfm")};
}

TEST(FarFromOriginPrecision, ModelAt1e5And1e7RendersAsAtTheOrigin) {
    const std::string dir = tempDir("camera_far");
    const FarRender origin = renderMoved(dir, glm::dvec3(0.0), "origin");
    for (double distance : {1e5, 1e7}) {
        const std::string name = "far_1e" + std::to_string(int(std::log10(distance)));
        const FarRender far = renderMoved(dir, glm::dvec3(1.0, 0.7, -0.4) * distance, name);
        ASSERT_EQ(far.depth.data.size(), origin.depth.data.size());
        size_t flips = 0, hits = 0;
        double worst = 0.0;
        for (size_t i = 0; i < far.depth.data.size(); ++i) {
            const float a = origin.depth.data[i], b = far.depth.data[i];
            if (std::isinf(a) != std::isinf(b)) ++flips;
            if (std::isinf(a) || std::isinf(b)) continue;
            ++hits;
            worst = std::max(worst, std::abs(double(a) - double(b)) / double(a));
        }
        EXPECT_GT(hits, far.depth.data.size() / 2);
        EXPECT_EQ(flips, 0u) << name << ": pixels that hit in one and miss in the other";
        EXPECT_LT(worst, 1e-6) << name << ": largest relative depth difference";
        const ImageMetrics m = compareImages(far.image, origin.image, 8.0 / 255.0);
        EXPECT_LE(m.rmse, 1.0 / 255.0) << name << " (the regression tolerance)";
        EXPECT_LE(m.fractionOver, 0.001) << name;
    }
}

} // namespace
