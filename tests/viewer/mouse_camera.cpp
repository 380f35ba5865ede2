// The viewer's mouse camera: scripted drags, wheel and double clicks in the window, each ending on
// the image `canopy render` draws from the printed pose; then the orbit, pan and dolly math alone.
#include <cmath>
#include <string>
#include <glm/gtc/constants.hpp>
#include "orbit_camera.h"
#include <gtest/gtest.h>
#include "support/cli_errors.h"
#include "support/image_tolerance.h"
#include "viewer/viewer_harness.h"

using namespace canopy;
using namespace canopy::test;

// The mouse camera, scripted (--drag-at, --wheel-at, --double-click-at give the camera the input
// the mouse would): each ends on the image `canopy render` draws from the printed pose.
TEST(ViewerMouse, OrbitDragTurnsAboutTheSceneCentre) {
    if (!useDisplay()) return;
    std::string dir = tempDir("viewer-orbit");
    // The strip is on: the render area is below it, and the drag starts over the picture.
    CommandResult r = viewThenRenderThePrintedPose(dir, cornell(), "--width 240 --height 180 --frames 3 --drag-at 1:left,100,100,60,-25");
    EXPECT_EQ(field(r.out, "camera mode"), "orbit") << "orbit is the default";
    CameraPose pose = poseOfArgs(field(r.out, "camera"));
    glm::vec3 pivot = vec3Of(field(r.out, "pivot"));
    EXPECT_NEAR(pivot.x, 278.0f, 1e-3f) << "the pivot is not the scene's centre";
    EXPECT_GT(glm::length(glm::vec3(pose.eye) - kCornellEye), 50.0f) << "the drag did not move the camera";
    EXPECT_NEAR(glm::length(glm::vec3(pose.eye) - pivot), glm::length(kCornellEye - pivot), 1e-2f) << "orbit changed the distance to the pivot";
    // The camera looks along +z with up +y: its right is -x.
    EXPECT_GT(pose.eye.x, kCornellEye.x) << "a drag to the right turns the scene right: the camera goes left (+x) about it";
    EXPECT_LT(pose.eye.y, kCornellEye.y) << "a drag up tilts the scene up: the camera goes down";
}

TEST(ViewerMouse, MiddleAndShiftDragPanWithThePivot) {
    if (!useDisplay()) return;
    for (std::string button : {"middle", "shift-left"}) {
        std::string dir = tempDir("viewer-pan-" + button);
        // With the panels on: the render area is beside them.
        CommandResult r = viewThenRenderThePrintedPose(
            dir, cornell(), "--width 420 --height 200 --frames 2 --panels on --drag-at 1:" + button + ",60,100,30,12");
        CameraPose pose = poseOfArgs(field(r.out, "camera"));
        glm::vec3 pivot = vec3Of(field(r.out, "pivot"));
        glm::vec3 moved = glm::vec3(pose.eye) - kCornellEye;
        EXPECT_GT(glm::length(moved), 1.0f) << button;
        EXPECT_NEAR(moved.z, 0.0f, 1e-3f) << button << ": a pan stays in the view plane";
        EXPECT_GT(moved.x, 0.0f) << button << ": dragging right moves the scene right, the camera left (looking +z, right is -x)";
        EXPECT_GT(moved.y, 0.0f) << button << ": dragging down moves the camera up";
        glm::vec3 centre(278.0f, 274.4f, 279.6f);
        EXPECT_NEAR(glm::length(pivot - centre - moved), 0.0f, 1e-2f) << button << ": the pivot goes along";
        // The pivot's depth moves by exactly the drag: 2 * depth * tan(fov/2) / height per pixel.
        Rect area = rectField(r.out, "render area");
        float perPixel = 2.0f * (centre.z - kCornellEye.z) * std::tan(glm::radians(pose.fovDegrees) * 0.5f) / float(area.height);
        EXPECT_NEAR(glm::length(moved), perPixel * std::sqrt(30.0f * 30.0f + 12.0f * 12.0f), 1e-2f) << button;
    }
}

TEST(ViewerMouse, WheelDolliesTowardThePointUnderTheCursor) {
    if (!useDisplay()) return;
    std::string dir = tempDir("viewer-dolly");
    CommandResult r = viewThenRenderThePrintedPose(dir, cornell(), "--width 200 --height 150 --overlay off --frames 3 --wheel-at 1:150,110,2");
    CameraPose pose = poseOfArgs(field(r.out, "camera"));
    // The eye moved along the eye ray through the cursor's pixel of the first frame.
    CameraPose start = pose;
    start.eye = kCornellEye;
    start.target = kCornellEye + glm::vec3(0, 0, 1);
    glm::vec3 ray = viewer::pixelRay(start, 150.0f, 110.0f, 200, 150);
    glm::vec3 moved = glm::vec3(pose.eye) - kCornellEye;
    ASSERT_GT(glm::length(moved), 10.0f) << "the wheel did not dolly";
    EXPECT_GT(glm::dot(glm::normalize(moved), ray), 0.9999f) << "not toward the cursor";
    // Two steps: the eye is kDollyPerStep^2 of its distance from the surface point, i.e. it moved
    // (1 - 0.64) of it; the point is on the box (z between 0 and 559.2 here).
    float distance = glm::length(moved) / (1.0f - viewer::kDollyPerStep * viewer::kDollyPerStep);
    float z = kCornellEye.z + ray.z * distance;
    EXPECT_GT(z, -1.0f);
    EXPECT_LT(z, 560.0f);
    EXPECT_NEAR(glm::length(pose.target - pose.eye), 1.0f, 1e-3f) << "the view direction changed";
}

