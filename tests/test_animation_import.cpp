// The importer's animation semantics (engine/scene/gltf_animation.cpp, the dynamic instances) on
// glTF fixtures written by the test: channels, ancestors, deep hierarchies, skins (inverse binds,
// mirroring, normalized weights, two joint sets), morph weights, ignored channels, and the
// one-line errors for malformed animations and skins.
#include <gtest/gtest.h>
#include <cmath>
#include <functional>
#include <string>
#include <vector>
#include <glm/glm.hpp>
#include "engine/scene/animation.h"
#include "engine/scene/scene.h"
#include "import/gltf_fixture.h"
#include "support/animation_fixtures.h"
#include "support/test_support.h"

using namespace canopy;
using namespace canopy::test::import;
using canopy::test::expectVec;

namespace {

// ---- import semantics on fixtures ---------------------------------------------------------------

class AnimationImport : public Import {
protected:
    void SetUp() override {
        dir = test::tempDir(std::string("animation_") + ::testing::UnitTest::GetInstance()->current_test_info()->name());
    }
};

const std::vector<glm::vec3> kTri = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};

// One triangle on node 0 (translated by `at`), animated by a translation channel from (0,0,0)
// to (1,0,0) over one second (LINEAR) unless `animate` is false.
GltfBuilder movingTriangle(bool animate = true) {
    GltfBuilder g;
    int m = g.mesh({{"attributes", {{"POSITION", g.positions(kTri)}}}});
    g.scene({g.node({{"mesh", m}})});
    if (animate) {
        int in = g.floats({0, 1}, "SCALAR", 1), out = g.floats({0, 0, 0, 1, 0, 0}, "VEC3", 3);
        g.doc["animations"] = json::array({{{"name", "Slide"},
                                            {"samplers", json::array({{{"input", in}, {"output", out}}})},
                                            {"channels", json::array({{{"sampler", 0}, {"target", {{"node", 0}, {"path", "translation"}}}}})}}});
    }
    return g;
}

TEST_F(AnimationImport, TranslationChannelMakesADynamicInstance) {
    Scene s = loadScene(movingTriangle().write(dir, "slide"));
    ASSERT_TRUE(s.animated);
    ASSERT_EQ(s.animation.geometry.instances.size(), 1u);
    const DynamicInstance& inst = s.animation.geometry.instances[0];
    EXPECT_EQ(inst.node, 0u);
    EXPECT_EQ(inst.skin, -1);
    EXPECT_EQ(inst.vertexCount, 3u);
    EXPECT_EQ(inst.triangleCount, 1u);
    EXPECT_EQ(s.animation.geometry.corners, (std::vector<uint32_t>{0, 1, 2}));
    EXPECT_TRUE(s.animation.geometry.normals.empty()) << "no NORMAL anywhere";
    EXPECT_TRUE(s.animation.geometry.joints0.empty());
    ASSERT_EQ(s.animation.animations.size(), 1u);
    EXPECT_EQ(s.animation.animations[0].name, "Slide");
    EXPECT_EQ(s.animation.animations[0].duration, 1.0);
    auto p = animatedPositionsReference(s.animation, evaluatePose(s.animation, 0, 0.5));
    expectVec(p[1], {1.5, 0, 0}, 1e-12, "vertex 1 at 0.5 s");
    // No animation: the same triangle is static.
    Scene still = loadScene(movingTriangle(false).write(dir, "still"));
    EXPECT_FALSE(still.animated);
    EXPECT_TRUE(still.animation.geometry.instances.empty());
    EXPECT_EQ(still.triangles[0].v1, s.triangles[0].v1);
}

