// The glTF importer (loadScene), its error messages, and `canopy info`.
// Expected values come from outside the importer: the scenes README table, the scene files'
// JSON and raw buffers decoded here, or small fixtures whose triangles are worked out by hand.
#include <gtest/gtest.h>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <map>
#include <sstream>
#include <nlohmann/json.hpp>
#include <glm/glm.hpp>
#include "engine/core/error.h"
#include "engine/scene/scene.h"
#include "engine/scene/scene_summary.h"
#include "import/gltf_fixture.h"
#include "support/test_support.h"

namespace fs = std::filesystem;
using json = nlohmann::json;
using namespace canopy;
using namespace canopy::test::import;

namespace {

constexpr double kPi = 3.14159265358979323846;

glm::vec3 vec3Of(const json& a, size_t first = 0) {
    return {a[first].get<float>(), a[first + 1].get<float>(), a[first + 2].get<float>()};
}

glm::vec3 normalOf(const gpu::Triangle& t) { return glm::cross(t.v1 - t.v0, t.v2 - t.v0); }

// Two triangles, one node with TRS: translation (10,0,0), 90 degrees about +Z, uniform scale 2.
// World = T * R * S maps local (x,y,0) to (10 - 2y, 2x, 0):
//   p0 (0,0,0) -> (10,0,0)   p1 (1,0,0) -> (10,2,0)   p2 (0,1,0) -> (8,0,0)   p3 (1,1,0) -> (8,2,0)
// indices 0,1,2 / 2,1,3, one material (0.25, 0.5, 0.75, 1).
const std::vector<glm::vec3> kQuad = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}};
const std::vector<uint16_t> kQuadIndices = {0, 1, 2, 2, 1, 3};
const glm::vec3 kW0{10, 0, 0}, kW1{10, 2, 0}, kW2{8, 0, 0}, kW3{8, 2, 0};
const float kS45 = 0.70710678f;

GltfBuilder trsQuad(bool indexed = true) {
    GltfBuilder g;
    json prim;
    if (indexed) {
        prim = {{"attributes", {{"POSITION", g.positions(kQuad)}}}, {"indices", g.indices(kQuadIndices)}};
    } else {
        std::vector<glm::vec3> flat;
        for (uint16_t i : kQuadIndices) flat.push_back(kQuad[i]);
        prim = {{"attributes", {{"POSITION", g.positions(flat)}}}};
    }
    prim["material"] = 0;
    g.doc["materials"] = json::array({{{"pbrMetallicRoughness", {{"baseColorFactor", {0.25, 0.5, 0.75, 1.0}}}}}});
    int m = g.mesh(prim, "Quad");
    g.scene({g.node({{"mesh", m}, {"translation", {10, 0, 0}}, {"rotation", {0, 0, kS45, kS45}}, {"scale", {2, 2, 2}}})});
    return g;
}

// ---- the corpus scenes (the README table: tests/import/corpus_table.cpp) ----------------

// A scene whose accessor 0 holds the indices and accessor 1 the positions with a sparse
// substitution (the sparse fixture, SimpleSparseAccessor).
void expectSparseSubstitution(const std::string& path) {
    json doc = json::parse(readText(path));
    auto bin = readBytes(fs::path(path).parent_path() / doc["buffers"][0]["uri"].get<std::string>());
    auto viewAt = [&](int v) { return doc["bufferViews"][v].value("byteOffset", size_t(0)); };
    const json& acc = doc["accessors"][1];
    const json& sparse = acc["sparse"];
    ASSERT_EQ(acc["componentType"], 5126);
    ASSERT_EQ(sparse["indices"]["componentType"], 5123);

    // Decode the file here: base positions, then the sparse substitution, then the triangles.
    std::vector<glm::vec3> pos(acc["count"].get<size_t>());
    std::memcpy(pos.data(), bin.data() + viewAt(acc["bufferView"]), pos.size() * 12);
    std::vector<glm::vec3> base = pos;
    for (int k = 0; k < sparse["count"].get<int>(); ++k) {
        uint16_t target;
        std::memcpy(&target, bin.data() + viewAt(sparse["indices"]["bufferView"]) + 2 * k, 2);
        std::memcpy(&pos[target], bin.data() + viewAt(sparse["values"]["bufferView"]) + 12 * k, 12);
    }
    ASSERT_NE(pos, base) << "the substitution should change something";
    const json& ia = doc["accessors"][0];
    std::vector<uint16_t> idx(ia["count"].get<size_t>());
    std::memcpy(idx.data(), bin.data() + viewAt(ia["bufferView"]), idx.size() * 2);

    Scene s = loadScene(path);
    ASSERT_EQ(s.triangles.size(), idx.size() / 3);
    for (size_t t = 0; t < s.triangles.size(); ++t) {
        EXPECT_EQ(s.triangles[t].v0, pos[idx[3 * t]]) << t;
        EXPECT_EQ(s.triangles[t].v1, pos[idx[3 * t + 1]]) << t;
        EXPECT_EQ(s.triangles[t].v2, pos[idx[3 * t + 2]]) << t;
    }
    // The accessor's min/max describe the substituted data.
    EXPECT_EQ(s.boundsMax, vec3Of(acc["max"]));
    EXPECT_EQ(s.boundsMin, vec3Of(acc["min"]));
}

TEST_F(Import, SparseAccessorSubstitutionIsApplied) { expectSparseSubstitution(test::fixturePath("sparse")); }

