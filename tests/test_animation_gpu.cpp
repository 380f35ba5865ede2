// The animate pass on lavapipe against the double-precision CPU evaluation of the same pose
// (engine/scene/animation.h: animatedPositionsReference): every dynamic vertex of the animated
// scenes of ../shared/scenes at several times, within 1e-5 relative to the scene's size.
#include <gtest/gtest.h>
#include <algorithm>
#include <cmath>
#include "engine/frame/animator.h"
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

TEST_P(AnimateGpu, VerticesMatchTheDoublePrecisionEvaluation) {
    Scene scene = loadScene(scenePath(GetParam().scene));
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
        if (first.empty()) first = got;
        else
            for (size_t i = 0; i < got.size(); ++i)
                moved += got[i].v0 != first[i].v0 || got[i].v1 != first[i].v1 || got[i].v2 != first[i].v2 ? 1 : 0;
    }
    EXPECT_GT(moved, 0u) << "nothing moved over the animation";
    destroyGpuAnimation(*b->ctx, g);
    EXPECT_EQ(validationMessageCount(), 0u);
}

INSTANTIATE_TEST_SUITE_P(Shared, AnimateGpu,
                         ::testing::Values(Animated{"AnimatedTriangle"}, Animated{"BoxAnimated"}, Animated{"SimpleMorph"},
                                           Animated{"AnimatedMorphCube"}, Animated{"RiggedSimple"}, Animated{"CesiumMan"},
                                           Animated{"CesiumMilkTruck"}),
                         [](const auto& p) { return std::string(p.param.scene); });

} // namespace