TEST_F(AnimationImport, AnAnimatedAncestorMovesItsDescendantsOnly) {
    GltfBuilder g;
    int m = g.mesh({{"attributes", {{"POSITION", g.positions(kTri)}}}});
    int leaf = g.node({{"mesh", m}, {"translation", {0, 0, 1}}});
    int mid = g.node({{"children", {leaf}}});
    int animated = g.node({{"children", {mid}}});
    int other = g.node({{"mesh", m}, {"translation", {5, 0, 0}}});
    g.scene({animated, other});
    int in = g.floats({0, 1}, "SCALAR", 1), out = g.floats({0, 0, 0, 0, 1, 0}, "VEC3", 3);
    g.doc["animations"] = json::array({{{"samplers", json::array({{{"input", in}, {"output", out}}})},
                                        {"channels", json::array({{{"sampler", 0}, {"target", {{"node", animated}, {"path", "translation"}}}}})}}});
    Scene s = loadScene(g.write(dir, "ancestor"));
    ASSERT_EQ(s.animation.geometry.instances.size(), 1u);
    EXPECT_EQ(s.animation.geometry.instances[0].node, uint32_t(leaf));
    EXPECT_EQ(s.animation.nodes[size_t(leaf)].parent, mid);
    EXPECT_EQ(s.animation.nodes[size_t(mid)].parent, animated);
    EXPECT_EQ(s.animation.nodes[size_t(animated)].parent, -1);
    EXPECT_EQ(s.triangles[0].v0, glm::vec3(0, 0, 1));
    EXPECT_EQ(s.triangles[1].v0, glm::vec3(5, 0, 0)) << "the static node's triangle, flattened as before";
    auto p = animatedPositionsReference(s.animation, evaluatePose(s.animation, 0, 1.0));
    expectVec(p[0], {0, 1, 1}, 1e-12, "moved with the ancestor");
}

TEST_F(AnimationImport, HierarchyDeeperThan64ThroughTheImporter) {
    GltfBuilder g;
    int m = g.mesh({{"attributes", {{"POSITION", g.positions(kTri)}}}});
    int child = g.node({{"mesh", m}, {"translation", {1, 0, 0}}});
    for (int i = 1; i < 100; ++i) child = g.node({{"children", {child}}, {"translation", {1, 0, 0}}});
    g.scene({child});
    int in = g.floats({0, 2}, "SCALAR", 1), out = g.floats({1, 0, 0, 21, 0, 0}, "VEC3", 3);
    g.doc["animations"] = json::array({{{"samplers", json::array({{{"input", in}, {"output", out}}})},
                                        {"channels", json::array({{{"sampler", 0}, {"target", {{"node", child}, {"path", "translation"}}}}})}}});
    Scene s = loadScene(g.write(dir, "deep"));
    ASSERT_EQ(s.animation.geometry.instances.size(), 1u);
    EXPECT_EQ(s.triangles[0].v0, glm::vec3(100, 0, 0)) << "100 nested translations by 1";
    auto p = animatedPositionsReference(s.animation, evaluatePose(s.animation, 0, 1.0));
    expectVec(p[0], {110, 0, 0}, 1e-9, "the root at 11 halfway");
}

// A triangle skinned by joints A (node 1) and B (node 2); the mesh node 0 is translated by 100
// (ignored by skinning). Joints/weights as given, inverse binds identity unless `ibm`.
GltfBuilder skinnedTriangle(const std::vector<uint8_t>& joints, const std::vector<float>& weights,
                            const json& jointA = {{"translation", {1, 0, 0}}}, bool ibm = true) {
    GltfBuilder g;
    int pos = g.positions(kTri);
    int j = g.attribute(joints, 5121, 3, "VEC4");
    int w = g.floats(weights, "VEC4", 4);
    int m = g.mesh({{"attributes", {{"POSITION", pos}, {"JOINTS_0", j}, {"WEIGHTS_0", w}}}});
    int node = g.node({{"mesh", m}, {"skin", 0}, {"translation", {100, 0, 0}}});
    json a = jointA;
    int ja = g.node(a);
    int jb = g.node({{"translation", {0, 2, 0}}});
    g.scene({node, ja, jb});
    json skin = {{"joints", {ja, jb}}};
    if (ibm) {
        std::vector<float> id(32, 0.0f);
        for (int k = 0; k < 2; ++k)
            for (int d = 0; d < 4; ++d) id[size_t(16 * k + 5 * d)] = 1.0f;
        skin["inverseBindMatrices"] = g.attribute(id, 5126, 2, "MAT4");
    }
    g.doc["skins"] = json::array({skin});
    return g;
}

