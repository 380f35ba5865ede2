// canopy record: N frames written, frame k the render at time k/fps with the same camera (an
// animated scene), or of a static scene the render of k + 1 times the samples (accumulation; with
// --accumulate off every frame is the one render), the raw frames piped to ffmpeg (a stand-in script here), a clear
// error without ffmpeg, progress lines on a non-terminal, one-line errors for bad options.
#include <gtest/gtest.h>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <sys/stat.h>
#include "engine/image/image.h"
#include "support/image_tolerance.h"
#include "support/cli_errors.h"
#include "support/test_support.h"

using namespace canopy;
using namespace canopy::test;
namespace fs = std::filesystem;

namespace {

std::string frameName(int k) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "frame_%05d.png", k);
    return buf;
}

std::string timeOf(int k, double fps) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.17g", double(k) / fps);
    return buf;
}

/// Records `frames` frames of `scene` at `fps` with `camera` (and `recordOptions`); checks that
/// exactly those files exist and that frame k is `canopy render --time k/fps` for each k in
/// `check`, with --spp k + 1 where the frames `accumulate`.
std::vector<Image8> recordAndCheck(const std::string& dir, const std::string& scene, const std::string& camera, int frames,
                                   double fps, std::vector<int> check, const std::string& recordOptions = "",
                                   bool accumulate = false) {
    std::string options = " --width 64 --height 48 " + camera;
    char fpsText[32];
    std::snprintf(fpsText, sizeof fpsText, "%g", fps);
    CommandResult r = runCanopy("record " + scene + " --frames " + std::to_string(frames) + " --fps " + fpsText + " -o " + dir +
                                "/frames/" + options + recordOptions, 120);
    EXPECT_EQ(r.exitCode, 0) << r.err;
    std::vector<Image8> images;
    for (int k = 0; k < frames; ++k) {
        EXPECT_TRUE(fs::exists(dir + "/frames/" + frameName(k))) << frameName(k);
        images.push_back(readPng(dir + "/frames/" + frameName(k)));
    }
    EXPECT_FALSE(fs::exists(dir + "/frames/" + frameName(frames)));
    for (int k : check) {
        std::string out = dir + "/render" + std::to_string(k) + ".png";
        const std::string spp = accumulate ? " --spp " + std::to_string(k + 1) : "";
        CommandResult rr = runCanopy("render " + scene + options + spp + " --time " + timeOf(k, fps) + " -o " + out, 120);
        EXPECT_EQ(rr.exitCode, 0) << rr.err;
        expectSameImage(images[size_t(k)], readPng(out), "frame " + std::to_string(k) + " vs render --time " + timeOf(k, fps));
    }
    return images;
}

} // namespace

TEST(Record, StaticSceneFramesAccumulateOrAreTheRender) {
    std::string dir = tempDir("record-static");
    const std::string camera = "--eye 278,273,-700 --target 278,273,0 --fov 40";
    // Accumulating: frame k holds samples 0..k, as one frame of --spp k + 1 draws them.
    auto images = recordAndCheck(dir, cornell(), camera, 3, 10.0, {0, 2}, "", true);
    ASSERT_EQ(images.size(), 3u);
    EXPECT_NE(images[0].rgba, images[1].rgba) << "the second frame added no samples";
    // Without: a static scene is the same at every time.
    auto alone = recordAndCheck(dir + "/off", cornell(), camera, 3, 10.0, {0, 2}, " --accumulate off");
    ASSERT_EQ(alone.size(), 3u);
    EXPECT_EQ(alone[0].rgba, alone[1].rgba) << "a static scene is the same at every time";
    EXPECT_EQ(alone[0].rgba, images[0].rgba);
}

TEST(Record, AnimatedSceneFrameKIsTheRenderAtKOverFps) {
    std::string dir = tempDir("record-animated");
    // trs_animation: cubes move and turn over 2 s; 4 fps: t = 0, 0.25, 0.5.
    auto images = recordAndCheck(dir, fixturePath("trs_animation"), "", 3, 4.0, {0, 1, 2});
    ASSERT_EQ(images.size(), 3u);
    ImageMetrics moved = compareImages(images[0], images[2], kPixelThreshold);
    EXPECT_GT(moved.fractionOver, 0.01) << "the animation did not move between t = 0 and t = 0.5";
}

