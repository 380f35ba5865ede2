// The canopy command line: every error is one line naming the option or file, exit code 1;
// render writes what it says it writes.
#include <gtest/gtest.h>
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include "support/test_support.h"

using namespace canopy::test;
namespace fs = std::filesystem;

namespace {

int lineCount(const std::string& s) {
    int n = 0;
    for (char c : s) n += c == '\n';
    return n + (!s.empty() && s.back() != '\n');
}

void expectOneLineError(const std::string& args, const std::string& mustMention) {
    CommandResult r = runCanopy(args);
    EXPECT_EQ(r.exitCode, 1) << args << "\n" << r.err;
    EXPECT_EQ(lineCount(r.err), 1) << args << "\n" << r.err;
    EXPECT_NE(r.err.find(mustMention), std::string::npos) << args << ": '" << r.err << "' should name " << mustMention;
}

std::string cornell() { return sourcePath("assets/cornell_box.gltf"); }

TEST(Cli, UsageAndUnknownCommand) {
    CommandResult none = runCanopy("");
    EXPECT_EQ(none.exitCode, 2);
    EXPECT_NE(none.err.find("usage"), std::string::npos);
    CommandResult bad = runCanopy("paint x");
    EXPECT_EQ(bad.exitCode, 2);
    EXPECT_NE(bad.err.find("paint"), std::string::npos);
}

TEST(Cli, RenderOptionErrorsNameTheOption) {
    std::string out = tempDir("cli-errors") + "/x.png";
    expectOneLineError("render " + cornell(), "-o");
    expectOneLineError("render " + cornell() + " -o " + out + " --width abc", "--width");
    expectOneLineError("render " + cornell() + " -o " + out + " --width 0", "--width");
    expectOneLineError("render " + cornell() + " -o " + out + " --device 7", "--device");
    expectOneLineError("render " + cornell() + " -o " + out + " --device quantum", "--device");
    expectOneLineError("render " + cornell() + " -o " + out + " --traversal bogus", "--traversal");
    expectOneLineError("render " + cornell() + " -o " + out + " --morton-bits 12", "--morton-bits");
    expectOneLineError("render " + cornell() + " -o " + out + " --camera 5", "--camera");
    expectOneLineError("render " + cornell() + " -o " + out + " --eye 1,2", "--eye");
    expectOneLineError("render " + cornell() + " -o " + out + " --fov 200", "--fov");
    expectOneLineError("render " + cornell() + " -o " + out + " --frobnicate 3", "--frobnicate");
    expectOneLineError("render " + cornell() + " -o " + out + " --aov depth", "--aov-prefix");
    expectOneLineError("render " + cornell() + " -o " + out + " --aov colour --aov-prefix p", "colour");
    expectOneLineError("render /nonexistent/scene.gltf -o " + out, "/nonexistent/scene.gltf");
    expectOneLineError("render " + cornell() + " -o /nonexistent-dir/x.png", "/nonexistent-dir/x.png");
    EXPECT_FALSE(fs::exists(out));
}

TEST(Cli, RenderWritesImageAovsAndStats) {
    std::string dir = tempDir("cli-render");
    CommandResult r = runCanopy("render " + cornell() + " -o " + dir + "/c.png --width 64 --height 48 --validate" +
                                " --aov depth,normal,prim --aov-prefix " + dir + "/c --stats " + dir + "/c.json");
    ASSERT_EQ(r.exitCode, 0) << r.err;
    for (const char* f : {"c.png", "c.depth.pfm", "c.normal.pfm", "c.prim.bin", "c.json"})
        EXPECT_TRUE(fs::exists(dir + "/" + f)) << f;
    EXPECT_EQ(fs::file_size(dir + "/c.prim.bin"), 64u * 48u * 4u);
    std::ifstream f(dir + "/c.json");
    nlohmann::json j = nlohmann::json::parse(f);
    // Every key of DESIGN.md's stats schema is present.
    const std::map<std::string, std::vector<std::string>> schema = {
        {"device", {"name", "driver", "subgroup_size"}},
        {"scene", {"path", "triangles", "meshes", "materials", "textures", "lights", "animated", "features"}},
        {"frame", {"width", "height", "gpu_ms", "passes"}},
        {"rays", {"primary", "shadow", "reflection", "refraction", "total", "mrays_per_s"}},
        {"bvh", {"nodes", "leaves", "max_leaf_size", "depth", "sah_cost", "treelets"}},
        {"traversal", {"warp_occupancy", "nodes_per_ray", "leaves_per_ray", "queue_rounds"}}};
    for (auto& [group, keys] : schema)
        for (auto& k : keys) EXPECT_TRUE(j[group].contains(k)) << group << "." << k;
    EXPECT_TRUE(j.contains("config"));
    EXPECT_EQ(j["frame"]["width"], 64);
    EXPECT_EQ(j["frame"]["height"], 48);
    EXPECT_EQ(j["rays"]["primary"], 64 * 48);
    EXPECT_EQ(j["scene"]["triangles"], 30);
    EXPECT_EQ(j["rays"]["total"].get<int>(), j["rays"]["primary"].get<int>() + j["rays"]["shadow"].get<int>());
    EXPECT_EQ(j["device"]["subgroup_size"], 8) << "lavapipe's subgroup size, read from the device";
    EXPECT_GT(j["frame"]["passes"].size(), 0u);
    EXPECT_EQ(j["bvh"]["leaves"].get<int>(), j["bvh"]["nodes"].get<int>() + 1);
}

} // namespace

