// canopy bench's records and rows: every field of DESIGN.md's stats schema filled, and the error
// against the most exact render of the same view (tools/canopy/bench_error.h): converged over
// samples by default and falling as --spp rises; with the reference's samples fixed
// (--reference-spp 1: the tests of one setting at a time), zero for the reference configuration
// itself, falling with --depth on a scene with a mirror and glass, at the image's own animation
// time; skipped with --error off.
#include <gtest/gtest.h>
#include <algorithm>
#include <cfloat>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>
#include <nlohmann/json.hpp>
#include "support/cli_errors.h"
#include "support/test_support.h"

using namespace canopy::test;

namespace {

const std::string kLavapipe = " --device lavapipe --validate --width 32 --height 32 --frames 2 --warmup 1";
// A reference of one sample, as the runs take: the error is that of --depth and --min-weight alone.
const std::string kOneSampleReference = " --reference-spp 1";
const double kPsnrCapDb = 150.0; // tools/canopy/bench_error.h: PSNR of identical images
const char* kSmallestMinWeight = "1.17549435e-38"; // FLT_MIN: the reference's --min-weight

std::vector<std::string> splitCsv(const std::string& line) { // the fields of one row (quotes as writeCsv makes them)
    std::vector<std::string> fields(1);
    bool quoted = false;
    for (size_t i = 0; i < line.size(); ++i) {
        char c = line[i];
        if (c == '"') {
            if (quoted && i + 1 < line.size() && line[i + 1] == '"') fields.back() += '"', ++i;
            else quoted = !quoted;
        } else if (c == ',' && !quoted) {
            fields.emplace_back();
        } else {
            fields.back() += c;
        }
    }
    return fields;
}

/// The CSV as one map per row, column name -> field.
std::vector<std::map<std::string, std::string>> readCsv(const std::string& path) {
    std::ifstream f(path);
    std::string line;
    std::getline(f, line);
    std::vector<std::string> header = splitCsv(line);
    std::vector<std::map<std::string, std::string>> rows;
    while (std::getline(f, line)) {
        std::vector<std::string> fields = splitCsv(line);
        EXPECT_EQ(fields.size(), header.size()) << line;
        rows.emplace_back();
        for (size_t i = 0; i < header.size() && i < fields.size(); ++i) rows.back()[header[i]] = fields[i];
    }
    return rows;
}

std::string glassBox() { return sourcePath("assets/cornell_box_glass.gltf"); }

TEST(Bench, EveryFieldOfTheStatsSchemaIsFilled) {
    std::string dir = tempDir("bench-schema");
    CommandResult r = runCanopy("bench " + sourcePath("assets/cornell_box.gltf") + kLavapipe +
                                kOneSampleReference + " --sweep traversal=stack,treelet --json " + dir + "/b.json --csv " + dir + "/b.csv");
    ASSERT_EQ(r.exitCode, 0) << r.err;
    nlohmann::json records = readJson(dir + "/b.json");
    ASSERT_EQ(records.size(), 2u);
    const std::map<std::string, std::vector<std::string>> schema = {
        {"device", {"name", "driver", "subgroup_size"}},
        {"scene", {"path", "triangles", "meshes", "materials", "textures", "lights", "animated", "features"}},
        {"frame", {"width", "height", "gpu_ms", "gpu_span_ms", "record_ms", "passes", "spread", "gpu_ms_spread", "build_ms", "wall_ms", "host_ms", "shade_iterations",
                   "nan_pixels", "recentres"}},
        {"rays", {"primary", "shadow", "reflection", "refraction", "total", "mrays_per_s"}},
        {"bvh", {"nodes", "leaves", "max_leaf_size", "depth", "sah_cost", "treelets"}},
        {"traversal", {"warp_occupancy", "nodes_per_ray", "leaves_per_ray", "treelets_per_ray", "queue_rounds"}},
        {"error", {"reference", "psnr", "rmse", "flip"}}};
    // The stack traversal cuts no treelets and builds no queues: those fields alone stay null.
    const std::map<std::string, std::vector<std::string>> treeletOnly = {
        {"bvh", {"treelets"}}, {"traversal", {"treelets_per_ray", "queue_rounds"}}};
    for (const nlohmann::json& rec : records) {
        bool stack = rec["config"]["traversal"] == "stack";
        for (auto& [group, keys] : schema)
            for (const std::string& k : keys) {
                ASSERT_TRUE(rec.contains(group) && rec[group].contains(k)) << group << "." << k;
                bool notApplicable = stack && treeletOnly.count(group) &&
                                     std::count(treeletOnly.at(group).begin(), treeletOnly.at(group).end(), k);
                if (notApplicable)
                    EXPECT_TRUE(rec[group][k].is_null()) << group << "." << k;
                else
                    EXPECT_FALSE(rec[group][k].is_null()) << rec["config"]["traversal"] << ": " << group << "." << k;
            }
        EXPECT_TRUE(rec.contains("config"));
        EXPECT_GT(rec["frame"]["gpu_ms"].get<double>(), 0.0);
        EXPECT_GT(rec["traversal"]["warp_occupancy"].get<double>(), 0.0);
        EXPECT_LE(rec["traversal"]["warp_occupancy"].get<double>(), 1.0);
        EXPECT_GT(rec["traversal"]["nodes_per_ray"].get<double>(), 0.0);
        for (auto& p : rec["frame"]["passes"]) {
            EXPECT_GE(p["ms"].get<double>(), 0.0) << p["name"];
            EXPECT_GE(p["dispatches"].get<int>(), 1) << p["name"];
        }
        EXPECT_EQ(rec["rays"]["total"].get<int>(), rec["rays"]["primary"].get<int>() + rec["rays"]["shadow"].get<int>())
            << "no mirror or glass in the Cornell box";
        // The Cornell box has no mirror and no glass: depth and min-weight change nothing.
        EXPECT_EQ(rec["error"]["rmse"].get<double>(), 0.0);
        EXPECT_EQ(rec["error"]["flip"].get<double>(), 0.0);
        EXPECT_EQ(rec["error"]["psnr"].get<double>(), kPsnrCapDb);
        const nlohmann::json& ref = rec["error"]["reference"];
        EXPECT_EQ(ref["traversal"], "stack");
        EXPECT_EQ(ref["depth"], 8);
        EXPECT_EQ(ref["min_weight"].get<double>(), double(FLT_MIN));
        EXPECT_EQ(ref["width"], 32);
        EXPECT_EQ(ref["camera"], rec["config"]["camera"]);
    }
    EXPECT_EQ(records[0]["error"]["reference"], records[1]["error"]["reference"]) << "one reference for both runs";

    auto rows = readCsv(dir + "/b.csv");
    ASSERT_EQ(rows.size(), 2u);
    for (size_t i = 0; i < rows.size(); ++i) {
        const nlohmann::json& rec = records[i];
        for (const char* column : {"traversal", "scene", "triangles", "device", "median_ms", "min_ms", "max_ms", "p25_ms",
                                   "p75_ms", "build_ms", "mrays_per_s", "wall_ms", "host_ms", "rays_total", "warp_occupancy", "psnr",
                                   "rmse", "flip"}) {
            ASSERT_TRUE(rows[i].count(column)) << column;
            EXPECT_FALSE(rows[i][column].empty()) << "row " << i << ": " << column;
        }
        for (auto& p : rec["frame"]["passes"]) EXPECT_FALSE(rows[i][p["name"].get<std::string>() + "_ms"].empty());
        EXPECT_EQ(std::stod(rows[i]["flip"]), 0.0);
        EXPECT_EQ(std::stod(rows[i]["psnr"]), kPsnrCapDb);
        EXPECT_NEAR(std::stod(rows[i]["warp_occupancy"]), rec["traversal"]["warp_occupancy"].get<double>(), 1e-6);
        EXPECT_EQ(std::stoll(rows[i]["rays_total"]), rec["rays"]["total"].get<long long>());
    }
}

TEST(Bench, TheReferenceConfigurationHasNoErrorAgainstItself) {
    std::string dir = tempDir("bench-reference");
    CommandResult r = runCanopy("bench " + glassBox() + kLavapipe + kOneSampleReference + " --traversal stack --depth 8 --min-weight " +
                                kSmallestMinWeight + " --json " + dir + "/b.json --csv " + dir + "/b.csv");
    ASSERT_EQ(r.exitCode, 0) << r.err;
    nlohmann::json rec = readJson(dir + "/b.json")[0];
    EXPECT_GT(rec["rays"]["reflection"].get<int>(), 0) << "the scene's mirror and glass are traced";
    EXPECT_EQ(rec["error"]["rmse"].get<double>(), 0.0);
    EXPECT_EQ(rec["error"]["flip"].get<double>(), 0.0);
    EXPECT_EQ(rec["error"]["psnr"].get<double>(), kPsnrCapDb) << "identical images: the documented cap";
    // The reference is this run's own configuration.
    const nlohmann::json& ref = rec["error"]["reference"];
    for (const char* k : {"traversal", "depth", "min_weight", "width", "height", "camera", "ambient", "device"})
        EXPECT_EQ(ref[k], rec["config"][k]) << k;
    auto rows = readCsv(dir + "/b.csv");
    ASSERT_EQ(rows.size(), 1u);
    EXPECT_EQ(std::stod(rows[0]["rmse"]), 0.0);
    EXPECT_EQ(std::stod(rows[0]["flip"]), 0.0);
    EXPECT_EQ(std::stod(rows[0]["psnr"]), kPsnrCapDb);
}

TEST(Bench, ErrorFallsAsDepthRisesOnAMirrorScene) {
    std::string dir = tempDir("bench-depth");
    CommandResult r = runCanopy("bench " + glassBox() + kLavapipe + kOneSampleReference + " --sweep depth=0,1,2,4 --json " + dir +
                                "/b.json --csv " + dir + "/b.csv");
    ASSERT_EQ(r.exitCode, 0) << r.err;
    nlohmann::json records = readJson(dir + "/b.json");
    ASSERT_EQ(records.size(), 4u);
    std::vector<double> rmse, flip, psnr;
    for (const nlohmann::json& rec : records) {
        rmse.push_back(rec["error"]["rmse"]);
        flip.push_back(rec["error"]["flip"]);
        psnr.push_back(rec["error"]["psnr"]);
        EXPECT_EQ(rec["error"]["reference"], records[0]["error"]["reference"]) << "one reference, rendered once";
    }
    for (size_t i = 1; i < records.size(); ++i) {
        EXPECT_LE(rmse[i], rmse[i - 1]) << "depth " << records[i]["config"]["depth"];
        EXPECT_LE(flip[i], flip[i - 1]) << "depth " << records[i]["config"]["depth"];
        EXPECT_GE(psnr[i], psnr[i - 1]) << "depth " << records[i]["config"]["depth"];
    }
    EXPECT_LT(rmse[3], rmse[0]);
    EXPECT_LT(flip[3], flip[0]);
    EXPECT_GT(rmse[0], 0.01) << "depth 0 drops the mirror's and the glass's rays";
    EXPECT_GT(flip[0], 0.01);
    auto rows = readCsv(dir + "/b.csv");
    ASSERT_EQ(rows.size(), 4u);
    for (size_t i = 0; i < 4; ++i) {
        EXPECT_NEAR(std::stod(rows[i]["rmse"]), rmse[i], 1e-6 * std::max(rmse[i], 1.0));
        EXPECT_NEAR(std::stod(rows[i]["flip"]), flip[i], 1e-6);
    }
}

TEST(Bench, TheDefaultReferenceIsConvergedAndErrorFallsWithSamples) {
    // The box's edges alias at one sample: the converged reference keeps doubling its samples
    // until a doubling changes FLIP by under the bound (0.001 by default; 0.02 here, which this
    // 16x16 box reaches at about 256 samples on lavapipe), and the runs' error falls as --spp rises.
    // 16x16 rather than kLavapipe's 32x32: the two ladders of this test are most of its time.
    std::string dir = tempDir("bench-converged");
    const std::string box = sourcePath("assets/cornell_box.gltf");
    const std::string small = " --device lavapipe --validate --width 16 --height 16 --frames 2 --warmup 1";
    CommandResult r = runCanopy("bench " + box + small + " --reference-flip 0.02 --sweep spp=1,4,16 --json " + dir + "/b.json");
    ASSERT_EQ(r.exitCode, 0) << r.err;
    EXPECT_EQ(r.err.find("did not converge"), std::string::npos) << r.err;
    nlohmann::json records = readJson(dir + "/b.json");
    ASSERT_EQ(records.size(), 3u);
    const nlohmann::json& ref = records[0]["error"]["reference"];
    int refSpp = ref["spp"].get<int>();
    EXPECT_GT(refSpp, 16) << "more samples than any run";
    EXPECT_EQ(refSpp & (refSpp - 1), 0) << "a rung of the doubling ladder";
    EXPECT_LT(ref["converged_flip"].get<double>(), 0.02);
    // The ladder's every doubling: log2(spp) of them, falling below the bound at the last alone.
    const nlohmann::json& ladder = ref["ladder"];
    ASSERT_EQ(ladder.size(), size_t(std::log2(refSpp)));
    EXPECT_EQ(ladder.back().get<double>(), ref["converged_flip"].get<double>());
    for (size_t i = 0; i + 1 < ladder.size(); ++i) EXPECT_GE(ladder[i].get<double>(), 0.02) << "rung " << i;
    std::vector<double> flip;
    for (const nlohmann::json& rec : records) {
        EXPECT_EQ(rec["error"]["reference"], ref) << "one reference for every --spp";
        flip.push_back(rec["error"]["flip"]);
    }
    EXPECT_GT(flip[0], 0.01) << "one sample a pixel aliases the edges";
    EXPECT_LT(flip[1], flip[0]);
    EXPECT_LT(flip[2], flip[1]);
    // The reference's own settings at its samples in one frame: the same image (the sample
    // sequence of one frame of N samples is that of N accumulated frames of one).
    CommandResult self = runCanopy("bench " + box + small + " --reference-flip 0.02 --traversal stack --depth 8 --min-weight " +
                                   kSmallestMinWeight + " --spp " + std::to_string(refSpp) + " --json " + dir + "/s.json");
    ASSERT_EQ(self.exitCode, 0) << self.err;
    nlohmann::json s = readJson(dir + "/s.json")[0];
    EXPECT_EQ(s["error"]["reference"]["spp"], refSpp);
    EXPECT_EQ(s["error"]["rmse"].get<double>(), 0.0) << "the converged reference is the reference settings' image";
}

TEST(Bench, TheReferenceLadderGoesPastOneFramesSamplesWithReferenceMaxSpp) {
    // A bound no ladder reaches: it runs to its last rung, the largest power of two up to
    // --reference-max-spp. 8192 is past what one frame (--spp) and the viewer's sum take (4096),
    // so the accumulation must go on past its usual cap; a doubling that added no samples would
    // change nothing and end the ladder early with a FLIP change of 0.
    std::string dir = tempDir("bench-max-spp");
    const std::string box = sourcePath("assets/cornell_box.gltf");
    CommandResult r = runCanopy("bench " + box + " --device lavapipe --width 2 --height 2 --frames 1 --warmup 0 "
                                "--reference-flip 1e-9 --reference-max-spp 12000 --json " + dir + "/b.json", 600);
    ASSERT_EQ(r.exitCode, 0) << r.err;
    EXPECT_NE(r.err.find("did not converge by 8192 samples"), std::string::npos) << r.err;
    const nlohmann::json ref = readJson(dir + "/b.json")[0]["error"]["reference"];
    EXPECT_EQ(ref["spp"].get<int>(), 8192);
    ASSERT_EQ(ref["ladder"].size(), 13u);
    CommandResult bad = runCanopy("bench " + box + " --device lavapipe --reference-max-spp 65537", 60);
    EXPECT_NE(bad.exitCode, 0);
    EXPECT_NE(bad.err.find("--reference-max-spp"), std::string::npos) << bad.err;
}

TEST(Bench, AnAnimatedSceneIsComparedAtItsImagesTime) {
    // Frames of an animated scene advance 1/60 s each; the image of the last timed frame (frame 2
    // of 3 here) is compared with a reference at that same time, so a scene without mirrors has
    // no error. A reference at the run's --time instead would differ (the cubes move).
    std::string dir = tempDir("bench-animated");
    CommandResult r = runCanopy("bench " + fixturePath("trs_animation") + kLavapipe + kOneSampleReference + " --sweep time=0,0.5 --json " + dir +
                                "/b.json");
    ASSERT_EQ(r.exitCode, 0) << r.err;
    nlohmann::json records = readJson(dir + "/b.json");
    ASSERT_EQ(records.size(), 2u);
    for (const nlohmann::json& rec : records) {
        EXPECT_EQ(rec["error"]["rmse"].get<double>(), 0.0) << rec["config"]["time"];
        EXPECT_NEAR(rec["error"]["reference"]["time"].get<double>(), rec["config"]["time"].get<double>() + 2.0 / 60.0, 1e-9);
    }
    std::string a = dir + "/t0.png", b = dir + "/t1.png";
    ASSERT_EQ(runCanopy("render " + fixturePath("trs_animation") + " -o " + a + " --width 32 --height 32 --time 0.5").exitCode, 0);
    ASSERT_EQ(runCanopy("render " + fixturePath("trs_animation") + " -o " + b + " --width 32 --height 32 --time " +
                        std::to_string(0.5 + 2.0 / 60.0))
                  .exitCode,
              0);
    CommandResult c = runCanopy("compare " + a + " " + b + " --json");
    ASSERT_EQ(c.exitCode, 0) << c.err;
    EXPECT_GT(nlohmann::json::parse(c.out)["rmse"].get<double>(), 0.0) << "the cubes move in 2/60 s";
}

TEST(Bench, ErrorOffSkipsIt) {
    std::string dir = tempDir("bench-error-off");
    CommandResult r = runCanopy("bench " + glassBox() + kLavapipe + " --error off --json " + dir + "/b.json --csv " + dir +
                                "/b.csv");
    ASSERT_EQ(r.exitCode, 0) << r.err;
    nlohmann::json rec = readJson(dir + "/b.json")[0];
    EXPECT_TRUE(rec["error"].is_null());
    EXPECT_EQ(rec["config"]["error"], false);
    auto rows = readCsv(dir + "/b.csv");
    ASSERT_EQ(rows.size(), 1u);
    for (const char* k : {"psnr", "rmse", "flip"}) EXPECT_TRUE(rows[0][k].empty()) << k;
    EXPECT_EQ(r.out.find("psnr"), std::string::npos) << r.out;
    CommandResult bad = runCanopy("bench " + glassBox() + " --device lavapipe --error maybe");
    EXPECT_EQ(bad.exitCode, 2) << "a usage error";
    EXPECT_NE(bad.err.find("--error"), std::string::npos) << bad.err;
}

TEST(Bench, PlotsAndTablesFromTheRecords) {
    // tools/bench_plots.py with Debian's python3-matplotlib (tools/install_deps.sh installs it).
    if (std::system("/usr/bin/python3 -c 'import matplotlib' 2>/dev/null") != 0)
        GTEST_SKIP() << "no python3-matplotlib for /usr/bin/python3";
    std::string dir = tempDir("bench-plots");
    // 16x16: the plots and tables need the records, not their images.
    CommandResult r = runCanopy("bench " + glassBox() + " --device lavapipe --validate --width 16 --height 16 --frames 2 --warmup 1" +
                                kOneSampleReference + " --sweep depth=0,2,4 --sweep min-weight=0.01,0.0001" +
                                " --json " + dir + "/p.json --csv " + dir + "/p.csv");
    ASSERT_EQ(r.exitCode, 0) << r.err;
    std::string plots = sourcePath("tools/bench_plots.py");
    for (const char* input : {"p.json", "p.csv"}) {
        std::string name = std::string(input) == "p.json" ? "json" : "csv";
        std::string cmd = plots + " " + dir + "/" + input + " --out " + dir + " --name " + name + " --tables " + dir + "/" +
                          name + ".md 2>" + dir + "/" + name + ".err";
        ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
        for (const char* plot : {"pareto", "depth"})
            EXPECT_TRUE(std::ifstream(dir + "/" + plot + "-" + name + ".png").good()) << plot << " from " << input;
        std::ifstream md(dir + "/" + name + ".md");
        std::stringstream text;
        text << md.rdbuf();
        EXPECT_NE(text.str().find("Pareto"), std::string::npos) << text.str();
        EXPECT_NE(text.str().find("lavapipe ms"), std::string::npos) << "lavapipe times are labelled as such";
        EXPECT_NE(text.str().find("| cornell_box_glass.gltf | 4 |"), std::string::npos) << text.str();
    }
}

} // namespace