TEST(Record, VideoFramesArePipedRawToFfmpeg) {
    std::string dir = tempDir("record-pipe");
    // A stand-in for ffmpeg: its arguments to one file, the frames on stdin to its last argument.
    std::string fake = dir + "/ffmpeg";
    {
        std::ofstream f(fake);
        f << "#!/bin/sh\necho \"$@\" > \"" << dir << "/args.txt\"\nfor last; do :; done\ncat > \"$last\"\n";
    }
    chmod(fake.c_str(), 0755);
    setenv("CANOPY_FFMPEG", fake.c_str(), 1);
    CommandResult r = runCanopy("record " + cornell() + " --frames 2 --fps 24 -o " + dir + "/out.mp4 --width 32 --height 24", 120);
    unsetenv("CANOPY_FFMPEG");
    ASSERT_EQ(r.exitCode, 0) << r.err;
    std::ifstream args(dir + "/args.txt");
    std::string argLine((std::istreambuf_iterator<char>(args)), std::istreambuf_iterator<char>());
    EXPECT_NE(argLine.find("-f rawvideo -pix_fmt rgba -s 32x24 -r 24 -i -"), std::string::npos) << argLine;
    EXPECT_NE(argLine.find(dir + "/out.mp4"), std::string::npos) << argLine;
    std::ifstream raw(dir + "/out.mp4", std::ios::binary);
    std::vector<uint8_t> bytes((std::istreambuf_iterator<char>(raw)), std::istreambuf_iterator<char>());
    ASSERT_EQ(bytes.size(), size_t(2 * 32 * 24 * 4));
    // A static scene: frame 1 has accumulated two samples.
    CommandResult rr = runCanopy("render " + cornell() + " --width 32 --height 24 --spp 2 -o " + dir + "/render.png", 120);
    ASSERT_EQ(rr.exitCode, 0) << rr.err;
    Image8 frame{32, 24, std::vector<uint8_t>(bytes.begin() + 32 * 24 * 4, bytes.end())};
    expectSameImage(frame, readPng(dir + "/render.png"), "piped frame 1");
}

TEST(Record, WithoutFfmpegAVideoIsAClearError) {
    std::string dir = tempDir("record-no-ffmpeg");
    setenv("CANOPY_FFMPEG", "/nonexistent/ffmpeg", 1);
    CommandResult r = runCanopy("record " + cornell() + " --frames 2 -o " + dir + "/out.mp4 --width 16 --height 16");
    unsetenv("CANOPY_FFMPEG");
    EXPECT_EQ(r.exitCode, 1);
    EXPECT_EQ(lineCount(r.err), 1) << r.err;
    EXPECT_NE(r.err.find("ffmpeg is not installed"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(dir + "/out.mp4"));
}

TEST(Record, ProgressIsPlainLinesOffATerminal) {
    std::string dir = tempDir("record-progress");
    CommandResult r = runCanopy("record " + cornell() + " --frames 2 -o " + dir + "/f/ --width 16 --height 16", 120);
    ASSERT_EQ(r.exitCode, 0) << r.err;
    EXPECT_NE(r.err.find("record: 1/2 (50%)"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("record: 2/2 (100%)"), std::string::npos) << r.err;
    EXPECT_EQ(r.err.find('\r'), std::string::npos) << "no bar redrawn in place off a terminal";
    EXPECT_NE(r.out.find("2 frames of 16x16 at 30 fps"), std::string::npos) << r.out;
}

TEST(Record, BadOptionsAreOneLineErrors) {
    std::string dir = tempDir("record-errors");
    struct Case {
        std::string args, mention;
        int exitCode = 2; // a usage error; 1 where a file or folder is at fault
    };
    std::vector<Case> cases = {
        {cornell() + " -o " + dir + "/a/", "--frames"},
        {cornell() + " --frames 3", "-o"},
        {cornell() + " --frames 0 -o " + dir + "/a/", "--frames"},
        {cornell() + " --frames 2 --fps 0 -o " + dir + "/a/", "--fps"},
        {cornell() + " --frames 2 --fps x -o " + dir + "/a/", "--fps"},
        {cornell() + " --frames 2 -o " + dir + "/a.png", "a.png"},
        {cornell() + " --frames 2 -o /proc/no/such/dir/", "/proc/no/such/dir/", 1},
        {cornell() + " --frames 2 -o " + dir + "/a/ --time -1", "--time"},
        {cornell() + " --frames 2 -o " + dir + "/a/ --frobnicate 1", "--frobnicate"},
        {cornell() + " --frames 2 -o " + dir + "/a/ --accumulate maybe", "--accumulate"},
        {cornell() + " --frames 2 -o " + dir + "/a/ --spp 0", "--spp"},
        {"--frames 2 -o " + dir + "/a/", "SCENE"},
        {"/nonexistent/scene.gltf --frames 2 -o " + dir + "/a/", "/nonexistent/scene.gltf", 1},
    };
    for (const Case& c : cases) {
        expectOneLineError("record " + c.args, c.mention, c.exitCode);
    }
}
