// queues: the treelet traversal's work queues, rebuilt every round (the report's III.D): tag each
// ray with its next treelet (and a ray hash), sort, flag queue starts, exclusive scan, write
// queues of at most one workgroup of rays and the traversal's indirect dispatch. The round's
// length and grids come from queues_round, on the GPU.
#include "treelet_passes.h"
#include <cstddef>
#include "passes.h"

namespace canopy {

QueuePrograms createQueuePrograms(const VulkanContext& ctx) {
    QueuePrograms p;
    p.tag = createProgram(ctx, "queues_tag", sizeof(gpu::QueuesTagArgs), gpu::kWorkgroupSize);
    p.flags = createProgram(ctx, "queues_flags", sizeof(gpu::QueuesFlagsArgs), gpu::kWorkgroupSize);
    p.write = createProgram(ctx, "queues_write", sizeof(gpu::QueuesWriteArgs), gpu::kWorkgroupSize);
    p.round = createProgram(ctx, "queues_round", sizeof(gpu::QueuesRoundArgs), gpu::kWorkgroupSize);
    p.build = createProgram(ctx, "queues_build", sizeof(gpu::QueuesWriteArgs), gpu::kWorkgroupSize);
    return p;
}

void destroyQueuePrograms(const VulkanContext& ctx, QueuePrograms& p) {
    for (ComputeProgram* program : {&p.tag, &p.flags, &p.write, &p.round, &p.build}) destroyProgram(ctx, *program);
}

namespace {
/// The grid queues_round wrote at `field` of the control block.
IndirectGrid gridAt(const QueueBuffers& b, VkDeviceSize field) { return {b.control.buffer, field}; }

/// The fields that queues.flags, queues.write and queues.build share: the sorted keys, the control
/// block and the key layout of the tag pass.
template <class Args>
Args sortedKeyArgs(const QueueBuffers& b, const gpu::QueuesTagArgs& tag, uint32_t sorted) {
    Args a{};
    a.keys = b.sort.keys[sorted].address;
    a.control = b.control.address;
    a.hashBits = tag.hashBits;
    a.queueSize = b.queueSize;
    a.doneTreelet = tag.doneTreelet;
    return a;
}
} // namespace

void recordRoundStep(const VulkanContext& ctx, VkCommandBuffer cmd, PassTimer& timer, const QueuePrograms& p,
                     const QueueBuffers& b, gpu::QueuesRoundArgs args) {
    args.control = b.control.address;
    args.tileSize = b.sort.tileSize;
    recordPass(ctx, cmd, timer, "queues.round", p.round, 1, args);
}

uint32_t recordQueues(const VulkanContext& ctx, VkCommandBuffer cmd, PassTimer& timer, const QueuePrograms& p,
                      QueueBuffers& b, gpu::QueuesTagArgs tag, uint32_t keyBits, bool fused) {
    // Every pass reads the round's list length (control.count) and runs the grid queues_round
    // wrote: a round with nothing to do dispatches empty grids. The scans' grids are their largest,
    // their workgroups past the count return at once.
    const IndirectGrid rayGrid = gridAt(b, offsetof(gpu::QueueControl, rayGroups));
    tag.keys = b.sort.keys[0].address;
    tag.values = b.sort.values[0].address;
    tag.control = b.control.address;
    recordPass(ctx, cmd, timer, "queues.tag", p.tag, 0, tag, rayGrid);

    uint32_t sorted = recordRadixSort(ctx, cmd, timer, b.sort, b.control.address + offsetof(gpu::QueueControl, count),
                                      gridAt(b, offsetof(gpu::QueueControl, tileGroups)), keyBits);

    if (fused) { // flags, slots (an atomic counter for the scan) and queues in one dispatch
        auto build = sortedKeyArgs<gpu::QueuesWriteArgs>(b, tag, sorted);
        build.queues = b.queues.address;
        recordPass(ctx, cmd, timer, "queues.build", p.build, 0, build, rayGrid);
        return sorted;
    }

    auto flags = sortedKeyArgs<gpu::QueuesFlagsArgs>(b, tag, sorted);
    flags.flags = b.flags.address;
    recordPass(ctx, cmd, timer, "queues.flags", p.flags, 0, flags, rayGrid);

    recordScan(ctx, cmd, timer, b.scan, b.flags.address, b.queueIndex.address, b.maxRays, false, "queues.scan",
               GpuScanCount{b.control.address + offsetof(gpu::QueueControl, count)});

    auto write = sortedKeyArgs<gpu::QueuesWriteArgs>(b, tag, sorted);
    write.flags = b.flags.address;
    write.queueIndex = b.queueIndex.address;
    write.queues = b.queues.address;
    recordPass(ctx, cmd, timer, "queues.write", p.write, 0, write, rayGrid);
    return sorted;
}

} // namespace canopy
