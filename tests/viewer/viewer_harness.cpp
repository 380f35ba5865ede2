// The viewer tests' harness: an X server of their own, canopy view and render runs, and what
// they read from the viewer's output (tests/viewer/viewer_harness.h).
#include "viewer/viewer_harness.h"
#include <gtest/gtest.h>
#include <algorithm>
#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <poll.h>
#include <sstream>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>
#include "support/image_tolerance.h"

namespace canopy::test {
namespace fs = std::filesystem;

namespace {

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

} // namespace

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

/// "X Y W H" after "KEY: " (an empty rectangle where absent).
viewer::Rect rectField(const std::string& out, const std::string& key) {
    viewer::Rect r;
    if (std::sscanf(field(out, key).c_str(), "%d %d %d %d", &r.x, &r.y, &r.width, &r.height) != 4) return viewer::Rect{};
    return r;
}

Image8 crop(const Image8& image, const viewer::Rect& r) {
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
    viewer::Rect area = rectField(r.out, "render area");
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

} // namespace canopy::test
