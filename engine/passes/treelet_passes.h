// The treelet traversal's passes: `queues` (shaders/queues_tag.comp, queues_flags.comp,
// queues_write.comp, with Canopy's radix sort and scan between them) and `traverse_treelet`
// (shaders/traverse_treelet.comp). The round loop that drives them is engine/frame/treelet_tracer.
#pragma once
#include "core/compute_program.h"
#include "core/gpu_buffer.h"
#include "core/pass_timer.h"
#include "passes/prefix_scan.h"
#include "passes/radix_sort.h"
#include "shaders/shared/treelet_args.h"

namespace canopy {

/// The queue buffers of one batch of rays, sized once.
struct QueueBuffers {
    RadixSort sort;          ///< keys: treelet << hashBits | hash; values: ray ids
    PrefixScan scan;         ///< exclusive scan of the queue-start flags
    GpuBuffer flags, queueIndex, queues, control;
    uint32_t maxRays = 0, queueSize = 0;
};

struct QueuePrograms {
    ComputeProgram tag, flags, write, round, build; ///< build: flags + scan + write fused (--treelet-fused-queues)
};

QueuePrograms createQueuePrograms(const VulkanContext& ctx);
void destroyQueuePrograms(const VulkanContext& ctx, QueuePrograms& programs);

/// queues_round's step `args.step` (shaders/queues_round.comp): the round's list length and grids.
void recordRoundStep(const VulkanContext& ctx, VkCommandBuffer cmd, PassTimer& timer, const QueuePrograms& programs,
                     const QueueBuffers& buffers, gpu::QueuesRoundArgs args);

/// One round's queues over the list queues_round sized (control.count): tag -> sort -> flags ->
/// scan -> write, or with `fused` tag -> sort -> build (queues_build.comp: the last three in one
/// dispatch, the queues in no fixed order). Returns which of sort.values[] holds the sorted ray
/// list (the traversal's and the next round's input).
uint32_t recordQueues(const VulkanContext& ctx, VkCommandBuffer cmd, PassTimer& timer, const QueuePrograms& programs,
                      QueueBuffers& buffers, gpu::QueuesTagArgs tag, uint32_t keyBits, bool fused = false);

/// The traversal of every queue the round wrote: one workgroup per queue (indirect dispatch,
/// pass `traverse`), or with persistentGroups > 0 that many workgroups of a PERSISTENT program
/// pulling the queues (pass `traverse.persistent`).
void recordTraverseTreelet(const VulkanContext& ctx, VkCommandBuffer cmd, PassTimer& timer, const ComputeProgram& program,
                           const QueueBuffers& buffers, bool anyHit, const gpu::TraverseTreeletArgs& args,
                           uint32_t persistentGroups = 0);

} // namespace canopy
