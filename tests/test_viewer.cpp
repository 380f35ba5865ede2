// The viewer: the real window under Xvfb on lavapipe (validation on), a few frames each
// (`--frames N` quits): its screenshot is the headless render of the same camera, the overlay is
// drawn where it says, a resize and a camera flight during the run, the record toggle, the
// animation time, the one-line errors. Then the fly camera and the stats history without a window.
#include <gtest/gtest.h>
#include <cerrno>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <poll.h>
#include <sys/prctl.h>
#include <sstream>
#include <sys/wait.h>
#include <unistd.h>
#include <glm/gtc/constants.hpp>
#include "engine/image/image.h"
#include "fly_camera.h"
#include "support/test_support.h"
#include "view_state.h"

using namespace canopy;
using namespace canopy::test;
namespace fs = std::filesystem;

namespace {

// The regression tolerance of tests/test_regression.cpp.
const double kMaxRmse = 1.0 / 255.0;
const double kMaxFractionOver = 0.001;
const double kPixelThreshold = 8.0 / 255.0;

/// An X server of our own for this test process (Xvfb picks a free display number and writes it
/// to a pipe when it is ready), stopped at exit. Without Xvfb, an existing $DISPLAY.
class XServer {
public:
    static XServer& get() {
        static XServer server;
        return server;
    }
    const std::string& display() const { return display_; }
    const std::string& problem() const { return problem_; }
    ~XServer() {
        if (pid_ > 0) {
            kill(pid_, SIGTERM);
            waitpid(pid_, nullptr, 0);
        }
    }

private:
    XServer() {
        int fds[2];
        if (pipe(fds) != 0) {
            problem_ = "pipe failed";
            return;
        }
        std::string log = binaryPath("test-output/xvfb.log");
        fs::create_directories(fs::path(log).parent_path());
        pid_ = fork();
        if (pid_ == 0) {
            prctl(PR_SET_PDEATHSIG, SIGTERM); // never outlives a test that crashed
            close(fds[0]);
            FILE* f = std::freopen(log.c_str(), "w", stderr);
            (void)f;
            std::string fd = std::to_string(fds[1]);
            execlp("Xvfb", "Xvfb", "-displayfd", fd.c_str(), "-screen", "0", "1024x768x24", "-nolisten", "tcp", "-noreset",
                   (char*)nullptr);
            _exit(127);
        }
        close(fds[1]);
        std::string number;
        pollfd p{fds[0], POLLIN, 0};
        while (poll(&p, 1, 15000) > 0) {
            char c;
            ssize_t n = read(fds[0], &c, 1);
            if (n <= 0 || c == '\n') break;
            number += c;
        }
        close(fds[0]);
        if (!number.empty()) {
            display_ = ":" + number;
            return;
        }
        if (pid_ > 0) {
            kill(pid_, SIGTERM);
            waitpid(pid_, nullptr, 0);
            pid_ = -1;
        }
        const char* existing = std::getenv("DISPLAY");
        if (existing && *existing) display_ = existing;
        else problem_ = "neither Xvfb (apt-get install xvfb, as tools/install_deps.sh does) nor a $DISPLAY";
    }
    pid_t pid_ = -1;
    std::string display_, problem_;
};

/// Sets DISPLAY for the canopy processes the test starts; fails the test without a display.
bool useDisplay() {
    XServer& x = XServer::get();
    if (x.display().empty()) {
        ADD_FAILURE() << "no display for the viewer test: " << x.problem();
        return false;
    }
    setenv("DISPLAY", x.display().c_str(), 1);
    return true;
}

int lineCount(const std::string& s) {
    int n = 0;
    for (char c : s) n += c == '\n';
    return n + (!s.empty() && s.back() != '\n');
}

/// The text after "KEY: " on its own line of `out`.
std::string field(const std::string& out, const std::string& key) {
    std::istringstream in(out);
    std::string line;
    while (std::getline(in, line))
        if (line.rfind(key + ": ", 0) == 0) return line.substr(key.size() + 2);
    return "";
}

CommandResult view(const std::string& args) {
    CommandResult r = runCanopy("view " + args, 120);
    EXPECT_EQ(r.exitCode, 0) << "canopy view " << args << "\n" << r.err;
    EXPECT_EQ(r.err.find("validation"), std::string::npos) << r.err;
    return r;
}

Image8 render(const std::string& args, const std::string& out) {
    CommandResult r = runCanopy("render " + args + " -o " + out, 120);
    EXPECT_EQ(r.exitCode, 0) << "canopy render " << args << "\n" << r.err;
    return readPng(out);
}

void expectSameImage(const Image8& a, const Image8& b, const std::string& what) {
    ASSERT_EQ(a.width, b.width) << what;
    ASSERT_EQ(a.height, b.height) << what;
    ImageMetrics m = compareImages(a, b, kPixelThreshold);
    EXPECT_LE(m.rmse, kMaxRmse) << what;
    EXPECT_LE(m.fractionOver, kMaxFractionOver) << what;
}

std::string cornell() { return sourcePath("assets/cornell_box.gltf"); }

bool pixelDiffers(const Image8& a, const Image8& b, uint32_t x, uint32_t y) {
    size_t i = (size_t(y) * a.width + x) * 4;
    for (int c = 0; c < 3; ++c)
        if (std::abs(int(a.rgba[i + c]) - int(b.rgba[i + c])) > 8) return true;
    return false;
}

} // namespace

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