TEST_F(Import, SparseAccessorOfTheCorpus) {
    CANOPY_SCENE(path, "SimpleSparseAccessor");
    expectSparseSubstitution(path);
}

// `meshes` are closed and authored counter-clockwise outward, each instanced `instances` times,
// with and without a mirroring world transform. With the winding fixed up, every triangle of
// every instance faces away from its centre.
void expectFrontFacing(const std::string& path, const std::vector<uint32_t>& meshes, size_t instances) {
    Scene s = loadScene(path);
    std::map<uint32_t, std::vector<gpu::Triangle>> byMesh;
    for (const auto& t : s.triangles) byMesh[t.mesh].push_back(t);
    for (uint32_t mesh : meshes) {
        const auto& tris = byMesh[mesh];
        ASSERT_FALSE(tris.empty());
        ASSERT_EQ(tris.size() % instances, 0u);
        size_t half = tris.size() / instances; // instances are consecutive in the flattened order
        for (size_t inst = 0; inst < instances; ++inst) {
            glm::dvec3 centre(0.0);
            for (size_t i = inst * half; i < (inst + 1) * half; ++i)
                centre += glm::dvec3(tris[i].v0 + tris[i].v1 + tris[i].v2) / 3.0;
            centre /= double(half);
            size_t inward = 0;
            for (size_t i = inst * half; i < (inst + 1) * half; ++i) {
                glm::dvec3 mid = glm::dvec3(tris[i].v0 + tris[i].v1 + tris[i].v2) / 3.0;
                if (glm::dot(glm::dvec3(normalOf(tris[i])), mid - centre) <= 0.0) ++inward;
            }
            EXPECT_EQ(inward, 0u) << "mesh " << mesh << " instance " << inst;
        }
    }
}

// The octahedron of the negative_scale fixture: plain, mirrored in X, mirrored in all three axes.
TEST_F(Import, NegativeScaleKeepsTrianglesFrontFacing) { expectFrontFacing(test::fixturePath("negative_scale"), {0}, 3); }

// The three icosphere meshes of NegativeScaleTest, two node instances each.
TEST_F(Import, NegativeScaleOfTheCorpus) {
    CANOPY_SCENE(path, "NegativeScaleTest");
    expectFrontFacing(path, {5, 6, 7}, 2);
}

TEST_F(Import, DefaultLightWhenTheSceneHasNone) {
    Scene s = loadScene(test::fixturePath("box"));
    ASSERT_EQ(s.lights.size(), 1u);
    EXPECT_TRUE(s.defaultLight);
    const auto& l = s.lights[0];
    EXPECT_EQ(l.type, gpu::kLightDirectional);
    expectNear(l.direction, glm::normalize(glm::vec3(-0.3f, -1.0f, -0.5f)), 1e-6f, "direction");
    expectNear(l.color, glm::vec3(1.0f), 0.0f, "color");
    EXPECT_FLOAT_EQ(l.intensity, float(kPi));
}

TEST_F(Import, PunctualLightsOfTheLamp) {
    CANOPY_SCENE(path, "LightsPunctualLamp");
    json doc = json::parse(readText(path));
    const json& defs = doc["extensions"]["KHR_lights_punctual"]["lights"];
    Scene s = loadScene(path);
    EXPECT_FALSE(s.defaultLight);
    ASSERT_EQ(s.lights.size(), 5u); // README: 5 point lights
    // Light nodes are scene roots with a matrix: position = column 3, direction = -column 2.
    size_t k = 0;
    for (int n : doc["scenes"][0]["nodes"]) {
        const json& node = doc["nodes"][n];
        if (!node.contains("extensions")) continue;
        ASSERT_LT(k, s.lights.size());
        const json& def = defs[node["extensions"]["KHR_lights_punctual"]["light"].get<int>()];
        const auto& l = s.lights[k++];
        const json& m = node["matrix"];
        EXPECT_EQ(l.type, gpu::kLightPoint);
        EXPECT_FLOAT_EQ(l.intensity, def["intensity"].get<float>());
        glm::vec3 color = def.contains("color") ? vec3Of(def["color"]) : glm::vec3(1.0f);
        expectNear(l.color, color, 1e-6f, "color");
        expectNear(l.position, vec3Of(m, 12), 1e-6f, "position");
        expectNear(l.direction, -glm::normalize(vec3Of(m, 8)), 1e-6f, "direction");
        EXPECT_EQ(l.range, 0.0f); // not given: infinite
    }
    EXPECT_EQ(k, 5u);
}

