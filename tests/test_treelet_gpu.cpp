// The GPU treelet traversal (queues + traverse_treelet rounds) against the double-precision
// oracle and the stack traversal, on lavapipe with the validation layer on.
#include <gtest/gtest.h>
#include "engine/frame/frame.h"
#include "support/built_scene.h"
#include "support/ray_sets.h"
#include "support/test_support.h"

using namespace canopy;
using namespace canopy::test;

namespace {

TEST(TreeletGpu, SmokeBox) {
    Scene scene = loadScene(scenePath("Duck"));
    auto gpu = buildOnGpu(scene);
    std::vector<gpu::Ray> rays = makeRays(scene, RayKind::Eye, 4000, 1);
    std::vector<gpu::Hit> stack = gpu->trace(rays, false);
    gpu->useTreelets(TreeletSettings{3, 4, 1000, false}, 1000);
    FrameStats stats;
    std::vector<gpu::Hit> tree = gpu->trace(rays, false, &stats);
    uint32_t diff = 0, hits = 0;
    for (size_t i = 0; i < rays.size(); ++i) {
        if (stack[i].prim != gpu::kInvalid) ++hits;
        if (stack[i].prim != tree[i].prim || stack[i].t != tree[i].t) {
            if (diff < 5) ADD_FAILURE() << "ray " << i << ": stack " << stack[i].prim << " t " << stack[i].t << ", treelet " << tree[i].prim << " t " << tree[i].t;
            ++diff;
        }
    }
    EXPECT_EQ(diff, 0u);
    EXPECT_GT(hits, 100u);
    std::printf("treelets %zu rounds %u\n", gpu->layout.treelets.size(), stats.queueRounds);
    gpu.reset();
    EXPECT_EQ(validationMessageCount(), 0u);
}

} // namespace
