// Files the viewer opens: a scene or an .hdr dropped on the window, a file that does not open, the
// kind of a file by its extension and the recent files list.
#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include "recent_files.h"
#include <gtest/gtest.h>
#include "support/cli_errors.h"
#include "support/image_tolerance.h"
#include "viewer/viewer_harness.h"

using namespace canopy;
using namespace canopy::test;
namespace fs = std::filesystem;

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

