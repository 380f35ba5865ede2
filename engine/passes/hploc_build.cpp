// The GPU H-PLOC build's buffers, program and recording: fill the slots, one dispatch.
// This work is based on: C. Benthin, D. Meister, J. Barczak, R. Mehalwal, J. Tsakok, A. Kensler,
// "H-PLOC: Hierarchical Parallel Locally-Ordered Clustering for Bounding Volume Hierarchy
// Construction", HPG 2024; the rules are engine/reference/cpu_hploc.cpp's.
#include "hploc_build.h"
#include <algorithm>
#include "core/error.h"
#include "passes.h"

namespace canopy {

GpuHploc createGpuHploc(const VulkanContext& ctx, uint32_t maxTriangles) {
    using namespace gpu;
    GpuHploc g;
    g.maxTriangles = maxTriangles;
    if (ctx.limits.maxWorkgroupSize < kHplocCapacity)
        throw Error("--bvh hploc: the device's workgroups hold " + std::to_string(ctx.limits.maxWorkgroupSize) +
                    " invocations, the build needs " + std::to_string(kHplocCapacity));
    try {
        g.program = createProgram(ctx, "hploc", sizeof(HplocArgs), kHplocCapacity);
        const VkDeviceSize n = std::max<uint32_t>(maxTriangles, 1);
        g.clusters = createBuffer(ctx, n * sizeof(PlocCluster), "hploc clusters");
        g.counts = createBuffer(ctx, n * sizeof(uint32_t), "hploc counts");
        g.slots = createBuffer(ctx, n * sizeof(uint32_t), "hploc slots");
    } catch (...) {
        destroyGpuHploc(ctx, g);
        throw;
    }
    return g;
}

void destroyGpuHploc(const VulkanContext& ctx, GpuHploc& g) {
    destroyProgram(ctx, g.program);
    for (GpuBuffer* b : {&g.clusters, &g.counts, &g.slots}) destroyBuffer(ctx, *b);
    g = GpuHploc{};
}

void recordHploc(const VulkanContext& ctx, VkCommandBuffer cmd, PassTimer& timer, GpuHploc& g, GpuLbvh& lbvh,
                 uint32_t count) {
    using namespace gpu;
    if (count > g.maxTriangles)
        throw Error("H-PLOC build of " + std::to_string(count) + " triangles: buffers sized for " +
                    std::to_string(g.maxTriangles));
    if (count == 0) return; // the leaves pass left the empty tree's header
    vkCmdFillBuffer(cmd, g.slots.buffer, 0, VK_WHOLE_SIZE, kInvalid);
    computeBarrier(cmd);
    HplocArgs a{};
    a.leafKeys = lbvh.leafKeys.address;
    a.leaves = lbvh.leaves.address;
    a.clusters = g.clusters.address;
    a.counts = g.counts.address;
    a.slots = g.slots.address;
    a.nodes = lbvh.nodes.address;
    a.leafParent = lbvh.leafParent.address;
    a.header = lbvh.header.address;
    a.count = count;
    a.radius = std::max(g.radius, 1u);
    recordPass(ctx, cmd, timer, "hploc", g.program, count, a);
}

} // namespace canopy