TEST_F(AnimationImport, SkinnedTrianglesAtRestIgnoreTheNodeTransform) {
    // Every vertex half on A (+ (1,0,0)) and half on B (+ (0,2,0)): moved by (0.5, 1, 0).
    Scene s = loadScene(skinnedTriangle({0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0}, {0.5f, 0.5f, 0, 0, 0.5f, 0.5f, 0, 0, 0.5f, 0.5f, 0, 0})
                            .write(dir, "skinned"));
    EXPECT_FALSE(s.animated) << "a skin, but no animation";
    ASSERT_EQ(s.animation.geometry.instances.size(), 1u);
    const DynamicInstance& inst = s.animation.geometry.instances[0];
    EXPECT_EQ(inst.skin, 0);
    EXPECT_EQ(inst.jointSets, 1u);
    ASSERT_EQ(s.animation.skins.size(), 1u);
    EXPECT_EQ(s.animation.skins[0].joints, (std::vector<uint32_t>{1, 2}));
    EXPECT_EQ(s.animation.geometry.joints0[0], glm::uvec4(0, 1, 0, 0));
    EXPECT_EQ(s.animation.geometry.weights0[2], glm::vec4(0.5f, 0.5f, 0, 0));
    EXPECT_TRUE(s.animation.geometry.joints1.empty());
    expectNear(s.triangles[0].v0, {0.5f, 1, 0}, 0, "v0");
    expectNear(s.triangles[0].v1, {1.5f, 1, 0}, 0, "v1");
    expectNear(s.triangles[0].v2, {0.5f, 2, 0}, 0, "v2");
    // Without inverseBindMatrices: identity, the same triangle.
    Scene noIbm = loadScene(skinnedTriangle({0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0}, {0.5f, 0.5f, 0, 0, 0.5f, 0.5f, 0, 0, 0.5f, 0.5f, 0, 0},
                                            {{"translation", {1, 0, 0}}}, false)
                                .write(dir, "noibm"));
    EXPECT_EQ(noIbm.triangles[0].v1, s.triangles[0].v1);
}

TEST_F(AnimationImport, SkinMirroredByItsFirstJointFlipsTheWinding) {
    // All weight on A, which mirrors x: the node (translation only) would not flip, the skin does.
    const std::vector<uint8_t> j = {0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0};
    const std::vector<float> w = {1, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0};
    Scene s = loadScene(skinnedTriangle(j, w, {{"scale", {-1, 1, 1}}}).write(dir, "mirror"));
    EXPECT_EQ(s.animation.geometry.corners, (std::vector<uint32_t>{0, 2, 1}));
    expectNear(s.triangles[0].v1, {0, 1, 0}, 0, "v1 is vertex 2");
    expectNear(s.triangles[0].v2, {-1, 0, 0}, 0, "v2 is vertex 1, mirrored");
    const glm::vec3 n = glm::cross(s.triangles[0].v1 - s.triangles[0].v0, s.triangles[0].v2 - s.triangles[0].v0);
    EXPECT_GT(n.z, 0.0f) << "still counter-clockwise seen from +z, as the unmirrored triangle";
    Scene plain = loadScene(skinnedTriangle(j, w).write(dir, "plain"));
    EXPECT_EQ(plain.animation.geometry.corners, (std::vector<uint32_t>{0, 1, 2}));
}

TEST_F(AnimationImport, NormalizedWeightsAndTwoJointSets) {
    GltfBuilder g = skinnedTriangle({0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0}, {0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0});
    // WEIGHTS_0 as normalized UNSIGNED_BYTE (A 51/255 = 0.2), JOINTS_1/WEIGHTS_1 (B 0.8 as USHORT).
    std::vector<uint8_t> w0 = {51, 0, 0, 0, 51, 0, 0, 0, 51, 0, 0, 0};
    std::vector<uint16_t> w1 = {0, 52428, 0, 0, 0, 52428, 0, 0, 0, 52428, 0, 0};
    std::vector<uint8_t> j1 = {0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0};
    auto& attrs = g.doc["meshes"][0]["primitives"][0]["attributes"];
    attrs["WEIGHTS_0"] = g.attribute(w0, 5121, 3, "VEC4", true);
    attrs["JOINTS_1"] = g.attribute(j1, 5121, 3, "VEC4");
    attrs["WEIGHTS_1"] = g.attribute(w1, 5123, 3, "VEC4", true);
    Scene s = loadScene(g.write(dir, "sets"));
    const auto& geo = s.animation.geometry;
    ASSERT_EQ(geo.instances.size(), 1u);
    EXPECT_EQ(geo.instances[0].jointSets, 2u);
    EXPECT_FLOAT_EQ(geo.weights0[0].x, 0.2f);
    EXPECT_FLOAT_EQ(geo.weights1[0].y, 52428.0f / 65535.0f);
    // 0.2 * (1, 0, 0) + 0.8 * (0, 2, 0) (sum 1: the weights as stored, not renormalised).
    expectNear(s.triangles[0].v0, {0.2f, 2.0f * 52428.0f / 65535.0f, 0}, 1e-6f, "v0");
}

