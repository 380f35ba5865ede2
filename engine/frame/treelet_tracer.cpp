#include "treelet_tracer.h"
#include <algorithm>
#include <bit>
#include <cstdlib>
#include <cstring>
#include "core/error.h"

namespace canopy {

uint32_t treeletSharedBytes(const VulkanContext& ctx) { return ctx.limits.maxSharedMemory; }

TreeletTracer createTreeletTracer(const VulkanContext& ctx, const TreeletLayout& layout, uint32_t maxRays,
                                  const TreeletSettings& settings, bool countStats, uint32_t maxLeafSize,
                                  bool triangleFlags) {
    TreeletTracer t;
    t.settings = settings;
    t.countStats = countStats;
    t.treeletCount = uint32_t(layout.treelets.size());
    t.roundCap = 2 * t.treeletCount + 2;
    // Rounds recorded per submission (1: the host reads the live count after every round).
    if (const char* env = std::getenv("CANOPY_TREELET_ROUNDS_PER_SUBMIT")) t.roundsPerSubmit = std::max(1, std::atoi(env));
    uint32_t maxNodes = std::max(layout.maxNodeCount, 1u), maxLeaves = std::max(layout.maxLeafCount, 1u);
    uint64_t shared = uint64_t(maxNodes) * 64 + uint64_t(maxLeaves) * 8;
    if (shared > ctx.limits.maxSharedMemory)
        throw Error("treelets of " + std::to_string(maxNodes) + " nodes need " + std::to_string(shared) +
                    " bytes of shared memory; " + ctx.deviceName + " has " + std::to_string(ctx.limits.maxSharedMemory));
    // A round's walk through one treelet takes at most the shader's step cap of that treelet.
    uint32_t roundSteps = 4 * (maxNodes + maxLeaves) + 16;
    if (roundSteps > loopSafeSteps(ctx, maxLeafSize))
        throw Error("treelets of " + std::to_string(maxNodes) + " nodes with leaves of up to " +
                    std::to_string(maxLeafSize) + " triangles could run past " + ctx.deviceName +
                    "'s shader loop limit (" + std::to_string(ctx.limits.shaderLoopLimit) +
                    " iterations); lower --treelet-depth, --treelet-min or --max-leaf-size");
    t.tailSteps = std::min(t.tailSteps, loopSafeSteps(ctx, maxLeafSize));
    try { // a failed allocation (a batch too large for the device) releases what was made
        t.treelets = createBuffer(ctx, layout.treelets.size() * sizeof(gpu::Treelet), "treelets");
        t.nodes = createBuffer(ctx, layout.nodes.size() * sizeof(gpu::TreeletNode), "treelet nodes");
        t.leaves = createBuffer(ctx, layout.leaves.size() * sizeof(gpu::TreeletLeaf), "treelet leaves");
        uploadVector(ctx, t.treelets, layout.treelets);
        uploadVector(ctx, t.nodes, layout.nodes);
        uploadVector(ctx, t.leaves, layout.leaves);

        maxRays = std::max(maxRays, 1u);
        QueueBuffers& q = t.queues;
        q.maxRays = maxRays;
        // Rays per work queue = the traversal's workgroup size (CANOPY_TREELET_QUEUE_SIZE overrides,
        // for measurements).
        q.queueSize = gpu::kWorkgroupSize;
        if (const char* env = std::getenv("CANOPY_TREELET_QUEUE_SIZE"))
            q.queueSize = std::clamp(uint32_t(std::atoi(env)), ctx.limits.subgroupSize, ctx.limits.maxWorkgroupSize);
        q.sort = createRadixSort(ctx, maxRays);
        q.sort.timerPrefix = "queues.sort";
        q.scan = createPrefixScan(ctx, maxRays);
        q.flags = createBuffer(ctx, uint64_t(maxRays) * 4, "queue flags");
        q.queueIndex = createBuffer(ctx, uint64_t(maxRays) * 4, "queue index");
        q.queues = createBuffer(ctx, uint64_t(maxRays) * sizeof(gpu::WorkQueue), "work queues");
        q.control = createBuffer(ctx, sizeof(gpu::QueueControl), "queue control");
        t.states = createBuffer(ctx, uint64_t(maxRays) * sizeof(gpu::TraversalState), "traversal states");
        t.stats = createBuffer(ctx, sizeof(gpu::TraversalCounters), "traversal counters");
        t.readback = createReadbackBuffer(ctx, sizeof(gpu::QueueControl), "queue control readback");
        t.queuePrograms = createQueuePrograms(ctx);
        uint32_t stats = countStats ? 1u : 0u, flags = triangleFlags ? 1u : 0u;
        t.triangleFlags = triangleFlags;
        t.traverseClosest = createProgram(ctx, "traverse_treelet", sizeof(gpu::TraverseTreeletArgs), q.queueSize,
                                              {0u, stats, maxNodes, maxLeaves, 0u, flags});
        t.traverseAny = createProgram(ctx, "traverse_treelet", sizeof(gpu::TraverseTreeletArgs), q.queueSize,
                                      {1u, stats, maxNodes, maxLeaves, 0u, flags});
        t.tailClosest = createProgram(ctx, "traverse_treelet", sizeof(gpu::TraverseTreeletArgs), gpu::kWorkgroupSize,
                                      {0u, stats, 1u, 1u, 1u, flags});
        t.tailAny = createProgram(ctx, "traverse_treelet", sizeof(gpu::TraverseTreeletArgs), gpu::kWorkgroupSize,
                                  {1u, stats, 1u, 1u, 1u, flags});
        if (const char* env = std::getenv("CANOPY_TREELET_TAIL_FRACTION")) t.tailFraction = float(std::atof(env));
    } catch (...) {
        destroyTreeletTracer(ctx, t);
        throw;
    }
    return t;
}

void destroyTreeletTracer(const VulkanContext& ctx, TreeletTracer& t) {
    for (GpuBuffer* b : {&t.treelets, &t.nodes, &t.leaves, &t.states, &t.stats, &t.readback, &t.queues.flags,
                         &t.queues.queueIndex, &t.queues.queues, &t.queues.control})
        destroyBuffer(ctx, *b);
    destroyRadixSort(ctx, t.queues.sort);
    destroyPrefixScan(ctx, t.queues.scan);
    destroyQueuePrograms(ctx, t.queuePrograms);
    destroyProgram(ctx, t.traverseClosest);
    destroyProgram(ctx, t.traverseAny);
    destroyProgram(ctx, t.tailClosest);
    destroyProgram(ctx, t.tailAny);
    t = TreeletTracer{};
}

VkCommandBuffer traceTreelets(const VulkanContext& ctx, VkCommandBuffer cmd, PassTimer& timer, TreeletTracer& t,
                              const GpuScene& scene, const BvhView& bvh, VkDeviceAddress rays, VkDeviceAddress hits,
                              uint32_t count, bool anyHit, VkDeviceAddress frameCounters, TreeletTraceStats& stats) {
    const uint32_t hashBits = t.settings.rayHash ? gpu::kRayHashBits : 0u;
    // The finished-ray key (treelet count) must fit: bits for the treelet count, then the hash.
    const uint32_t keyBits = uint32_t(std::bit_width(std::max(t.treeletCount, 1u))) + hashBits;
    const uint32_t batch = t.queues.maxRays;
    if (t.countStats) {
        vkCmdFillBuffer(cmd, t.stats.buffer, 0, VK_WHOLE_SIZE, 0);
        computeBarrier(cmd);
    }
    for (uint32_t offset = 0; offset < count; offset += batch) {
        uint32_t n = std::min(batch, count - offset);
        VkDeviceAddress batchRays = rays + VkDeviceAddress(offset) * sizeof(gpu::Ray);
        VkDeviceAddress batchHits = hits + VkDeviceAddress(offset) * sizeof(gpu::Hit);
        // listed: entries of the ray list that can hold live rays (they sort first; the rays that
        // finish during a round are still among them until the next round's sort drops them).
        uint32_t listed = n, sorted = 0, recorded = 0;
        const uint32_t tailLimit = uint32_t(double(t.tailFraction) * double(n));
        gpu::TraverseTreeletArgs trav{};
        trav.treeletCount = t.treeletCount;
        trav.rayCount = n;
        vkCmdFillBuffer(cmd, t.queues.control.buffer, 0, VK_WHOLE_SIZE, 0);
        computeBarrier(cmd);
        bool tailNext = false;
        uint32_t tails = 0;
        for (;;) {
            if (tailNext) {
                // The few rays left go on in one dispatch, crossing treelets in global memory (each
                // stops after a bounded amount of work; those that stop go on next time).
                trav.rayIds = t.queues.sort.values[sorted].address;
                trav.tailCount = listed;
                trav.tailSteps = t.tailSteps;
                uint32_t pair = beginPass(ctx, cmd, timer, anyHit ? "traverse_shadow.tail" : "traverse.tail");
                dispatch(cmd, anyHit ? t.tailAny : t.tailClosest, listed, trav);
                endPass(ctx, cmd, timer, pair);
                computeBarrier(cmd);
                ++tails;
            }
            // Otherwise roundsPerSubmit rounds per submission: each sorts the list as long as it
            // was at the last readback (finished rays sort last and cost only their share).
            for (uint32_t k = 0; !tailNext && k < t.roundsPerSubmit; ++k, ++recorded) {
                gpu::QueuesTagArgs tag{};
                tag.rayList = t.queues.sort.values[sorted].address;
                tag.states = t.states.address;
                tag.rays = batchRays;
                tag.hits = batchHits;
                tag.header = bvh.header;
                tag.count = listed;
                tag.firstRound = recorded == 0 ? 1u : 0u;
                tag.doneTreelet = t.treeletCount;
                tag.hashBits = hashBits;
                sorted = recordQueues(ctx, cmd, timer, t.queuePrograms, t.queues, tag, keyBits);

                trav.queues = t.queues.queues.address;
                trav.control = t.queues.control.address;
                trav.rayIds = t.queues.sort.values[sorted].address;
                trav.states = t.states.address;
                trav.rays = batchRays;
                trav.hits = batchHits;
                trav.treelets = t.treelets.address;
                trav.nodes = t.nodes.address;
                trav.leaves = t.leaves.address;
                trav.prims = bvh.prims;
                trav.triangles = scene.triangles.address;
                trav.scene = scene.refs.address;
                trav.stats = t.stats.address;
                trav.counters = frameCounters;
                trav.tailCount = 0;
                recordTraverseTreelet(ctx, cmd, timer, anyHit ? t.traverseAny : t.traverseClosest, t.queues, anyHit, trav);
            }
            VkBufferCopy region{0, 0, sizeof(gpu::QueueControl)};
            vkCmdCopyBuffer(cmd, t.queues.control.buffer, t.readback.buffer, 1, &region);
            submitAndWait(ctx, cmd);
            cmd = beginCommands(ctx);
            if (timer.used + 64 * t.roundsPerSubmit > timer.capacity) foldPassTimes(ctx, cmd, timer);
            gpu::QueueControl control;
            std::memcpy(&control, t.readback.mapped, sizeof(control));
            // The next round's sizes come from the GPU: a count beyond the list is a bug to report,
            // not a size to sort by (on lavapipe the overrun would land in the process's heap).
            if (control.outOfBounds)
                throw Error("treelet traversal: a work queue, ray id or treelet index outside its buffers (a malformed "
                            "treelet layout?); frame abandoned");
            if (control.live > listed || control.queueCount > listed || control.finished > n)
                throw Error("treelet traversal: the GPU's round counts are out of range (live " + std::to_string(control.live) +
                            ", queues " + std::to_string(control.queueCount) + ", finished " +
                            std::to_string(control.finished) + " of " + std::to_string(listed) + " rays); frame abandoned");
            // live: rays live at the start of the last round; finished: those that finished since
            // (in that round and in the tail dispatches after it).
            listed = control.live;
            if (control.finished >= control.live) {
                stats.rounds += control.rounds + tails;
                break;
            }
            if (recorded >= t.roundCap || tails > t.roundCap)
                throw Error("treelet traversal: rays still unfinished after " + std::to_string(t.roundCap) +
                            " rounds (a malformed treelet layout?); frame abandoned");
            tailNext = listed <= tailLimit;
        }
    }
    if (t.countStats) {
        VkBufferCopy region{0, 0, sizeof(gpu::TraversalCounters)};
        computeBarrier(cmd);
        vkCmdCopyBuffer(cmd, t.stats.buffer, t.readback.buffer, 1, &region);
        submitAndWait(ctx, cmd);
        cmd = beginCommands(ctx);
        gpu::TraversalCounters c;
        std::memcpy(&c, t.readback.mapped, sizeof(c));
        stats.gpu.leafVisits += c.leafVisits;
        stats.gpu.leafSlots += c.leafSlots;
        stats.gpu.nodeVisits += c.nodeVisits;
        stats.gpu.treeletVisits += c.treeletVisits;
    }
    return cmd;
}

} // namespace canopy