// tools/make_fixtures.cpp's lights: a point light at (-1.5, 2.5, 1) of 20 cd, colour (1, 0.5, 0.25)
// and range 10; a spot light at (1.5, 3, 0) turned -90 degrees about X (its -Z points down) with
// cones 0.2 and 0.5 rad; a directional light turned -50 degrees about (1, 1, 0).
TEST_F(Import, PunctualLightsOfThreeKinds) {
    Scene s = loadScene(test::fixturePath("lights"));
    EXPECT_FALSE(s.defaultLight);
    ASSERT_EQ(s.lights.size(), 3u);
    const gpu::Light& point = s.lights[0];
    EXPECT_EQ(point.type, gpu::kLightPoint);
    expectNear(point.position, {-1.5f, 2.5f, 1.0f}, 1e-6f, "point position");
    expectNear(point.color, {1.0f, 0.5f, 0.25f}, 1e-6f, "point colour");
    EXPECT_FLOAT_EQ(point.intensity, 20.0f);
    EXPECT_FLOAT_EQ(point.range, 10.0f);
    const gpu::Light& spot = s.lights[1];
    EXPECT_EQ(spot.type, gpu::kLightSpot);
    expectNear(spot.position, {1.5f, 3.0f, 0.0f}, 1e-6f, "spot position");
    expectNear(spot.direction, {0.0f, -1.0f, 0.0f}, 1e-6f, "spot direction");
    EXPECT_NEAR(spot.innerCos, std::cos(0.2f), 1e-6f);
    EXPECT_NEAR(spot.outerCos, std::cos(0.5f), 1e-6f);
    EXPECT_EQ(spot.range, 0.0f) << "not given: infinite";
    const gpu::Light& sun = s.lights[2];
    EXPECT_EQ(sun.type, gpu::kLightDirectional);
    // Rodrigues: -Z turned by a = -50 degrees about the unit axis k = (1, 1, 0) / sqrt 2.
    const double a = -50.0 * kPi / 180.0;
    const glm::dvec3 k = glm::normalize(glm::dvec3(1, 1, 0)), v(0, 0, -1);
    const glm::dvec3 want = v * std::cos(a) + glm::cross(k, v) * std::sin(a) + k * glm::dot(k, v) * (1 - std::cos(a));
    expectNear(sun.direction, glm::vec3(want), 1e-6f, "sun direction");
    EXPECT_FLOAT_EQ(sun.intensity, 2.0f);
}

// Cameras.gltf and the cameras fixture: nodes 1 and 2 at translation (0.5, 0.5, 3), no rotation;
// camera 0 is perspective with yfov 0.7, camera 1 orthographic.
void expectTwoCameras(const std::string& path) {
    Scene s = loadScene(path);
    ASSERT_EQ(s.cameras.size(), 2u);
    EXPECT_FALSE(s.cameras[0].orthographic);
    EXPECT_FLOAT_EQ(s.cameras[0].yfov, 0.7f);
    EXPECT_TRUE(s.cameras[1].orthographic);
    EXPECT_FLOAT_EQ(s.cameras[1].xmag, 1.0f); // the view's half-extents and where its rays start
    EXPECT_FLOAT_EQ(s.cameras[1].ymag, 1.0f);
    EXPECT_FLOAT_EQ(s.cameras[1].znear, 0.01f);
    for (const auto& c : s.cameras) {
        EXPECT_FALSE(c.animated);
        expectNear(c.eye, {0.5f, 0.5f, 3.0f}, 1e-6f, "eye");
        expectNear(c.forward, {0, 0, -1}, 1e-6f, "forward");
        expectNear(c.up, {0, 1, 0}, 1e-6f, "up");
    }
}

TEST_F(Import, PerspectiveAndOrthographicCameras) { expectTwoCameras(test::fixturePath("cameras")); }

TEST_F(Import, CamerasOfCamerasGltf) {
    CANOPY_SCENE(path, "Cameras");
    expectTwoCameras(path);
}

// One indexed primitive per mesh, modes 0..6, 16 triangles (MeshPrimitiveModes, the fixture).
void expectPrimitiveModes(const std::string& path) {
    json doc = json::parse(readText(path));
    Scene s = loadScene(path);
    // Per mesh: TRIANGLES count/3, strips and fans count-2, other modes nothing.
    std::map<uint32_t, size_t> expected, got;
    for (size_t m = 0; m < doc["meshes"].size(); ++m) {
        const json& p = doc["meshes"][m]["primitives"][0];
        size_t n = doc["accessors"][p["indices"].get<int>()]["count"].get<size_t>();
        int mode = p.value("mode", 4);
        if (mode == 4) expected[uint32_t(m)] = n / 3;
        if (mode == 5 || mode == 6) expected[uint32_t(m)] = n - 2;
    }
    for (const auto& t : s.triangles) ++got[t.mesh];
    EXPECT_EQ(got, expected);
    EXPECT_EQ(s.triangles.size(), 16u); // README, tools/make_fixtures.cpp
    EXPECT_EQ(s.meshCount, doc["meshes"].size());
    ASSERT_EQ(s.warnings.size(), 4u); // one line per skipped kind
    for (const char* kind : {"POINTS", "LINES", "LINE_LOOP", "LINE_STRIP"}) {
        bool found = false;
        for (const auto& w : s.warnings) found |= w.find(std::string(" ") + kind + " ") != std::string::npos;
        EXPECT_TRUE(found) << kind;
    }
    for (const auto& w : s.warnings) EXPECT_EQ(w.rfind(path, 0), 0u) << "warnings name the file: " << w;
}

TEST_F(Import, PrimitiveModesTriangulatedAndLinesSkipped) { expectPrimitiveModes(test::fixturePath("primitive_modes")); }

TEST_F(Import, PrimitiveModesOfTheCorpus) {
    CANOPY_SCENE(path, "MeshPrimitiveModes");
    expectPrimitiveModes(path);
}

TEST_F(Import, TriangleWithoutMaterialUsesTheDefault) {
    Scene s = loadScene(test::fixturePath("triangle"));
    ASSERT_EQ(s.materials.size(), 1u);
    EXPECT_EQ(s.materials[0].baseColor, glm::vec4(1.0f));
    ASSERT_EQ(s.triangles.size(), 1u);
    EXPECT_EQ(s.triangles[0].material, 0u);
    EXPECT_EQ(s.meshCount, 1u);
}

