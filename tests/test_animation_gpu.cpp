// The animate pass on lavapipe against the double-precision CPU evaluation of the same pose
// (engine/scene/animation.h: animatedPositionsReference): every dynamic vertex of the animated
// fixtures (tools/make_fixtures.cpp) and of the corpus scenes (CANOPY_SCENES) at several times, within 1e-5 relative to the scene's size.
#include <gtest/gtest.h>
#include <algorithm>
#include <cmath>
#include "engine/frame/animator.h"
#include <glm/gtc/matrix_transform.hpp>
#include "engine/scene/scene.h"
#include "support/built_scene.h"
#include "support/test_support.h"

using namespace canopy;
using namespace canopy::test;

namespace {

struct Animated {
    const char* scene;
};
void PrintTo(const Animated& a, std::ostream* os) { *os << a.scene; }

class AnimateGpu : public ::testing::TestWithParam<Animated> {};

// The GPU's triangles of the dynamic instances after the animate pass at `time`.
std::vector<gpu::Triangle> animateOnGpu(BuiltScene& b, const GpuAnimation& g, const Scene& scene, int animation, double time) {
    VulkanContext& ctx = *b.ctx;
    VkCommandBuffer cmd = beginCommands(ctx);
    resetPassTimer(cmd, b.renderer.timer);
    recordAnimate(ctx, cmd, b.renderer.timer, b.renderer.programs, g, b.scene, scene.animation,
                  evaluatePose(scene.animation, animation, time));
    submitAndWait(ctx, cmd);
    return readbackVector<gpu::Triangle>(ctx, b.scene.triangles, scene.triangles.size());
}


// Largest distance between the GPU's vertex normals of the dynamic triangles and the reference's.
double worstNormalError(BuiltScene& b, const Scene& scene, const AnimationPose& pose) {
    const SceneAnimation& anim = scene.animation;
    const std::vector<glm::dvec3> refN = animatedNormalsReference(anim, pose);
    const auto normals = readbackVector<gpu::TriangleNormals>(*b.ctx, b.scene.normals, scene.normals.size());
    double worst = 0.0;
    for (const DynamicInstance& in : anim.geometry.instances)
        for (uint32_t t = 0; t < in.triangleCount; ++t) {
            const gpu::TriangleNormals& n = normals[in.firstTriangle + t];
            const glm::vec3 corners[3] = {n.a, n.b, n.c};
            for (int k = 0; k < 3; ++k) {
                const glm::dvec3 want = refN[in.firstVertex + anim.geometry.corners[in.firstCorner + 3 * t + k]];
                if (glm::length(want) == 0.0) continue; // the face normal stands in
                worst = std::max(worst, glm::length(glm::dvec3(corners[k]) - want));
            }
        }
    return worst;
}

TEST_P(AnimateGpu, VerticesMatchTheDoublePrecisionEvaluation) {
    CANOPY_SCENE(path, GetParam().scene);
    Scene scene = loadScene(path);
    ASSERT_TRUE(scene.animated);
    const SceneAnimation& anim = scene.animation;
    ASSERT_FALSE(anim.geometry.instances.empty());
    auto b = buildOnGpu(scene);
    GpuAnimation g = createGpuAnimation(*b->ctx, scene);
    ASSERT_TRUE(g.active());
    const double extent = std::max(1e-6, double(glm::length(scene.boundsMax - scene.boundsMin)));
    const double duration = anim.animations.empty() ? 1.0 : anim.animations[0].duration;
    size_t moved = 0;
    std::vector<gpu::Triangle> first;
    for (double f : {0.0, 0.13, 0.5, 0.77, 1.0, 1.5}) { // 1.5: past the last key
        const double time = f * duration;
        const AnimationPose pose = evaluatePose(anim, 0, time);
        const std::vector<glm::dvec3> ref = animatedPositionsReference(anim, pose);
        const std::vector<gpu::Triangle> got = animateOnGpu(*b, g, scene, 0, time);
        double worst = 0.0;
        for (const DynamicInstance& in : anim.geometry.instances)
            for (uint32_t t = 0; t < in.triangleCount; ++t) {
                const gpu::Triangle& tri = got[in.firstTriangle + t];
                const glm::vec3 corners[3] = {tri.v0, tri.v1, tri.v2};
                for (int k = 0; k < 3; ++k) {
                    const glm::dvec3 want = ref[in.firstVertex + anim.geometry.corners[in.firstCorner + 3 * t + k]];
                    const double err = glm::length(glm::dvec3(corners[k]) - want) / std::max(extent, glm::length(want));
                    worst = std::max(worst, err);
                }
            }
        EXPECT_LE(worst, 1e-5) << GetParam().scene << " at t=" << time;
        if (!scene.normals.empty()) { // the shading normals too, where the primitive has them
            EXPECT_LE(worstNormalError(*b, scene, pose), 1e-4) << GetParam().scene << " normals at t=" << time;
        }
        if (first.empty()) first = got;
        else
            for (size_t i = 0; i < got.size(); ++i)
                moved += got[i].v0 != first[i].v0 || got[i].v1 != first[i].v1 || got[i].v2 != first[i].v2 ? 1 : 0;
    }
    EXPECT_GT(moved, 0u) << "nothing moved over the animation";
    destroyGpuAnimation(*b->ctx, g);
    EXPECT_EQ(validationMessageCount(), 0u);
}

INSTANTIATE_TEST_SUITE_P(Corpus, AnimateGpu,
                         ::testing::Values(Animated{"AnimatedTriangle"}, Animated{"BoxAnimated"}, Animated{"SimpleMorph"},
                                           Animated{"AnimatedMorphCube"}, Animated{"RiggedSimple"}, Animated{"CesiumMan"},
                                           Animated{"CesiumMilkTruck"}),
                         [](const auto& p) { return std::string(p.param.scene); });

// tools/make_fixtures.cpp: STEP, LINEAR and CUBICSPLINE TRS with a moving parent; two joint sets
// with inverse binds; a dense and a sparse morph target.
INSTANTIATE_TEST_SUITE_P(Fixtures, AnimateGpu,
                         ::testing::Values(Animated{"fixture:trs_animation"}, Animated{"fixture:skinned"}, Animated{"fixture:morph"}),
                         [](const auto& p) { return caseNameOf(p.param.scene); });

// ---- made edge cases: scenes built in code, each with one or more dynamic instances ----------

// A scene around `a`: its instances' rest triangles from the reference (as the importer does).
Scene sceneFrom(SceneAnimation a) {
    Scene s;
    s.path = "made";
    s.animation = std::move(a);
    const AnimatedGeometry& g = s.animation.geometry;
    uint32_t triangles = 0;
    for (const DynamicInstance& in : g.instances) triangles = std::max(triangles, in.firstTriangle + in.triangleCount);
    s.triangles.resize(triangles);
    const std::vector<glm::dvec3> rest = animatedPositionsReference(s.animation, evaluatePose(s.animation, -1, 0.0));
    for (const DynamicInstance& in : g.instances)
        for (uint32_t t = 0; t < in.triangleCount; ++t) {
            gpu::Triangle& tri = s.triangles[in.firstTriangle + t];
            const uint32_t* c = &g.corners[in.firstCorner + 3 * t];
            tri.v0 = glm::vec3(rest[in.firstVertex + c[0]]);
            tri.v1 = glm::vec3(rest[in.firstVertex + c[1]]);
            tri.v2 = glm::vec3(rest[in.firstVertex + c[2]]);
        }
    if (!g.normals.empty()) s.normals.resize(triangles); // the animate pass fills them
    gpu::Material m{glm::vec4(0.8f)};
    m.doubleSided = 1;
    s.materials.push_back(m);
    gpu::Light sun{};
    sun.direction = glm::vec3(0.0f, -1.0f, 0.0f);
    sun.color = glm::vec3(1.0f);
    sun.intensity = 3.14f;
    s.lights.push_back(sun);
    s.animated = true;
    s.boundsMin = glm::vec3(-10.0f);
    s.boundsMax = glm::vec3(10.0f);
    computeFeatures(s);
    return s;
}

// A strip of `rings` x 2 vertices along y (0.1 apart) as one instance of node `node`.
DynamicInstance& addStrip(SceneAnimation& a, uint32_t node, uint32_t rings, uint32_t& triangleBase) {
    AnimatedGeometry& g = a.geometry;
    DynamicInstance in;
    in.node = node;
    in.firstVertex = uint32_t(g.positions.size());
    in.firstCorner = uint32_t(g.corners.size());
    in.firstTriangle = triangleBase;
    for (uint32_t r = 0; r < rings; ++r)
        for (float x : {-0.2f, 0.2f}) g.positions.push_back(glm::vec3(x, 0.1f * float(r), 0.05f * float(r % 3)));
    for (uint32_t r = 0; r + 1 < rings; ++r)
        for (uint32_t v : {2 * r, 2 * r + 1, 2 * r + 3, 2 * r, 2 * r + 3, 2 * r + 2}) g.corners.push_back(v);
    in.vertexCount = 2 * rings;
    in.triangleCount = 2 * (rings - 1);
    triangleBase += in.triangleCount;
    g.instances.push_back(in);
    return g.instances.back();
}

AnimationSampler sampler(Interpolation mode, std::vector<double> times, std::vector<double> values, uint32_t components) {
    AnimationSampler sm;
    sm.interpolation = mode;
    sm.times = std::move(times);
    sm.values = std::move(values);
    sm.components = components;
    return sm;
}

void addChannel(Animation& anim, AnimationSampler sm, uint32_t node, ChannelPath path) {
    anim.samplers.push_back(std::move(sm));
    anim.channels.push_back({uint32_t(anim.samplers.size() - 1), node, path});
    anim.duration = std::max(anim.duration, anim.samplers.back().times.back());
}

struct MadeCase {
    const char* name;
    SceneAnimation (*make)();
    std::vector<double> times;
};
void PrintTo(const MadeCase& c, std::ostream* os) { *os << c.name; }

// Keys at 1 and 2 s only: times before the first and after the last hold the end values.
SceneAnimation keysInsideTheTimes() {
    SceneAnimation a;
    a.nodes.resize(1);
    uint32_t tris = 0;
    addStrip(a, 0, 4, tris);
    Animation anim;
    addChannel(anim, sampler(Interpolation::Linear, {1.0, 2.0}, {0, 0, 0, 3, 1, -2}, 3), 0, ChannelPath::Translation);
    addChannel(anim, sampler(Interpolation::Step, {1.0, 2.0}, {1, 1, 1, 2, 0.5, 1}, 3), 0, ChannelPath::Scale);
    a.animations.push_back(anim);
    return a;
}

// One key per channel: constant whatever the time.
SceneAnimation singleKeys() {
    SceneAnimation a;
    a.nodes.resize(1);
    uint32_t tris = 0;
    addStrip(a, 0, 3, tris);
    Animation anim;
    glm::dquat q = glm::angleAxis(0.7, glm::normalize(glm::dvec3(1, 2, 3)));
    addChannel(anim, sampler(Interpolation::Linear, {0.5}, {q.x, q.y, q.z, q.w}, 4), 0, ChannelPath::Rotation);
    addChannel(anim, sampler(Interpolation::Linear, {0.5}, {1, 2, 3}, 3), 0, ChannelPath::Translation);
    a.animations.push_back(anim);
    return a;
}

// CUBICSPLINE with non-zero tangents on translation and rotation.
SceneAnimation cubicTangents() {
    SceneAnimation a;
    a.nodes.resize(1);
    uint32_t tris = 0;
    addStrip(a, 0, 4, tris);
    Animation anim;
    // Per key: in-tangent, value, out-tangent.
    addChannel(anim, sampler(Interpolation::CubicSpline, {0.0, 1.0, 3.0},
                             {0, 0, 0, 0, 0, 0, 4, -1, 2, 1, 2, 3, 2, 1, 0, -3, 1, 1, 0, 0, 0, 2, 2, 2, 0, 0, 0}, 3),
               0, ChannelPath::Translation);
    glm::dquat q0(1, 0, 0, 0), q1 = glm::angleAxis(1.2, glm::dvec3(0, 1, 0)), q2 = glm::angleAxis(2.5, glm::dvec3(1, 0, 0));
    std::vector<double> r;
    for (const glm::dquat& q : {q0, q1, q2}) r.insert(r.end(), {0.3, -0.2, 0.1, 0.0, q.x, q.y, q.z, q.w, -0.1, 0.4, 0.0, 0.2});
    addChannel(anim, sampler(Interpolation::CubicSpline, {0.0, 1.0, 3.0}, r, 4), 0, ChannelPath::Rotation);
    a.animations.push_back(anim);
    return a;
}

// A joint chain 100 deep, each joint turning a little over time; a strip skinned to joints 0, 50, 99.
SceneAnimation deepJointChain() {
    SceneAnimation a;
    const uint32_t depth = 100;
    a.nodes.resize(1 + depth);
    Skin skin;
    Animation anim;
    for (uint32_t j = 0; j < depth; ++j) {
        AnimNode& n = a.nodes[1 + j];
        n.parent = int(j == 0 ? 0 : j);
        n.translation = glm::dvec3(0.0, j == 0 ? 0.0 : 0.05, 0.0);
        skin.joints.push_back(1 + j);
        skin.inverseBind.push_back(glm::translate(glm::dmat4(1.0), glm::dvec3(0.0, -0.05 * j, 0.0)));
        glm::dquat q0(1, 0, 0, 0), q1 = glm::angleAxis(0.02 + 0.0003 * j, glm::dvec3(0, 0, 1));
        addChannel(anim, sampler(Interpolation::Linear, {0.0, 1.0}, {q0.x, q0.y, q0.z, q0.w, q1.x, q1.y, q1.z, q1.w}, 4),
                   1 + j, ChannelPath::Rotation);
    }
    a.skins.push_back(skin);
    uint32_t tris = 0;
    DynamicInstance& in = addStrip(a, 0, 40, tris);
    in.skin = 0;
    in.jointSets = 2;
    AnimatedGeometry& g = a.geometry;
    for (uint32_t v = 0; v < in.vertexCount; ++v) {
        uint32_t r = v / 2;
        g.joints0.push_back(glm::uvec4(std::min(99u, r * 99 / 39), 50, 0, 0));
        g.weights0.push_back(glm::vec4(0.5f, 0.25f, 0.0f, 0.0f));
        g.joints1.push_back(glm::uvec4(99, 0, 0, 0));
        g.weights1.push_back(glm::vec4(0.25f, 0.0f, 0.0f, 0.0f));
    }
    a.animations.push_back(anim);
    return a;
}

// Zero weights: morph targets whose weights are 0 at some keys, skin influences of weight 0.
SceneAnimation zeroWeights() {
    SceneAnimation a;
    a.nodes.resize(3);
    a.nodes[1].parent = 0;
    a.nodes[2].parent = 0;
    a.nodes[2].translation = glm::dvec3(0.0, 1.0, 0.0);
    a.nodes[0].weights = {0.0, 0.0};
    uint32_t tris = 0;
    DynamicInstance& m = addStrip(a, 0, 3, tris);
    m.targetCount = 2;
    m.firstDelta = 0;
    AnimatedGeometry& g = a.geometry;
    for (uint32_t t = 0; t < 2; ++t)
        for (uint32_t v = 0; v < m.vertexCount; ++v) g.positionDeltas.push_back(glm::vec3(0.1f * (t + 1), 0.05f * v, -0.2f));
    Animation anim;
    addChannel(anim, sampler(Interpolation::Linear, {0.0, 1.0, 2.0}, {0, 0, 1, 0, 0, 0.5}, 2), 0, ChannelPath::Weights);
    Skin skin;
    skin.joints = {1, 2};
    skin.inverseBind = {glm::dmat4(1.0), glm::translate(glm::dmat4(1.0), glm::dvec3(0.0, -1.0, 0.0))};
    a.skins.push_back(skin);
    DynamicInstance& sk = addStrip(a, 0, 3, tris);
    sk.skin = 0;
    sk.jointSets = 1;
    g.joints0.resize(g.positions.size() - sk.vertexCount, glm::uvec4(0));
    g.weights0.resize(g.positions.size() - sk.vertexCount, glm::vec4(0.0f));
    for (uint32_t v = 0; v < sk.vertexCount; ++v) {
        g.joints0.push_back(glm::uvec4(0, 1, 1, 0));
        g.weights0.push_back(v % 2 ? glm::vec4(1.0f, 0.0f, 0.0f, 0.0f) : glm::vec4(0.0f, 1.0f, 0.0f, 0.0f));
    }
    glm::dquat q1 = glm::angleAxis(0.8, glm::dvec3(1, 0, 0));
    addChannel(anim, sampler(Interpolation::Linear, {0.0, 2.0}, {0, 0, 0, 1, q1.x, q1.y, q1.z, q1.w}, 4), 2, ChannelPath::Rotation);
    a.animations.push_back(anim);
    return a;
}

// A node whose scale turns negative in x (a mirror) over time, with vertex normals (one zero).
SceneAnimation mirroredNormals() {
    SceneAnimation a;
    a.nodes.resize(1);
    uint32_t tris = 0;
    addStrip(a, 0, 4, tris);
    AnimatedGeometry& g = a.geometry;
    for (size_t v = 0; v < g.positions.size(); ++v)
        g.normals.push_back(v == 3 ? glm::vec3(0.0f) : glm::normalize(glm::vec3(0.3f, 0.2f * float(v % 3), 1.0f)));
    Animation anim;
    addChannel(anim, sampler(Interpolation::Linear, {0.0, 1.0}, {1, 1, 1, -1, 2, 0.5}, 3), 0, ChannelPath::Scale);
    a.animations.push_back(anim);
    return a;
}

class AnimateGpuMade : public ::testing::TestWithParam<MadeCase> {};

TEST_P(AnimateGpuMade, VerticesMatchTheDoublePrecisionEvaluation) {
    Scene scene = sceneFrom(GetParam().make());
    auto b = buildOnGpu(scene);
    GpuAnimation g = createGpuAnimation(*b->ctx, scene);
    ASSERT_TRUE(g.active());
    for (double time : GetParam().times) {
        const std::vector<glm::dvec3> ref = animatedPositionsReference(scene.animation, evaluatePose(scene.animation, 0, time));
        const std::vector<gpu::Triangle> got = animateOnGpu(*b, g, scene, 0, time);
        double worst = 0.0;
        for (const DynamicInstance& in : scene.animation.geometry.instances)
            for (uint32_t t = 0; t < in.triangleCount; ++t) {
                const gpu::Triangle& tri = got[in.firstTriangle + t];
                const glm::vec3 corners[3] = {tri.v0, tri.v1, tri.v2};
                for (int k = 0; k < 3; ++k) {
                    const glm::dvec3 want = ref[in.firstVertex + scene.animation.geometry.corners[in.firstCorner + 3 * t + k]];
                    worst = std::max(worst, glm::length(glm::dvec3(corners[k]) - want) / std::max(1.0, glm::length(want)));
                }
            }
        EXPECT_LE(worst, 1e-5) << GetParam().name << " at t=" << time;
        if (!scene.normals.empty()) {
            EXPECT_LE(worstNormalError(*b, scene, evaluatePose(scene.animation, 0, time)), 1e-4)
                << GetParam().name << " normals at t=" << time;
        }
    }
    destroyGpuAnimation(*b->ctx, g);
    EXPECT_EQ(validationMessageCount(), 0u);
}

INSTANTIATE_TEST_SUITE_P(Made, AnimateGpuMade,
                         ::testing::Values(MadeCase{"keys_inside_the_times", keysInsideTheTimes, {0.0, 0.99, 1.0, 1.5, 2.0, 7.0}},
                                           MadeCase{"single_keys", singleKeys, {0.0, 0.5, 3.0}},
                                           MadeCase{"cubic_tangents", cubicTangents, {0.0, 0.3, 1.0, 2.2, 3.0, 4.0}},
                                           MadeCase{"deep_joint_chain", deepJointChain, {0.0, 0.4, 1.0}},
                                           MadeCase{"zero_weights", zeroWeights, {0.0, 0.5, 1.0, 1.7}},
                                           MadeCase{"mirrored_normals", mirroredNormals, {0.0, 0.3, 1.0}}),
                         [](const auto& p) { return std::string(p.param.name); });

} // namespace
