// The treelet tracer's knobs from the report's future work (issue 19, point 5), on lavapipe with
// the validation layer on: --treelet-persistent (a fixed grid of workgroups pulling queues from
// an atomic cursor) and --treelet-fused-queues (the queues' flags, scan and write in one
// dispatch), each alone and together: the same hits as the stack traversal and the oracle on
// every ray kind, the same any-hit answers as brute force, and the dispatch structure each
// promises (the pass timer's names and dispatch counts).
#include <gtest/gtest.h>
#include <algorithm>
#include "engine/frame/frame.h"
#include "engine/frame/treelet_tracer.h"
#include "engine/scene/generated_scene.h"
#include "support/built_scene.h"
#include "support/ray_sets.h"
#include "support/test_support.h"

using namespace canopy;
using namespace canopy::test;

namespace {


struct Knobs {
    bool persistent, fused;
};
const Knobs kKnobs[] = {{true, false}, {false, true}, {true, true}};

std::string knobName(const Knobs& k) {
    return std::string(k.persistent ? "persistent" : "") + (k.persistent && k.fused ? "+" : "") + (k.fused ? "fused" : "");
}

/// Dispatches of the passes named `name` in the trace's pass times (0 where none ran).
uint32_t dispatchesOf(const FrameStats& stats, const std::string& name) {
    uint32_t n = 0;
    for (const PassTime& p : stats.passes)
        if (p.name == name) n += p.dispatches;
    return n;
}

Scene sceneOf(const std::string& name) {
    if (name.rfind("city:", 0) == 0) return *generatedScene(name);
    return loadScene(scenePathOf(name));
}

class TreeletKnobs : public ::testing::TestWithParam<const char*> {};

TEST_P(TreeletKnobs, SameHitsAsTheStackTraversalAndTheOracle) {
    const Scene scene = sceneOf(GetParam());
    auto gpu = buildOnGpu(scene);
    const uint32_t n = 2500, batch = 2000; // two batches per trace
    uint32_t seed = 11;
    std::vector<std::vector<gpu::Ray>> sets;
    std::vector<std::vector<gpu::Hit>> stackHits;
    for (RayKind kind : {RayKind::Eye, RayKind::Random, RayKind::Inside, RayKind::AxisParallel}) {
        sets.push_back(makeRays(scene, kind, n, seed++));
        stackHits.push_back(gpu->trace(sets.back(), false));
    }
    std::vector<gpu::Ray> segments = makeRays(scene, RayKind::Random, n / 2, seed++);
    const float diag = glm::length(scene.boundsMax - scene.boundsMin);
    for (size_t i = 0; i < segments.size(); ++i) segments[i].tmax = diag * (0.05f + 0.5f * float(i % 7) / 7.0f);
    for (const Knobs& k : kKnobs) {
        TreeletSettings settings{4, 8, batch, k.fused}; // the ray hash with the fused build
        settings.persistent = k.persistent;
        settings.fusedQueues = k.fused;
        gpu->useTreelets(settings, batch);
        for (size_t s = 0; s < sets.size(); ++s) {
            FrameStats stats;
            std::vector<gpu::Hit> hits = gpu->trace(sets[s], false, &stats);
            std::string first;
            EXPECT_EQ(differencesFromStack(stackHits[s], hits, first), 0u) << knobName(k) << " kind " << s << ": " << first;
            HitComparison o = compareWithOracle(scene, sets[s], hits, true);
            EXPECT_EQ(o.mismatches, 0u) << knobName(k) << " kind " << s << ": " << o.firstMismatch;
            if (s != 1) continue;
            // The dispatch structure: the old passes gone where a knob replaces them.
            EXPECT_EQ(dispatchesOf(stats, "traverse") > 0, !k.persistent) << knobName(k);
            EXPECT_EQ(dispatchesOf(stats, "traverse.persistent") > 0, k.persistent) << knobName(k);
            EXPECT_EQ(dispatchesOf(stats, "queues.build") > 0, k.fused) << knobName(k);
            EXPECT_EQ(dispatchesOf(stats, "queues.flags") > 0, !k.fused) << knobName(k);
            EXPECT_EQ(dispatchesOf(stats, "queues.write") > 0, !k.fused) << knobName(k);
            if (k.fused) {
                EXPECT_EQ(dispatchesOf(stats, "queues.build"), dispatchesOf(stats, "queues.tag"));
            }
            EXPECT_GT(stats.queueRounds, 0u);
        }
        HitComparison any = compareWithOracle(scene, segments, gpu->trace(segments, true), false);
        EXPECT_EQ(any.mismatches, 0u) << knobName(k) << " shadow: " << any.firstMismatch;
        EXPECT_GT(any.hits, 0u);
    }
    gpu.reset();
    EXPECT_EQ(validationMessageCount(), 0u);
}

INSTANTIATE_TEST_SUITE_P(Scenes, TreeletKnobs, ::testing::Values("cornell_box", "fixture:spheres", "city:20000"),
                         [](const ::testing::TestParamInfo<const char*>& i) {
                             std::string s = i.param;
                             std::replace_if(s.begin(), s.end(), [](char c) { return !std::isalnum(unsigned(c)); }, '_');
                             return s;
                         });

// The persistent grid really loops: one workgroup for the whole round takes queue after queue
// (at most queuesPerGroup under lavapipe's loop limit; the queues it cannot take wait for the next
// round or the tail), and the hits stay the stack traversal's.
TEST(TreeletKnobs, OnePersistentWorkgroupTakesQueueAfterQueue) {
    const Scene scene = *generatedScene("city:20000");
    auto gpu = buildOnGpu(scene);
    std::vector<gpu::Ray> rays = makeRays(scene, RayKind::Random, 3000, 7);
    std::vector<gpu::Hit> stack = gpu->trace(rays, false);
    TreeletSettings settings{4, 8, 0, false};
    settings.persistent = true;
    gpu->useTreelets(settings, 3000);
    std::string first;
    ASSERT_EQ(differencesFromStack(stack, gpu->trace(rays, false), first), 0u) << first;
    TreeletTracer& tracer = *gpu->treelets();
    // Under the loop limit the default grid still takes a round's most queues (one ray each).
    ASSERT_GE(tracer.queuesPerGroup, 2u) << "a workgroup that takes one queue does not loop";
    EXPECT_GE(uint64_t(tracer.persistentGroups) * tracer.queuesPerGroup, 3000u);
    // The full grid: the rounds recorded (learned from the trace before) finish the batch.
    gpu->trace(rays, false);
    ASSERT_FALSE(tracer.roundsSeen.empty());
    EXPECT_EQ(tracer.roundsSeen[0] & gpu::kRoundsCutShort, 0u) << "the full grid's rounds reach the tail as learned";
    tracer.persistentGroups = 1;
    EXPECT_EQ(differencesFromStack(stack, gpu->trace(rays, false), first), 0u) << "one workgroup: " << first;
    // One workgroup takes fewer queues per round than there are: rays are still live when the
    // rounds recorded run out (the tail finishes them).
    if (tracer.queuesPerGroup != UINT32_MAX) { // without a loop limit one workgroup takes every queue
        EXPECT_NE(tracer.roundsSeen[0] & gpu::kRoundsCutShort, 0u) << "one workgroup did the work of the whole grid";
    }
    EXPECT_EQ(validationMessageCount(), 0u);
}

} // namespace
