// The GPU PLOC build's buffers, programs and orchestration: init -> grid iterations -> tail.
// This work is based on: D. Meister and J. Bittner, "Parallel Locally-Ordered Clustering for
// Bounding Volume Hierarchy Construction", IEEE TVCG 2018; the rules are
// engine/reference/cpu_ploc.cpp's.
//
// Why a fixed number of recorded iterations with indirect grids: an animated scene rebuilds its
// tree inside the frame's command buffer, so the host never learns how many clusters an iteration
// left. The build therefore records plocGridIterations(N) iterations whose workgroup grids are
// indirect: the pass before each (ploc_init for the first, else the previous ploc_merge's last
// thread, which knows the new count) writes its grid from the live count on the GPU. Once
// kPlocTailClusters or fewer clusters live, nobody writes the grids after, so they keep the zeros
// the build starts with (an empty indirect dispatch and its barrier cost a few microseconds), and
// one workgroup (ploc_tail) finishes whatever is left in a loop of its own, so the tree is
// complete even when a pathological scene needs more iterations than were recorded (then the tail
// is slow, never wrong).
#include "ploc_build.h"
#include <algorithm>
#include <cmath>
#include "core/error.h"
#include "passes.h"

namespace canopy {

uint32_t plocGridIterations(uint32_t maxTriangles) {
    if (maxTriangles <= gpu::kPlocTailClusters) return 0;
    // An iteration with r = 16 leaves about 0.6-0.8 of the clusters on the corpus scenes and
    // triangle soups, more as fewer remain (PlocCpu.IterationsShrinkTheClustersAsTheBuildAssumes
    // prints the counts); 0.85 with a margin of 4 covers them.
    const double ratio = double(maxTriangles) / double(gpu::kPlocTailClusters);
    return uint32_t(std::ceil(std::log(ratio) / std::log(1.0 / 0.85))) + 4u;
}

GpuPloc createGpuPloc(const VulkanContext& ctx, uint32_t maxTriangles) {
    using namespace gpu;
    GpuPloc g;
    g.maxTriangles = maxTriangles;
    g.gridIterations = plocGridIterations(maxTriangles);
    try {
        g.init = createProgram(ctx, "ploc_init", sizeof(PlocInitArgs), kWorkgroupSize);
        g.nearest = createProgram(ctx, "ploc_nearest", sizeof(PlocNearestArgs), kWorkgroupSize);
        g.flags = createProgram(ctx, "ploc_flags", sizeof(PlocFlagsArgs), kWorkgroupSize);
        g.merge = createProgram(ctx, "ploc_merge", sizeof(PlocMergeArgs), kWorkgroupSize);
        g.tail = createProgram(ctx, "ploc_tail", sizeof(PlocTailArgs),
                               std::min(kPlocTailWorkgroup, ctx.limits.maxWorkgroupSize));
        const VkDeviceSize n = std::max<uint32_t>(maxTriangles, 1);
        g.clusters[0] = createBuffer(ctx, n * sizeof(PlocCluster), "ploc clusters 0");
        g.clusters[1] = createBuffer(ctx, n * sizeof(PlocCluster), "ploc clusters 1");
        g.neighbours = createBuffer(ctx, n * sizeof(uint32_t), "ploc neighbours");
        g.offsets = createBuffer(ctx, n * sizeof(uint32_t), "ploc offsets");
        g.state = createBuffer(ctx, (kPlocIterationBase + g.gridIterations) * sizeof(uint32_t), "ploc state");
        g.grids = createBuffer(ctx, std::max<VkDeviceSize>(g.gridIterations, 1) * 3 * sizeof(uint32_t), "ploc grids");
    } catch (...) {
        destroyGpuPloc(ctx, g);
        throw;
    }
    return g;
}

void destroyGpuPloc(const VulkanContext& ctx, GpuPloc& g) {
    for (ComputeProgram* p : {&g.init, &g.nearest, &g.flags, &g.merge, &g.tail}) destroyProgram(ctx, *p);
    for (GpuBuffer* b : {&g.clusters[0], &g.clusters[1], &g.neighbours, &g.offsets, &g.state, &g.grids})
        destroyBuffer(ctx, *b);
    g = GpuPloc{};
}

void recordPloc(const VulkanContext& ctx, VkCommandBuffer cmd, PassTimer& timer, GpuPloc& g, GpuLbvh& lbvh,
                uint32_t count) {
    using namespace gpu;
    if (count > g.maxTriangles)
        throw Error("PLOC build of " + std::to_string(count) + " triangles: buffers sized for " +
                    std::to_string(g.maxTriangles));
    if (count == 0) return; // the leaves pass left the empty tree's header
    const VkDeviceAddress stateAt = g.state.address;
    vkCmdFillBuffer(cmd, g.state.buffer, 0, VK_WHOLE_SIZE, 0);
    vkCmdFillBuffer(cmd, g.grids.buffer, 0, VK_WHOLE_SIZE, 0);
    computeBarrier(cmd);

    PlocInitArgs init{};
    init.leaves = lbvh.leaves.address;
    init.clusters = g.clusters[0].address;
    init.leafParent = lbvh.leafParent.address;
    init.header = lbvh.header.address;
    init.state = stateAt;
    init.grids = g.grids.address;
    init.count = count;
    init.gridIterations = g.gridIterations;
    recordPass(ctx, cmd, timer, "ploc", g.init, count, init);

    for (uint32_t k = 0; k < g.gridIterations; ++k) {
        const IndirectGrid grid{g.grids.buffer, VkDeviceSize(k) * 3 * sizeof(uint32_t)};
        const VkDeviceAddress in = g.clusters[k & 1u].address, out = g.clusters[(k + 1u) & 1u].address;
        uint32_t pair = beginPass(ctx, cmd, timer, "ploc");
        PlocNearestArgs na{};
        na.clusters = in;
        na.nearest = g.neighbours.address;
        na.state = stateAt;
        na.iteration = k;
        dispatchIndirect(cmd, g.nearest, grid.buffer, grid.offset, &na, sizeof(na));
        computeBarrier(cmd);

        PlocFlagsArgs fa{};
        fa.nearest = g.neighbours.address;
        fa.flags = g.offsets.address;
        fa.state = stateAt;
        fa.iteration = k;
        dispatchIndirect(cmd, g.flags, grid.buffer, grid.offset, &fa, sizeof(fa));
        endPass(ctx, cmd, timer, pair, 2);
        computeBarrier(cmd);

        const VkDeviceAddress iterationCount = stateAt + (kPlocIterationBase + k) * sizeof(uint32_t);
        recordScan(ctx, cmd, timer, lbvh.scan, g.offsets.address, g.offsets.address, count, false, "ploc",
                   GpuScanCount{iterationCount});

        PlocMergeArgs ma{};
        ma.clustersIn = in;
        ma.clustersOut = out;
        ma.nearest = g.neighbours.address;
        ma.offsets = g.offsets.address;
        ma.nodes = lbvh.nodes.address;
        ma.leafParent = lbvh.leafParent.address;
        ma.state = stateAt;
        ma.grids = g.grids.address;
        ma.iteration = k;
        ma.gridIterations = g.gridIterations;
        recordPass(ctx, cmd, timer, "ploc", g.merge, 0, ma, grid);
    }

    PlocTailArgs ta{};
    ta.clusters0 = g.clusters[0].address;
    ta.clusters1 = g.clusters[1].address;
    ta.nearest = g.neighbours.address;
    ta.offsets = g.offsets.address;
    ta.nodes = lbvh.nodes.address;
    ta.leafParent = lbvh.leafParent.address;
    ta.state = stateAt;
    ta.header = lbvh.header.address;
    uint32_t pair = beginPass(ctx, cmd, timer, "ploc");
    dispatchGroups(cmd, g.tail, 1, 1, &ta, sizeof(ta));
    endPass(ctx, cmd, timer, pair);
    computeBarrier(cmd);
}

} // namespace canopy