// A scene whose material 0 reads image 0 as base colour, image 1 as metallicRoughness and image 2
// as normal texture, and no other material image 0 or 2 (the textured fixture, Avocado), its folder
// copied minus image 0, then minus image 2: a missing texture gets a fallback (the factor, or the
// vertex normals) and a warning.
void expectMissingTextureWarning(const std::string& scene, const fs::path& dir) {
    fs::path src = fs::path(scene).parent_path();
    const std::string file = fs::path(scene).filename().string();
    json doc = json::parse(readText(scene));
    const size_t triangles = loadScene(scene).triangles.size();
    fs::copy(src, dir, fs::copy_options::recursive | fs::copy_options::overwrite_existing);
    std::string missing = doc["images"][0]["uri"];
    fs::remove(dir / missing);
    Scene lost = loadScene((dir / file).string());
    EXPECT_EQ(lost.triangles.size(), triangles);
    ASSERT_EQ(lost.warnings.size(), 1u);
    EXPECT_EQ(lost.warnings[0], (dir / file).string() + ": image 0 '" + missing +
                                    "': file not found; the materials that read it use their factors alone");
    EXPECT_EQ(lost.materials[0].baseColorTexture.texture, -1);
    EXPECT_GE(lost.materials[0].metallicRoughnessTexture.texture, 0);
    EXPECT_GE(lost.materials[0].normalTexture.texture, 0);
    const size_t lostTextures = lost.textures.size();
    // The normal texture's image missing: the same warning, and the vertex normals alone.
    fs::copy_file(src / missing, dir / missing);
    std::string normal = doc["images"][2]["uri"];
    ASSERT_EQ(doc["materials"][0]["normalTexture"]["index"], 2);
    fs::remove(dir / normal);
    Scene s = loadScene((dir / file).string());
    EXPECT_EQ(s.triangles.size(), triangles);
    ASSERT_EQ(s.warnings.size(), 1u);
    EXPECT_EQ(s.warnings[0], (dir / file).string() + ": image 2 '" + normal +
                                 "': file not found; the materials that read it use their factors alone");
    EXPECT_EQ(s.materials[0].normalTexture.texture, -1);
    EXPECT_FALSE(s.features.normalTextures);
    EXPECT_TRUE(s.tangents.empty());
    EXPECT_EQ(s.textures.size(), lostTextures) << "image 0 back (sRGB base colour), image 2 (the linear normal texture) gone";
}

TEST_F(Import, MissingTextureImageIsAWarningAndTheFactorAlone) { expectMissingTextureWarning(test::fixturePath("textured"), dir); }

TEST_F(Import, MissingTextureImageOfTheCorpus) {
    CANOPY_SCENE(path, "Avocado");
    expectMissingTextureWarning(path, dir);
}

// ---- hand-made fixtures -----------------------------------------------------------------------

TEST_F(Import, NodeTrsIndexed) {
    Scene s = loadScene(trsQuad(true).write(dir, "quad"));
    ASSERT_EQ(s.triangles.size(), 2u);
    EXPECT_EQ(s.triangles[0].v0, kW0);
    expectNear(s.triangles[0].v1, kW1, 1e-6f, "t0 v1");
    expectNear(s.triangles[0].v2, kW2, 1e-6f, "t0 v2");
    expectNear(s.triangles[1].v0, kW2, 1e-6f, "t1 v0");
    expectNear(s.triangles[1].v1, kW1, 1e-6f, "t1 v1");
    expectNear(s.triangles[1].v2, kW3, 1e-6f, "t1 v2");
    for (const auto& t : s.triangles) {
        EXPECT_EQ(t.material, 0u);
        EXPECT_EQ(t.mesh, 0u);
    }
    ASSERT_EQ(s.materials.size(), 2u);
    EXPECT_EQ(s.materials[0].baseColor, glm::vec4(0.25f, 0.5f, 0.75f, 1.0f));
    EXPECT_EQ(s.materials[1].baseColor, glm::vec4(1.0f));
    expectNear(s.boundsMin, {8, 0, 0}, 1e-6f, "min");
    expectNear(s.boundsMax, {10, 2, 0}, 1e-6f, "max");
    EXPECT_EQ(s.meshCount, 1u);
    EXPECT_TRUE(s.warnings.empty());
}

TEST_F(Import, NodeTrsNonIndexed) {
    Scene s = loadScene(trsQuad(false).write(dir, "flat"));
    ASSERT_EQ(s.triangles.size(), 2u);
    const glm::vec3 want[6] = {kW0, kW1, kW2, kW2, kW1, kW3};
    for (size_t t = 0; t < 2; ++t) {
        expectNear(s.triangles[t].v0, want[3 * t], 1e-6f, "v0");
        expectNear(s.triangles[t].v1, want[3 * t + 1], 1e-6f, "v1");
        expectNear(s.triangles[t].v2, want[3 * t + 2], 1e-6f, "v2");
    }
}

