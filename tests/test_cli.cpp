// The canopy command line: every error is one line naming the option or file, exit code 2 for a
// usage error and 1 for any other; render writes what it says it writes.
#include <gtest/gtest.h>
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <tuple>
#include <vector>
#include <nlohmann/json.hpp>
#include "engine/frame/tunables.h"
#include "support/cli_errors.h"
#include "support/test_support.h"

using namespace canopy;
using namespace canopy::test;
namespace fs = std::filesystem;

namespace {

// The error's reference of one sample a pixel: these tests check what bench writes, not the
// error itself (test_bench checks the converged reference, which can take thousands of samples).
const std::string kOneSampleReference = " --reference-spp 1";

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
    expectUsageError("render " + cornell(), "-o");
    expectUsageError("render " + cornell() + " -o " + out + " --width abc", "--width");
    expectUsageError("render " + cornell() + " -o " + out + " --width 0", "--width");
    expectOneLineError("render " + cornell() + " -o " + out + " --device 7", "--device");
    expectUsageError("render " + cornell() + " -o " + out + " --device quantum", "--device");
    expectUsageError("render " + cornell() + " -o " + out + " --traversal bogus", "--traversal");
    expectUsageError("render " + cornell() + " -o " + out + " --morton-bits 12", "--morton-bits");
    expectOneLineError("render " + cornell() + " -o " + out + " --camera 5", "--camera"); // the scene has one camera
    expectUsageError("render " + cornell() + " -o " + out + " --eye 1,2", "--eye");
    expectUsageError("render " + cornell() + " -o " + out + " --fov 200", "--fov");
    expectUsageError("render " + cornell() + " -o " + out + " --frobnicate 3", "--frobnicate");
    expectUsageError("render " + cornell() + " -o " + out + " --aov depth", "--aov-prefix");
    expectUsageError("render " + cornell() + " -o " + out + " --aov colour --aov-prefix p", "colour");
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
    nlohmann::json j = readJson(dir + "/c.json");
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
                                " --warmup 1 --bvh lbvh" + kOneSampleReference + " --json " + dir + "/b.json --csv " + dir + "/b.csv");
    ASSERT_EQ(r.exitCode, 0) << r.err;
    nlohmann::json j = readJson(dir + "/b.json");
    ASSERT_TRUE(j.is_array());
    ASSERT_EQ(j.size(), 1u);
    const nlohmann::json& rec = j[0];
    EXPECT_EQ(rec["config"]["frames"], 3);
    EXPECT_EQ(rec["bvh"]["leaves"], 30) << "one leaf per triangle of the Cornell box at 30-bit codes";
    std::vector<std::string> names;
    for (auto& p : rec["frame"]["passes"]) names.push_back(p["name"]);
    for (const char* pass : {"raygen", "traverse", "shade", "traverse_shadow", "resolve"}) {
        EXPECT_NE(std::find(names.begin(), names.end(), pass), names.end()) << pass;
        EXPECT_TRUE(rec["frame"]["spread"].contains(pass)) << pass;
        EXPECT_LE(rec["frame"]["spread"][pass]["min"].get<double>(), rec["frame"]["spread"][pass]["median"].get<double>());
    }
    // A static scene is built once, in the warm-up frame (DESIGN.md: no animation, no rebuild).
    for (const char* pass : {"morton.codes", "sort.scatter", "hierarchy", "bounds"})
        EXPECT_EQ(std::find(names.begin(), names.end(), pass), names.end()) << pass << " timed in a static scene";
    EXPECT_EQ(rec["frame"]["build_ms"].get<double>(), 0.0);
    EXPECT_GT(rec["frame"]["wall_ms"].get<double>(), 0.0);
    std::ifstream csv(dir + "/b.csv");
    std::string header;
    std::getline(csv, header);
    std::string columns = "scene,triangles,device,median_ms,min_ms,max_ms,p25_ms,p75_ms,build_ms,mrays_per_s";
    EXPECT_EQ(header.rfind(columns, 0), 0u) << header;
    for (auto& name : names) EXPECT_NE(header.find("," + name + "_ms"), std::string::npos) << name;
    size_t rows = 0;
    for (std::string line; std::getline(csv, line);) rows++;
    EXPECT_EQ(rows, 1u) << "one row per run";
}

