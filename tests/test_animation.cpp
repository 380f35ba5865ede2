// Animation on the CPU (engine/scene/animation.cpp, gltf_animation.cpp and the importer's dynamic
// instances), without a GPU: evaluatePose against values worked out by hand (LINEAR, STEP,
// CUBICSPLINE with tangents, clamping, single keys, slerp and its shortest arc, weights), deep
// hierarchies, skinning and morphing by hand, the real animated scenes of ../shared/scenes (rest
// triangles equal the CPU reference, vertices move later), fixtures for import semantics, the
// malformed-animation errors, and `canopy info --animation/--time`.
#include <gtest/gtest.h>
#include <cmath>
#include <functional>
#include <string>
#include <vector>
#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>
#include "engine/core/error.h"
#include "engine/scene/animation.h"
#include "engine/scene/scene.h"
#include "import/gltf_fixture.h"
#include "support/test_support.h"

using namespace canopy;
using namespace canopy::test::import;

namespace {

constexpr double kPi = 3.14159265358979323846;

AnimationSampler makeSampler(Interpolation mode, std::vector<double> times, std::vector<double> values, uint32_t components) {
    AnimationSampler s;
    s.interpolation = mode;
    s.times = std::move(times);
    s.values = std::move(values);
    s.components = components;
    return s;
}

// One node (plus `extra` more, roots), one animation with one channel on node 0.
SceneAnimation oneChannel(ChannelPath path, AnimationSampler s, size_t nodes = 1) {
    SceneAnimation a;
    a.nodes.resize(nodes);
    Animation anim;
    anim.name = "one";
    anim.samplers.push_back(std::move(s));
    anim.channels.push_back({0, 0, path});
    anim.duration = anim.samplers[0].times.back();
    a.animations.push_back(anim);
    return a;
}

glm::dvec3 translationOf(const glm::dmat4& m) { return glm::dvec3(m[3]); }

void expectVec(const glm::dvec3& got, const glm::dvec3& want, double tol, const std::string& what) {
    EXPECT_NEAR(got.x, want.x, tol) << what;
    EXPECT_NEAR(got.y, want.y, tol) << what;
    EXPECT_NEAR(got.z, want.z, tol) << what;
}

glm::dvec3 translationAt(const SceneAnimation& a, double t) { return translationOf(evaluatePose(a, 0, t).world[0]); }

// ---- sampling ---------------------------------------------------------------------------------

TEST(Animation, LinearTranslationAndClamping) {
    SceneAnimation a = oneChannel(ChannelPath::Translation,
                                  makeSampler(Interpolation::Linear, {1, 2, 4}, {0, 0, 0, 1, 2, 3, 3, 2, 1}, 3));
    expectVec(translationAt(a, 1.5), {0.5, 1, 1.5}, 1e-12, "halfway through the first interval");
    expectVec(translationAt(a, 3.0), {2, 2, 2}, 1e-12, "halfway through the second");
    expectVec(translationAt(a, 2.0), {1, 2, 3}, 1e-12, "on a key");
    expectVec(translationAt(a, 0.0), {0, 0, 0}, 0, "before the first key: the first value");
    expectVec(translationAt(a, -5.0), {0, 0, 0}, 0, "long before");
    expectVec(translationAt(a, 4.0), {3, 2, 1}, 0, "on the last key");
    expectVec(translationAt(a, 100.0), {3, 2, 1}, 0, "after the last key: the last value (no looping)");
}

TEST(Animation, StepHoldsEachKey) {
    SceneAnimation a = oneChannel(ChannelPath::Scale,
                                  makeSampler(Interpolation::Step, {0, 1, 2}, {1, 1, 1, 2, 2, 2, 3, 3, 3}, 3));
    auto scaleAt = [&](double t) { return evaluatePose(a, 0, t).world[0][0][0]; };
    EXPECT_EQ(scaleAt(0.0), 1.0);
    EXPECT_EQ(scaleAt(0.999), 1.0);
    EXPECT_EQ(scaleAt(1.0), 2.0);
    EXPECT_EQ(scaleAt(1.5), 2.0);
    EXPECT_EQ(scaleAt(2.0), 3.0);
    EXPECT_EQ(scaleAt(7.0), 3.0);
}

TEST(Animation, CubicSplineUsesScaledTangents) {
    // Keys at 1 and 3 (dt = 2): in-tangent a, value v, out-tangent b per key, x only.
    //   key 0: a0 = 9 (never used), v0 = 1, b0 = 2;  key 1: a1 = -1, v1 = 5, b1 = 9 (never used)
    // p(s) = (2s^3-3s^2+1) v0 + (s^3-2s^2+s) dt b0 + (-2s^3+3s^2) v1 + (s^3-s^2) dt a1
    // s = 0.5:  0.5*1 + 0.125*2*2 + 0.5*5 + (-0.125)*2*(-1) = 3.75
    // s = 0.25: 0.84375*1 + 0.140625*4 + 0.15625*5 + (-0.046875)*(-2) = 2.28125
    SceneAnimation a = oneChannel(
        ChannelPath::Translation,
        makeSampler(Interpolation::CubicSpline, {1, 3}, {9, 0, 0, 1, 0, 0, 2, 0, 0, -1, 0, 0, 5, 0, 0, 9, 0, 0}, 3));
    EXPECT_NEAR(translationAt(a, 2.0).x, 3.75, 1e-12);
    EXPECT_NEAR(translationAt(a, 1.5).x, 2.28125, 1e-12);
    EXPECT_EQ(translationAt(a, 0.0).x, 1.0) << "before the first key: its value, not its in-tangent";
    EXPECT_EQ(translationAt(a, 1.0).x, 1.0);
    EXPECT_EQ(translationAt(a, 3.0).x, 5.0);
    EXPECT_EQ(translationAt(a, 10.0).x, 5.0) << "after the last key: its value, not its out-tangent";
    // Zero tangents: the smoothstep between the values.
    SceneAnimation flat = oneChannel(
        ChannelPath::Translation,
        makeSampler(Interpolation::CubicSpline, {0, 1}, {0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 4, 0, 0, 0, 0, 0}, 3));
    EXPECT_NEAR(translationAt(flat, 0.25).x, 4 * (3 * 0.0625 - 2 * 0.015625), 1e-12);
}

TEST(Animation, CubicSplineRotationIsNormalised) {
    const double c = std::cos(kPi / 4), s = std::sin(kPi / 4); // 90 degrees about z: (0, 0, s, c)
    // Tangents of 1 on w make the Hermite result longer than 1: it must come back normalised.
    SceneAnimation a = oneChannel(ChannelPath::Rotation,
                                  makeSampler(Interpolation::CubicSpline, {0, 1},
                                              {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, s, c, 0, 0, 0, 1}, 4));
    glm::dmat3 r(evaluatePose(a, 0, 0.5).world[0]);
    EXPECT_NEAR(glm::determinant(r), 1.0, 1e-12) << "a rotation, not a scaled one";
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(glm::length(r[i]), 1.0, 1e-12);
}

TEST(Animation, SingleKeyIsConstant) {
    SceneAnimation a = oneChannel(ChannelPath::Translation, makeSampler(Interpolation::Linear, {2}, {7, 8, 9}, 3));
    for (double t : {0.0, 2.0, 5.0}) expectVec(translationAt(a, t), {7, 8, 9}, 0, "t = " + std::to_string(t));
    SceneAnimation cubic = oneChannel(ChannelPath::Translation,
                                      makeSampler(Interpolation::CubicSpline, {2}, {1, 1, 1, 7, 8, 9, 3, 3, 3}, 3));
    for (double t : {0.0, 2.0, 5.0}) expectVec(translationAt(cubic, t), {7, 8, 9}, 0, "cubic, t = " + std::to_string(t));
}

glm::dvec3 rotatedX(const SceneAnimation& a, double t) { return glm::dmat3(evaluatePose(a, 0, t).world[0]) * glm::dvec3(1, 0, 0); }

TEST(Animation, SlerpHalfwayAndTheShortestArc) {
    const double c = std::cos(kPi / 4), s = std::sin(kPi / 4);
    // Identity to 90 degrees about z: halfway is 45 degrees, x goes to (cos 45, sin 45, 0).
    SceneAnimation a = oneChannel(ChannelPath::Rotation,
                                  makeSampler(Interpolation::Linear, {0, 1}, {0, 0, 0, 1, 0, 0, s, c}, 4));
    expectVec(rotatedX(a, 0.5), {c, s, 0}, 1e-12, "slerp at 0.5");
    // A quarter of the way: 22.5 degrees (slerp, not a normalised lerp: lerp would give 23.9).
    expectVec(rotatedX(a, 0.25), {std::cos(kPi / 8), std::sin(kPi / 8), 0}, 1e-12, "slerp at 0.25");
    // The same end rotation written as the negated quaternion (dot < 0): still the short way,
    // 45 degrees at 0.5, not -135 degrees.
    SceneAnimation neg = oneChannel(ChannelPath::Rotation,
                                    makeSampler(Interpolation::Linear, {0, 1}, {0, 0, 0, 1, 0, 0, -s, -c}, 4));
    expectVec(rotatedX(neg, 0.5), {c, s, 0}, 1e-12, "shortest arc with negative dot");
    // 170 degrees apart with a negative dot: 10 degrees the other way round.
    const double h = 170.0 / 2 * kPi / 180;
    SceneAnimation far = oneChannel(ChannelPath::Rotation, makeSampler(Interpolation::Linear, {0, 1},
                                                                      {0, 0, 0, 1, 0, 0, -std::sin(h), -std::cos(h)}, 4));
    const double mid = 85.0 * kPi / 180;
    expectVec(rotatedX(far, 0.5), {std::cos(mid), std::sin(mid), 0}, 1e-12, "170 degrees, negated");
}

TEST(Animation, WeightsChannels) {
    SceneAnimation a;
    a.nodes.resize(1);
    a.nodes[0].weights = {0.5, 0.5}; // rest
    Animation anim;
    anim.samplers.push_back(makeSampler(Interpolation::Linear, {0, 1}, {0, 1, 1, 0}, 2));
    anim.samplers.push_back(makeSampler(Interpolation::Step, {0, 1}, {0, 1, 1, 0}, 2));
    anim.channels.push_back({0, 0, ChannelPath::Weights});
    a.animations.push_back(anim);
    auto pose = evaluatePose(a, 0, 0.25);
    ASSERT_EQ(pose.weights[0].size(), 2u);
    EXPECT_DOUBLE_EQ(pose.weights[0][0], 0.25);
    EXPECT_DOUBLE_EQ(pose.weights[0][1], 0.75);
    EXPECT_EQ(evaluatePose(a, -1, 0.25).weights[0], (std::vector<double>{0.5, 0.5})) << "rest weights";
    a.animations[0].channels[0].sampler = 1;
    EXPECT_EQ(evaluatePose(a, 0, 0.75).weights[0], (std::vector<double>{0, 1})) << "STEP weights";
    // CUBICSPLINE weights: per key, in-tangents (2), values (2), out-tangents (2).
    a.animations[0].samplers[1] = makeSampler(Interpolation::CubicSpline, {0, 2},
                                              {0, 0, 0, 1, 1, 0, /**/ 0, -1, 1, 0, 0, 0}, 2);
    a.animations[0].channels[0].sampler = 1;
    // s = 0.5, dt = 2: w0 = 0.5*0 + 0.125*2*1 + 0.5*1 + (-0.125)*2*0 = 0.75;
    //                  w1 = 0.5*1 + 0.125*2*0 + 0.5*0 + (-0.125)*2*(-1) = 0.75
    pose = evaluatePose(a, 0, 1.0);
    EXPECT_DOUBLE_EQ(pose.weights[0][0], 0.75);
    EXPECT_DOUBLE_EQ(pose.weights[0][1], 0.75);
}

TEST(Animation, ChannelsComposeTrsAndKeepTheRestOfTheNode) {
    SceneAnimation a = oneChannel(ChannelPath::Translation, makeSampler(Interpolation::Linear, {0, 1}, {0, 0, 0, 2, 0, 0}, 3));
    a.nodes[0].scale = glm::dvec3(3.0);
    const double c = std::cos(kPi / 4), s = std::sin(kPi / 4);
    a.nodes[0].rotation = glm::dquat(c, 0, 0, s); // 90 degrees about z
    glm::dmat4 w = evaluatePose(a, 0, 0.5).world[0];
    // T * R * S applied to (1, 0, 0): scaled to 3, rotated to (0, 3, 0), moved by (1, 0, 0).
    expectVec(glm::dvec3(w * glm::dvec4(1, 0, 0, 1)), {1, 3, 0}, 1e-12, "T * R * S");
}

// ---- hierarchy --------------------------------------------------------------------------------

TEST(Animation, HierarchyDeeperThan64) {
    for (size_t depth : {65u, 100u, 100000u}) {
        // Node i's parent is node i + 1 (the leaf is node 0: children before parents in the list),
        // each translated by 1 along x.
        SceneAnimation a;
        a.nodes.resize(depth);
        for (size_t i = 0; i < depth; ++i) {
            a.nodes[i].parent = i + 1 < depth ? int(i + 1) : -1;
            a.nodes[i].translation = glm::dvec3(1, 0, 0);
        }
        AnimationPose rest = evaluatePose(a, -1, 0);
        EXPECT_DOUBLE_EQ(translationOf(rest.world[0]).x, double(depth)) << depth;
        // An animation on the root moves the leaf.
        Animation anim;
        anim.samplers.push_back(makeSampler(Interpolation::Linear, {0, 1}, {0, 0, 0, 10, 0, 0}, 3));
        anim.channels.push_back({0, uint32_t(depth - 1), ChannelPath::Translation});
        a.animations.push_back(anim);
        EXPECT_DOUBLE_EQ(translationOf(evaluatePose(a, 0, 0.5).world[0]).x, double(depth - 1) + 5.0) << depth;
    }
}

TEST(Animation, ParentCycleIsAnErrorNotAHang) {
    SceneAnimation a;
    a.nodes.resize(3);
    a.nodes[0].parent = 2;
    a.nodes[1].parent = 0;
    a.nodes[2].parent = 1;
    EXPECT_THROW(evaluatePose(a, -1, 0), Error);
}

// ---- morph targets and skinning by hand ----------------------------------------------------------

// One dynamic instance of `vertices` vertices on node 0.
DynamicInstance& addInstance(SceneAnimation& a, const std::vector<glm::vec3>& positions) {
    DynamicInstance inst;
    inst.firstVertex = uint32_t(a.geometry.positions.size());
    inst.vertexCount = uint32_t(positions.size());
    a.geometry.positions.insert(a.geometry.positions.end(), positions.begin(), positions.end());
    a.geometry.instances.push_back(inst);
    return a.geometry.instances.back();
}

TEST(Animation, MorphTargetsThenTheNodeTransform) {
    SceneAnimation a;
    a.nodes.resize(1);
    a.nodes[0].translation = glm::dvec3(0, 0, 10);
    a.nodes[0].weights = {0.5, 2.0};
    DynamicInstance& inst = addInstance(a, {{1, 0, 0}, {0, 1, 0}});
    inst.targetCount = 2;
    // target 0: (1, 0, 0) on every vertex; target 1: (0, 0, 1) on vertex 1 only
    a.geometry.positionDeltas = {{1, 0, 0}, {1, 0, 0}, {0, 0, 0}, {0, 0, 1}};
    auto p = animatedPositionsReference(a, evaluatePose(a, -1, 0));
    ASSERT_EQ(p.size(), 2u);
    expectVec(p[0], {1.5, 0, 10}, 1e-12, "vertex 0: + 0.5 * (1, 0, 0), then + (0, 0, 10)");
    expectVec(p[1], {0.5, 1, 12}, 1e-12, "vertex 1: + 0.5 * (1, 0, 0) + 2 * (0, 0, 1)");
    // Zero weights: the base positions.
    a.nodes[0].weights = {0.0, 0.0};
    p = animatedPositionsReference(a, evaluatePose(a, -1, 0));
    expectVec(p[0], {1, 0, 10}, 0, "zero weights");
    expectVec(p[1], {0, 1, 10}, 0, "zero weights");
}

// Two joints: A translated by (1, 0, 0), B rotated 90 degrees about z; the skinned node itself is
// translated by 100, which skinning ignores.
SceneAnimation twoJointSkin() {
    SceneAnimation a;
    a.nodes.resize(3);
    a.nodes[0].translation = glm::dvec3(100, 0, 0); // the mesh node
    a.nodes[1].translation = glm::dvec3(1, 0, 0);   // joint A
    const double c = std::cos(kPi / 4), s = std::sin(kPi / 4);
    a.nodes[2].rotation = glm::dquat(c, 0, 0, s);   // joint B
    Skin skin;
    skin.joints = {1, 2};
    glm::dmat4 ib(1.0);
    ib[3] = glm::dvec4(0, -1, 0, 1); // B's inverse bind: translate by (0, -1, 0) first
    skin.inverseBind = {glm::dmat4(1.0), ib};
    a.skins.push_back(skin);
    return a;
}

TEST(Animation, SkinningOneVertexByTwoJoints) {
    SceneAnimation a = twoJointSkin();
    DynamicInstance& inst = addInstance(a, {{1, 1, 0}});
    inst.skin = 0;
    inst.jointSets = 1;
    a.geometry.joints0 = {{0, 1, 0, 0}};
    a.geometry.weights0 = {{0.25f, 0.75f, 0.0f, 0.0f}};
    // A: (1, 1, 0) + (1, 0, 0) = (2, 1, 0).  B: (1, 1, 0) - (0, 1, 0) = (1, 0, 0), rotated: (0, 1, 0).
    // 0.25 * (2, 1, 0) + 0.75 * (0, 1, 0) = (0.5, 1, 0); the node's translation by 100 is ignored.
    auto pose = evaluatePose(a, -1, 0);
    ASSERT_EQ(pose.jointMatrices.size(), 2u);
    ASSERT_EQ(pose.skinJointOffset, (std::vector<uint32_t>{0}));
    auto p = animatedPositionsReference(a, pose);
    expectVec(p[0], {0.5, 1, 0}, 1e-12, "skinned by hand");
    // The same influences split over JOINTS_0 and JOINTS_1 (8 influences).
    a.geometry.instances[0].jointSets = 2;
    a.geometry.weights0 = {{0.25f, 0.0f, 0.0f, 0.0f}};
    a.geometry.joints1 = {{0, 0, 1, 0}};
    a.geometry.weights1 = {{0.0f, 0.0f, 0.75f, 0.0f}};
    expectVec(animatedPositionsReference(a, pose)[0], {0.5, 1, 0}, 1e-12, "second joint set");
    // Weights as stored, not renormalised: all zero puts the vertex at the origin.
    a.geometry.weights0 = {glm::vec4(0.0f)};
    a.geometry.weights1 = {glm::vec4(0.0f)};
    expectVec(animatedPositionsReference(a, pose)[0], {0, 0, 0}, 0, "zero skin weights");
}

TEST(Animation, MorphBeforeSkin) {
    SceneAnimation a = twoJointSkin();
    a.nodes[0].weights = {1.0};
    DynamicInstance& inst = addInstance(a, {{1, 0, 0}});
    inst.skin = 0;
    inst.jointSets = 1;
    inst.targetCount = 1;
    a.geometry.positionDeltas = {{0, 1, 0}};
    a.geometry.joints0 = {{1, 0, 0, 0}};
    a.geometry.weights0 = {{1.0f, 0.0f, 0.0f, 0.0f}};
    // Morphed to (1, 1, 0), then by B: (1, 0, 0) rotated to (0, 1, 0) (skin first would give (1, 2, 0)).
    expectVec(animatedPositionsReference(a, evaluatePose(a, -1, 0))[0], {0, 1, 0}, 1e-12, "morph, then skin");
}

TEST(Animation, NormalsByTheInverseTranspose) {
    SceneAnimation a;
    a.nodes.resize(1);
    a.nodes[0].scale = glm::dvec3(2, 1, 1);
    addInstance(a, {{0, 0, 0}, {1, 0, 0}});
    a.geometry.normals = {glm::normalize(glm::vec3(1, 1, 0)), {0, 0, 0}};
    auto n = animatedNormalsReference(a, evaluatePose(a, -1, 0));
    // Scaling x by 2 turns the (1, 1) normal towards y: inverse transpose (0.5, 1), normalised.
    expectVec(n[0], glm::normalize(glm::dvec3(0.5, 1, 0)), 1e-7, "inverse transpose");
    expectVec(n[1], {0, 0, 0}, 0, "no normal stays zero");
}

// ---- findAnimation ----------------------------------------------------------------------------

TEST(Animation, FindAnimationByNumberOrName) {
    SceneAnimation a;
    EXPECT_EQ(findAnimation(a, ""), -1);
    EXPECT_THROW(findAnimation(a, "0"), Error);
    for (const char* name : {"Walk", "Run", "7"}) {
        Animation anim;
        anim.name = name;
        a.animations.push_back(anim);
    }
    EXPECT_EQ(findAnimation(a, ""), 0);
    EXPECT_EQ(findAnimation(a, "1"), 1);
    EXPECT_EQ(findAnimation(a, "Run"), 1);
    EXPECT_EQ(findAnimation(a, "7"), 2) << "no animation 7: the name '7'";
    try {
        findAnimation(a, "Jump");
        ADD_FAILURE() << "no error for an unknown name";
    } catch (const Error& e) {
        std::string m = e.what();
        EXPECT_NE(m.find("--animation Jump: "), std::string::npos) << m;
        EXPECT_NE(m.find("0 'Walk', 1 'Run', 2 '7'"), std::string::npos) << m;
        EXPECT_EQ(m.find('\n'), std::string::npos) << m;
    }
}

// ---- the real scenes --------------------------------------------------------------------------

// Every posed corner of every dynamic triangle against Scene::triangles: the largest distance.
double maxCornerDistance(const Scene& s, const std::vector<glm::dvec3>& posed, bool& exact) {
    const AnimatedGeometry& g = s.animation.geometry;
    double worst = 0.0;
    exact = true;
    for (const DynamicInstance& inst : g.instances)
        for (uint32_t t = 0; t < inst.triangleCount; ++t) {
            const gpu::Triangle& tri = s.triangles[inst.firstTriangle + t];
            const glm::vec3 v[3] = {tri.v0, tri.v1, tri.v2};
            for (int k = 0; k < 3; ++k) {
                glm::dvec3 p = posed[inst.firstVertex + g.corners[inst.firstCorner + 3 * size_t(t) + size_t(k)]];
                exact = exact && glm::vec3(p) == v[k];
                worst = std::max(worst, glm::length(p - glm::dvec3(v[k])));
            }
        }
    return worst;
}

// The geometry's ranges hold together (what the GPU pass will index by).
void expectConsistent(const Scene& s) {
    const AnimatedGeometry& g = s.animation.geometry;
    const size_t vertices = g.positions.size();
    uint64_t nextVertex = 0, nextCorner = 0;
    for (const DynamicInstance& inst : g.instances) {
        EXPECT_EQ(inst.firstVertex, nextVertex) << "instances are concatenated";
        EXPECT_EQ(inst.firstCorner, nextCorner);
        nextVertex += inst.vertexCount;
        nextCorner += 3ull * inst.triangleCount;
        ASSERT_LE(uint64_t(inst.firstTriangle) + inst.triangleCount, s.triangles.size());
        ASSERT_LT(inst.node, s.animation.nodes.size());
        for (uint64_t c = inst.firstCorner; c < nextCorner; ++c) ASSERT_LT(g.corners[c], inst.vertexCount);
        if (inst.targetCount) {
            ASSERT_LE(uint64_t(inst.firstDelta) + uint64_t(inst.targetCount) * inst.vertexCount, g.positionDeltas.size());
            EXPECT_EQ(s.animation.nodes[inst.node].weights.size(), inst.targetCount);
        }
        if (inst.skin >= 0) {
            ASSERT_LT(size_t(inst.skin), s.animation.skins.size());
            ASSERT_GE(inst.jointSets, 1u);
            const size_t joints = s.animation.skins[size_t(inst.skin)].joints.size();
            for (uint32_t v = 0; v < inst.vertexCount; ++v)
                for (int c = 0; c < 4; ++c) {
                    ASSERT_LT(g.joints0[inst.firstVertex + v][c], joints);
                    if (inst.jointSets > 1) {
                        ASSERT_LT(g.joints1[inst.firstVertex + v][c], joints);
                    }
                }
        }
    }
    EXPECT_EQ(nextVertex, vertices);
    EXPECT_EQ(nextCorner, g.corners.size());
    EXPECT_TRUE(g.normals.empty() || g.normals.size() == vertices);
    EXPECT_TRUE(g.normalDeltas.empty() || g.normalDeltas.size() == g.positionDeltas.size());
    EXPECT_TRUE(g.joints0.empty() || (g.joints0.size() == vertices && g.weights0.size() == vertices));
    EXPECT_TRUE(g.joints1.empty() || (g.joints1.size() == vertices && g.weights1.size() == vertices));
}

struct AnimatedScene {
    const char* name;
    size_t instances;    // dynamic (node, primitive) instances, from the file's nodes and channels
    size_t skins, targets; // the skinned instances, and morph targets per morphed instance
    bool timeZeroIsRest; // the animation's first keys equal the nodes' rest values
};

void PrintTo(const AnimatedScene& c, std::ostream* os) { *os << c.name; }

class AnimationScenes : public ::testing::TestWithParam<AnimatedScene> {};

TEST_P(AnimationScenes, RestTrianglesAreTheReferenceAndVerticesMoveLater) {
    const AnimatedScene& c = GetParam();
    Scene s = loadScene(test::scenePath(c.name));
    EXPECT_TRUE(s.animated);
    EXPECT_TRUE(s.animation.dynamic());
    ASSERT_EQ(s.animation.geometry.instances.size(), c.instances);
    size_t skinned = 0;
    for (const auto& inst : s.animation.geometry.instances) {
        skinned += inst.skin >= 0;
        EXPECT_EQ(inst.targetCount, c.targets);
    }
    EXPECT_EQ(skinned, c.skins);
    EXPECT_TRUE(s.warnings.empty()) << s.warnings.front();
    expectConsistent(s);
    ASSERT_EQ(s.animation.animations.size(), 1u);
    const double duration = s.animation.animations[0].duration;
    ASSERT_GT(duration, 0.0);

    // The imported triangles are the rest pose through the reference, to the bit.
    bool exact = false;
    const auto rest = animatedPositionsReference(s.animation, evaluatePose(s.animation, -1, 0));
    maxCornerDistance(s, rest, exact);
    EXPECT_TRUE(exact) << "the imported triangles are the rest reference rounded to float";
    // At time 0, where the first keys are the rest values, the same within float rounding.
    const double size = glm::length(glm::dvec3(s.boundsMax - s.boundsMin));
    const double atZero = maxCornerDistance(s, animatedPositionsReference(s.animation, evaluatePose(s.animation, 0, 0.0)), exact);
    if (c.timeZeroIsRest)
        EXPECT_LE(atZero, 1e-5 * size) << "time 0 against the imported triangles";
    else
        EXPECT_GT(atZero, 1e-3 * size) << "the first keys differ from the rest pose (the table says so)";
    // Later, vertices move, and stay finite.
    double moved = 0.0;
    for (double f : {0.25, 0.5, 0.75}) {
        const auto posed = animatedPositionsReference(s.animation, evaluatePose(s.animation, 0, f * duration));
        for (const auto& p : posed) ASSERT_TRUE(std::isfinite(p.x + p.y + p.z));
        moved = std::max(moved, maxCornerDistance(s, posed, exact));
    }
    EXPECT_GT(moved, 1e-2 * size) << "nothing moves";
}

// Counts from the files' JSON: BoxAnimated moves node 2's mesh through node 0's translation
// (node 3's mesh stays static); the milk truck's two wheel nodes rotate, its body does not.
INSTANTIATE_TEST_SUITE_P(Shared, AnimationScenes,
                         ::testing::Values(AnimatedScene{"AnimatedTriangle", 1, 0, 0, true},
                                           AnimatedScene{"BoxAnimated", 1, 0, 0, true},
                                           AnimatedScene{"SimpleMorph", 1, 0, 2, false},
                                           AnimatedScene{"AnimatedMorphCube", 1, 0, 2, true},
                                           AnimatedScene{"RiggedSimple", 1, 1, 0, true},
                                           AnimatedScene{"CesiumMan", 1, 1, 0, false},
                                           AnimatedScene{"CesiumMilkTruck", 2, 0, 0, true}));

TEST(AnimationScenesStatic, StaticScenesHaveNoDynamicInstances) {
    for (const char* name : {"Box", "Duck", "NegativeScaleTest", "MeshPrimitiveModes"}) {
        Scene s = loadScene(test::scenePath(name));
        EXPECT_FALSE(s.animated) << name;
        EXPECT_TRUE(s.animation.geometry.instances.empty()) << name;
        EXPECT_EQ(s.animation.nodes.size(), s.animation.nodes.size()) << name;
    }
}

TEST(AnimationScenesStatic, SimpleMorphRestsAtItsMeshWeights) {
    // SimpleMorph: base (0,0,0) (1,0,0) (0,0.5,0); targets (-1,0,0)/(0,1,0) on vertex... as in
    // the file: weights 0.5, 0.5 at rest. The imported triangle is base + 0.5 t0 + 0.5 t1.
    Scene s = loadScene(test::scenePath("SimpleMorph"));
    const AnimatedGeometry& g = s.animation.geometry;
    ASSERT_EQ(g.instances.size(), 1u);
    ASSERT_EQ(s.animation.nodes[0].weights, (std::vector<double>{0.5, 0.5}));
    const DynamicInstance& inst = g.instances[0];
    const gpu::Triangle& tri = s.triangles[0];
    const glm::vec3 v[3] = {tri.v0, tri.v1, tri.v2};
    for (int k = 0; k < 3; ++k) {
        uint32_t i = g.corners[size_t(k)];
        glm::vec3 want = g.positions[i] + 0.5f * g.positionDeltas[i] + 0.5f * g.positionDeltas[inst.vertexCount + i];
        expectNear(v[k], want, 1e-6f, "corner " + std::to_string(k));
    }
}

// ---- import semantics on fixtures ---------------------------------------------------------------

class AnimationImport : public Import {
protected:
    void SetUp() override {
        dir = test::tempDir(std::string("animation_") + ::testing::UnitTest::GetInstance()->current_test_info()->name());
    }
};

int floats(GltfBuilder& g, const std::vector<float>& v, const char* type, size_t components) {
    return g.attribute(v, 5126, v.size() / components, type);
}

const std::vector<glm::vec3> kTri = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};

