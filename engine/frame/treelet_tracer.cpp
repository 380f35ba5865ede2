#include "treelet_tracer.h"
#include <algorithm>
#include <bit>
#include <cstdlib>
#include <cstddef>
#include <cstring>
#include "core/error.h"
#include "passes/passes.h"

namespace canopy {

uint32_t treeletSharedBytes(const VulkanContext& ctx) { return ctx.limits.maxSharedMemory; }

TreeletTracer createTreeletTracer(const VulkanContext& ctx, const TreeletLayout& layout, uint32_t maxRays,
                                  uint32_t rayCapacity, const TreeletSettings& settings, bool countStats,
                                  uint32_t maxLeafSize, bool triangleFlags) {
    TreeletTracer t;
    t.settings = settings;
    t.countStats = countStats;
    t.treeletCount = uint32_t(layout.treelets.size());
    // The loop iterations a leaf costs under a loop limit: its triangles, or with the leaf pool
    // (shared/leaf_pool.glsl) up to maxLeafSize rounds, each a binary search over the subgroup
    // and a read-back of up to maxLeafSize results.
    const uint32_t leafSize = std::max(maxLeafSize, 1u);
    const uint64_t poolRound = 1 + uint32_t(std::bit_width(std::max(ctx.limits.subgroupSize, 1u))) + leafSize;
    const uint32_t leafIterations = settings.leafShuffle ? uint32_t(leafSize * poolRound) : leafSize;
    t.roundCap = 2 * t.treeletCount + 2;
    uint32_t maxNodes = std::max(layout.maxNodeCount, 1u), maxLeaves = std::max(layout.maxLeafCount, 1u);
    uint64_t shared = uint64_t(maxNodes) * 64 + uint64_t(maxLeaves) * 8;
    if (shared > ctx.limits.maxSharedMemory)
        throw Error("treelets of " + std::to_string(maxNodes) + " nodes need " + std::to_string(shared) +
                    " bytes of shared memory; " + ctx.deviceName + " has " + std::to_string(ctx.limits.maxSharedMemory));
    // A round's walk through one treelet takes at most the shader's step cap of that treelet.
    uint32_t roundSteps = 4 * (maxNodes + maxLeaves) + 16;
    // With the pool, a round's pool rounds are bounded more tightly than per step: one per outer
    // iteration (at most roundSteps) plus the pairs of a lane's leaves (each leaf of the treelet at
    // most once: maxLeaves * maxLeafSize) spread over the subgroup.
    const bool roundFits = !settings.leafShuffle ? roundSteps <= loopSafeSteps(ctx, maxLeafSize)
                           : ctx.limits.shaderLoopLimit == 0 ||
                                 2ull * roundSteps + (uint64_t(roundSteps) + uint64_t(maxLeaves) * leafSize) * poolRound + 64 <=
                                     ctx.limits.shaderLoopLimit;
    if (!roundFits)
        throw Error("treelets of " + std::to_string(maxNodes) + " nodes with leaves of up to " +
                    std::to_string(maxLeafSize) + " triangles could run past " + ctx.deviceName +
                    "'s shader loop limit (" + std::to_string(ctx.limits.shaderLoopLimit) + " iterations" +
                    (settings.leafShuffle ? " with --treelet-leaf-shuffle on" : "") +
                    "); lower --treelet-depth, --treelet-min or --max-leaf-size");
    // Without a loop limit one tail dispatch finishes every ray. Under one (lavapipe), each ray
    // stops after tailSteps and goes on in the next tail: enough tails for a walk through every
    // treelet of the layout (the tails past the last live ray are empty dispatches).
    t.tailSteps = loopSafeSteps(ctx, leafIterations);
    if (t.tailSteps != UINT32_MAX) {
        const uint64_t walk = 4ull * (layout.nodes.size() + layout.leaves.size()) + 16ull * (t.treeletCount + 1);
        t.tails = uint32_t(std::clamp<uint64_t>((walk + t.tailSteps - 1) / t.tailSteps, 1, 4096));
    }
    try { // a failed allocation (a batch too large for the device) releases what was made
        t.treelets = createBuffer(ctx, layout.treelets.size() * sizeof(gpu::Treelet), "treelets");
        t.nodes = createBuffer(ctx, layout.nodes.size() * sizeof(gpu::TreeletNode), "treelet nodes");
        t.leaves = createBuffer(ctx, layout.leaves.size() * sizeof(gpu::TreeletLeaf), "treelet leaves");
        uploadVector(ctx, t.treelets, layout.treelets);
        uploadVector(ctx, t.nodes, layout.nodes);
        uploadVector(ctx, t.leaves, layout.leaves);

        maxRays = std::max(maxRays, 1u);
        t.rayCapacity = std::max(rayCapacity, maxRays);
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
        t.states = createBuffer(ctx, uint64_t(t.rayCapacity) * sizeof(gpu::TraversalState), "traversal states");
        t.stats = createBuffer(ctx, sizeof(gpu::TraversalCounters), "traversal counters");
        t.roundLog = createBuffer(ctx, (1 + kRoundLogTraces) * sizeof(uint32_t), "treelet round log");
        t.queuePrograms = createQueuePrograms(ctx);
        uint32_t stats = countStats ? 1u : 0u, flags = triangleFlags ? 1u : 0u;
        t.triangleFlags = triangleFlags;
        if (settings.persistent) {
            // A persistent workgroup's loops run over all its queues: under a loop limit, no more
            // queues each than fit below it, and a grid large enough for a round of one-ray queues.
            const uint64_t perQueue = roundSteps + (maxNodes + maxLeaves) / q.queueSize + 4;
            const uint32_t safe = loopSafeSteps(ctx, leafIterations);
            t.queuesPerGroup = safe == UINT32_MAX ? UINT32_MAX : uint32_t(std::max<uint64_t>(1, safe / perQueue));
            t.persistentGroups = kPersistentGroups;
            if (const char* env = std::getenv("CANOPY_TREELET_PERSISTENT_GROUPS"))
                t.persistentGroups = std::clamp(uint32_t(std::atoi(env)), 1u, 1u << 22);
            if (t.queuesPerGroup != UINT32_MAX)
                t.persistentGroups = std::max(t.persistentGroups, (maxRays + t.queuesPerGroup - 1) / t.queuesPerGroup);
        }
        const uint32_t persistent = settings.persistent ? 1u : 0u, shuffle = settings.leafShuffle ? 1u : 0u;
        t.traverseClosest = createProgram(ctx, "traverse_treelet", sizeof(gpu::TraverseTreeletArgs), q.queueSize,
                                          {0u, stats, maxNodes, maxLeaves, 0u, flags, persistent, t.queuesPerGroup, shuffle});
        t.traverseAny = createProgram(ctx, "traverse_treelet", sizeof(gpu::TraverseTreeletArgs), q.queueSize,
                                      {1u, stats, maxNodes, maxLeaves, 0u, flags, persistent, t.queuesPerGroup, shuffle});
        t.tailClosest = createProgram(ctx, "traverse_treelet", sizeof(gpu::TraverseTreeletArgs), gpu::kWorkgroupSize,
                                      {0u, stats, 1u, 1u, 1u, flags, 0u, UINT32_MAX, shuffle});
        t.tailAny = createProgram(ctx, "traverse_treelet", sizeof(gpu::TraverseTreeletArgs), gpu::kWorkgroupSize,
                                  {1u, stats, 1u, 1u, 1u, flags, 0u, UINT32_MAX, shuffle});
        if (const char* env = std::getenv("CANOPY_TREELET_TAIL_FRACTION")) t.tailFraction = float(std::atof(env));
    } catch (...) {
        destroyTreeletTracer(ctx, t);
        throw;
    }
    return t;
}

void destroyTreeletTracer(const VulkanContext& ctx, TreeletTracer& t) {
    for (GpuBuffer* b : {&t.treelets, &t.nodes, &t.leaves, &t.states, &t.stats, &t.roundLog, &t.queues.flags,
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

void recordTreeletBegin(VkCommandBuffer cmd, TreeletTracer& t) {
    vkCmdFillBuffer(cmd, t.roundLog.buffer, 0, VK_WHOLE_SIZE, 0);
    if (t.countStats) vkCmdFillBuffer(cmd, t.stats.buffer, 0, VK_WHOLE_SIZE, 0);
    computeBarrier(cmd);
    t.traces = 0;
}

void recordTreeletTrace(const VulkanContext& ctx, VkCommandBuffer cmd, PassTimer& timer, TreeletTracer& t,
                        const GpuScene& scene, const BvhView& bvh, const TraceRays& rays) {
    if (rays.count > t.rayCapacity)
        throw Error("treelet traversal: " + std::to_string(rays.count) + " rays, more than the " +
                    std::to_string(t.rayCapacity) + " its tracer was made for");
    const uint32_t hashBits = t.settings.rayHash ? gpu::kRayHashBits : 0u;
    // The finished-ray key (treelet count) must fit: bits for the treelet count, then the hash.
    const uint32_t keyBits = uint32_t(std::bit_width(std::max(t.treeletCount, 1u))) + hashBits;
    const uint32_t batch = t.queues.maxRays;
    // Keyed by the trace's place in its sample, so that each sample of a frame learns from the
    // same trace (their log entries are one: the last sample's writes it).
    const uint32_t trace = rays.trace;
    t.traces = std::max(t.traces, trace + 1);
    // Rounds ahead: as many as this trace had work for in the last frame (a round recorded past
    // them costs its ~27 empty dispatches, on an H200 about 0.13 ms); twice as many where they ran
    // out before the batch reached its tail (the tail did the rest, with the same hits).
    uint32_t ahead = t.roundsAhead;
    if (ahead == 0) {
        ahead = kFirstRoundsAhead;
        if (trace < t.roundsSeen.size()) {
            const uint32_t seen = t.roundsSeen[trace] & ~gpu::kRoundsCutShort;
            ahead = t.roundsSeen[trace] & gpu::kRoundsCutShort ? 2 * seen : seen;
        }
    }
    ahead = std::clamp(ahead, 1u, t.roundCap);
    const uint32_t tailDivisor = t.tailFraction > 0.0f ? uint32_t(std::max(1.0f, 1.0f / t.tailFraction)) : 0u;
    const uint32_t sorted = radixSortResult(t.queues.sort, keyBits);

    gpu::QueuesRoundArgs step{};
    step.liveCount = rays.liveCount;
    step.counters = rays.counters;
    step.roundLog = t.roundLog.address;
    step.rayCount = rays.count;
    step.raysPerId = rays.raysPerId;
    step.batch = batch;
    step.tailDivisor = tailDivisor;
    step.logIndex = 1 + std::min(trace, kRoundLogTraces - 1);

    gpu::TraverseTreeletArgs trav{};
    trav.queues = t.queues.queues.address;
    trav.control = t.queues.control.address;
    trav.rayIds = t.queues.sort.values[sorted].address;
    trav.states = t.states.address;
    trav.rays = rays.rays;
    trav.hits = rays.hits;
    trav.treelets = t.treelets.address;
    trav.nodes = t.nodes.address;
    trav.leaves = t.leaves.address;
    trav.prims = bvh.prims;
    trav.triangles = scene.triangles.address;
    trav.scene = scene.refs.address;
    trav.stats = t.stats.address;
    trav.counters = rays.counters;
    trav.listCapacity = batch;
    trav.tailSteps = t.tailSteps;
    trav.treeletCount = t.treeletCount;
    trav.rayCount = t.rayCapacity;
    const IndirectGrid tailGrid{t.queues.control.buffer, offsetof(gpu::QueueControl, tailGroups)};

    // Batches over the most rays the pass can have; those past the GPU's count are empty.
    for (uint32_t offset = 0; offset < std::max(rays.count, 1u); offset += batch) {
        step.batchOffset = offset;
        step.step = gpu::kRoundStart;
        recordRoundStep(ctx, cmd, timer, t.queuePrograms, t.queues, step);
        for (uint32_t round = 0; round < ahead; ++round) {
            if (round > 0) {
                step.step = gpu::kRoundNext;
                recordRoundStep(ctx, cmd, timer, t.queuePrograms, t.queues, step);
            }
            gpu::QueuesTagArgs tag{};
            tag.rayList = t.queues.sort.values[sorted].address;
            tag.liveIds = rays.ids;
            tag.raysPerId = rays.raysPerId;
            tag.batchOffset = offset;
            tag.states = t.states.address;
            tag.rays = rays.rays;
            tag.hits = rays.hits;
            tag.header = bvh.header;
            tag.firstRound = round == 0 ? 1u : 0u;
            tag.doneTreelet = t.treeletCount;
            tag.hashBits = hashBits;
            recordQueues(ctx, cmd, timer, t.queuePrograms, t.queues, tag, keyBits, t.settings.fusedQueues);
            recordTraverseTreelet(ctx, cmd, timer, rays.anyHit ? t.traverseAny : t.traverseClosest, t.queues, rays.anyHit, trav,
                                  t.persistentGroups);
        }
        // The few rays left (or all that the rounds ahead did not finish) go on in the tail,
        // crossing treelets in global memory.
        for (uint32_t k = 0; k < t.tails; ++k) {
            step.step = gpu::kRoundTail;
            recordRoundStep(ctx, cmd, timer, t.queuePrograms, t.queues, step);
            recordPass(ctx, cmd, timer, rays.anyHit ? "traverse_shadow.tail" : "traverse.tail",
                       rays.anyHit ? t.tailAny : t.tailClosest, 0, trav, tailGrid);
        }
        step.step = gpu::kRoundEnd;
        recordRoundStep(ctx, cmd, timer, t.queuePrograms, t.queues, step);
    }
}

VkDeviceSize treeletResultBytes() { return (1 + kRoundLogTraces) * sizeof(uint32_t) + sizeof(gpu::TraversalCounters); }

void recordTreeletResults(VkCommandBuffer cmd, const TreeletTracer& t, const GpuBuffer& results, VkDeviceSize offset) {
    const VkDeviceSize logBytes = (1 + kRoundLogTraces) * sizeof(uint32_t);
    VkBufferCopy log{0, offset, logBytes};
    vkCmdCopyBuffer(cmd, t.roundLog.buffer, results.buffer, 1, &log);
    if (t.countStats) {
        VkBufferCopy counters{0, offset + logBytes, sizeof(gpu::TraversalCounters)};
        vkCmdCopyBuffer(cmd, t.stats.buffer, results.buffer, 1, &counters);
    }
}

void readTreeletResults(TreeletTracer& t, const void* results, FrameStats& stats) {
    const uint32_t* log = static_cast<const uint32_t*>(results);
    stats.queueRounds += log[0];
    const uint32_t traces = std::min(t.traces, kRoundLogTraces);
    t.roundsSeen.assign(log + 1, log + 1 + traces);
    if (t.countStats) {
        gpu::TraversalCounters c;
        std::memcpy(&c, log + 1 + kRoundLogTraces, sizeof(c));
        stats.counters.leafVisits += c.leafVisits;
        stats.counters.leafSlots += c.leafSlots;
        stats.counters.nodeVisits += c.nodeVisits;
        stats.counters.treeletVisits += c.treeletVisits;
        stats.counters.pooledPairs += c.pooledPairs;
        stats.counters.pooledSlots += c.pooledSlots;
    }
}

} // namespace canopy