namespace {

TEST(Cli, BenchWritesJsonAndCsvWithMediansAndSpread) {
    std::string dir = tempDir("cli-bench");
    CommandResult r = runCanopy("bench " + cornell() + " --device lavapipe --validate --width 32 --height 32 --frames 3" +
                                " --warmup 1 --json " + dir + "/b.json --csv " + dir + "/b.csv");
    ASSERT_EQ(r.exitCode, 0) << r.err;
    std::ifstream f(dir + "/b.json");
    nlohmann::json j = nlohmann::json::parse(f);
    ASSERT_TRUE(j.is_array());
    ASSERT_EQ(j.size(), 1u);
    const nlohmann::json& rec = j[0];
    EXPECT_EQ(rec["config"]["frames"], 3);
    EXPECT_EQ(rec["bvh"]["leaves"], 30) << "one leaf per triangle of the Cornell box at 30-bit codes";
    std::vector<std::string> names;
    for (auto& p : rec["frame"]["passes"]) names.push_back(p["name"]);
    for (const char* pass : {"morton.codes", "sort.scatter", "leaves", "hierarchy", "bounds", "traverse", "resolve"}) {
        EXPECT_NE(std::find(names.begin(), names.end(), pass), names.end()) << pass;
        EXPECT_TRUE(rec["frame"]["spread"].contains(pass)) << pass;
        EXPECT_LE(rec["frame"]["spread"][pass]["min"].get<double>(), rec["frame"]["spread"][pass]["median"].get<double>());
    }
    EXPECT_GT(rec["frame"]["build_ms"].get<double>(), 0.0);
    std::ifstream csv(dir + "/b.csv");
    std::string header;
    std::getline(csv, header);
    EXPECT_EQ(header, "scene,triangles,device,pass,median_ms,min_ms,max_ms,p25_ms,p75_ms");
    size_t rows = 0;
    for (std::string line; std::getline(csv, line);) rows++;
    EXPECT_EQ(rows, names.size());
}

TEST(Cli, BenchBuildOnlyOnAGeneratedSoup) {
    std::string dir = tempDir("cli-bench-soup");
    CommandResult r = runCanopy("bench soup:5000 --device lavapipe --validate --build-only --frames 2 --warmup 0 --json " +
                                dir + "/s.json");
    ASSERT_EQ(r.exitCode, 0) << r.err;
    std::ifstream f(dir + "/s.json");
    nlohmann::json rec = nlohmann::json::parse(f)[0];
    EXPECT_EQ(rec["scene"]["triangles"], 5000);
    EXPECT_EQ(rec["rays"]["primary"], 0) << "--build-only traces nothing";
    EXPECT_EQ(rec["bvh"]["nodes"].get<int>() + 1, rec["bvh"]["leaves"].get<int>());
    CommandResult bad = runCanopy("bench soup:abc --device lavapipe");
    EXPECT_EQ(bad.exitCode, 1);
    EXPECT_NE(bad.err.find("soup:abc"), std::string::npos);
}

} // namespace