TEST_F(Import, StripAndFanFollowTheSpec) {
    // glTF 2.0 3.7.2.1: strip triangle i = (i, i+1+i%2, i+2-i%2), fan triangle i = (i+1, i+2, 0).
    // A zig-zag strip of five points, and a fan of four points counter-clockwise around (0,0,0).
    const std::vector<glm::vec3> p = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}, {0, 2, 0}};
    const std::vector<glm::vec3> q = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {-1, 1, 0}};
    GltfBuilder g;
    int strip = g.mesh({{"attributes", {{"POSITION", g.positions(p)}}}, {"mode", 5}});
    int fan = g.mesh(
        {{"attributes", {{"POSITION", g.positions(q)}}}, {"mode", 6}, {"indices", g.indices({0, 1, 2, 3, 4})}});
    g.scene({g.node({{"mesh", strip}}), g.node({{"mesh", fan}})});
    Scene s = loadScene(g.write(dir, "stripfan"));
    const int want[6][3] = {{0, 1, 2}, {1, 3, 2}, {2, 3, 4}, {1, 2, 0}, {2, 3, 0}, {3, 4, 0}};
    ASSERT_EQ(s.triangles.size(), 6u);
    for (size_t t = 0; t < 6; ++t) {
        const auto& v = t < 3 ? p : q;
        EXPECT_EQ(s.triangles[t].v0, v[want[t][0]]) << t;
        EXPECT_EQ(s.triangles[t].v1, v[want[t][1]]) << t;
        EXPECT_EQ(s.triangles[t].v2, v[want[t][2]]) << t;
        EXPECT_EQ(s.triangles[t].mesh, t < 3 ? 0u : 1u);
        EXPECT_EQ(s.triangles[t].material, 0u) << "default material (no materials in the file)";
        EXPECT_GT(normalOf(s.triangles[t]).z, 0.0f) << "all wound counter-clockwise seen from +z";
    }
    EXPECT_EQ(s.meshCount, 2u);
}

TEST_F(Import, MirroredChildSwapsWindingAndComposesWithParent) {
    // parent: translation (0,0,5); child: scale (-1,1,1). World maps (x,y,z) to (-x, y, z+5).
    // Triangle (0,0,0) (1,0,0) (0,1,0) faces +z; mirrored it must still face +z, so v1/v2 swap.
    GltfBuilder g;
    int m = g.mesh({{"attributes", {{"POSITION", g.positions({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}})}}}});
    int child = g.node({{"mesh", m}, {"scale", {-1, 1, 1}}});
    g.scene({g.node({{"children", {child}}, {"translation", {0, 0, 5}}})});
    Scene s = loadScene(g.write(dir, "mirror"));
    ASSERT_EQ(s.triangles.size(), 1u);
    EXPECT_EQ(s.triangles[0].v0, glm::vec3(0, 0, 5));
    EXPECT_EQ(s.triangles[0].v1, glm::vec3(0, 1, 5));
    EXPECT_EQ(s.triangles[0].v2, glm::vec3(-1, 0, 5));
    EXPECT_GT(normalOf(s.triangles[0]).z, 0.0f);
}

TEST_F(Import, AccessorWithoutBufferViewIsZerosPlusSparse) {
    GltfBuilder g;
    const std::vector<uint16_t> targets = {1, 2};
    const std::vector<glm::vec3> values = {{1, 0, 0}, {0, 1, 0}};
    int iv = g.view(targets.data(), 4), vv = g.view(values.data(), 24);
    int acc = g.accessor({{"componentType", 5126}, {"count", 3}, {"type", "VEC3"},
                          {"sparse", {{"count", 2}, {"indices", {{"bufferView", iv}, {"componentType", 5123}}},
                                      {"values", {{"bufferView", vv}}}}}});
    g.scene({g.node({{"mesh", g.mesh({{"attributes", {{"POSITION", acc}}}})}})});
    Scene s = loadScene(g.write(dir, "zeros"));
    ASSERT_EQ(s.triangles.size(), 1u);
    EXPECT_EQ(s.triangles[0].v0, glm::vec3(0, 0, 0));
    EXPECT_EQ(s.triangles[0].v1, glm::vec3(1, 0, 0));
    EXPECT_EQ(s.triangles[0].v2, glm::vec3(0, 1, 0));
}

TEST_F(Import, CamerasAndLightsFollowTheirNodes) {
    GltfBuilder g = trsQuad();
    g.doc["cameras"] = json::array({{{"type", "perspective"}, {"perspective", {{"yfov", 0.9}, {"znear", 0.1}}}}});
    g.doc["extensionsUsed"] = {"KHR_lights_punctual"};
    g.doc["extensionsRequired"] = {"KHR_lights_punctual"};
    g.doc["extensions"]["KHR_lights_punctual"]["lights"] = json::array(
        {{{"type", "spot"}, {"color", {1, 0.5, 0.25}}, {"intensity", 40}, {"range", 12},
          {"spot", {{"innerConeAngle", 0.2}, {"outerConeAngle", 0.5}}}},
         {{"type", "directional"}, {"intensity", 2}}});
    // Camera node: 90 degrees about +Y at (1,2,3): -Z turns into -X, +Y stays.
    int cam = g.node({{"camera", 0}, {"translation", {1, 2, 3}}, {"rotation", {0, kS45, 0, kS45}}});
    // Spot: -90 degrees about +X at (0,4,0): -Z turns into -Y (pointing down).
    int spot = g.node({{"translation", {0, 4, 0}}, {"rotation", {-kS45, 0, 0, kS45}},
                       {"extensions", {{"KHR_lights_punctual", {{"light", 0}}}}}});
    int sun = g.node({{"extensions", {{"KHR_lights_punctual", {{"light", 1}}}}}});
    auto roots = g.doc["scenes"][0]["nodes"].get<std::vector<int>>();
    roots.insert(roots.end(), {cam, spot, sun});
    g.scene(roots);
    Scene s = loadScene(g.write(dir, "camlight"));

    ASSERT_EQ(s.cameras.size(), 1u);
    EXPECT_FALSE(s.cameras[0].orthographic);
    EXPECT_FLOAT_EQ(s.cameras[0].yfov, 0.9f);
    expectNear(s.cameras[0].eye, {1, 2, 3}, 1e-6f, "eye");
    expectNear(s.cameras[0].forward, {-1, 0, 0}, 1e-6f, "forward");
    expectNear(s.cameras[0].up, {0, 1, 0}, 1e-6f, "up");

    EXPECT_FALSE(s.defaultLight);
    ASSERT_EQ(s.lights.size(), 2u);
    const auto& l = s.lights[0];
    EXPECT_EQ(l.type, gpu::kLightSpot);
    expectNear(l.position, {0, 4, 0}, 1e-6f, "spot position");
    expectNear(l.direction, {0, -1, 0}, 1e-6f, "spot direction");
    expectNear(l.color, {1, 0.5f, 0.25f}, 1e-6f, "spot color");
    EXPECT_FLOAT_EQ(l.intensity, 40.0f);
    EXPECT_FLOAT_EQ(l.range, 12.0f);
    EXPECT_FLOAT_EQ(l.innerCos, float(std::cos(0.2)));
    EXPECT_FLOAT_EQ(l.outerCos, float(std::cos(0.5)));
    EXPECT_EQ(s.lights[1].type, gpu::kLightDirectional);
    expectNear(s.lights[1].direction, {0, 0, -1}, 1e-6f, "sun direction");
    expectNear(s.lights[1].color, {1, 1, 1}, 0.0f, "default color");
}

