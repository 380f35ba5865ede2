// What the commands write: the image format by the extension of -o (an extension Canopy cannot
// write is a usage error before the scene is read), every output path checked before the render,
// `canopy compare` on Canopy's own linear files (the depth AOV's +inf misses, 3-channel normals,
// RGBE), the layout of prim.bin, bench's --json (one document) against --jsonl (JSON lines), and
// the stats' host times of the CPU SAH build and of the treelet cut, each in a field of its own.
#include <gtest/gtest.h>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <vector>
#include <nlohmann/json.hpp>
#include "engine/image/image.h"
#include "support/cli_errors.h"
#include "support/test_support.h"

using namespace canopy;
using namespace canopy::test;
namespace fs = std::filesystem;

namespace {

std::string head(const std::string& path, size_t n) {
    std::ifstream f(path, std::ios::binary);
    std::string s(n, '\0');
    f.read(s.data(), std::streamsize(n));
    return s.substr(0, size_t(f.gcount()));
}

// The one-line error of an output path or format, found before anything is rendered.
void expectError(const std::string& args, int exitCode, const std::string& mention) {
    EXPECT_EQ(expectOneLineError(args, mention, exitCode).out, "") << args << ": nothing rendered";
}

TEST(CliOutputs, TheExtensionPicksTheFormat) {
    const std::string dir = tempDir("cli-outputs-format");
    const std::string render = "render " + cornell() + " --width 16 --height 12 -o " + dir;
    for (auto [name, magic] : std::vector<std::pair<std::string, std::string>>{
             {"/a.png", "\x89PNG\r\n\x1a\n"}, {"/a.hdr", "#?RADIANCE"}, {"/a.pfm", "PF\n"}, {"/b.PNG", "\x89PNG"}}) {
        CommandResult r = runCanopy(render + name);
        ASSERT_EQ(r.exitCode, 0) << name << ": " << r.err;
        EXPECT_EQ(head(dir + name, magic.size()), magic) << name;
    }
    // Formats Canopy cannot write: one line, exit 2, nothing written, before the scene is read
    // (the scene does not exist and the error is still about -o).
    for (const std::string name : {"/x.jpg", "/x.exr", "/x", "/x.tiff"}) {
        expectError("render /nonexistent/scene.gltf -o " + dir + name, 2, "-o " + dir + name);
        EXPECT_FALSE(fs::exists(dir + name)) << name;
    }
    expectError("render " + cornell() + " -o " + dir + "/x.jpg", 2, "cannot write .jpg");
    expectError("render " + cornell() + " -o " + dir + "/x.exr", 2, "OpenEXR");
}

TEST(CliOutputs, OutputPathsAreCheckedBeforeTheRender) {
    const std::string dir = tempDir("cli-outputs-paths");
    fs::create_directories(dir + "/folder.png");
    // The scene does not exist: an error naming the output shows that the output came first.
    expectError("render /nonexistent/scene.gltf -o /nonexistent-dir/x.png", 1, "-o /nonexistent-dir/x.png: no folder");
    expectError("render " + cornell() + " -o " + dir + "/folder.png", 1, "is a folder");
    expectError("render /nonexistent/scene.gltf -o " + dir + "/x.png --stats /nonexistent-dir/s.json", 1, "--stats");
    expectError("render /nonexistent/scene.gltf -o " + dir + "/x.png --aov depth --aov-prefix /nonexistent-dir/p", 1,
                "/nonexistent-dir/p.depth.pfm");
    for (const char* option : {"--json", "--jsonl", "--csv"})
        expectError("bench /nonexistent/scene.gltf --frames 1 " + std::string(option) + " /nonexistent-dir/b", 1, option);
    expectError("compare " + dir + "/a.png " + dir + "/b.png --diff /nonexistent-dir/d.png", 1, "--diff");
    expectError("compare " + dir + "/a.png " + dir + "/b.png --diff " + dir + "/d.jpg", 2, "--diff");
    EXPECT_FALSE(fs::exists(dir + "/x.png"));
}

nlohmann::json compareJson(const std::string& a, const std::string& b) {
    CommandResult r = runCanopy("compare " + a + " " + b + " --json");
    EXPECT_EQ(r.exitCode, 0) << r.err;
    return r.exitCode == 0 ? nlohmann::json::parse(r.out) : nlohmann::json();
}

// Canopy's depth AOV holds +inf where the eye ray misses: +inf equals +inf, and a miss against
// a hit is an error of 1 (not NaN, which would count as no error at all).
TEST(CliOutputs, CompareReadsDepthPfmsWithInfiniteMisses) {
    const std::string dir = tempDir("cli-outputs-depth");
    const float inf = std::numeric_limits<float>::infinity();
    writePfm(dir + "/a.pfm", 2, 2, 1, {1.0f, inf, 2.0f, inf});
    writePfm(dir + "/same.pfm", 2, 2, 1, {1.0f, inf, 2.0f, inf});
    writePfm(dir + "/hit.pfm", 2, 2, 1, {1.0f, 5.0f, 2.0f, inf});
    nlohmann::json same = compareJson(dir + "/a.pfm", dir + "/same.pfm");
    EXPECT_EQ(same["rmse"].get<double>(), 0.0);
    EXPECT_EQ(same["max_diff"].get<double>(), 0.0);
    EXPECT_EQ(same["linear"], true);
    nlohmann::json hit = compareJson(dir + "/a.pfm", dir + "/hit.pfm");
    EXPECT_EQ(hit["max_diff"].get<double>(), 1.0) << "a miss against a hit";
    EXPECT_DOUBLE_EQ(hit["fraction_over"].get<double>(), 0.25);
    EXPECT_NEAR(hit["rmse"].get<double>(), 0.5, 1e-9);
}

// A real render's AOVs: its depth PFM (a soup seen from outside: misses and hits) and its
// 3-channel signed normal PFM compare with themselves as identical, and with the normals
// reversed as the relative error 2p / (p + 0.01) at every hit (p its largest component); prim.bin is W x H uint32, row 0 at
// the top, 0xFFFFFFFF exactly where the depth is +inf; the HDR image compares with itself.
TEST(CliOutputs, CompareReadsCanopysOwnAovsAndPrimBinIsItsLayout) {
    const std::string dir = tempDir("cli-outputs-aovs");
    const uint32_t w = 24, h = 16;
    const std::string render = "render soup:200 --width " + std::to_string(w) + " --height " + std::to_string(h) +
                               " --aov depth,normal,prim";
    for (const char* name : {"a", "b"}) {
        CommandResult r = runCanopy(render + " -o " + dir + "/" + name + ".hdr --aov-prefix " + dir + "/" + name);
        ASSERT_EQ(r.exitCode, 0) << r.err;
    }
    for (const char* file : {".depth.pfm", ".normal.pfm", ".hdr"}) {
        nlohmann::json j = compareJson(dir + "/a" + file, dir + "/b" + file);
        EXPECT_EQ(j["identical"], true) << file;
        EXPECT_EQ(j["rmse"].get<double>(), 0.0) << file;
    }
    ImageF depth = readPfm(dir + "/a.depth.pfm");
    ImageF normal = readPfm(dir + "/a.normal.pfm");
    ASSERT_EQ(depth.channels, 1u);
    ASSERT_EQ(normal.channels, 3u);
    std::ifstream prim(dir + "/a.prim.bin", std::ios::binary);
    std::vector<uint32_t> ids(size_t(w) * h);
    prim.read(reinterpret_cast<char*>(ids.data()), std::streamsize(ids.size() * 4));
    ASSERT_EQ(size_t(prim.gcount()), ids.size() * 4);
    size_t misses = 0;
    for (size_t i = 0; i < ids.size(); ++i) {
        EXPECT_EQ(ids[i] == 0xFFFFFFFFu, std::isinf(depth.data[i])) << "pixel " << i;
        EXPECT_TRUE(ids[i] == 0xFFFFFFFFu || ids[i] < 200u) << ids[i];
        misses += ids[i] == 0xFFFFFFFFu;
    }
    ASSERT_GT(misses, 0u) << "the soup should leave some sky";
    ASSERT_LT(misses, ids.size()) << "and cover some pixels";
    std::vector<float> flipped = normal.data;
    for (float& v : flipped) v = -v;
    writePfm(dir + "/flipped.normal.pfm", w, h, 3, flipped);
    nlohmann::json j = compareJson(dir + "/a.normal.pfm", dir + "/flipped.normal.pfm");
    // Per pixel: largest channel difference 2p over the largest magnitude p plus the 0.01 floor.
    double worst = 0.0;
    for (size_t i = 0; i < ids.size(); ++i) {
        double p = std::max({std::abs(normal.data[3 * i]), std::abs(normal.data[3 * i + 1]), std::abs(normal.data[3 * i + 2])});
        worst = std::max(worst, 2.0 * p / (p + 0.01));
    }
    EXPECT_GT(worst, 1.9);
    EXPECT_NEAR(j["max_diff"].get<double>(), worst, 1e-5);
    EXPECT_NEAR(j["fraction_over"].get<double>(), double(ids.size() - misses) / double(ids.size()), 1e-12)
        << "every hit differs, every miss (normal 0,0,0) does not";
}

TEST(CliOutputs, BenchJsonIsOneDocumentAndJsonlOneRecordPerLine) {
    const std::string dir = tempDir("cli-outputs-bench");
    CommandResult r = runCanopy("bench soup:64 --device lavapipe --width 8 --height 8 --frames 1 --warmup 0 --error off"
                                " --sweep zorder=on,off --json " + dir + "/b.json --jsonl " + dir + "/b.jsonl");
    ASSERT_EQ(r.exitCode, 0) << r.err;
    nlohmann::json array = readJson(dir + "/b.json");
    ASSERT_TRUE(array.is_array());
    ASSERT_EQ(array.size(), 2u);
    std::ifstream jsonl(dir + "/b.jsonl");
    std::vector<nlohmann::json> lines;
    for (std::string line; std::getline(jsonl, line);) lines.push_back(nlohmann::json::parse(line));
    ASSERT_EQ(lines.size(), 2u) << "one record per line";
    for (size_t i = 0; i < 2; ++i) {
        EXPECT_TRUE(lines[i].is_object());
        EXPECT_EQ(lines[i], array[i]) << i;
    }
    EXPECT_EQ(lines[0]["config"]["sweep"]["zorder"], "on");
    EXPECT_EQ(lines[1]["config"]["sweep"]["zorder"], "off");
}

// The host's work before a frame, timed apart: the CPU SAH build (--bvh sah, for the stack and the
// wide traversals; also the default tree of a static scene) as frame.sah_cpu_ms, the treelet cut
// as frame.treelets_cpu_ms; neither for the GPU's LBVH traced by the stack.
TEST(CliOutputs, StatsTimeTheSahBuildApartFromTheTreeletCut) {
    const std::string dir = tempDir("cli-outputs-host-times");
    const std::string render = "render " + cornell() + " --width 8 --height 8 -o " + dir + "/x.png --stats " + dir + "/s.json";
    struct Case {
        const char* args;
        std::vector<std::string> timed, absent;
    };
    // The default (--bvh auto) is the SAH tree of a static scene for the stack traversal: no run
    // of --bvh sah alone besides it.
    for (const Case& c : {Case{"", {"sah_cpu_ms"}, {"treelets_cpu_ms"}},
                          Case{" --bvh sah --traversal wide", {"sah_cpu_ms"}, {"treelets_cpu_ms"}},
                          Case{" --traversal treelet", {"treelets_cpu_ms"}, {"sah_cpu_ms"}},
                          Case{" --bvh lbvh", {}, {"sah_cpu_ms", "treelets_cpu_ms"}}}) {
        SCOPED_TRACE(c.args);
        CommandResult r = runCanopy(render + c.args);
        ASSERT_EQ(r.exitCode, 0) << r.err;
        const nlohmann::json frame = readJson(dir + "/s.json")["frame"];
        for (const std::string& key : c.timed) {
            ASSERT_TRUE(frame.contains(key)) << key << " missing: " << frame.dump();
            EXPECT_GT(frame[key].get<double>(), 0.0) << key;
        }
        for (const std::string& key : c.absent) EXPECT_FALSE(frame.contains(key)) << key << ": " << frame.dump();
    }
}

} // namespace
