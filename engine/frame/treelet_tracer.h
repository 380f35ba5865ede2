// The treelet traversal on the GPU (the report's III.C-D and IV.C): the treelet layout uploaded,
// the queue buffers sized once for a batch of rays, and the bulk-synchronous rounds: each round
// builds work queues (engine/passes/queues.cpp) and traverses them (traverse_treelet), until no
// ray is left. The rounds are recorded ahead and driven by the GPU: queues_round sizes each
// round from the last one's outcome (empty grids once a batch is done or in its tail), a tail
// dispatch finishes the last few rays, and the host reads the rounds each trace took only when
// the frame's fence signals, to record as many (and a few more) in the next frame.
#pragma once
#include <cstdint>
#include <vector>
#include "frame.h"
#include "passes/treelet_passes.h"
#include "treelets.h"

namespace canopy {

/// Rounds recorded per trace before the tracer has seen a frame (a trace that needs more goes
/// on in the tail dispatches: slower, the same hits).
constexpr uint32_t kFirstRoundsAhead = 6;
/// Traces per frame whose rounds the log keeps (2 per ray stack iteration, and the bench's ray sets).
constexpr uint32_t kRoundLogTraces = 2 * kMaxShadeIterations + 2;
/// Workgroups of the persistent traversal's grid on a GPU: about what an H100's 132 SMs hold at
/// once with a 64-invocation workgroup and a treelet of up to 32 KiB of shared memory each.
constexpr uint32_t kPersistentGroups = 1024;

struct TreeletTracer {
    GpuBuffer treelets, nodes, leaves;   ///< the layout
    uint32_t treeletCount = 0;
    uint32_t roundCap = 0;               ///< a ray visits a treelet at most once from above and once
                                         ///< back from each child treelet: 2 x treelets rounds
    QueueBuffers queues;
    uint32_t rayCapacity = 0;            ///< rays a trace may name (states and hits are per ray)
    GpuBuffer states, stats, roundLog;   ///< roundLog: [0] rounds of the frame, [1 + k] trace k's
    QueuePrograms queuePrograms;
    ComputeProgram traverseClosest, traverseAny;
    ComputeProgram tailClosest, tailAny;  ///< traverse_treelet with TAIL = 1
    /// Once no more than this fraction of a batch is live, the tail dispatch finishes those rays
    /// (0: rounds to the end of those recorded); CANOPY_TREELET_TAIL_FRACTION overrides (measurements).
    float tailFraction = 1.0f / 16.0f;
    uint32_t tailSteps = UINT32_MAX;     ///< node steps per ray per tail dispatch (bounded under a loop limit)
    uint32_t tails = 1;                  ///< tail dispatches recorded per batch (under a loop limit, enough
                                         ///< for a walk through every treelet)
    uint32_t roundsAhead = 0;            ///< rounds recorded per batch (0: learned from the last frame)
    std::vector<uint32_t> roundsSeen;    ///< per trace of the last collected frame, rounds that had work
                                         ///< (| gpu::kRoundsCutShort where they ran out before the tail)
    uint32_t traces = 0;                 ///< traces of a sample recorded since recordTreeletBegin (TraceRays::trace + 1 at most)
    /// --treelet-persistent on: workgroups of the traversal's fixed grid (0: one per queue). On a
    /// GPU kPersistentGroups (CANOPY_TREELET_PERSISTENT_GROUPS overrides, for measurements); under
    /// a shader loop limit enough that queuesPerGroup each take every queue a round can have.
    uint32_t persistentGroups = 0;
    uint32_t queuesPerGroup = UINT32_MAX; ///< queues one persistent workgroup takes at most (the loop limit)
    TreeletSettings settings;
    bool countStats = false;
    bool triangleFlags = false;  ///< traversal variant with the alpha test and back-face culling
};

/// Throws canopy::Error when the layout's largest treelet does not fit the device's shared memory,
/// or could not be walked within the driver's shader loop limit with leaves of maxLeafSize.
/// `batch`: rays per batch (the queue buffers); `rayCapacity`: rays a trace may name.
TreeletTracer createTreeletTracer(const VulkanContext& ctx, const TreeletLayout& layout, uint32_t batch,
                                  uint32_t rayCapacity, const TreeletSettings& settings, bool countStats,
                                  uint32_t maxLeafSize, bool triangleFlags = false);
void destroyTreeletTracer(const VulkanContext& ctx, TreeletTracer& tracer);

/// The device's shared memory per workgroup, for TreeletOptions::sharedBytes.
uint32_t treeletSharedBytes(const VulkanContext& ctx);

/// Before a frame's (or a query's) first trace: the round log and the counters cleared.
void recordTreeletBegin(VkCommandBuffer cmd, TreeletTracer& tracer);
/// Records the trace of `rays` in batches of the tracer's capacity, every round and tail ahead;
/// never submits or waits.
void recordTreeletTrace(const VulkanContext& ctx, VkCommandBuffer cmd, PassTimer& timer, TreeletTracer& tracer,
                        const GpuScene& scene, const BvhView& bvh, const TraceRays& rays);
/// After the last trace: the round log (and with countStats the counters) copied to `results`
/// at `offset` (treeletResultBytes()).
void recordTreeletResults(VkCommandBuffer cmd, const TreeletTracer& tracer, const GpuBuffer& results, VkDeviceSize offset);
VkDeviceSize treeletResultBytes();
/// Reads that copy once the fence signalled: stats.queueRounds, stats.counters, and the rounds
/// the next frame records.
void readTreeletResults(TreeletTracer& tracer, const void* results, FrameStats& stats);

} // namespace canopy
