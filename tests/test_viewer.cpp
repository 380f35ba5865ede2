// The viewer: the real window under Xvfb on lavapipe (validation on), a few frames each
// (`--frames N` quits): its screenshot is the headless render of the same camera, the overlay is
// drawn where it says, a resize and a camera flight during the run, the record toggle, the
// animation time, the one-line errors, and --camera fit. One binary with tests/viewer/*.cpp: the
// mouse camera, opened files, and the window-free parts (fly camera, layout, stats history).
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>
#include "engine/frame/camera_fit.h"
#include <gtest/gtest.h>
#include "support/cli_errors.h"
#include "support/image_tolerance.h"
#include "viewer/viewer_harness.h"

using namespace canopy;
using namespace canopy::test;
namespace fs = std::filesystem;

// The window on the engine's own device (the GPU path) and on a device of its own fed through the
// host (lavapipe's default): the same pixels either way.
TEST(ViewerWindow, ScreenshotIsTheHeadlessRender) {
    if (!useDisplay()) return;
    std::string dir = tempDir("viewer-plain");
    // Two frames of a still view: the second has accumulated two samples per pixel.
    Image8 headless = render(cornell() + " --width 160 --height 120 --spp 2", dir + "/render.png");
    for (std::string device : {"same", "separate"}) {
        std::string shotPath = dir + "/view-" + device + ".png";
        CommandResult r = view(cornell() + " --width 160 --height 120 --frames 2 --overlay off --present-device " + device +
                               " --screenshot " + shotPath);
        EXPECT_EQ(field(r.out, "frames"), "2, last 160x120") << device;
        EXPECT_EQ(field(r.out, "samples"), "2 per pixel in the last frame") << device;
        EXPECT_EQ(field(r.out, "overlay"), "hidden") << device;
        expectSameImage(readPng(shotPath), headless, "viewer screenshot (" + device + " device) vs canopy render");
        if (device == "separate") {
            // The pass times are the engine's: on lavapipe a device that presented would read ~0 ms.
            double gpuMs = 0.0;
            EXPECT_EQ(std::sscanf(field(r.out, "gpu").c_str(), "%lf", &gpuMs), 1) << r.out;
            EXPECT_GT(gpuMs, 1.0) << "the last frame's pass times look like llvmpipe's deferred timestamps";
        }
    }
}

// --traversal driver in the window, on Mesa 25's lavapipe (the one CPU driver with ray tracing):
// the screenshot is the headless render of Canopy's own traversal, and the overlay lists the driver.
TEST(ViewerWindow, DriverTraversalShowsTheSameFrame) {
    if (!useDisplay()) return;
    std::string dir = tempDir("viewer-driver");
    // The box's own light alone: the sampled sky's rays from the driver's hit points (as exact, not
    // bit for bit the same) would flip near shadow edges.
    Image8 headless = render(cornell() + " --width 160 --height 120 --spp 2 --environment none", dir + "/render.png"); // two frames accumulated
    if (!useMesa25()) return;
    CommandResult r = view(cornell() + " --width 160 --height 120 --frames 2 --overlay off --traversal driver --environment none --screenshot " +
                           dir + "/view.png");
    unsetMesa25();
    EXPECT_EQ(field(r.out, "frames"), "2, last 160x120") << r.out;
    expectSameImage(readPng(dir + "/view.png"), headless, "viewer screenshot through the driver vs canopy render");
}

