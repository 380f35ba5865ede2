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
#include "engine/frame/camera_fit.h"
#include "fly_camera.h"
#include "orbit_camera.h"
#include "recent_files.h"
#include "view_layout.h"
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
    // The recent files list of these runs goes under the build folder, never the user's.
    // One folder per test (ctest runs tests in parallel, each in its own process).
    static const std::string state = tempDir(std::string("viewer-state-") + ::testing::UnitTest::GetInstance()->current_test_info()->name());
    setenv("XDG_STATE_HOME", state.c_str(), 1);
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

using viewer::Rect;

/// "X Y W H" after "KEY: " (an empty rectangle where absent).
Rect rectField(const std::string& out, const std::string& key) {
    Rect r;
    if (std::sscanf(field(out, key).c_str(), "%d %d %d %d", &r.x, &r.y, &r.width, &r.height) != 4) return Rect{};
    return r;
}

Image8 crop(const Image8& image, const Rect& r) {
    Image8 out;
    out.width = uint32_t(r.width);
    out.height = uint32_t(r.height);
    out.rgba.resize(size_t(r.width) * r.height * 4);
    for (int y = 0; y < r.height; ++y)
        std::copy_n(&image.rgba[(size_t(y + r.y) * image.width + r.x) * 4], size_t(r.width) * 4, &out.rgba[size_t(y) * r.width * 4]);
    return out;
}

/// "--eye X,Y,Z --target ..." as a pose.
CameraPose poseOfArgs(const std::string& args) {
    CameraPose p;
    EXPECT_EQ(std::sscanf(args.c_str(), "--eye %lf,%lf,%lf --target %lf,%lf,%lf --up %f,%f,%f --fov %f", &p.eye.x, &p.eye.y, &p.eye.z,
                          &p.target.x, &p.target.y, &p.target.z, &p.up.x, &p.up.y, &p.up.z, &p.fovDegrees),
              10)
        << args;
    return p;
}

glm::vec3 vec3Of(const std::string& text) {
    glm::vec3 v(0.0f);
    EXPECT_EQ(std::sscanf(text.c_str(), "%f,%f,%f", &v.x, &v.y, &v.z), 3) << text;
    return v;
}

/// The viewer after scripted input (`hooks`): its render area (from the window screenshot) is the
/// headless render of the printed pose, with the samples it accumulated. Returns its output.
CommandResult viewThenRenderThePrintedPose(const std::string& dir, const std::string& scene, const std::string& args) {
    CommandResult r = view(scene + " " + args + " --screenshot " + dir + "/view.png");
    std::string camera = field(r.out, "camera");
    Rect area = rectField(r.out, "render area");
    unsigned spp = 0;
    EXPECT_EQ(std::sscanf(field(r.out, "samples").c_str(), "%u", &spp), 1) << r.out;
    if (camera.empty() || area.empty() || spp == 0) {
        ADD_FAILURE() << r.out;
        return r;
    }
    Image8 headless = render(scene + " --width " + std::to_string(area.width) + " --height " + std::to_string(area.height) +
                                 " --spp " + std::to_string(spp) + " " + camera,
                             dir + "/render.png");
    expectSameImage(crop(readPng(dir + "/view.png"), area), headless, args + ": the render area vs canopy render " + camera);
    return r;
}

// Cornell box's camera (its glTF camera, the viewer's start) and the centre of its bounds (the pivot).
const glm::vec3 kCornellEye{278.0f, 273.0f, -800.0f};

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
        CommandResult r = runCanopy("view " + c.args);
        EXPECT_EQ(r.exitCode, c.exitCode) << c.args << "\n" << r.err;
        EXPECT_EQ(lineCount(r.err), 1) << c.args << "\n" << r.err;
        EXPECT_NE(r.err.find(c.mention), std::string::npos) << c.args << ": " << r.err;
    }
    CommandResult help = runCanopy("view --help");
    EXPECT_EQ(help.exitCode, 0);
    EXPECT_NE(help.out.find("--screenshot"), std::string::npos);
}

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