TEST(Cli, BenchBuildOnlyOnAGeneratedSoup) {
    std::string dir = tempDir("cli-bench-soup");
    CommandResult r = runCanopy("bench soup:5000 --device lavapipe --validate --build-only --frames 2 --warmup 0 --json " +
                                dir + "/s.json");
    ASSERT_EQ(r.exitCode, 0) << r.err;
    nlohmann::json rec = readJson(dir + "/s.json")[0];
    EXPECT_EQ(rec["scene"]["triangles"], 5000);
    EXPECT_EQ(rec["rays"]["primary"], 0) << "--build-only traces nothing";
    EXPECT_EQ(rec["bvh"]["nodes"].get<int>() + 1, rec["bvh"]["leaves"].get<int>());
    CommandResult bad = runCanopy("bench soup:abc --device lavapipe");
    EXPECT_EQ(bad.exitCode, 1);
    EXPECT_NE(bad.err.find("soup:abc"), std::string::npos);
}

} // namespace

namespace {

std::vector<std::string> csvLines(const std::string& path) {
    std::ifstream f(path);
    std::vector<std::string> lines;
    for (std::string line; std::getline(f, line);) lines.push_back(line);
    return lines;
}

TEST(Cli, TunableErrorsNameTheOptionAndTheValue) {
    std::string out = tempDir("cli-tunable-errors") + "/x.png";
    std::string render = "render " + cornell() + " -o " + out;
    for (auto [args, option, value] : std::vector<std::tuple<std::string, std::string, std::string>>{
             {"--treelet-depth 0", "--treelet-depth", "0"},
             {"--treelet-depth 9", "--treelet-depth", "9"},
             {"--treelet-depth x", "--treelet-depth", "x"},
             {"--treelet-min -1", "--treelet-min", "-1"},
             {"--batch 0", "--batch", "0"},
             {"--batch abc", "--batch", "abc"},
             {"--ray-hash maybe", "--ray-hash", "maybe"},
             {"--zorder maybe", "--zorder", "maybe"},
             {"--traversal bogus", "--traversal", "bogus"},
             {"--driver-build slow", "--driver-build", "slow"},
             {"--ambient 2", "--ambient", "2"}}) {
        expectUsageError(render + " " + args, option);
        expectUsageError(render + " " + args, value);
        expectUsageError("bench soup:64 --device lavapipe " + args, option);
    }
    EXPECT_FALSE(fs::exists(out));
}

// Debian 12's lavapipe (Mesa 22.3) has no ray tracing: --traversal driver is one line naming the
// device, before any frame (test_driver_gpu runs the driver path on Mesa 25's lavapipe).
TEST(Cli, DriverTraversalWithoutRayTracingIsOneLine) {
    std::string out = tempDir("cli-driver-unsupported") + "/x.png";
    for (const std::string& args : std::vector<std::string>{"render " + cornell() + " --device lavapipe --traversal driver -o " + out,
                                    "bench soup:64 --device lavapipe --traversal driver --frames 1",
                                    "bench soup:64 --device lavapipe --frames 1 --sweep traversal=stack,driver",
                                    "record " + cornell() + " --device lavapipe --traversal driver --frames 1 -o " +
                                        tempDir("cli-driver-unsupported-record") + "/"}) {
        expectOneLineError(args, "--traversal driver: not supported on this device");
        expectOneLineError(args, "llvmpipe");
    }
    EXPECT_FALSE(fs::exists(out));
}

TEST(Cli, TunablesReachTheConfig) {
    std::string dir = tempDir("cli-tunables");
    const std::string tunables =
        " --traversal treelet --treelet-depth 3 --treelet-min 0 --batch 1000 --ray-hash on --zorder off";
    CommandResult r = runCanopy("render " + cornell() + " -o " + dir + "/t.png --width 16 --height 16 --validate" +
                                tunables + " --stats " + dir + "/t.json");
    ASSERT_EQ(r.exitCode, 0) << r.err;
    CommandResult b = runCanopy("bench " + cornell() + " --device lavapipe --validate --width 16 --height 16" +
                                " --frames 1 --warmup 0" + kOneSampleReference + tunables + " --json " + dir + "/b.json");
    ASSERT_EQ(b.exitCode, 0) << b.err;
    nlohmann::json render = readJson(dir + "/t.json")["config"], bench = readJson(dir + "/b.json")[0]["config"];
    for (const nlohmann::json& c : {render, bench}) {
        EXPECT_EQ(c["traversal"], "treelet");
        EXPECT_EQ(c["treelet_depth"], 3);
        EXPECT_EQ(c["treelet_min"], 0);
        EXPECT_EQ(c["batch"], 1000);
        EXPECT_EQ(c["ray_hash"], true);
        EXPECT_EQ(c["zorder"], false);
    }
    EXPECT_EQ(render["stats"], true) << "--stats compiles in the traversal counters";
    EXPECT_EQ(bench["stats"], false);

    // The defaults, written out.
    CommandResult d = runCanopy("render " + cornell() + " -o " + dir + "/d.png --width 8 --height 8 --stats " + dir +
                                "/d.json");
    ASSERT_EQ(d.exitCode, 0) << d.err;
    nlohmann::json c = readJson(dir + "/d.json")["config"];
    EXPECT_EQ(c["traversal"], "stack");
    EXPECT_EQ(c["treelet_depth"], 4);
    EXPECT_EQ(c["treelet_min"], 8);
    EXPECT_EQ(c["batch"], 0) << "0: all rays at once";
    EXPECT_EQ(c["ray_hash"], false);
    EXPECT_EQ(c["zorder"], true);
}

// Every row of the tunables table (engine/frame/tunables.h): a value other than its default,
// written as the command line writes it (tunableArguments' form), parses back to itself, and
// reaches the stats' config under the row's key; the CLI accepts every row at once.
TEST(Tunables, EveryRowRoundTripsAndReachesTheConfig) {
    Tunables want;
    std::string args;
    for (const Tunable& t : tunableTable()) {
        const double def = tunableDefault(t, want);
        double x = def;
        switch (t.kind) {
        case TunableKind::Choice: x = double((size_t(def) + 1) % t.choices.size()); break;
        case TunableKind::OnOff: x = def != 0.0 ? 0.0 : 1.0; break;
        case TunableKind::Int:
            if (!t.only.empty()) x = t.only.front() == int(def) ? t.only.back() : t.only.front();
            else x = std::min(t.max, t.min + 64.0) == def ? t.min : std::min(t.max, t.min + 64.0);
            break;
        case TunableKind::Real: x = t.min + 0.25 * (t.max - t.min); break;
        }
        ASSERT_NE(x, def) << t.name;
        t.set(want, x);
        Tunables back = want;
        t.set(back, def);
        setTunable(t, back, tunableText(t, want));
        EXPECT_EQ(t.get(back), x) << "--" << t.name << " " << tunableText(t, want);
        // --bvh sah wants --traversal stack (checkTunables): the run below keeps the LBVH, and
        // --bvh sah goes through the command line alone after it.
        if (std::string(t.name) == "bvh") {
            t.set(want, def);
            continue;
        }
        args += " --" + std::string(t.name) + " " + tunableText(t, want);
    }
    checkTunables(want);
    std::string dir = tempDir("cli-tunable-table");
    CommandResult r = runCanopy("render " + cornell() + " -o " + dir + "/t.png --width 8 --height 8" + args +
                                " --stats " + dir + "/t.json");
    ASSERT_EQ(r.exitCode, 0) << args << ": " << r.err;
    nlohmann::json config = readJson(dir + "/t.json")["config"];
    for (const Tunable& t : tunableTable()) {
        std::string key = t.name;
        std::replace(key.begin(), key.end(), '-', '_');
        EXPECT_EQ(config[key], tunableJson(t, want)) << key;
    }
    r = runCanopy("render " + cornell() + " -o " + dir + "/s.png --width 8 --height 8 --bvh sah --stats " + dir + "/s.json");
    ASSERT_EQ(r.exitCode, 0) << r.err;
    EXPECT_EQ(readJson(dir + "/s.json")["config"]["bvh"], "sah");
    r = runCanopy("render " + cornell() + " -o " + dir + "/s.png --width 8 --height 8 --bvh sah --traversal treelet");
    EXPECT_NE(r.exitCode, 0);
    EXPECT_NE(r.err.find("--bvh: sah is traced by --traversal stack or wide only"), std::string::npos) << r.err;
}

TEST(Cli, BenchSweepRunsEveryCombination) {
    std::string dir = tempDir("cli-sweep");
    CommandResult r = runCanopy("bench soup:64 --device lavapipe --validate --width 16 --height 16 --frames 1 --warmup 0" +
                                kOneSampleReference + " --sweep treelet-depth=1,2 --sweep zorder=on,off --json " + dir +
                                "/s.json --csv " + dir + "/s.csv");
    ASSERT_EQ(r.exitCode, 0) << r.err;
    nlohmann::json j = readJson(dir + "/s.json");
    ASSERT_TRUE(j.is_array());
    ASSERT_EQ(j.size(), 4u);
    const std::vector<std::pair<int, bool>> expected = {{1, true}, {1, false}, {2, true}, {2, false}};
    for (size_t i = 0; i < 4; ++i) {
        EXPECT_EQ(j[i]["config"]["treelet_depth"], expected[i].first) << i;
        EXPECT_EQ(j[i]["config"]["zorder"], expected[i].second) << i;
        EXPECT_EQ(j[i]["config"]["sweep"]["treelet-depth"], std::to_string(expected[i].first)) << i;
        EXPECT_EQ(j[i]["rays"]["primary"], 16 * 16);
    }
    std::vector<std::string> csv = csvLines(dir + "/s.csv");
    ASSERT_EQ(csv.size(), 5u) << "a header and one row per combination";
    EXPECT_EQ(csv[0].rfind("treelet-depth,zorder,scene,triangles,device,median_ms", 0), 0u) << csv[0];
    EXPECT_EQ(csv[1].rfind("1,on,soup:64,64,", 0), 0u) << csv[1];
    EXPECT_EQ(csv[2].rfind("1,off,", 0), 0u) << csv[2];
    EXPECT_EQ(csv[3].rfind("2,on,", 0), 0u) << csv[3];
    EXPECT_EQ(csv[4].rfind("2,off,", 0), 0u) << csv[4];
    EXPECT_EQ(lineCount(r.out), 6) << "a title, a header and one line per combination:\n" << r.out;
}

TEST(Cli, BenchSweepRebuildsTheTreeAndTheTargets) {
    std::string dir = tempDir("cli-sweep-rebuild");
    CommandResult r = runCanopy("bench " + cornell() + " --device lavapipe --validate --frames 1 --warmup 0" +
                                kOneSampleReference + " --bvh lbvh --sweep morton-bits=30,63 --sweep width=8,16 --height 8 --json " + dir + "/s.json");
    ASSERT_EQ(r.exitCode, 0) << r.err;
    nlohmann::json j = readJson(dir + "/s.json");
    ASSERT_EQ(j.size(), 4u);
    for (size_t i = 0; i < 4; ++i) {
        int bits = i < 2 ? 30 : 63, width = i % 2 ? 16 : 8;
        EXPECT_EQ(j[i]["config"]["morton_bits"], bits) << i;
        EXPECT_EQ(j[i]["config"]["leaf_bits"], bits) << i;
        EXPECT_EQ(j[i]["frame"]["width"], width) << i;
        EXPECT_EQ(j[i]["rays"]["primary"], width * 8) << i;
        EXPECT_EQ(j[i]["bvh"]["leaves"], 30) << i;
    }
    CommandResult b = runCanopy("bench soup:500 --device lavapipe --validate --build-only --frames 1 --warmup 0" +
                                std::string(" --sweep max-leaf-size=1,8 --sweep leaf-bits=6 --json ") + dir + "/b.json");
    ASSERT_EQ(b.exitCode, 0) << b.err;
    nlohmann::json jb = readJson(dir + "/b.json");
    ASSERT_EQ(jb.size(), 2u);
    EXPECT_EQ(jb[0]["config"]["max_leaf_size"], 1);
    EXPECT_EQ(jb[1]["config"]["max_leaf_size"], 8);
    EXPECT_EQ(jb[0]["bvh"]["leaves"], 500) << "leaves of one triangle";
    EXPECT_LT(jb[1]["bvh"]["leaves"].get<int>(), 500) << "6 leaf bits group triangles into leaves of up to 8";
    for (auto& rec : jb) {
        EXPECT_EQ(rec["config"]["build_only"], true);
        EXPECT_EQ(rec["rays"]["primary"], 0);
    }
}

TEST(Cli, BenchSweepErrorsNameTheSweep) {
    std::string dir = tempDir("cli-sweep-errors");
    std::string bench = "bench soup:64 --device lavapipe --width 8 --height 8 --frames 1 --warmup 0 --json " + dir +
                        "/never.json ";
    expectUsageError(bench + "--sweep bogus=1", "--sweep");
    expectUsageError(bench + "--sweep bogus=1", "bogus");
    expectUsageError(bench + "--sweep treelet-depth=", "--sweep");
    expectUsageError(bench + "--sweep treelet-depth=", "treelet-depth=");
    expectUsageError(bench + "--sweep treelet-depth=1,,2", "treelet-depth=1,,2");
    expectUsageError(bench + "--sweep treelet-depth", "--sweep");
    expectUsageError(bench + "--sweep zorder=on --sweep treelet-depth=2,9", "treelet-depth=9");
    expectUsageError(bench + "--sweep zorder=on --sweep treelet-depth=2,9", "--treelet-depth");
    expectUsageError(bench + "--sweep batch=abc", "batch=abc");
    expectUsageError(bench + "--sweep width=8 --sweep width=16", "width");
    expectUsageError(bench + "--sweep eye=1,2,3", "eye");
    expectUsageError(bench + "--sweep frames=1,2", "frames");
    expectUsageError(bench + "--sweep", "--sweep");
    EXPECT_FALSE(fs::exists(dir + "/never.json")) << "errors come before any run";
}

} // namespace