TEST_F(Import, DataUriBuffer) {
    // tests/data/data_uri_triangle.gltf (its "extras" say what it holds).
    Scene s = loadScene(test::sourcePath("tests/data/data_uri_triangle.gltf"));
    ASSERT_EQ(s.triangles.size(), 1u);
    EXPECT_EQ(s.triangles[0].v0, glm::vec3(1, 2, 3));
    EXPECT_EQ(s.triangles[0].v1, glm::vec3(2, 2, 3));
    EXPECT_EQ(s.triangles[0].v2, glm::vec3(1, 3, 3));
    EXPECT_EQ(s.triangles[0].material, 0u);
    EXPECT_EQ(s.materials.size(), 1u);
}

TEST_F(Import, WithoutScenesEveryRootNodeIsShown) {
    GltfBuilder g;
    int m = g.mesh({{"attributes", {{"POSITION", g.positions({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}})}}}});
    int child = g.node({{"mesh", m}, {"translation", {0, 0, 1}}});
    g.node({{"mesh", m}, {"children", {child}}}); // root 1
    g.node({{"mesh", m}, {"translation", {0, 0, 7}}}); // root 2
    Scene s = loadScene(g.write(dir, "noscene"));
    ASSERT_EQ(s.triangles.size(), 3u); // node 1, its child 0 (z = 1), node 2 (z = 7)
    EXPECT_EQ(s.triangles[0].v0.z, 0.0f);
    EXPECT_EQ(s.triangles[1].v0.z, 1.0f);
    EXPECT_EQ(s.triangles[2].v0.z, 7.0f);
}

TEST_F(Import, SummaryNamesTheCountsOfTheLamp) {
    CANOPY_SCENE(path, "LightsPunctualLamp");
    Scene s = loadScene(path);
    std::string text = describeScene(s);
    EXPECT_NE(text.find(s.path), std::string::npos);
    EXPECT_NE(text.find("triangles: 6,000"), std::string::npos) << text; // README
    EXPECT_NE(text.find("5 point"), std::string::npos) << text;
    // Its one warning: material 2 has a transmissionTexture (material 1's alphaMode BLEND is modelled).
    EXPECT_NE(text.find("warnings: 1"), std::string::npos) << text;
    EXPECT_NE(text.find("features: textures, normals, reflection, transmission, emissive, normal_textures, alpha_blend, "
                        "shadow_transmit\n"),
              std::string::npos)
        << text;
    EXPECT_NE(text.find("texture memory: "), std::string::npos) << text;
}

TEST_F(Import, SummaryNamesTheCounts) {
    Scene s = loadScene(test::fixturePath("lights"));
    std::string text = describeScene(s);
    EXPECT_NE(text.find(s.path), std::string::npos);
    EXPECT_NE(text.find("triangles: 14\n"), std::string::npos) << text; // floor 2 + cube 12
    EXPECT_NE(text.find("1 point"), std::string::npos) << text;
    EXPECT_NE(text.find("1 spot"), std::string::npos) << text;
    EXPECT_NE(text.find("1 directional"), std::string::npos) << text;
    EXPECT_NE(text.find("warnings: 0"), std::string::npos) << text;
    Scene box = loadScene(test::fixturePath("box"));
    const std::string boxText = describeScene(box);
    EXPECT_NE(boxText.find("default"), std::string::npos) << boxText;
    EXPECT_NE(boxText.find("texture memory: "), std::string::npos) << boxText;
}

// ---- malformed input: one line, naming the file ----------------------------------------------

TEST_F(Import, BadJson) {
    std::string p = (dir / "badjson.gltf").string();
    std::ofstream(p) << "{ \"asset\": { \"version\": \"2.0\" }, \"nodes\": [ { \"mesh\": 0, } ";
    expectError(p, "invalid JSON");
}

TEST_F(Import, MissingSceneFile) { expectError((dir / "nothere.gltf").string(), "not found"); }

TEST_F(Import, TruncatedBin) {
    std::string p = trsQuad().write(dir, "truncated");
    fs::resize_file(dir / "truncated.bin", fs::file_size(dir / "truncated.bin") - 8);
    expectError(p, "truncated");
}