// The overlay beside the picture: the strip across the top, the panels at the right, and the
// render area (the frame targets' size) in the rest, showing exactly the headless render of that
// size; the overlay's own rectangles are drawn (most of their pixels differ from the scene's).
TEST(ViewerWindow, OverlayLeavesThePictureFree) {
    if (!useDisplay()) return;
    std::string dir = tempDir("viewer-overlay");
    CommandResult r = view(cornell() + " --width 640 --height 300 --frames 2 --panels on --screenshot " + dir + "/view.png");
    EXPECT_EQ(field(r.out, "overlay"), "strip and panels") << r.out;
    Rect strip = rectField(r.out, "strip"), panels = rectField(r.out, "panels"), area = rectField(r.out, "render area");
    ASSERT_FALSE(strip.empty() || panels.empty() || area.empty()) << r.out;
    EXPECT_EQ(field(r.out, "frames"), "2, last " + std::to_string(area.width) + "x" + std::to_string(area.height))
        << "the frame targets are not the render area's size";
    EXPECT_EQ(strip.x, 0);
    EXPECT_EQ(strip.y, 0);
    EXPECT_EQ(strip.width, 640);
    EXPECT_EQ(area.y, strip.height);
    EXPECT_EQ(panels.x, area.x + area.width) << "the panels are not beside the picture";
    EXPECT_EQ(panels.x + panels.width, 640);
    EXPECT_EQ(area.y + area.height, 300);
    EXPECT_GT(area.width, 300);
    Image8 shot = readPng(dir + "/view.png");
    ASSERT_EQ(shot.width, 640u);
    ASSERT_EQ(shot.height, 300u);
    Image8 headless = render(cornell() + " --width " + std::to_string(area.width) + " --height " + std::to_string(area.height) +
                                 " --spp 2", dir + "/render.png"); // two frames accumulated
    expectSameImage(crop(shot, area), headless, "the render area vs canopy render of its size");
    // The overlay is drawn in its rectangles: they are not the scene (a uniform background at the least).
    for (const Rect& part : {strip, panels}) {
        Image8 o = crop(shot, part);
        uint64_t dark = 0;
        for (size_t i = 0; i < o.rgba.size(); i += 4) dark += o.rgba[i] < 60 && o.rgba[i + 1] < 60 && o.rgba[i + 2] < 70;
        EXPECT_GT(double(dark) / double(o.width * o.height), 0.3) << "the overlay's background is not drawn";
    }
}

TEST(ViewerWindow, ResizeAndFlightThenTheRenderOfThePrintedCamera) {
    if (!useDisplay()) return;
    std::string dir = tempDir("viewer-resize");
    CommandResult r = view(cornell() + " --width 200 --height 150 --frames 3 --overlay off --resize-at 2:160x100"
                                       " --fly-at 1:20,10,100,10,-5 --screenshot " + dir + "/view.png");
    EXPECT_EQ(field(r.out, "frames"), "3, last 160x100");
    EXPECT_EQ(field(r.out, "samples"), "1 per pixel in the last frame") << "the resize did not restart the accumulation";
    unsigned made = 0;
    EXPECT_EQ(std::sscanf(field(r.out, "swapchain").c_str(), "%u made", &made), 1) << r.out;
    EXPECT_GE(made, 2u) << "the resize did not make the swapchain again";
    std::string camera = field(r.out, "camera");
    ASSERT_FALSE(camera.empty()) << r.out;
    EXPECT_EQ(camera.find("--eye 278,273,-800 "), std::string::npos) << "the flight did not move the camera: " << camera;
    Image8 shot = readPng(dir + "/view.png");
    EXPECT_EQ(shot.width, 160u);
    EXPECT_EQ(shot.height, 100u);
    Image8 headless = render(cornell() + " --width 160 --height 100 " + camera, dir + "/render.png");
    expectSameImage(shot, headless, "after resize and flight, vs canopy render " + camera);
}

