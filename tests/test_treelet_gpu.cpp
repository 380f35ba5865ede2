// The GPU treelet traversal (queues + traverse_treelet rounds) against the double-precision
// oracle and against the stack traversal, on lavapipe with the validation layer on: every ray
// kind, treelet depths 1 to 8, several minimum sizes, batches smaller than the ray count, and
// shadow any-hit against brute force.
#include <gtest/gtest.h>
#include "engine/frame/frame.h"
#include "engine/scene/hard_cases.h"
#include "support/built_scene.h"
#include "support/ray_sets.h"
#include "support/test_support.h"

using namespace canopy;
using namespace canopy::test;

namespace {

struct Config {
    uint32_t depth, minNodes;
};
// Depths 1..8, minimum sizes 0 (no merging) to 64.
const Config kConfigs[] = {{1, 16}, {2, 0}, {3, 8}, {4, 1}, {5, 32}, {6, 8}, {7, 64}, {8, 0}};

class TreeletTraversal : public ::testing::TestWithParam<SceneCase> {};

TEST_P(TreeletTraversal, MatchesTheOracleAndTheStackTraversal) {
    CANOPY_SCENE(path, GetParam().name);
    Scene scene = loadScene(path);
    auto gpu = buildOnGpu(scene);
    const uint32_t perConfig = 6250; // x 8 configurations = 50,000 rays of each kind
    const uint32_t batch = 5000;      // smaller than the ray count: three batches per trace
    uint32_t seed = 1, totalHits = 0, totalRays = 0, totalTies = 0;
    for (const Config& c : kConfigs) {
        gpu->useStack();
        std::vector<std::vector<gpu::Ray>> sets;
        std::vector<std::vector<gpu::Hit>> stackHits;
        for (RayKind kind : {RayKind::Eye, RayKind::Random, RayKind::Inside, RayKind::AxisParallel}) {
            sets.push_back(makeRays(scene, kind, perConfig, seed++));
            stackHits.push_back(gpu->trace(sets.back(), false));
        }
        gpu->useTreelets(TreeletSettings{c.depth, c.minNodes, batch, c.depth % 2 == 0}, batch);
        for (size_t k = 0; k < sets.size(); ++k) {
            std::vector<gpu::Hit> hits = gpu->trace(sets[k], false);
            HitComparison o = compareWithOracle(scene, sets[k], hits, true);
            EXPECT_EQ(o.mismatches, 0u) << "depth " << c.depth << " min " << c.minNodes << " kind " << k << ": " << o.firstMismatch;
            std::string first;
            EXPECT_EQ(differencesFromStack(stackHits[k], hits, first), 0u)
                << "depth " << c.depth << " min " << c.minNodes << " kind " << k << ": " << first;
            totalHits += o.hits;
            totalRays += o.rays;
            totalTies += o.ties;
        }
        // Shadow rays: finite segments; any-hit must agree with brute force on blocked or clear.
        std::vector<gpu::Ray> segments = makeRays(scene, RayKind::Random, perConfig / 4, seed++);
        float diag = glm::length(scene.boundsMax - scene.boundsMin);
        for (size_t i = 0; i < segments.size(); ++i) segments[i].tmax = diag * (0.05f + 0.5f * float(i % 7) / 7.0f);
        HitComparison s = compareWithOracle(scene, segments, gpu->trace(segments, true), false);
        EXPECT_EQ(s.mismatches, 0u) << "depth " << c.depth << " shadow: " << s.firstMismatch;
        EXPECT_GT(s.hits, 0u);
    }
    EXPECT_GT(totalHits, totalRays / 10) << "too few rays hit anything";
    EXPECT_LT(totalTies, totalRays / 100) << "more than 1% of rays excused as ties";
    gpu.reset();
    EXPECT_EQ(validationMessageCount(), 0u);
}

INSTANTIATE_TEST_SUITE_P(Scenes, TreeletTraversal, ::testing::Values(SceneCase{"cornell_box"}, SceneCase{"fixture:spheres"}),
                         sceneCaseName);
INSTANTIATE_TEST_SUITE_P(Corpus, TreeletTraversal, ::testing::Values(SceneCase{"Duck"}, SceneCase{"StanfordBunny"}),
                         sceneCaseName);

TEST(TreeletTraversal, EmptyAndOneTriangleScenes) {
    Scene empty;
    auto e = buildOnGpu(empty);
    e->useTreelets(TreeletSettings{}, 64);
    std::vector<gpu::Ray> rays(100, gpu::Ray{glm::vec3(0.0f), 0.0f, glm::vec3(0.0f, 0.0f, 1.0f), 1e30f});
    for (auto& h : e->trace(rays, false)) EXPECT_EQ(h.prim, gpu::kInvalid);
    e.reset();

    Scene one = oneTriangleScene();
    auto g = buildOnGpu(one);
    g->useTreelets(TreeletSettings{}, 64);
    std::vector<gpu::Ray> q = {{glm::vec3(0, 0, 0), 0.0f, glm::vec3(0, 0, 1), 1e30f},
                               {glm::vec3(0, 0, 0), 0.0f, glm::vec3(0, 0, -1), 1e30f},
                               {glm::vec3(0, 0, 0), 0.0f, glm::vec3(0, 0, 1), 4.0f},
                               {glm::vec3(0, 0, 0), 2.0f, glm::vec3(0, 0, 1), 1.0f}}; // tmax < tmin: inactive
    auto hits = g->trace(q, false);
    EXPECT_EQ(hits[0].prim, 0u);
    EXPECT_NEAR(hits[0].t, 5.0f, 1e-6f);
    EXPECT_EQ(hits[1].prim, gpu::kInvalid);
    EXPECT_EQ(hits[2].prim, gpu::kInvalid) << "tmax 4 ends before the triangle at 5";
    EXPECT_EQ(hits[3].prim, gpu::kInvalid);
    EXPECT_TRUE(g->trace(q, true)[0].prim == 0u);
    g.reset();
    EXPECT_EQ(validationMessageCount(), 0u);
}

// This test once corrupted the heap now and then on CI: not the tracer but the validation layer
// (1.3.239), whose thread retired a freed command buffer after the next one got its handle and
// erased that one's debug labels while they were being recorded (valgrind: a write into freed
// label blocks at the radix sort's passes of the rounds). submitAndWait now waits for the queue
// with the layer on (engine/core/vk_context.cpp); valgrind with the layer is clean.
TEST(TreeletTraversal, HardCasesMatchTheStackTraversal) {
    // Many triangles sharing one centroid (one deep chain of equal codes) and a huge ground plane
    // with a tiny object: the trees whose treelets are the least regular.
    bool manyRounds = false;
    for (Scene scene : {hard::sharedCentroid(20000, glm::vec3(0.3f, 0.2f, 0.1f), 7), hard::groundPlaneWithTinyObject(1e4f, 1e-2f)}) {
        auto gpu = buildOnGpu(scene);
        std::vector<gpu::Ray> rays = makeRays(scene, RayKind::Random, 5000, 3);
        std::vector<gpu::Hit> stack = gpu->trace(rays, false);
        std::vector<gpu::Hit> stackAny = gpu->trace(rays, true);
        gpu->useTreelets(TreeletSettings{4, 8, 2000, false}, 2000);
        std::string first;
        EXPECT_EQ(differencesFromStack(stack, gpu->trace(rays, false), first), 0u) << first;
        TreeletTracer& tracer = *gpu->treelets();
        // Rounds ahead as the last trace needed them (learned), then one round with the rest in the
        // tail, then every round the layout allows without a tail: the same hits.
        EXPECT_FALSE(tracer.roundsSeen.empty()) << "the first trace's rounds were read back with it";
        EXPECT_EQ(differencesFromStack(stack, gpu->trace(rays, false), first), 0u) << "learned rounds: " << first;
        for (uint32_t ahead : {1u, tracer.roundCap}) {
            tracer.roundsAhead = ahead;
            for (float tail : {0.0f, 1.0f / 16.0f, 1.0f}) {
                tracer.tailFraction = tail;
                if (ahead == 1 && tail == 0.0f) continue; // no tail would leave rays unfinished
                EXPECT_EQ(differencesFromStack(stack, gpu->trace(rays, false), first), 0u)
                    << ahead << " rounds ahead, tail " << tail << ": " << first;
                std::vector<gpu::Hit> any = gpu->trace(rays, true);
                uint32_t blockedDiffer = 0;
                for (size_t i = 0; i < any.size(); ++i)
                    blockedDiffer += (any[i].prim == gpu::kInvalid) != (stackAny[i].prim == gpu::kInvalid);
                EXPECT_EQ(blockedDiffer, 0u) << "any hit, " << ahead << " rounds ahead, tail " << tail;
            }
        }
        // Rounds to the end, and a pass timer far smaller than the trace's passes: the timer
        // grows while the trace records (no timestamp is read before the fence).
        tracer.roundsAhead = tracer.roundCap;
        tracer.tailFraction = 0.0f;
        destroyPassTimer(*gpu->ctx, gpu->renderer.timer);
        gpu->renderer.timer = createPassTimer(*gpu->ctx, 200);
        FrameStats stats;
        EXPECT_EQ(differencesFromStack(stack, gpu->trace(rays, false, &stats), first), 0u) << "small timer: " << first;
        uint32_t traverseDispatches = 0;
        for (const PassTime& p : stats.passes)
            if (p.name == "traverse") traverseDispatches = p.dispatches;
        EXPECT_GE(traverseDispatches, stats.queueRounds) << "a round with work is a recorded traverse";
        EXPECT_GT(stats.queueRounds, 1u);
        manyRounds = manyRounds || traverseDispatches * 8 > 200;
    }
    EXPECT_TRUE(manyRounds) << "no scene had more passes than the small timer holds";
    EXPECT_EQ(validationMessageCount(), 0u);
}

// A treelet larger than the shared memory the traversal was made for (a layout that no longer
// matches its tracer): the traversal reports an error instead of writing past its shared arrays
// (on lavapipe, past a heap block of the process).
TEST(TreeletTraversal, ATreeletBeyondItsSharedMemoryIsAnError) {
    Scene scene = loadScene(fixturePath("spheres"));
    auto gpu = buildOnGpu(scene);
    std::vector<gpu::Ray> rays = makeRays(scene, RayKind::Eye, 2048, 5);
    std::vector<gpu::Hit> stack = gpu->trace(rays, false);
    gpu->useTreelets(TreeletSettings{4, 8, 0, false}, 4096);
    std::string first;
    ASSERT_EQ(differencesFromStack(stack, gpu->trace(rays, false), first), 0u) << first; // the layout as made works
    const TreeletLayout& layout = *treeletLayoutOf(*gpu->tracer);
    std::vector<gpu::Treelet> bad = layout.treelets;
    bad[0].nodeCount = layout.maxNodeCount + 64; // the root treelet: every ray starts there
    uploadVector(*gpu->ctx, gpu->treelets()->treelets, bad);
    try {
        gpu->trace(rays, false);
        FAIL() << "a treelet of " << bad[0].nodeCount << " nodes traversed with room for " << layout.maxNodeCount;
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("outside its range"), std::string::npos) << e.what();
    }
    EXPECT_EQ(validationMessageCount(), 0u);
}