TEST_F(Import, MissingBin) {
    std::string p = trsQuad().write(dir, "nobin");
    fs::remove(dir / "nobin.bin");
    expectError(p, "nobin.bin");
}

TEST_F(Import, TruncatedGlb) {
    auto bytes = readBytes(test::fixturePath("box"));
    std::string p = (dir / "cut.glb").string();
    std::ofstream(p, std::ios::binary).write(reinterpret_cast<const char*>(bytes.data()), long(bytes.size() / 2));
    expectError(p, "GLB");
}

TEST_F(Import, AccessorOutOfRange) {
    GltfBuilder g = trsQuad();
    g.doc["accessors"][0]["count"] = 5; // POSITION: 4 vertices in its bufferView
    expectError(g.write(dir, "accessor"), "accessor 0 (POSITION of mesh 0 'Quad' primitive 0): byte range 0..60 exceeds bufferView 0 length 48");
}

TEST_F(Import, BufferViewOutOfRange) {
    GltfBuilder g = trsQuad();
    g.doc["bufferViews"][1]["byteLength"] = 400;
    expectError(g.write(dir, "view"), "bufferView 1");
}

TEST_F(Import, IndexOutOfRange) {
    GltfBuilder g;
    int pos = g.positions(kQuad);
    int idx = g.indices({0, 1, 7});
    g.scene({g.node({{"mesh", g.mesh({{"attributes", {{"POSITION", pos}}}, {"indices", idx}})}})});
    expectError(g.write(dir, "index"), "index 7");
}

TEST_F(Import, UnsupportedRequiredExtension) {
    GltfBuilder g = trsQuad();
    g.doc["extensionsUsed"] = {"KHR_draco_mesh_compression"};
    g.doc["extensionsRequired"] = {"KHR_draco_mesh_compression"};
    expectError(g.write(dir, "draco"), "KHR_draco_mesh_compression");
}

TEST_F(Import, UsedButNotRequiredExtensionIsIgnored) {
    GltfBuilder g = trsQuad();
    g.doc["extensionsUsed"] = {"KHR_draco_mesh_compression", "EXT_whatever"};
    EXPECT_EQ(loadScene(g.write(dir, "used")).triangles.size(), 2u);
}

TEST_F(Import, UriOutsideTheSceneFolder) {
    GltfBuilder g = trsQuad();
    fs::create_directories(dir / "sub");
    g.write(dir, "x"); // dir/x.bin exists: refused for where it is, not for being missing
    g.doc["buffers"] = json::array({{{"uri", "../x.bin"}, {"byteLength", g.bin.size()}}});
    expectError(g.write(dir / "sub", "up"), "outside the scene folder");
    g.doc["buffers"][0]["uri"] = "sub/%2E%2E/../x.bin";
    expectError(g.write(dir / "sub", "escaped"), "outside the scene folder");
    fs::create_symlink(dir / "x.bin", dir / "sub" / "link.bin"); // inside by name, outside in fact
    g.doc["buffers"][0]["uri"] = "link.bin";
    expectError(g.write(dir / "sub", "link"), "outside the scene folder");
}

TEST_F(Import, AbsoluteUri) {
    GltfBuilder g = trsQuad();
    g.write(dir, "abs");
    g.doc["buffers"] = json::array({{{"uri", fs::absolute(dir / "abs.bin").string()}, {"byteLength", g.bin.size()}}});
    expectError(g.write(dir, "absolute"), "absolute");
    g.doc["buffers"][0]["uri"] = "file://" + fs::absolute(dir / "abs.bin").string();
    expectError(g.write(dir, "scheme"), "scheme");
}

TEST_F(Import, NanPosition) {
    GltfBuilder g;
    const float nan = std::numeric_limits<float>::quiet_NaN();
    int pos = g.positions({{0, 0, 0}, {1, nan, 0}, {0, 1, 0}});
    int m = g.mesh({{"attributes", {{"POSITION", pos}}}}, "Bad");
    g.scene({g.node({{"mesh", m}})});
    expectError(g.write(dir, "nan"), "accessor 0 (POSITION of mesh 0 'Bad' primitive 0): vertex 1 has a non-finite");
}

TEST_F(Import, NodeCycle) {
    GltfBuilder g = trsQuad();
    g.doc["nodes"][0]["children"] = {1};
    g.doc["nodes"].push_back({{"children", {0}}});
    expectError(g.write(dir, "cycle"), "reached twice");
}