// A file dropped on the window (through the code of GLFW's drop callback) opens; the recent
// files list it first, then the scene before it.
TEST(ViewerFiles, DroppedSceneOpens) {
    if (!useDisplay()) return;
    std::string dir = tempDir("viewer-drop");
    std::string state = dir + "/state";
    setenv("XDG_STATE_HOME", state.c_str(), 1);
    std::string scene = fixturePath("textured");
    CommandResult r = view(cornell() + " --width 160 --height 120 --overlay off --frames 3 --drop-at 1:" + scene + " --screenshot " +
                           dir + "/view.png");
    useDisplay(); // XDG_STATE_HOME back to the shared one
    EXPECT_EQ(field(r.out, "scene"), scene) << r.out;
    EXPECT_EQ(field(r.out, "message"), "opened " + scene) << r.out;
    std::string camera = field(r.out, "camera");
    EXPECT_EQ(camera.find("--eye 278,273,-800"), std::string::npos) << "the pose is still the Cornell box's";
    unsigned spp = 0;
    EXPECT_EQ(std::sscanf(field(r.out, "samples").c_str(), "%u", &spp), 1);
    expectSameImage(readPng(dir + "/view.png"), render(scene + " --width 160 --height 120 --spp " + std::to_string(spp), dir + "/render.png"),
                    "after the drop vs canopy render of the dropped scene");
    std::ifstream recent(state + "/canopy/recent.txt");
    std::vector<std::string> lines;
    for (std::string line; std::getline(recent, line);) lines.push_back(line);
    ASSERT_EQ(lines.size(), 2u) << "recent files: " << state;
    EXPECT_EQ(lines[0], fs::absolute(scene).lexically_normal().string());
    EXPECT_EQ(lines[1], fs::absolute(cornell()).lexically_normal().string());
}

// A dropped .hdr is the light from outside (--environment FILE.hdr): the scene and the camera stay.
TEST(ViewerFiles, DroppedEnvironmentLightsTheScene) {
    if (!useDisplay()) return;
    std::string dir = tempDir("viewer-drop-hdr");
    ImageF sky;
    sky.width = 16;
    sky.height = 8;
    sky.channels = 3;
    sky.data.assign(size_t(sky.width) * sky.height * 3, 0.0f);
    for (size_t i = 0; i < sky.data.size(); i += 3) sky.data[i] = 2.0f, sky.data[i + 1] = 0.5f, sky.data[i + 2] = 0.1f; // orange
    const std::string hdr = dir + "/orange.hdr";
    writeHdr(hdr, sky);
    CommandResult r = view(cornell() + " --width 160 --height 120 --overlay off --frames 3 --drop-at 1:" + hdr + " --screenshot " +
                           dir + "/view.png");
    EXPECT_EQ(field(r.out, "scene"), cornell()) << r.out;
    EXPECT_EQ(field(r.out, "message"), "environment " + hdr) << r.out;
    unsigned spp = 0;
    ASSERT_EQ(std::sscanf(field(r.out, "samples").c_str(), "%u", &spp), 1) << r.out;
    const std::string size = " --width 160 --height 120 --spp " + std::to_string(spp);
    const Image8 lit = render(cornell() + size + " --environment " + hdr, dir + "/lit.png");
    expectSameImage(readPng(dir + "/view.png"), lit, "after the drop vs canopy render --environment of the map");
    const Image8 sky0 = render(cornell() + size, dir + "/sky.png");
    EXPECT_GT(compareImages(lit, sky0, 8.0 / 255.0).fractionOver, 0.01) << "the map changed nothing";
}

