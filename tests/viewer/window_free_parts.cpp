// The viewer's parts that need no window: the layout of the picture and the overlay, the fly
// camera, and the overlay's stats history.
#include <glm/gtc/constants.hpp>
#include "engine/frame/frame.h"
#include "fly_camera.h"
#include "view_state.h"
#include <gtest/gtest.h>
#include "support/cli_errors.h"
#include "support/image_tolerance.h"
#include "viewer/viewer_harness.h"

using namespace canopy;
using namespace canopy::test;

TEST(ViewLayout, ThePictureAndTheOverlayNeverOverlap) {
    viewer::ViewLayout none = viewer::layoutWindow(1280, 720, false, true, 37, 405);
    EXPECT_TRUE(none.strip.empty() && none.panel.empty());
    EXPECT_EQ(none.render.width, 1280);
    EXPECT_EQ(none.render.height, 720);
    viewer::ViewLayout strip = viewer::layoutWindow(1280, 720, true, false, 37, 405);
    EXPECT_EQ(strip.render.y, 37);
    EXPECT_EQ(strip.render.height, 683);
    EXPECT_TRUE(strip.panel.empty());
    viewer::ViewLayout full = viewer::layoutWindow(1280, 720, true, true, 37, 405);
    EXPECT_EQ(full.render.width + full.panel.width, 1280);
    EXPECT_EQ(full.panel.x, full.render.width);
    EXPECT_EQ(full.panel.y, 37);
    viewer::ViewLayout narrow = viewer::layoutWindow(300, 40, true, true, 37, 405);
    EXPECT_LE(narrow.panel.width, 150) << "the panels take at most half the window";
    EXPECT_GE(narrow.render.width, 1);
    EXPECT_GE(narrow.render.height, 1);
}


// The fly camera and the overlay's history, without a window.

TEST(FlyCamera, StartsAtThePoseAndMovesAsTheKeysSay) {
    CameraPose pose;
    pose.eye = {1, 2, 3};
    pose.target = {1, 2, -1};
    pose.up = {0, 1, 0};
    pose.fovDegrees = 50;
    viewer::FlyCamera c = viewer::flyFromPose(pose, 2.0f);
    CameraPose back = viewer::poseOf(c);
    EXPECT_NEAR(glm::length(back.eye - pose.eye), 0.0f, 1e-6f);
    EXPECT_NEAR(glm::length(back.target - pose.target), 0.0f, 1e-5f);
    EXPECT_EQ(back.fovDegrees, 50.0f);

    viewer::FlyInput forward;
    forward.forward = true;
    EXPECT_TRUE(viewer::updateFly(c, forward, 0.5f)); // 2 units/s for 0.5 s along -z
    EXPECT_NEAR(glm::length(c.eye - glm::dvec3(1, 2, 2)), 0.0, 1e-5);
    viewer::FlyInput run = forward;
    run.run = true;
    viewer::updateFly(c, run, 0.1f);
    EXPECT_NEAR(c.eye.z, 2.0f - 2.0f * 0.1f * viewer::kRunFactor, 1e-5f);
    viewer::FlyInput rise;
    rise.up = true;
    viewer::updateFly(c, rise, 1.0f);
    EXPECT_NEAR(c.eye.y, 4.0f, 1e-5f);
    viewer::FlyInput right;
    right.right = true;
    glm::dvec3 before = c.eye;
    viewer::updateFly(c, right, 1.0f); // DESIGN.md: right = cross(forward, up) = +x looking along -z
    EXPECT_NEAR(c.eye.x - before.x, 2.0f, 1e-5f);
    EXPECT_FALSE(viewer::updateFly(c, viewer::FlyInput{}, 1.0f));
}

TEST(FlyCamera, MouseLooksWheelSpeedsPitchStopsShortOfUp) {
    CameraPose pose;
    pose.eye = {0, 0, 0};
    pose.target = {0, 0, -1};
    viewer::FlyCamera c = viewer::flyFromPose(pose, 1.0f);
    viewer::FlyInput look;
    look.look = {glm::half_pi<float>() / viewer::kLookRadiansPerPixel, 0.0f}; // a quarter turn right
    viewer::updateFly(c, look, 0.016f);
    glm::vec3 f = viewer::forwardOf(c);
    EXPECT_NEAR(f.x, 1.0f, 1e-4f);
    EXPECT_NEAR(f.z, 0.0f, 1e-4f);
    viewer::FlyInput up;
    up.look = {0.0f, -10000.0f}; // far up: clamped
    viewer::updateFly(c, up, 0.016f);
    EXPECT_NEAR(glm::degrees(c.pitch), viewer::kMaxPitchDegrees, 1e-3f);
    EXPECT_NO_THROW(cameraToGpu(viewer::poseOf(c), 64, 64));
    viewer::FlyInput wheel;
    wheel.wheel = 2.0f;
    viewer::updateFly(c, wheel, 0.016f);
    EXPECT_NEAR(c.speed, viewer::kWheelFactor * viewer::kWheelFactor, 1e-5f);
}

TEST(StatsHistory, KeepsTheLastFramesPerPass) {
    viewer::StatsHistory h;
    for (int i = 0; i < 200; ++i) {
        FrameStats s;
        s.gpuMs = i;
        s.passes.push_back({"raygen", double(i), 1});
        if (i >= 150) s.passes.push_back({"treelet", 1.0, 1}); // a pass that starts late
        h.push(s, 10.0);
    }
    ASSERT_EQ(h.gpuMs().size(), viewer::StatsHistory::kLength);
    EXPECT_EQ(h.gpuMs().back(), 199.0f);
    ASSERT_EQ(h.passes().size(), 2u);
    for (auto& p : h.passes()) EXPECT_EQ(p.ms.size(), viewer::StatsHistory::kLength) << p.name;
    EXPECT_EQ(h.passes()[1].ms.front(), 0.0f);
    EXPECT_EQ(h.passes()[1].ms.back(), 1.0f);
    EXPECT_DOUBLE_EQ(h.meanWallMs(), 10.0);
    EXPECT_TRUE(h.passes()[1].live);
    FrameStats onlyRaygen;
    onlyRaygen.passes.push_back({"raygen", 1.0, 1});
    h.push(onlyRaygen, 10.0);
    EXPECT_FALSE(h.passes()[1].live) << "a pass that did not run in the last frame";
}