TEST_F(Import, MoreMalformedVariants) {
    struct Case {
        std::string name, expected;
        std::function<void(GltfBuilder&)> mutate;
    };
    const std::vector<Case> cases = {
        {"stride", "byteStride 4 is smaller than the element size 12",
         [](GltfBuilder& g) { g.doc["bufferViews"][0]["byteStride"] = 4; }},
        {"comptype", "componentType 5121", [](GltfBuilder& g) { g.doc["accessors"][0]["componentType"] = 5121; }},
        {"vec2", "type VEC2, expected VEC3", [](GltfBuilder& g) { g.doc["accessors"][0]["type"] = "VEC2"; }},
        {"normalized", "normalized", [](GltfBuilder& g) { g.doc["accessors"][0]["normalized"] = true; }},
        {"noview", "bufferView 9 does not exist", [](GltfBuilder& g) { g.doc["accessors"][0]["bufferView"] = 9; }},
        {"nomesh", "mesh 4 does not exist", [](GltfBuilder& g) { g.doc["nodes"][0]["mesh"] = 4; }},
        {"nomaterial", "material 3 does not exist",
         [](GltfBuilder& g) { g.doc["meshes"][0]["primitives"][0]["material"] = 3; }},
        {"mode", "invalid mode 9", [](GltfBuilder& g) { g.doc["meshes"][0]["primitives"][0]["mode"] = 9; }},
        {"child", "node 6 does not exist", [](GltfBuilder& g) { g.doc["nodes"][0]["children"] = {6}; }},
        {"twice", "reached twice", [](GltfBuilder& g) { g.doc["scenes"][0]["nodes"] = {0, 0}; }},
        {"scene", "default scene 2 does not exist", [](GltfBuilder& g) { g.doc["scene"] = 2; }},
        {"sparseidx", "sparse index 9",
         [](GltfBuilder& g) {
             uint16_t nine = 9;
             glm::vec3 v(0.0f);
             int iv = g.view(&nine, 2), vv = g.view(&v, 12);
             g.doc["accessors"][0]["sparse"] = {{"count", 1},
                                                {"indices", {{"bufferView", iv}, {"componentType", 5123}}},
                                                {"values", {{"bufferView", vv}}}};
         }},
        {"sparserange", "sparse values: byte range",
         [](GltfBuilder& g) {
             uint16_t one[2] = {1, 2};
             glm::vec3 v(0.0f);
             int iv = g.view(one, 4), vv = g.view(&v, 12);
             g.doc["accessors"][0]["sparse"] = {{"count", 2},
                                                {"indices", {{"bufferView", iv}, {"componentType", 5123}}},
                                                {"values", {{"bufferView", vv}}}};
         }},
        {"hugecount", "exceeds", [](GltfBuilder& g) { g.doc["accessors"][0]["count"] = 4000000000ull; }},
        {"matrix", "/nodes/0/matrix: expected an array of 16 numbers, got 3", [](GltfBuilder& g) { g.doc["nodes"][0]["matrix"] = {1, 0, 0}; }},
        {"imageview", "image 0: bufferView 2 byte range 1000..1004 exceeds buffer 0 length 60",
         [](GltfBuilder& g) {
             g.doc["bufferViews"].push_back({{"buffer", 0}, {"byteOffset", 1000}, {"byteLength", 4}});
             g.doc["images"] = json::array({{{"bufferView", 2}, {"mimeType", "image/png"}}});
         }},
        {"version", "glTF version '1.0' is not supported", [](GltfBuilder& g) { g.doc["asset"]["version"] = "1.0"; }},
        {"negoffset", "bufferView 0: byteOffset -4 is not a non-negative integer",
         [](GltfBuilder& g) { g.doc["bufferViews"][0]["byteOffset"] = -4; }},
        {"negcount", "accessor 0: count -3 is not a non-negative integer",
         [](GltfBuilder& g) { g.doc["accessors"][0]["count"] = -3; }},
        {"datauri", "unsupported data URI",
         [](GltfBuilder& g) {
             g.doc["buffers"] = json::array({{{"uri", "data:text/html,hello"}, {"byteLength", g.bin.size()}}});
         }},
    };
    for (const auto& c : cases) {
        SCOPED_TRACE(c.name);
        GltfBuilder g = trsQuad();
        c.mutate(g);
        expectError(g.write(dir, c.name), c.expected);
    }
}

// ---- canopy info ------------------------------------------------------------------------------

size_t lineCount(const std::string& s) {
    size_t n = 0;
    for (char c : s) n += c == '\n';
    return n + (!s.empty() && s.back() != '\n');
}

TEST_F(Import, CliInfoOnAValidScene) {
    auto r = test::runCanopy("info '" + test::fixturePath("box") + "'");
    EXPECT_EQ(r.exitCode, 0) << r.err;
    EXPECT_NE(r.out.find("triangles: 12\n"), std::string::npos) << r.out; // a cube
    EXPECT_EQ(r.err, "");
}

TEST_F(Import, CliInfoPrintsWarningsToStderr) {
    auto r = test::runCanopy("info '" + test::fixturePath("primitive_modes") + "'");
    EXPECT_EQ(r.exitCode, 0) << r.err;
    EXPECT_EQ(lineCount(r.err), 4u) << r.err;
    EXPECT_NE(r.out.find("triangles: 16\n"), std::string::npos) << r.out;
}

TEST_F(Import, CliInfoOnMalformedScenes) {
    GltfBuilder g = trsQuad();
    g.doc["accessors"][0]["count"] = 5;
    std::string bad = g.write(dir, "clibad");
    std::string badJson = (dir / "clijson.gltf").string();
    std::ofstream(badJson) << "{ nope";
    for (const std::string& p : {bad, badJson}) {
        auto r = test::runCanopy("info '" + p + "'");
        EXPECT_EQ(r.exitCode, 1) << r.err;
        EXPECT_EQ(lineCount(r.err), 1u) << r.err;
        EXPECT_NE(r.err.find(fs::path(p).filename().string()), std::string::npos) << r.err;
        EXPECT_EQ(r.err.rfind("canopy info: ", 0), 0u) << r.err;
    }
}

TEST_F(Import, CliInfoWithoutAScene) {
    auto r = test::runCanopy("info");
    EXPECT_EQ(r.exitCode, 2) << "a usage error";
    EXPECT_EQ(lineCount(r.err), 1u) << r.err;
}

} // namespace
