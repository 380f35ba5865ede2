// The corpus's README table against the importer: for every scene listed, the triangles, cameras,
// lights, animation and bounds that the table gives (../shared/scenes/README.md, read where the
// corpus has it or a glTF-Sample-Assets checkout does not).
#include <algorithm>
#include <cmath>
#include <sstream>
#include "engine/core/error.h"
#include "gltf_fixture.h"

namespace canopy::test::import {
namespace {

// ---- the scenes README ------------------------------------------------------------------------

struct ReadmeRow {
    std::string file;      // relative to scenes/
    uint64_t triangles = 0;
    std::string features;
    glm::dvec3 extent{0.0};
};

uint64_t leadingNumber(const std::string& cell) {
    uint64_t n = 0;
    for (char c : cell) {
        if (c >= '0' && c <= '9') n = n * 10 + uint64_t(c - '0');
        else if (c == ',' || c == ' ') continue;
        else break;
    }
    return n;
}

std::vector<std::string> splitCells(const std::string& line) {
    std::vector<std::string> cells;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, '|')) cells.push_back(cell);
    return cells;
}

// The table of the corpus's README.md (../shared/scenes has one; a glTF-Sample-Assets checkout
// does not, and then ../shared/scenes/README.md is read where it exists).
std::vector<ReadmeRow> readmeTable() {
    fs::path readme = fs::path(test::corpusDir()) / "README.md";
    if (!fs::exists(readme)) readme = fs::path(CANOPY_SHARED_DIR) / "scenes" / "README.md";
    if (!fs::exists(readme)) return {};
    std::istringstream in(readText(readme));
    std::vector<ReadmeRow> rows;
    std::string line;
    while (std::getline(in, line)) {
        if (line.rfind("| `", 0) != 0) continue;
        auto cells = splitCells(line); // "", file, source, license, triangles, features, bbox, notes
        if (cells.size() < 7) continue;
        ReadmeRow r;
        auto a = cells[1].find('`'), b = cells[1].rfind('`');
        r.file = cells[1].substr(a + 1, b - a - 1);
        r.triangles = leadingNumber(cells[4]);
        r.features = cells[5];
        std::string box = cells[6];
        for (size_t at; (at = box.find("\xC3\x97")) != std::string::npos;) box.replace(at, 2, " "); // '×'
        std::istringstream bs(box);
        bs >> r.extent.x >> r.extent.y >> r.extent.z;
        rows.push_back(r);
    }
    return rows;
}

// "cameras 2" -> 2; 0 when the feature is not listed.
int featureCount(const std::string& features, const std::string& name) {
    auto at = features.find(name + " ");
    return at == std::string::npos ? 0 : std::atoi(features.c_str() + at + name.size() + 1);
}

} // namespace

TEST_F(Import, EveryCorpusSceneMatchesTheReadmeTable) {
    auto rows = readmeTable();
    if (rows.empty()) {
        if (test::corpusRequired()) FAIL() << "no scenes README.md in " << test::corpusDir() << " (CANOPY_REQUIRE_SCENES=1)";
        GTEST_SKIP() << "no scenes README.md in " << test::corpusDir() << " (CANOPY_SCENES=DIR)";
    }
    ASSERT_GE(rows.size(), 27u) << "README table not found or changed format";
    std::vector<std::string> paths;
    for (const auto& r : rows) {
        paths.push_back(test::corpusScene(fs::path(r.file).stem().string()));
        if (paths.back().empty()) GTEST_SKIP() << test::corpusMissing(fs::path(r.file).stem().string());
    }
    for (size_t k = 0; k < rows.size(); ++k) {
        const ReadmeRow& r = rows[k];
        SCOPED_TRACE(r.file);
        const std::string& path = paths[k];
        Scene s;
        try {
            s = loadScene(path);
        } catch (const Error& e) {
            ADD_FAILURE() << e.what();
            continue;
        }
        EXPECT_EQ(s.path, path);
        EXPECT_EQ(s.triangles.size(), r.triangles);
        EXPECT_EQ(s.cameras.size(), size_t(featureCount(r.features, "cameras")));
        EXPECT_EQ(s.animated, r.features.find("anim ") != std::string::npos);
        int lights = featureCount(r.features, "lights");
        EXPECT_EQ(s.defaultLight, lights == 0);
        EXPECT_EQ(s.lights.size(), size_t(lights ? lights : 1));
        ASSERT_FALSE(s.materials.empty());
        EXPECT_EQ(s.materials.back().baseColor, glm::vec4(1.0f)) << "default material must be last";
        // The README's box covers every primitive, our bounds only triangles: compare where all
        // primitives are triangles (the README lists other modes under "modes").
        // The README's box is also the unmorphed one ("no skinning/morphing applied"), while our
        // triangles rest at the mesh's morph weights (glTF 3.7.2.2): skip where those are not
        // all zero (SimpleMorph; test_animation_scenes checks its triangle by hand).
        bool morphedAtRest = false;
        for (const auto& inst : s.animation.geometry.instances)
            for (double w : s.animation.nodes[inst.node].weights) morphedAtRest |= inst.targetCount > 0 && w != 0.0;
        if (r.features.find("modes ") == std::string::npos && !morphedAtRest) {
            glm::dvec3 extent = glm::dvec3(s.boundsMax - s.boundsMin);
            double tol = 0.01 * std::max({r.extent.x, r.extent.y, r.extent.z});
            EXPECT_NEAR(extent.x, r.extent.x, tol);
            EXPECT_NEAR(extent.y, r.extent.y, tol);
            EXPECT_NEAR(extent.z, r.extent.z, tol);
        }
        for (const auto& t : s.triangles) {
            ASSERT_LT(t.material, s.materials.size());
            ASSERT_TRUE(std::isfinite(t.v0.x + t.v1.y + t.v2.z));
        }
    }
}

} // namespace canopy::test::import