// One triangle with one morph target: POSITION delta (0, 0, 1) on vertex 1 as a sparse
// accessor without a bufferView; the mesh's weights and the node's as given.
GltfBuilder morphTriangle(const json& meshWeights, const json& nodeWeights) {
    GltfBuilder g;
    int pos = g.positions(kTri);
    std::vector<uint16_t> index = {1};
    std::vector<float> value = {0, 0, 1};
    int iv = g.view(index.data(), 2), vv = g.view(value.data(), 12);
    int delta = g.accessor({{"componentType", 5126},
                            {"count", 3},
                            {"type", "VEC3"},
                            {"sparse", {{"count", 1},
                                        {"indices", {{"bufferView", iv}, {"componentType", 5123}}},
                                        {"values", {{"bufferView", vv}}}}}});
    json mesh = {{"primitives", json::array({{{"attributes", {{"POSITION", pos}}}, {"targets", json::array({{{"POSITION", delta}}})}}})}};
    if (!meshWeights.is_null()) mesh["weights"] = meshWeights;
    g.doc["meshes"].push_back(mesh);
    json node = {{"mesh", 0}};
    if (!nodeWeights.is_null()) node["weights"] = nodeWeights;
    g.scene({g.node(node)});
    return g;
}

TEST_F(AnimationImport, MorphWeightsAtRest) {
    Scene zero = loadScene(morphTriangle(nullptr, nullptr).write(dir, "zero"));
    EXPECT_TRUE(zero.animation.geometry.instances.empty()) << "zero weights, not animated: static";
    EXPECT_EQ(zero.animation.nodes[0].weights, (std::vector<double>{0.0})) << "zeros sized by the targets";
    EXPECT_EQ(zero.triangles[0].v1, glm::vec3(1, 0, 0));
    Scene mesh = loadScene(morphTriangle({0.5}, nullptr).write(dir, "mesh"));
    ASSERT_EQ(mesh.animation.geometry.instances.size(), 1u) << "non-zero mesh weights: dynamic";
    EXPECT_FALSE(mesh.animated) << "but nothing animates";
    EXPECT_EQ(mesh.animation.geometry.instances[0].targetCount, 1u);
    EXPECT_EQ(mesh.animation.geometry.positionDeltas[1], glm::vec3(0, 0, 1)) << "sparse delta";
    EXPECT_EQ(mesh.triangles[0].v1, glm::vec3(1, 0, 0.5f));
    Scene node = loadScene(morphTriangle({0.5}, {2.0}).write(dir, "node"));
    EXPECT_EQ(node.animation.nodes[0].weights, (std::vector<double>{2.0})) << "the node's weights win";
    EXPECT_EQ(node.triangles[0].v1, glm::vec3(1, 0, 2));
    // Animated weights from zero: dynamic, the rest triangle unmorphed.
    GltfBuilder g = morphTriangle(nullptr, nullptr);
    int in = g.floats({0, 1}, "SCALAR", 1), out = g.floats({0, 1}, "SCALAR", 1);
    g.doc["animations"] = json::array({{{"samplers", json::array({{{"input", in}, {"output", out}}})},
                                        {"channels", json::array({{{"sampler", 0}, {"target", {{"node", 0}, {"path", "weights"}}}}})}}});
    Scene animated = loadScene(g.write(dir, "animated"));
    ASSERT_TRUE(animated.animated);
    EXPECT_EQ(animated.triangles[0].v1, glm::vec3(1, 0, 0));
    auto p = animatedPositionsReference(animated.animation, evaluatePose(animated.animation, 0, 0.25));
    expectVec(p[1], {1, 0, 0.25}, 1e-7, "weight 0.25");
}

TEST_F(AnimationImport, NormalizedRotationOutput) {
    GltfBuilder g = movingTriangle(false);
    int in = g.floats({0, 1}, "SCALAR", 1);
    // Identity, then 180 degrees about z as normalized SHORT (0, 0, 32767, 0).
    std::vector<int16_t> q = {0, 0, 0, 32767, 0, 0, 32767, 0};
    int out = g.attribute(q, 5122, 2, "VEC4", true);
    g.doc["animations"] = json::array({{{"samplers", json::array({{{"input", in}, {"output", out}, {"interpolation", "STEP"}}})},
                                        {"channels", json::array({{{"sampler", 0}, {"target", {{"node", 0}, {"path", "rotation"}}}}})}}});
    Scene s = loadScene(g.write(dir, "rot"));
    auto p = animatedPositionsReference(s.animation, evaluatePose(s.animation, 0, 1.0));
    expectVec(p[1], {-1, 0, 0}, 1e-9, "vertex 1 turned half round");
}