TEST(ViewerMouse, DoubleClickPutsThePivotOnTheSurface) {
    if (!useDisplay()) return;
    std::string dir = tempDir("viewer-pick");
    CommandResult r = viewThenRenderThePrintedPose(dir, cornell(), "--width 200 --height 150 --overlay off --frames 3 --double-click-at 1:40,75");
    glm::vec3 pivot = vec3Of(field(r.out, "pivot"));
    CameraPose pose = poseOfArgs(field(r.out, "camera"));
    EXPECT_NEAR(glm::length(glm::vec3(pose.target) - pivot), 0.0f, 1e-2f) << "the camera does not look at the pivot";
    EXPECT_NEAR(glm::length(glm::vec3(pose.eye) - kCornellEye), 0.0f, 1e-3f) << "the eye stays";
    // Pixel (40, 75) sees the red wall at x = 556 (the box is 0..556 wide, seen from -z).
    EXPECT_NEAR(pivot.x, 556.0f, 3.0f) << field(r.out, "pivot");
}


// The mouse camera's math, without a window.
TEST(OrbitCamera, OrbitKeepsTheDistanceAndStopsShortOfUp) {
    CameraPose pose;
    pose.eye = {0, 0, 5};
    pose.target = {0, 0, 4};
    glm::vec3 pivot(0, 0, 0);
    CameraPose q = viewer::orbit(pose, pivot, glm::half_pi<float>(), 0.0f);
    EXPECT_NEAR(glm::length(glm::vec3(q.eye) - glm::vec3(-5, 0, 0)), 0.0f, 1e-4f) << "a quarter turn of yaw";
    EXPECT_NEAR(glm::length(glm::vec3(q.target) - glm::vec3(-4, 0, 0)), 0.0f, 1e-4f);
    CameraPose up = viewer::orbit(pose, pivot, 0.0f, glm::radians(30.0f)); // drag down: the camera rises
    EXPECT_NEAR(glm::length(up.eye), 5.0f, 1e-4f);
    EXPECT_NEAR(up.eye.y, 5.0f * std::sin(glm::radians(30.0f)), 1e-4f);
    CameraPose top = viewer::orbit(pose, pivot, 0.0f, glm::radians(95.0f)); // past straight down: clamped
    EXPECT_NEAR(glm::dot(glm::normalize(glm::vec3(top.target) - glm::vec3(top.eye)), glm::vec3(0, 1, 0)),
                -std::cos(glm::radians(viewer::kMinViewAngleDegrees)), 1e-4f);
    EXPECT_NEAR(glm::length(top.eye), 5.0f, 1e-4f);
    EXPECT_NO_THROW(cameraToGpu(viewer::orbit(pose, pivot, 0.0f, glm::radians(88.5f)), 8, 8));
}

TEST(OrbitCamera, PanFollowsTheCursorAndDollyKeepsThePointOnItsPixel) {
    CameraPose pose;
    pose.eye = {1, 2, 10};
    pose.target = {1, 2, 0};
    pose.fovDegrees = 60.0f;
    const uint32_t w = 200, h = 100;
    // A point at depth 10 under pixel (120, 40) is under pixel (150, 60) after a pan of (30, 20).
    glm::vec3 ray = viewer::pixelRay(pose, 120, 40, w, h);
    glm::vec3 point = glm::vec3(pose.eye) + ray * (10.0f / glm::dot(ray, glm::vec3(0, 0, -1)));
    glm::vec3 moved;
    CameraPose p = viewer::pan(pose, {30, 20}, h, 10.0f, &moved);
    EXPECT_EQ(p.target - p.eye, pose.target - pose.eye);
    glm::vec3 now = viewer::pixelRay(p, 150, 60, w, h);
    EXPECT_GT(glm::dot(glm::normalize(point - glm::vec3(p.eye)), now), 0.999999f);
    EXPECT_NEAR(glm::length(moved - (glm::vec3(p.eye) - glm::vec3(pose.eye))), 0.0f, 1e-5f);
    // Dolly: the point stays on its ray from the eye (its pixel), the eye at 0.8^k of its distance.
    CameraPose d = viewer::dollyToward(pose, point, 3.0f);
    EXPECT_GT(glm::dot(glm::normalize(point - glm::vec3(d.eye)), ray), 0.999999f);
    EXPECT_NEAR(glm::length(point - glm::vec3(d.eye)), glm::length(point - glm::vec3(pose.eye)) * std::pow(viewer::kDollyPerStep, 3.0f), 1e-4f);
    CameraPose back = viewer::dollyToward(d, point, -3.0f);
    EXPECT_NEAR(glm::length(back.eye - pose.eye), 0.0f, 1e-4f);
    // The pixel ray is DESIGN.md's: the centre pixel of an odd image looks straight ahead.
    EXPECT_NEAR(glm::length(viewer::pixelRay(pose, 100, 50, 201, 101) - glm::vec3(0, 0, -1)), 0.0f, 1e-6f);
}