// A file that does not open leaves the scene shown as it was and says why, in the overlay (the
// message the viewer prints on exit is the one it draws) and on stderr.
TEST(ViewerFiles, BadDropKeepsTheSceneAndSaysWhy) {
    if (!useDisplay()) return;
    std::string dir = tempDir("viewer-bad-drop");
    { std::ofstream(dir + "/broken.gltf") << "{\"asset\": {\"version\": \"2.0\"}, \"meshes\": [ {"; }
    { std::ofstream(dir + "/model.obj") << "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n"; }
    { std::ofstream(dir + "/sky.hdr") << "#?RADIANCE\n"; }
    Image8 headless = render(cornell() + " --width 96 --height 72 --spp 3", dir + "/render.png");
    struct Case {
        std::string file, says;
    };
    for (const Case& c : {Case{dir + "/broken.gltf", dir + "/broken.gltf"}, Case{dir + "/model.obj", "not a glTF file"},
                          Case{dir + "/sky.hdr", "cannot read HDR"}}) {
        CommandResult r = view(cornell() + " --width 96 --height 72 --overlay off --frames 3 --drop-at 1:" + c.file + " --screenshot " +
                               dir + "/view.png");
        EXPECT_EQ(field(r.out, "scene"), cornell()) << c.file;
        std::string message = field(r.out, "message");
        EXPECT_NE(message.find(c.says), std::string::npos) << c.file << ": " << message;
        EXPECT_NE(message.find(c.file), std::string::npos) << "the message does not name the file: " << message;
        EXPECT_NE(r.err.find(message), std::string::npos) << r.err;
        EXPECT_EQ(field(r.out, "samples"), "3 per pixel in the last frame") << "the scene was disturbed";
        expectSameImage(readPng(dir + "/view.png"), headless, c.file + ": the old scene stays");
    }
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

TEST(ViewerFiles, KindByExtensionAndTheRecentFilesList) {
    EXPECT_EQ(viewer::fileKindOf("a/b.GLTF"), viewer::FileKind::Scene);
    EXPECT_EQ(viewer::fileKindOf("b.glb"), viewer::FileKind::Scene);
    EXPECT_EQ(viewer::fileKindOf("soup:100"), viewer::FileKind::Scene);
    EXPECT_EQ(viewer::fileKindOf("sky.hdr"), viewer::FileKind::Environment);
    EXPECT_EQ(viewer::fileKindOf("m.obj"), viewer::FileKind::Other);
    EXPECT_NE(viewer::notAScene("m.obj").find("m.obj: not a glTF file"), std::string::npos);
    std::string dir = tempDir("recent-files");
    std::string list = dir + "/canopy/recent.txt";
    {
        viewer::RecentFiles r(list);
        EXPECT_TRUE(r.files().empty());
        for (size_t i = 0; i < viewer::kRecentCap + 3; ++i) EXPECT_EQ(r.add("/s/" + std::to_string(i) + ".gltf"), "");
        EXPECT_EQ(r.add("/s/5.gltf"), ""); // again: to the front, once
        ASSERT_EQ(r.files().size(), viewer::kRecentCap);
        EXPECT_EQ(r.files()[0], "/s/5.gltf");
        EXPECT_EQ(r.files()[1], "/s/12.gltf");
        EXPECT_EQ(std::count(r.files().begin(), r.files().end(), "/s/5.gltf"), 1);
    }
    viewer::RecentFiles again(list);
    ASSERT_EQ(again.files().size(), viewer::kRecentCap) << "not kept in " << list;
    EXPECT_EQ(again.files()[0], "/s/5.gltf");
    setenv("XDG_STATE_HOME", "/x/state", 1);
    EXPECT_EQ(viewer::recentFilesPath(), "/x/state/canopy/recent.txt");
    std::string home = std::getenv("HOME") ? std::getenv("HOME") : "";
    setenv("XDG_STATE_HOME", "relative", 1); // the spec: ignored
    setenv("HOME", "/home/u", 1);
    EXPECT_EQ(viewer::recentFilesPath(), "/home/u/.local/state/canopy/recent.txt");
    setenv("HOME", home.c_str(), 1);
    unsetenv("XDG_STATE_HOME");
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