TEST_F(AnimationImport, ChannelsThatAreIgnoredWithAWarning) {
    GltfBuilder g = movingTriangle();
    g.doc["nodes"][0]["matrix"] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
    Scene s = loadScene(g.write(dir, "matrix"));
    EXPECT_FALSE(s.animated) << "the only channel is dropped";
    EXPECT_TRUE(s.animation.geometry.instances.empty());
    EXPECT_TRUE(s.animation.animations[0].channels.empty());
    ASSERT_EQ(s.warnings.size(), 1u);
    EXPECT_NE(s.warnings[0].find("has a matrix"), std::string::npos) << s.warnings[0];
    EXPECT_NE(s.warnings[0].find("matrix.gltf"), std::string::npos) << s.warnings[0];
    GltfBuilder p = movingTriangle();
    p.doc["animations"][0]["channels"][0]["target"]["path"] = "pointer";
    Scene ps = loadScene(p.write(dir, "pointer"));
    EXPECT_FALSE(ps.animated);
    ASSERT_EQ(ps.warnings.size(), 1u);
    EXPECT_NE(ps.warnings[0].find("'pointer'"), std::string::npos) << ps.warnings[0];
}

TEST_F(AnimationImport, JointsOutsideTheRenderedSceneKeepTheirParents) {
    // Joint A is a child of node 3, which no scene lists (translated by (0, 0, 5)).
    GltfBuilder g = skinnedTriangle({0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0}, {1, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0});
    g.node({{"children", {1}}, {"translation", {0, 0, 5}}});
    g.scene({0, 2});
    Scene s = loadScene(g.write(dir, "outside"));
    EXPECT_EQ(s.animation.nodes[1].parent, 3);
    expectNear(s.triangles[0].v0, {1, 0, 5}, 0, "joint A's world includes its parent's translation");
}

// ---- malformed animation data: one line naming the file ----------------------------------------

TEST_F(AnimationImport, MalformedAnimations) {
    struct Case {
        const char* name;
        std::function<void(GltfBuilder&)> edit;
        const char* expected;
    };
    auto setInput = [](GltfBuilder& g, std::vector<float> t) { g.doc["animations"][0]["samplers"][0]["input"] = g.floats(t, "SCALAR", 1); };
    auto setOutput = [](GltfBuilder& g, std::vector<float> v, const char* type, size_t n) {
        g.doc["animations"][0]["samplers"][0]["output"] = g.floats(v, type, n);
    };
    auto channel = [](GltfBuilder& g) -> json& { return g.doc["animations"][0]["channels"][0]; };
    const std::vector<Case> cases = {
        {"decreasing", [&](GltfBuilder& g) { setInput(g, {0, 1, 0.5f}), setOutput(g, std::vector<float>(9, 0), "VEC3", 3); },
         "animation 0 'Slide' sampler 0: input times are not strictly increasing (key 2: 0.5 after 1)"},
        {"repeated", [&](GltfBuilder& g) { setInput(g, {0, 1, 1}), setOutput(g, std::vector<float>(9, 0), "VEC3", 3); },
         "not strictly increasing"},
        {"nan_time", [&](GltfBuilder& g) { setInput(g, {0, std::nanf("")}); }, "non-finite"},
        {"count", [&](GltfBuilder& g) { setOutput(g, {0, 0, 0, 1, 0, 0, 2, 0, 0}, "VEC3", 3); },
         "animation 0 'Slide' sampler 0: output has 3 elements, expected 2 (2 input times)"},
        {"cubic_count", [&](GltfBuilder& g) { g.doc["animations"][0]["samplers"][0]["interpolation"] = "CUBICSPLINE"; },
         "output has 2 elements, expected 6 (2 input times x 3 (CUBICSPLINE))"},
        {"interpolation", [&](GltfBuilder& g) { g.doc["animations"][0]["samplers"][0]["interpolation"] = "SMOOTH"; },
         "sampler 0: interpolation 'SMOOTH' is not LINEAR, STEP or CUBICSPLINE"},
        {"path", [&](GltfBuilder& g) { channel(g)["target"]["path"] = "colour"; },
         "animation 0 'Slide' channel 0: target path 'colour' is not translation, rotation, scale or weights"},
        {"sampler_index", [&](GltfBuilder& g) { channel(g)["sampler"] = 3; }, "channel 0: sampler 3 does not exist"},
        {"node_index", [&](GltfBuilder& g) { channel(g)["target"]["node"] = 9; }, "channel 0: target node 9 does not exist"},
        {"rotation_vec3", [&](GltfBuilder& g) { channel(g)["target"]["path"] = "rotation"; }, "type VEC3, expected VEC4"},
        {"rotation_zero", [&](GltfBuilder& g) { channel(g)["target"]["path"] = "rotation"; setOutput(g, {0, 0, 0, 1, 0, 0, 0, 0}, "VEC4", 4); },
         "sampler 0: output key 1 is a zero quaternion"},
        {"input_type", [&](GltfBuilder& g) {
             std::vector<uint16_t> t = {0, 1};
             g.doc["animations"][0]["samplers"][0]["input"] = g.attribute(t, 5123, 2, "SCALAR");
         }, "componentType 5123 (UNSIGNED_SHORT), expected 5126 (FLOAT)"},
        {"weights_without_targets", [&](GltfBuilder& g) { channel(g)["target"]["path"] = "weights"; },
         "channel 0: animates the weights of node 0, which has no morph targets"},
    };
    for (const Case& c : cases) {
        SCOPED_TRACE(c.name);
        GltfBuilder g = movingTriangle();
        c.edit(g);
        expectError(g.write(dir, c.name), c.expected);
    }
}

