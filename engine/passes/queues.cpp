// queues: the treelet traversal's work queues, rebuilt every round (the report's III.D): tag each
// ray with its next treelet (and a ray hash), sort, flag queue starts, exclusive scan, write
// queues of at most one workgroup of rays and the traversal's indirect dispatch.
#include "treelet_passes.h"
#include "passes.h"

namespace canopy {

QueuePrograms createQueuePrograms(const VulkanContext& ctx) {
    QueuePrograms p;
    p.tag = createProgram(ctx, "queues_tag", sizeof(gpu::QueuesTagArgs), gpu::kWorkgroupSize);
    p.flags = createProgram(ctx, "queues_flags", sizeof(gpu::QueuesFlagsArgs), gpu::kWorkgroupSize);
    p.write = createProgram(ctx, "queues_write", sizeof(gpu::QueuesWriteArgs), gpu::kWorkgroupSize);
    return p;
}

void destroyQueuePrograms(const VulkanContext& ctx, QueuePrograms& p) {
    for (ComputeProgram* program : {&p.tag, &p.flags, &p.write}) destroyProgram(ctx, *program);
}

uint32_t recordQueues(const VulkanContext& ctx, VkCommandBuffer cmd, PassTimer& timer, const QueuePrograms& p,
                      QueueBuffers& b, gpu::QueuesTagArgs tag, uint32_t keyBits) {
    uint32_t count = tag.count;
    tag.keys = b.sort.keys[0].address;
    tag.values = b.sort.values[0].address;
    tag.control = b.control.address;
    recordPass(ctx, cmd, timer, "queues.tag", p.tag, count, tag);

    uint32_t sorted = recordRadixSort(ctx, cmd, timer, b.sort, count, keyBits);

    gpu::QueuesFlagsArgs flags{};
    flags.keys = b.sort.keys[sorted].address;
    flags.flags = b.flags.address;
    flags.control = b.control.address;
    flags.count = count;
    flags.hashBits = tag.hashBits;
    flags.queueSize = b.queueSize;
    flags.doneTreelet = tag.doneTreelet;
    recordPass(ctx, cmd, timer, "queues.flags", p.flags, count, flags);

    recordScan(ctx, cmd, timer, b.scan, b.flags.address, b.queueIndex.address, count, false, "queues.scan");

    gpu::QueuesWriteArgs write{};
    write.keys = flags.keys;
    write.flags = b.flags.address;
    write.queueIndex = b.queueIndex.address;
    write.queues = b.queues.address;
    write.control = b.control.address;
    write.count = count;
    write.hashBits = tag.hashBits;
    write.queueSize = b.queueSize;
    write.doneTreelet = tag.doneTreelet;
    recordPass(ctx, cmd, timer, "queues.write", p.write, count, write);
    return sorted;
}

} // namespace canopy
