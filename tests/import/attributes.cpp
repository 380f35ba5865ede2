// Per-triangle attributes through the importer: NORMAL to world space by the inverse transpose,
// face normals where a primitive has none, COLOR_0 and TEXCOORD_n decoding, and which arrays a
// scene gets at all.
#include <glm/gtc/quaternion.hpp>
#include "gltf_fixture.h"

namespace canopy::test::import {
namespace {

glm::vec3 faceNormal(const gpu::Triangle& t) { return glm::normalize(glm::cross(t.v1 - t.v0, t.v2 - t.v0)); }

} // namespace

TEST_F(Import, NormalsFollowTheInverseTransposeAndStayPerpendicular) {
    // A slanted triangle whose vertex normals are its local face normal; node 0 scales it
    // non-uniformly (and rotates it), node 1 mirrors it. A second primitive has no NORMAL.
    const std::vector<glm::vec3> p = {{0, 0, 0}, {1, 0, 1}, {0, 1, 1}};
    const glm::vec3 n = glm::normalize(glm::cross(p[1] - p[0], p[2] - p[0])); // (-1, -1, 1) / sqrt 3
    GltfBuilder g;
    int pos = g.positions(p);
    int nrm = g.attribute(std::vector<glm::vec3>(3, n), 5126, 3, "VEC3");
    json withNormals = {{"attributes", {{"POSITION", pos}, {"NORMAL", nrm}}}};
    json without = {{"attributes", {{"POSITION", pos}}}};
    g.doc["meshes"].push_back({{"primitives", {withNormals, without}}});
    int stretched = g.node({{"mesh", 0}, {"scale", {1, 5, 0.25}}, {"rotation", {0, 0.38268343, 0, 0.92387953}}});
    int mirrored = g.node({{"mesh", 0}, {"scale", {-2, 1, 1}}});
    g.scene({stretched, mirrored});
    Scene s = loadScene(g.write(dir, "normals"));
    ASSERT_EQ(s.triangles.size(), 4u);
    ASSERT_EQ(s.normals.size(), 4u);
    EXPECT_TRUE(s.features.normals);
    for (size_t t = 0; t < 4; ++t) {
        SCOPED_TRACE(t);
        const gpu::Triangle& tri = s.triangles[t];
        const gpu::TriangleNormals& tn = s.normals[t];
        glm::vec3 face = faceNormal(tri);
        for (const glm::vec3& c : {tn.a, tn.b, tn.c}) {
            EXPECT_NEAR(glm::length(c), 1.0f, 1e-6f);
            EXPECT_NEAR(glm::dot(c, tri.v1 - tri.v0), 0.0f, 1e-5f) << "perpendicular to the world edges";
            EXPECT_NEAR(glm::dot(c, tri.v2 - tri.v0), 0.0f, 1e-5f);
            // The emitted winding (swapped under the mirror) faces the way the normals point.
            expectNear(c, face, 1e-5f, "the face normal of the emitted winding");
        }
    }
    // The stretched normal is not the local one rotated: the scale changed its direction.
    glm::vec3 rotated = glm::quat(0.92387953f, 0.0f, 0.38268343f, 0.0f) * n;
    EXPECT_GT(glm::length(s.normals[0].a - rotated), 0.1f);
}

TEST_F(Import, VertexColorsAsNormalizedUbyteVec3) {
    GltfBuilder g;
    quadScene(g, {-1, -1}); // two primitives: only the first gets COLOR_0
    const std::vector<uint8_t> rgb = {255, 0, 0, 0, 255, 0, 0, 0, 255, 51, 102, 204}; // 4 x VEC3
    int c = g.attribute(rgb, 5121, 4, "VEC3", true);
    g.doc["meshes"][0]["primitives"][0]["attributes"]["COLOR_0"] = c;
    Scene s = loadScene(g.write(dir, "colors"));
    ASSERT_EQ(s.colors.size(), 4u);
    EXPECT_TRUE(s.features.vertexColors);
    const glm::vec4 v[4] = {{1, 0, 0, 1}, {0, 1, 0, 1}, {0, 0, 1, 1}, {0.2f, 0.4f, 0.8f, 1}};
    // Triangles 0, 1 are indices 0 1 2 and 2 1 3; alpha 1 from VEC3.
    EXPECT_EQ(s.colors[0].a, v[0]);
    EXPECT_EQ(s.colors[0].b, v[1]);
    EXPECT_EQ(s.colors[0].c, v[2]);
    EXPECT_EQ(s.colors[1].a, v[2]);
    EXPECT_EQ(s.colors[1].b, v[1]);
    EXPECT_EQ(s.colors[1].c, v[3]);
    for (size_t t : {size_t(2), size_t(3)})
        for (const glm::vec4& x : {s.colors[t].a, s.colors[t].b, s.colors[t].c}) EXPECT_EQ(x, glm::vec4(1.0f)) << t;
    EXPECT_TRUE(s.normals.empty()) << "no primitive has NORMAL";
    EXPECT_FALSE(s.features.normals);
}

TEST_F(Import, TexCoordSetsOnlyWhereATextureReadsThem) {
    auto build = [&](const std::string& name, int texCoord, bool textured) {
        GltfBuilder g;
        if (textured) {
            int tex = g.texture(g.image({{"uri", dataUri("image/png", pngBytes(1, 1, {9, 8, 7, 255}))}}));
            g.material({{"pbrMetallicRoughness", {{"baseColorTexture", {{"index", tex}, {"texCoord", texCoord}}}}}});
        } else {
            g.material(json::object());
        }
        quadScene(g, {0});
        return loadScene(g.write(dir, name));
    };
    Scene none = build("none", 0, false);
    EXPECT_TRUE(none.uv0.empty());
    EXPECT_TRUE(none.uv1.empty());
    Scene set0 = build("set0", 0, true);
    ASSERT_EQ(set0.uv0.size(), 2u);
    EXPECT_TRUE(set0.uv1.empty()) << "TEXCOORD_1 exists but nothing reads it";
    EXPECT_EQ(set0.uv0[1].a, glm::vec2(0, 1));
    EXPECT_EQ(set0.uv0[1].b, glm::vec2(1, 0));
    EXPECT_EQ(set0.uv0[1].c, glm::vec2(1, 1));
    Scene set1 = build("set1", 1, true);
    EXPECT_TRUE(set1.uv0.empty());
    ASSERT_EQ(set1.uv1.size(), 2u);
    // TEXCOORD_1 is normalized UNSIGNED_SHORT: (65535, 0) (0, 0) (65535, 32768) (0, 32768) / 65535.
    const float half = float(32768.0 / 65535.0);
    EXPECT_EQ(set1.uv1[0].a, glm::vec2(1, 0));
    EXPECT_EQ(set1.uv1[0].b, glm::vec2(0, 0));
    EXPECT_EQ(set1.uv1[0].c, glm::vec2(1, half));
    EXPECT_EQ(set1.uv1[1].c, glm::vec2(0, half));
    EXPECT_TRUE(set1.warnings.empty());
}

TEST_F(Import, MissingTexCoordSetIsZerosAndAWarning) {
    GltfBuilder g;
    int tex = g.texture(g.image({{"uri", dataUri("image/png", pngBytes(1, 1, {9, 8, 7, 255}))}}));
    g.material({{"pbrMetallicRoughness", {{"baseColorTexture", {{"index", tex}}}}}});
    quadScene(g, {0, -1});
    g.doc["meshes"][0]["primitives"][0]["attributes"].erase("TEXCOORD_0");
    Scene s = loadScene(g.write(dir, "nouv"));
    ASSERT_EQ(s.uv0.size(), 4u);
    EXPECT_EQ(s.uv0[0].b, glm::vec2(0.0f));
    EXPECT_EQ(s.uv0[3].c, glm::vec2(1.0f)) << "the untextured primitive keeps its TEXCOORD_0";
    ASSERT_EQ(s.warnings.size(), 1u);
    EXPECT_NE(s.warnings[0].find("mesh 0 'Quad' primitive 0: its material reads TEXCOORD_0"), std::string::npos)
        << s.warnings[0];
}

} // namespace canopy::test::import
