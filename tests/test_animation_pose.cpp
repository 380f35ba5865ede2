// Pose evaluation on the CPU (engine/scene/animation.cpp), without a GPU or a file: evaluatePose
// against values worked out by hand (LINEAR, STEP, CUBICSPLINE with tangents, clamping, single
// keys, slerp and its shortest arc, weights), deep hierarchies and parent cycles, skinning,
// morphing and normals through the CPU reference by hand, and findAnimation.
#include <gtest/gtest.h>
#include <cmath>
#include <string>
#include <vector>
#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>
#include "engine/core/error.h"
#include "engine/scene/animation.h"
#include "support/animation_fixtures.h"

using namespace canopy;
using canopy::test::expectVec;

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

} // namespace