TEST_F(AnimationImport, MalformedSkins) {
    const std::vector<uint8_t> j = {0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0};
    const std::vector<float> w = {1, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0};
    struct Case {
        const char* name;
        std::function<void(GltfBuilder&)> edit;
        const char* expected;
    };
    const std::vector<Case> cases = {
        {"joint_index", [&](GltfBuilder& g) {
             std::vector<uint8_t> bad = {0, 1, 0, 0, 0, 5, 0, 0, 0, 1, 0, 0};
             g.doc["meshes"][0]["primitives"][0]["attributes"]["JOINTS_0"] = g.attribute(bad, 5121, 3, "VEC4");
         }, "JOINTS_0 of mesh 0 primitive 0: vertex 1 names joint 5, but skin 0 has 2 joints"},
        {"joint_node", [&](GltfBuilder& g) { g.doc["skins"][0]["joints"][1] = 42; }, "skin 0: joint 1 is node 42, which does not exist"},
        {"ibm_short", [&](GltfBuilder& g) {
             std::vector<float> one(16, 0.0f);
             g.doc["skins"][0]["inverseBindMatrices"] = g.attribute(one, 5126, 1, "MAT4");
         }, "skin 0: inverseBindMatrices has 1 matrices for 2 joints"},
        {"ibm_type", [&](GltfBuilder& g) {
             std::vector<float> v(6, 0.0f);
             g.doc["skins"][0]["inverseBindMatrices"] = g.attribute(v, 5126, 2, "VEC3");
         }, "type VEC3, expected MAT4"},
        {"no_joints_attribute", [&](GltfBuilder& g) { g.doc["meshes"][0]["primitives"][0]["attributes"].erase("JOINTS_0"); },
         "node 0 has skin 0 but mesh 0 primitive 0 has no JOINTS_0"},
        {"skin_index", [&](GltfBuilder& g) { g.doc["nodes"][0]["skin"] = 4; }, "node 0: skin 4 does not exist"},
        {"weights_type", [&](GltfBuilder& g) {
             std::vector<uint8_t> bad(12, 0);
             g.doc["meshes"][0]["primitives"][0]["attributes"]["WEIGHTS_0"] = g.attribute(bad, 5121, 3, "VEC4");
         }, "must be normalized"},
        {"joints_float", [&](GltfBuilder& g) {
             g.doc["meshes"][0]["primitives"][0]["attributes"]["JOINTS_0"] = g.floats(std::vector<float>(12, 0.0f), "VEC4", 4);
         }, "componentType 5126 (FLOAT), expected 5121 (UNSIGNED_BYTE) or 5123 (UNSIGNED_SHORT)"},
    };
    for (const Case& c : cases) {
        SCOPED_TRACE(c.name);
        GltfBuilder g = skinnedTriangle(j, w);
        c.edit(g);
        expectError(g.write(dir, c.name), c.expected);
    }
    // Morph weights that do not match the targets.
    expectError(morphTriangle({0.5, 0.5}, nullptr).write(dir, "mesh_weights"), "mesh 0: weights has 2 values, expected 1");
    expectError(morphTriangle(nullptr, {1.0, 2.0}).write(dir, "node_weights"), "node 0: weights has 2 values, expected 1");
}

} // namespace