TEST(ViewerWindow, RecordToggleWritesFramesThatRenderAgain) {
    if (!useDisplay()) return;
    std::string dir = tempDir("viewer-record");
    std::string scene = fixturePath("trs_animation");
    // Playing while recording: the animation steps by exactly 1/fps per frame.
    view(scene + " --width 96 --height 72 --frames 3 --overlay off --record " + dir + "/rec/ --fps 8 --fly-at 1:0.1,0,0.2,15,0");
    for (int k = 0; k < 3; ++k) EXPECT_TRUE(fs::exists(dir + "/rec/frame_0000" + std::to_string(k) + ".png")) << k;
    EXPECT_FALSE(fs::exists(dir + "/rec/frame_00003.png"));
    std::ifstream path(dir + "/rec/camera_path.txt");
    std::vector<std::string> lines;
    for (std::string line; std::getline(path, line);) lines.push_back(line);
    ASSERT_EQ(lines.size(), 3u);
    EXPECT_NE(lines[2].find("--time 0.25"), std::string::npos) << lines[2];
    auto eyeOf = [](const std::string& line) {
        size_t at = line.find("--eye ");
        return at == std::string::npos ? std::string() : line.substr(at, line.find(" --target") - at);
    };
    EXPECT_FALSE(eyeOf(lines[0]).empty()) << lines[0];
    EXPECT_NE(eyeOf(lines[0]), eyeOf(lines[2])) << "the camera path did not follow the flight";
    for (int k : {0, 2}) {
        const std::string& line = lines[size_t(k)];
        ASSERT_EQ(line.rfind("canopy render ", 0), 0u) << line;
        std::string args = line.substr(std::string("canopy render ").size());
        std::string frame = dir + "/rec/frame_0000" + std::to_string(k) + ".png";
        std::string again = dir + "/again" + std::to_string(k) + ".png";
        args.replace(args.find(" -o " + frame), 4 + frame.size(), " -o " + again);
        CommandResult r = runCanopy("render " + args, 120);
        ASSERT_EQ(r.exitCode, 0) << args << "\n" << r.err;
        expectSameImage(readPng(frame), readPng(again), line);
    }
}

// The glTF camera the viewer starts with follows its animated node while the animation plays
// (recording: exact steps of 1/fps), and a fly input leaves it where it was.
TEST(ViewerWindow, PlayingFollowsTheAnimatedCameraUntilTheFlyInput) {
    if (!useDisplay()) return;
    std::string dir = tempDir("viewer-follow");
    std::string scene = fixturePath("moving_camera");
    view(scene + " --camera 0 --width 96 --height 72 --frames 4 --overlay off --record " + dir + "/rec/ --fps 4 --fly-at 2:0,0,0,0,0");
    std::ifstream path(dir + "/rec/camera_path.txt");
    std::vector<std::string> lines;
    for (std::string line; std::getline(path, line);) lines.push_back(line);
    ASSERT_EQ(lines.size(), 4u);
    auto eyeOf = [](const std::string& line) {
        size_t at = line.find("--eye ");
        return at == std::string::npos ? std::string() : line.substr(at, line.find(" --target") - at);
    };
    EXPECT_NE(eyeOf(lines[0]), eyeOf(lines[1])) << "the camera did not follow its node: " << lines[1];
    EXPECT_EQ(eyeOf(lines[2]), eyeOf(lines[3])) << "the fly input did not detach the camera: " << lines[3];
    // Frame 1 (t = 0.25) is the render of the glTF camera at that time.
    Image8 followed = render(scene + " --width 96 --height 72 --camera 0 --time 0.25", dir + "/t025.png");
    ImageMetrics m = compareImages(readPng(dir + "/rec/frame_00001.png"), followed, kPixelThreshold);
    EXPECT_LE(m.fractionOver, 0.001) << "frame 1 against canopy render --camera 0 --time 0.25";
}

TEST(ViewerWindow, PausedAnimationAtTimeIsTheRenderAtThatTime) {
    if (!useDisplay()) return;
    std::string dir = tempDir("viewer-time");
    std::string scene = fixturePath("trs_animation");
    CommandResult r = view(scene + " --width 96 --height 72 --frames 2 --overlay off --play off --time 0.5 --screenshot " + dir + "/view.png");
    EXPECT_EQ(field(r.out, "samples"), "2 per pixel in the last frame") << "paused, the pose is still: it accumulates";
    Image8 shot = readPng(dir + "/view.png");
    expectSameImage(shot, render(scene + " --width 96 --height 72 --time 0.5 --spp 2", dir + "/render.png"), "paused at t = 0.5");
    ImageMetrics rest = compareImages(shot, render(scene + " --width 96 --height 72", dir + "/rest.png"), kPixelThreshold);
    EXPECT_GT(rest.fractionOver, 0.01) << "t = 0.5 looks like the rest pose: the time did not reach the frame";
}