TEST(ViewerWindow, OverlayIsDrawnWhereItSays) {
    if (!useDisplay()) return;
    std::string dir = tempDir("viewer-overlay");
    CommandResult r = view(cornell() + " --width 420 --height 240 --frames 2 --screenshot " + dir + "/view.png");
    int x = 0, y = 0, w = 0, h = 0;
    ASSERT_EQ(std::sscanf(field(r.out, "overlay").c_str(), "%d %d %d %d", &x, &y, &w, &h), 4) << r.out;
    Image8 shot = readPng(dir + "/view.png");
    Image8 headless = render(cornell() + " --width 420 --height 240 --spp 2", dir + "/render.png"); // two frames accumulated
    ASSERT_EQ(shot.width, headless.width);
    ASSERT_EQ(shot.height, headless.height);
    ASSERT_GT(w, 100);
    ASSERT_GT(h, 100);
    ASSERT_LT(x + w + 40, int(shot.width)) << "the panel leaves no room to compare beside it";
    // Inside the panel most pixels differ from the scene; beyond it (2 pixels of anti-aliasing
    // aside) the window is the scene.
    uint64_t inside = 0, insideDiffer = 0, outside = 0, outsideDiffer = 0;
    for (uint32_t py = 0; py < shot.height; ++py)
        for (uint32_t px = 0; px < shot.width; ++px) {
            bool in = int(px) >= x && int(px) < x + w && int(py) >= y && int(py) < y + h;
            bool near = int(px) >= x - 2 && int(px) < x + w + 2 && int(py) >= y - 2 && int(py) < y + h + 2;
            bool differs = pixelDiffers(shot, headless, px, py);
            if (in) inside++, insideDiffer += differs;
            else if (!near) outside++, outsideDiffer += differs;
        }
    ASSERT_GT(inside, 0u);
    ASSERT_GT(outside, 0u);
    EXPECT_GT(double(insideDiffer) / double(inside), 0.5) << "the overlay is not drawn in its rectangle";
    EXPECT_LE(double(outsideDiffer) / double(outside), kMaxFractionOver) << "the window differs from the scene beyond the overlay";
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
        {"/nonexistent/scene.gltf", "/nonexistent/scene.gltf"},
    };
    for (const Case& c : cases) {
        CommandResult r = runCanopy("view " + c.args);
        EXPECT_EQ(r.exitCode, 1) << c.args << "\n" << r.err;
        EXPECT_EQ(lineCount(r.err), 1) << c.args << "\n" << r.err;
        EXPECT_NE(r.err.find(c.mention), std::string::npos) << c.args << ": " << r.err;
    }
    CommandResult help = runCanopy("view --help");
    EXPECT_EQ(help.exitCode, 0);
    EXPECT_NE(help.out.find("--screenshot"), std::string::npos);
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
    EXPECT_NEAR(glm::length(c.eye - glm::vec3(1, 2, 2)), 0.0f, 1e-5f);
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
    glm::vec3 before = c.eye;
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