// One triangle on node 0 (translated by `at`), animated by a translation channel from (0,0,0)
// to (1,0,0) over one second (LINEAR) unless `animate` is false.
GltfBuilder movingTriangle(bool animate = true) {
    GltfBuilder g;
    int m = g.mesh({{"attributes", {{"POSITION", g.positions(kTri)}}}});
    g.scene({g.node({{"mesh", m}})});
    if (animate) {
        int in = floats(g, {0, 1}, "SCALAR", 1), out = floats(g, {0, 0, 0, 1, 0, 0}, "VEC3", 3);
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
    int in = floats(g, {0, 1}, "SCALAR", 1), out = floats(g, {0, 0, 0, 0, 1, 0}, "VEC3", 3);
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
    int in = floats(g, {0, 2}, "SCALAR", 1), out = floats(g, {1, 0, 0, 21, 0, 0}, "VEC3", 3);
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
    int w = floats(g, weights, "VEC4", 4);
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
    int in = floats(g, {0, 1}, "SCALAR", 1), out = floats(g, {0, 1}, "SCALAR", 1);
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
    int in = floats(g, {0, 1}, "SCALAR", 1);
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
    auto setInput = [](GltfBuilder& g, std::vector<float> t) { g.doc["animations"][0]["samplers"][0]["input"] = floats(g, t, "SCALAR", 1); };
    auto setOutput = [](GltfBuilder& g, std::vector<float> v, const char* type, size_t n) {
        g.doc["animations"][0]["samplers"][0]["output"] = floats(g, v, type, n);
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
             g.doc["meshes"][0]["primitives"][0]["attributes"]["JOINTS_0"] = floats(g, std::vector<float>(12, 0.0f), "VEC4", 4);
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

// ---- canopy info --animation / --time --------------------------------------------------------------

int lineCount(const std::string& s) {
    int n = 0;
    for (char c : s) n += c == '\n';
    return n + (!s.empty() && s.back() != '\n');
}

void expectCliError(const std::string& args, const std::string& mustMention) {
    test::CommandResult r = test::runCanopy(args);
    EXPECT_EQ(r.exitCode, 1) << args << "\n" << r.err;
    EXPECT_EQ(lineCount(r.err), 1) << args << "\n" << r.err;
    EXPECT_NE(r.err.find(mustMention), std::string::npos) << args << ": '" << r.err << "' should name " << mustMention;
}

TEST(AnimationCli, InfoListsAnimationsAndDynamicInstances) {
    auto r = test::runCanopy("info '" + test::scenePath("CesiumMilkTruck") + "'");
    ASSERT_EQ(r.exitCode, 0) << r.err;
    EXPECT_NE(r.out.find("animated: yes\n"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("animations: 1 (0 'Wheels' 1.25 s)\n"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("dynamic instances: 2 (1,656 vertices, 1,536 triangles, 0 skins)\n"), std::string::npos) << r.out;
    EXPECT_EQ(r.out.find("pose:"), std::string::npos) << "no pose without --time or --animation";
    auto box = test::runCanopy("info '" + test::scenePath("Box") + "'");
    EXPECT_NE(box.out.find("animations: 0\n"), std::string::npos) << box.out;
    EXPECT_NE(box.out.find("dynamic instances: 0 ("), std::string::npos) << box.out;
}

TEST(AnimationCli, InfoPosesAtATime) {
    const std::string box = "info '" + test::scenePath("BoxAnimated") + "'";
    auto rest = test::runCanopy(box + " --time 0");
    ASSERT_EQ(rest.exitCode, 0) << rest.err;
    EXPECT_NE(rest.out.find("pose: animation 0 at 0 s: bounds min (-0.5, -0.5, -0.5) max (0.5, 0.5, 0.5)\n"), std::string::npos) << rest.out;
    auto later = test::runCanopy(box + " --animation 0 --time 1.5");
    ASSERT_EQ(later.exitCode, 0) << later.err;
    EXPECT_NE(later.out.find("pose: animation 0 at 1.5 s: bounds"), std::string::npos) << later.out;
    auto named = test::runCanopy("info '" + test::scenePath("CesiumMilkTruck") + "' --animation Wheels --time=0.5");
    ASSERT_EQ(named.exitCode, 0) << named.err;
    EXPECT_NE(named.out.find("pose: animation 0 'Wheels' at 0.5 s: bounds"), std::string::npos) << named.out;
}

TEST(AnimationCli, BadTimesAndAnimations) {
    const std::string truck = "info '" + test::scenePath("CesiumMilkTruck") + "'";
    expectCliError(truck + " --time -1", "option --time: -1 is negative");
    expectCliError(truck + " --time nan", "option --time: 'nan' is not a finite number");
    expectCliError(truck + " --time inf", "option --time");
    expectCliError(truck + " --animation Drive", "option --animation Drive: no animation of that number or name (the scene has 1: 0 'Wheels')");
    expectCliError(truck + " --animation 1", "--animation 1: ");
    expectCliError(truck + " --animation=", "option --animation: empty value");
    expectCliError("info '" + test::scenePath("Box") + "' --animation 0", "option --animation 0: ");
    expectCliError("info '" + test::scenePath("Box") + "' --animation 0", "is static");
    // bench takes both as frame options (and so as sweeps); values are checked before any GPU work.
    expectCliError("bench soup:10 --sweep time=0,-2", "option --sweep time=-2: option --time: -2 is negative");
    expectCliError("bench soup:10 --time x", "option --time: 'x' is not a finite number");
}

} // namespace