// Accumulation: frames of a still view add their samples (the screenshot is one frame of that
// many samples, bit for bit), a move restarts it, --accumulate off shows each frame alone; the
// playing animation of RecordToggleWritesFramesThatRenderAgain restarts it every frame.
TEST(ViewerWindow, StillViewAccumulatesAndAMoveRestarts) {
    if (!useDisplay()) return;
    std::string dir = tempDir("viewer-accumulate");
    CommandResult r = view(cornell() + " --width 96 --height 72 --frames 5 --overlay off --fly-at 2:5,0,20,3,0 --screenshot " +
                           dir + "/view.png");
    EXPECT_EQ(field(r.out, "samples"), "3 per pixel in the last frame") << "frames 2, 3 and 4 after the move";
    std::string camera = field(r.out, "camera");
    ASSERT_FALSE(camera.empty()) << r.out;
    Image8 again = render(cornell() + " --width 96 --height 72 --spp 3 " + camera, dir + "/render.png");
    EXPECT_TRUE(readPng(dir + "/view.png").rgba == again.rgba) << "three accumulated frames vs one of --spp 3";
    CommandResult off = view(cornell() + " --width 96 --height 72 --frames 3 --overlay off --accumulate off --screenshot " +
                             dir + "/off.png");
    EXPECT_EQ(field(off.out, "samples"), "1 per pixel in the last frame");
    expectSameImage(readPng(dir + "/off.png"), render(cornell() + " --width 96 --height 72", dir + "/one.png"), "--accumulate off");
}

TEST(ViewerWindow, LostDeviceIsOneLineAndAnExit) {
    if (!useDisplay()) return;
    CommandResult r = runCanopy("view " + cornell() + " --width 64 --height 48 --frames 5 --lose-device-at 2", 120);
    EXPECT_EQ(r.exitCode, 1) << r.err;
    EXPECT_EQ(lineCount(r.err), 1) << r.err;
    EXPECT_NE(r.err.find("the Vulkan device was lost"), std::string::npos) << r.err;
    EXPECT_EQ(field(r.out, "frames"), "") << "it went on after the loss";
}

TEST(ViewerCli, NoDisplayIsOneLine) {
    std::string saved = std::getenv("DISPLAY") ? std::getenv("DISPLAY") : "";
    unsetenv("DISPLAY");
    unsetenv("WAYLAND_DISPLAY");
    CommandResult r = runCanopy("view " + cornell() + " --frames 1");
    if (!saved.empty()) setenv("DISPLAY", saved.c_str(), 1);
    EXPECT_EQ(r.exitCode, 3) << r.err;
    EXPECT_EQ(lineCount(r.err), 1) << r.err;
    EXPECT_EQ(r.err.rfind("canopy view: no display: ", 0), 0u) << r.err;
}

TEST(ViewerCli, BadOptionsAreOneLineErrors) {
    unsetenv("DISPLAY"); // options and the scene are checked before any window
    struct Case {
        std::string args, mention;
        int exitCode = 2; // a usage error; 1 where the scene file is at fault
    };
    std::vector<Case> cases = {
        {cornell() + " --frames 0", "--frames"},
        {cornell() + " --frames x", "--frames"},
        {cornell() + " --render-scale 3", "--render-scale"},
        {cornell() + " --resize-at 2", "--resize-at"},
        {cornell() + " --resize-at 2:0x10", "--resize-at"},
        {cornell() + " --fly-at 1:2,3", "--fly-at"},
        {cornell() + " --overlay maybe", "--overlay"},
        {cornell() + " --accumulate maybe", "--accumulate"},
        {cornell() + " --spp 0", "--spp"},
        {cornell() + " --present-device other", "--present-device"},
        {cornell() + " --fps 0", "--fps"},
        {cornell() + " --frobnicate 1", "--frobnicate"},
        {cornell() + " --width 0", "--width"},
        {cornell() + " -o x.png", "-o"},
        {cornell() + " " + cornell(), "unexpected argument"},
        {"/nonexistent/scene.gltf", "/nonexistent/scene.gltf", 1},
    };
    for (const Case& c : cases) {
        expectOneLineError("view " + c.args, c.mention, c.exitCode);
    }
    CommandResult help = runCanopy("view --help");
    EXPECT_EQ(help.exitCode, 0);
    EXPECT_NE(help.out.find("--screenshot"), std::string::npos);
}


