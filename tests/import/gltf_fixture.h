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

class GltfBuilder {
public:
    json doc = {{"asset", {{"version", "2.0"}}}};
    std::vector<unsigned char> bin;

    int view(const void* data, size_t bytes, size_t stride = 0) {
        while (bin.size() % 4) bin.push_back(0);
        json v = {{"buffer", 0}, {"byteOffset", bin.size()}, {"byteLength", bytes}};
        if (stride) v["byteStride"] = stride;
        auto p = static_cast<const unsigned char*>(data);
        bin.insert(bin.end(), p, p + bytes);
        doc["bufferViews"].push_back(v);
        return int(doc["bufferViews"].size()) - 1;
    }
    int accessor(json a) {
        doc["accessors"].push_back(a);
        return int(doc["accessors"].size()) - 1;
    }
    int positions(const std::vector<glm::vec3>& p) {
        int v = view(p.data(), p.size() * sizeof(glm::vec3));
        return accessor({{"bufferView", v}, {"componentType", 5126}, {"count", p.size()}, {"type", "VEC3"}});
    }
    int indices(const std::vector<uint16_t>& i) {
        int v = view(i.data(), i.size() * 2);
        return accessor({{"bufferView", v}, {"componentType", 5123}, {"count", i.size()}, {"type", "SCALAR"}});
    }
    /// A vertex attribute of `count` elements of `type` ("VEC2", ...), bytes as given.
    template <class T>
    int attribute(const std::vector<T>& data, int componentType, size_t count, const char* type, bool normalized = false) {
        int v = view(data.data(), data.size() * sizeof(T));
        json a = {{"bufferView", v}, {"componentType", componentType}, {"count", count}, {"type", type}};
        if (normalized) a["normalized"] = true;
        return accessor(a);
    }
    int mesh(json primitive, const std::string& name = "") {
        json m = {{"primitives", json::array({primitive})}};
        if (!name.empty()) m["name"] = name;
        doc["meshes"].push_back(m);
        return int(doc["meshes"].size()) - 1;
    }
    int node(json n) {
        doc["nodes"].push_back(n);
        return int(doc["nodes"].size()) - 1;
    }
    int material(json m) {
        doc["materials"].push_back(m);
        return int(doc["materials"].size()) - 1;
    }
    /// An image (any JSON: {"uri": ...} or {"bufferView": ..., "mimeType": ...}) and a texture of it.
    int image(json i) {
        doc["images"].push_back(i);
        return int(doc["images"].size()) - 1;
    }
    int texture(int source, int sampler = -1) {
        json t = {{"source", source}};
        if (sampler >= 0) t["sampler"] = sampler;
        doc["textures"].push_back(t);
        return int(doc["textures"].size()) - 1;
    }
    int sampler(json s) {
        doc["samplers"].push_back(s);
        return int(doc["samplers"].size()) - 1;
    }
    void scene(std::vector<int> roots) {
        doc["scenes"] = json::array({{{"nodes", roots}}});
        doc["scene"] = 0;
    }
    // Writes NAME.gltf and NAME.bin (buffer 0) into dir; returns the .gltf path.
    std::string write(const fs::path& dir, const std::string& name) const {
        json d = doc;
        if (!d.contains("buffers")) d["buffers"] = json::array({{{"uri", name + ".bin"}, {"byteLength", bin.size()}}});
        std::ofstream(dir / (name + ".bin"), std::ios::binary).write(reinterpret_cast<const char*>(bin.data()), std::streamsize(bin.size()));
        std::ofstream(dir / (name + ".gltf")) << d.dump(2);
        return (dir / (name + ".gltf")).string();
    }
};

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
