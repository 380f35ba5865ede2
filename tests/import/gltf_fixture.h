// What the importer's tests share (test_import.cpp and tests/import/*.cpp, one test binary):
// a small glTF writer for fixtures, PNG bytes made with stb_image_write, the Import fixture and
// its one-line error check.
#pragma once
#include <gtest/gtest.h>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>
#include <nlohmann/json.hpp>
#include <glm/glm.hpp>
#include "engine/core/error.h"
#include "engine/scene/scene.h"
#include "support/test_support.h"
#include "tools/fixtures/gltf_builder.h"

namespace canopy::test::import {

namespace fs = std::filesystem;
using json = nlohmann::json;

inline std::string readText(const fs::path& p) {
    std::ifstream f(p, std::ios::binary);
    std::stringstream ss;
    ss << f.rdbuf();
    return ss.str();
}

inline std::vector<unsigned char> readBytes(const fs::path& p) {
    std::string s = readText(p);
    return {s.begin(), s.end()};
}

inline void writeBytes(const fs::path& p, const std::vector<unsigned char>& bytes) {
    std::ofstream(p, std::ios::binary).write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size()));
}

inline void expectNear(const glm::vec3& got, const glm::vec3& want, float tol, const std::string& what) {
    EXPECT_NEAR(got.x, want.x, tol) << what;
    EXPECT_NEAR(got.y, want.y, tol) << what;
    EXPECT_NEAR(got.z, want.z, tol) << what;
}

/// RGBA8 pixels (row 0 on top) as PNG bytes, written by stb_image_write (tests/import/png.cpp).
std::vector<unsigned char> pngBytes(int width, int height, const std::vector<uint8_t>& rgba);

/// "data:MEDIA;base64,...".
std::string dataUri(const std::string& media, const std::vector<unsigned char>& bytes);

using fixtures::GltfBuilder;

/// The unit quad (0,0,0) (1,0,0) (0,1,0) (1,1,0), indices 0 1 2 / 2 1 3, TEXCOORD_0 = (x, y) as
/// FLOAT and TEXCOORD_1 = (1 - x, y / 2) as normalized UNSIGNED_SHORT: one primitive per entry
/// of `materials` (-1: none) in one mesh, one node, the scene. Returns the mesh index.
inline int quadScene(GltfBuilder& g, const std::vector<int>& materials) {
    const std::vector<glm::vec3> p = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}};
    const std::vector<glm::vec2> uv0 = {{0, 0}, {1, 0}, {0, 1}, {1, 1}};
    const std::vector<uint16_t> uv1 = {65535, 0, 0, 0, 65535, 32768, 0, 32768};
    int pos = g.positions(p), idx = g.indices({0, 1, 2, 2, 1, 3});
    int t0 = g.attribute(uv0, 5126, 4, "VEC2"), t1 = g.attribute(uv1, 5123, 4, "VEC2", true);
    json prims = json::array();
    for (int m : materials) {
        json prim = {{"attributes", {{"POSITION", pos}, {"TEXCOORD_0", t0}, {"TEXCOORD_1", t1}}}, {"indices", idx}};
        if (m >= 0) prim["material"] = m;
        prims.push_back(prim);
    }
    g.doc["meshes"].push_back({{"name", "Quad"}, {"primitives", prims}});
    int mesh = int(g.doc["meshes"].size()) - 1;
    g.scene({g.node({{"mesh", mesh}})});
    return mesh;
}

class Import : public ::testing::Test {
protected:
    void SetUp() override {
        dir = tempDir(std::string("import_") + ::testing::UnitTest::GetInstance()->current_test_info()->name());
    }
    fs::path dir;

    // The import must fail with one line that names the file and says `expected`.
    void expectError(const std::string& path, const std::string& expected) {
        std::string name = fs::path(path).filename().string();
        try {
            loadScene(path);
            ADD_FAILURE() << name << ": imported, expected an error mentioning '" << expected << "'";
        } catch (const Error& e) {
            std::string msg = e.what();
            EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
            EXPECT_NE(msg.find(name), std::string::npos) << "message does not name the file: " << msg;
            EXPECT_NE(msg.find(expected), std::string::npos) << "expected '" << expected << "' in: " << msg;
        }
    }
};

} // namespace canopy::test::import