// --camera fit (every rendering command): DESIGN.md's whole-scene framing, of the bounds over the
// whole clip. trs_animation's cube travels: the fit sees more than the time-0 framing.
TEST(CameraFit, RenderFramesTheBoundsOverTheClip) {
    std::string dir = tempDir("camera-fit");
    std::string scene = fixturePath("trs_animation");
    Scene s = loadScene(scene);
    ASSERT_TRUE(s.animated);
    Bounds clip = animatedBounds(s, 0);
    // Every posed vertex at many times lies inside (the bounds are those of the same CPU pose).
    for (int i = 0; i <= 40; ++i) {
        AnimationPose pose = evaluatePose(s.animation, 0, s.animation.animations[0].duration * i / 40.0);
        for (const glm::dvec3& p : animatedPositionsReference(s.animation, pose))
            for (int k = 0; k < 3; ++k) {
                EXPECT_GE(float(p[k]), clip.min[k] - 1e-4f) << i;
                EXPECT_LE(float(p[k]), clip.max[k] + 1e-4f) << i;
            }
    }
    EXPECT_GT(glm::length(clip.max - clip.min), glm::length(s.boundsMax - s.boundsMin) * 1.05f) << "the clip moves nothing?";
    CameraPose fit = fitFraming(s, 0);
    CommandResult r = runCanopy("render " + scene + " --width 64 --height 48 --camera fit --time 0.5 -o " + dir + "/fit.png", 120);
    ASSERT_EQ(r.exitCode, 0) << r.err;
    char args[512];
    std::snprintf(args, sizeof args, " --eye %.9g,%.9g,%.9g --target %.9g,%.9g,%.9g --up 0,1,0 --fov 45", fit.eye.x, fit.eye.y, fit.eye.z,
                  fit.target.x, fit.target.y, fit.target.z);
    expectSameImage(readPng(dir + "/fit.png"), render(scene + " --width 64 --height 48 --time 0.5" + std::string(args), dir + "/pose.png"),
                    "--camera fit vs its pose");
    // A static scene: the default framing, even where the scene has a glTF camera (the Cornell box).
    Scene box = loadScene(cornell());
    CameraPose whole = defaultFraming(box), fitBox = fitFraming(box, -1);
    EXPECT_EQ(whole.eye, fitBox.eye);
    EXPECT_EQ(whole.target, fitBox.target);
    CommandResult bad = runCanopy("render " + cornell() + " --camera middle -o " + dir + "/x.png");
    EXPECT_EQ(bad.exitCode == 0, false);
    EXPECT_EQ(lineCount(bad.err), 1) << bad.err;
    EXPECT_NE(bad.err.find("--camera"), std::string::npos) << bad.err;
    EXPECT_NE(bad.err.find("fit"), std::string::npos) << bad.err;
}

// Not a glTF file, on the command line as in the window: named as such in one line.
TEST(ViewerCli, NonGltfFilesAreNamedAsSuch) {
    std::string dir = tempDir("not-gltf");
    { std::ofstream(dir + "/model.obj") << "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n"; }
    for (std::string command : {"render " + dir + "/model.obj -o " + dir + "/x.png", "view " + dir + "/model.obj", "info " + dir + "/model.obj"}) {
        CommandResult r = runCanopy(command);
        EXPECT_NE(r.exitCode, 0) << command;
        EXPECT_EQ(lineCount(r.err), 1) << command << "\n" << r.err;
        EXPECT_NE(r.err.find(dir + "/model.obj: not a glTF file"), std::string::npos) << command << ": " << r.err;
    }
}

