// The animated fixtures (tools/make_fixtures.cpp) and corpus scenes through the importer: their dynamic instances hold
// together, the rest triangles equal the CPU reference to the bit and vertices move later; static
// scenes stay static, morphs rest at their mesh weights; and `canopy info --animation/--time`.
#include <gtest/gtest.h>
#include <algorithm>
#include <cmath>
#include <ostream>
#include <string>
#include <vector>
#include <glm/glm.hpp>
#include "engine/scene/animation.h"
#include "engine/scene/scene.h"
#include "import/gltf_fixture.h"
#include "support/cli_errors.h"
#include "support/test_support.h"

using namespace canopy;
using namespace canopy::test::import;

namespace {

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
    CANOPY_SCENE(path, c.name);
    Scene s = loadScene(path);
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
    ASSERT_GE(s.animation.animations.size(), 1u);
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

// Counts from tools/make_fixtures.cpp: four of the cubes of trs_animation move (node 3 is static),
// the skinned strip is one instance of one skin, the morphed quad has two targets.
INSTANTIATE_TEST_SUITE_P(Made, AnimationScenes,
                         ::testing::Values(AnimatedScene{"fixture:trs_animation", 4, 0, 0, true},
                                           AnimatedScene{"fixture:skinned", 1, 1, 0, true},
                                           AnimatedScene{"fixture:morph", 1, 0, 2, false}));

// Counts from the files' JSON: BoxAnimated moves node 2's mesh through node 0's translation
// (node 3's mesh stays static); the milk truck's two wheel nodes rotate, its body does not.
INSTANTIATE_TEST_SUITE_P(Corpus, AnimationScenes,
                         ::testing::Values(AnimatedScene{"AnimatedTriangle", 1, 0, 0, true},
                                           AnimatedScene{"BoxAnimated", 1, 0, 0, true},
                                           AnimatedScene{"SimpleMorph", 1, 0, 2, false},
                                           AnimatedScene{"AnimatedMorphCube", 1, 0, 2, true},
                                           AnimatedScene{"RiggedSimple", 1, 1, 0, true},
                                           AnimatedScene{"CesiumMan", 1, 1, 0, false},
                                           AnimatedScene{"CesiumMilkTruck", 2, 0, 0, true}));

void expectStatic(const std::string& path) {
    Scene s = loadScene(path);
    EXPECT_FALSE(s.animated) << path;
    EXPECT_TRUE(s.animation.geometry.instances.empty()) << path;
}

TEST(AnimationScenesStatic, StaticScenesHaveNoDynamicInstances) {
    for (const char* name : {"box", "negative_scale", "primitive_modes", "sparse", "lights"}) expectStatic(test::fixturePath(name));
}

TEST(AnimationScenesStatic, StaticCorpusScenesHaveNoDynamicInstances) {
    for (const char* name : {"Box", "Duck", "NegativeScaleTest", "MeshPrimitiveModes"}) {
        CANOPY_SCENE(path, name);
    }
    for (const char* name : {"Box", "Duck", "NegativeScaleTest", "MeshPrimitiveModes"}) expectStatic(test::corpusScene(name));
}

// The first triangle of a one-node morphed mesh whose two targets rest at `weights` is
// base + w0 t0 + w1 t1.
void expectRestAtMeshWeights(const std::string& path, double w0, double w1) {
    Scene s = loadScene(path);
    const AnimatedGeometry& g = s.animation.geometry;
    ASSERT_EQ(g.instances.size(), 1u);
    ASSERT_EQ(s.animation.nodes[0].weights, (std::vector<double>{w0, w1}));
    const DynamicInstance& inst = g.instances[0];
    for (size_t t = 0; t < s.triangles.size(); ++t) {
        const gpu::Triangle& tri = s.triangles[t];
        const glm::vec3 v[3] = {tri.v0, tri.v1, tri.v2};
        for (size_t k = 0; k < 3; ++k) {
            uint32_t i = g.corners[3 * t + k];
            glm::vec3 want = g.positions[i] + float(w0) * g.positionDeltas[i] + float(w1) * g.positionDeltas[inst.vertexCount + i];
            expectNear(v[k], want, 1e-6f, "triangle " + std::to_string(t) + " corner " + std::to_string(k));
        }
    }
}

// The morph fixture: targets lift vertex 3 by (0,0,1) and (sparse) move vertex 2 by (0.5,0,0);
// weights 0.5, 0.25 at rest, so vertex 3 rests at z 0.5 and vertex 2 at x 0.125.
TEST(AnimationScenesStatic, MorphRestsAtItsMeshWeights) {
    expectRestAtMeshWeights(test::fixturePath("morph"), 0.5, 0.25);
    Scene s = loadScene(test::fixturePath("morph"));
    ASSERT_EQ(s.triangles.size(), 2u);
    expectNear(s.triangles[1].v2, {1.0f, 1.0f, 0.5f}, 1e-6f, "vertex 3");
    expectNear(s.triangles[0].v2, {0.125f, 1.0f, 0.0f}, 1e-6f, "vertex 2");
}

// SimpleMorph: weights 0.5, 0.5 at rest.
TEST(AnimationScenesStatic, SimpleMorphRestsAtItsMeshWeights) {
    CANOPY_SCENE(path, "SimpleMorph");
    expectRestAtMeshWeights(path, 0.5, 0.5);
}

// ---- canopy info --animation / --time --------------------------------------------------------------

// tools/make_fixtures.cpp: trs_animation's 'Move' (2 s) and 'Spin' (1 s) move four cubes of 24
// vertices and 12 triangles each; its rest bounds are those of cubes at (+-2, 0, 0), (0, +-2, 0), 0.
TEST(AnimationCli, InfoListsAnimationsAndDynamicInstances) {
    auto r = test::runCanopy("info '" + test::fixturePath("trs_animation") + "'");
    ASSERT_EQ(r.exitCode, 0) << r.err;
    EXPECT_NE(r.out.find("animated: yes (triangles)\n"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("animations: 2 (0 'Move' 2 s, 1 'Spin' 1 s)\n"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("dynamic instances: 4 (96 vertices, 48 triangles, 0 skins)\n"), std::string::npos) << r.out;
    EXPECT_EQ(r.out.find("pose:"), std::string::npos) << "no pose without --time or --animation";
    auto skin = test::runCanopy("info '" + test::fixturePath("skinned") + "'");
    EXPECT_NE(skin.out.find("dynamic instances: 1 (10 vertices, 8 triangles, 1 skins)\n"), std::string::npos) << skin.out;
    auto box = test::runCanopy("info '" + test::fixturePath("box") + "'");
    EXPECT_NE(box.out.find("animations: 0\n"), std::string::npos) << box.out;
    EXPECT_NE(box.out.find("dynamic instances: 0 ("), std::string::npos) << box.out;
}

TEST(AnimationCli, InfoPosesAtATime) {
    const std::string trs = "info '" + test::fixturePath("trs_animation") + "'";
    auto rest = test::runCanopy(trs + " --time 0");
    ASSERT_EQ(rest.exitCode, 0) << rest.err;
    EXPECT_NE(rest.out.find("pose: animation 0 'Move' at 0 s: bounds min (-2.5, -2.5, -0.5) max (2.5, 2.5, 0.5)\n"), std::string::npos) << rest.out;
    auto later = test::runCanopy(trs + " --animation 0 --time 1.5");
    ASSERT_EQ(later.exitCode, 0) << later.err;
    EXPECT_NE(later.out.find("pose: animation 0 'Move' at 1.5 s: bounds"), std::string::npos) << later.out;
    const size_t pose = later.out.find("pose: ");
    ASSERT_NE(pose, std::string::npos) << later.out;
    const std::string poseLine = later.out.substr(pose, later.out.find('\n', pose) - pose);
    EXPECT_EQ(poseLine.find("min (-2.5, -2.5, -0.5) max (2.5, 2.5, 0.5)"), std::string::npos) << "the cubes moved: " << poseLine;
    auto named = test::runCanopy(trs + " --animation Spin --time=0.5");
    ASSERT_EQ(named.exitCode, 0) << named.err;
    EXPECT_NE(named.out.find("pose: animation 1 'Spin' at 0.5 s: bounds"), std::string::npos) << named.out;
}

TEST(AnimationCli, BadTimesAndAnimations) {
    const std::string truck = "info '" + test::fixturePath("trs_animation") + "'";
    test::expectOneLineError(truck + " --time -1", "option --time: -1 is negative", 2);
    test::expectOneLineError(truck + " --time nan", "option --time: 'nan' is not a finite number", 2);
    test::expectOneLineError(truck + " --time inf", "option --time", 2);
    test::expectOneLineError(truck + " --animation Drive", "option --animation Drive: no animation of that number or name (the scene has 2: 0 'Move', 1 'Spin')");
    test::expectOneLineError(truck + " --animation 2", "--animation 2: ");
    test::expectOneLineError(truck + " --animation=", "option --animation: empty value", 2);
    test::expectOneLineError("info '" + test::fixturePath("box") + "' --animation 0", "option --animation 0: ");
    test::expectOneLineError("info '" + test::fixturePath("box") + "' --animation 0", "is static");
    // bench takes both as frame options (and so as sweeps); values are checked before any GPU work.
    test::expectOneLineError("bench soup:10 --sweep time=0,-2", "option --sweep time=-2: option --time: -2 is negative", 2);
    test::expectOneLineError("bench soup:10 --time x", "option --time: 'x' is not a finite number", 2);
}

} // namespace
