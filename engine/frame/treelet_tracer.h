// The treelet traversal on the GPU (the report's III.C-D and IV.C): the treelet layout uploaded,
// the queue buffers sized once for a batch of rays, and the bulk-synchronous rounds: each round
// builds work queues (engine/passes/queues.cpp) and traverses them (traverse_treelet), until no
// ray is left. The host reads one small block per round (how many rays are still live) to size
// the next round's sort; a round cap that no valid layout reaches turns a bug into an error.
#pragma once
#include <cstdint>
#include "frame.h"
#include "passes/treelet_passes.h"
#include "treelets.h"

namespace canopy {

struct TreeletTracer {
    GpuBuffer treelets, nodes, leaves;   ///< the layout
    uint32_t treeletCount = 0;
    uint32_t roundCap = 0;               ///< a ray visits a treelet at most once from above and once
                                         ///< back from each child treelet: 2 x treelets rounds
    uint32_t roundsPerSubmit = 4;        ///< rounds per submission (H200: wall time 1.7-2.4x lower than 1,
                                         ///< GPU time the same); CANOPY_TREELET_ROUNDS_PER_SUBMIT overrides
    QueueBuffers queues;
    GpuBuffer states, stats, readback;
    QueuePrograms queuePrograms;
    ComputeProgram traverseClosest, traverseAny;
    ComputeProgram tailClosest, tailAny;  ///< traverse_treelet with TAIL = 1
    /// Once no more than this fraction of a batch is live, one TAIL dispatch finishes those rays
    /// (0: rounds to the end); CANOPY_TREELET_TAIL_FRACTION overrides (measurements).
    float tailFraction = 1.0f / 16.0f;
    uint32_t tailSteps = 16384;         ///< node steps per ray per tail dispatch (less under a loop limit)
    TreeletSettings settings;
    bool countStats = false;
    bool triangleFlags = false;  ///< traversal variant with the alpha test and back-face culling
};

/// Throws canopy::Error when the layout's largest treelet does not fit the device's shared memory,
/// or could not be walked within the driver's shader loop limit with leaves of maxLeafSize.
TreeletTracer createTreeletTracer(const VulkanContext& ctx, const TreeletLayout& layout, uint32_t maxRays,
                                  const TreeletSettings& settings, bool countStats, uint32_t maxLeafSize,
                                  bool triangleFlags = false);
void destroyTreeletTracer(const VulkanContext& ctx, TreeletTracer& tracer);

/// The device's shared memory per workgroup, for TreeletOptions::sharedBytes.
uint32_t treeletSharedBytes(const VulkanContext& ctx);

struct TreeletTraceStats {
    uint32_t rounds = 0;            ///< rounds run (summed over batches and calls)
    gpu::TraversalCounters gpu{};   ///< with countStats
};

/// Traces `count` rays at `rays` into `hits` (device addresses), closest or any hit, in batches of
/// the tracer's capacity. `cmd` holds what the caller recorded before; it is submitted (and the
/// rounds with it), and a fresh, open command buffer is returned for what follows.
VkCommandBuffer traceTreelets(const VulkanContext& ctx, VkCommandBuffer cmd, PassTimer& timer, TreeletTracer& tracer,
                              const GpuScene& scene, const BvhView& bvh, VkDeviceAddress rays, VkDeviceAddress hits,
                              uint32_t count, bool anyHit, VkDeviceAddress frameCounters, TreeletTraceStats& stats);

} // namespace canopy