TEST(TreeletTraversal, StatsCountWarpOccupancyAndRounds) {
    Scene scene = loadScene(fixturePath("spheres"));
    auto gpu = buildOnGpu(scene);
    gpu->useTreelets(TreeletSettings{4, 8, 0, false}, 4096, true);
    std::vector<gpu::Ray> rays = makeRays(scene, RayKind::Eye, 4096, 5);
    FrameStats stats;
    std::vector<gpu::Hit> hits = gpu->trace(rays, false, &stats);
    const gpu::TraversalCounters& c = stats.counters;
    EXPECT_GT(stats.queueRounds, 1u);
    EXPECT_LE(stats.queueRounds, gpu->treelets()->roundCap);
    EXPECT_GT(c.leafVisits, 0u);
    EXPECT_GE(c.leafSlots, c.leafVisits) << "occupancy above 1";
    EXPECT_GE(c.treeletVisits, uint32_t(rays.size() / 2));
    EXPECT_GT(c.nodeVisits, c.treeletVisits / 2);

    // The stack traversal's counters on the same rays: the same tree, so about the same visits
    // (the treelet traversal re-tests a pending sibling against the nearer hit found since, and
    // so visits a little less).
    auto stack = buildOnGpu(scene);
    FrameStats s;
    stack->trace(rays, false, &s, true);
    EXPECT_GT(s.counters.leafVisits, 0u);
    EXPECT_GE(s.counters.leafSlots, s.counters.leafVisits);
    EXPECT_GE(s.counters.nodeVisits, c.nodeVisits);
    EXPECT_LT(s.counters.nodeVisits, c.nodeVisits * 5 / 4);
    EXPECT_EQ(validationMessageCount(), 0u);
}

} // namespace
