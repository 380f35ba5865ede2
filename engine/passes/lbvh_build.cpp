// The GPU LBVH build's buffers, programs and orchestration: leaves -> hierarchy -> bounds.
// This work is based on: T. Karras, "Maximizing Parallelism in the Construction of BVHs, Octrees,
// and k-d Trees" (HPG 2012), and the report seed/realtime-gpu-raytracing.md, section III.B.
#include "lbvh_build.h"
#include <algorithm>
#include "core/error.h"
#include "shaders/shared/pass_args.h"

namespace canopy {
namespace {

LbvhPrograms createLbvhPrograms(const VulkanContext& ctx) {
    using namespace gpu;
    LbvhPrograms p;
    p.flags = createProgram(ctx, "leaves_flags", sizeof(LeavesFlagsArgs), kWorkgroupSize);
    p.starts = createProgram(ctx, "leaves_starts", sizeof(LeavesStartsArgs), kWorkgroupSize);
    p.leafBounds = createProgram(ctx, "leaves_bounds", sizeof(LeavesBoundsArgs), kWorkgroupSize);
    p.hierarchy = createProgram(ctx, "hierarchy", sizeof(HierarchyArgs), kWorkgroupSize);
    p.bounds = createProgram(ctx, "bounds", sizeof(BoundsArgs), kWorkgroupSize);
    return p;
}

void destroyLbvhPrograms(const VulkanContext& ctx, LbvhPrograms& p) {
    for (ComputeProgram* program : {&p.flags, &p.starts, &p.leafBounds, &p.hierarchy, &p.bounds})
        destroyProgram(ctx, *program);
}

} // namespace

GpuLbvh createGpuLbvh(const VulkanContext& ctx, uint32_t maxTriangles) {
    GpuLbvh g;
    g.maxTriangles = maxTriangles;
    try {
        g.programs = createLbvhPrograms(ctx);
        const VkDeviceSize n = maxTriangles;
        g.nodes = createBuffer(ctx, (std::max<VkDeviceSize>(n, 2) - 1) * sizeof(gpu::BvhNode), "lbvh nodes");
        g.leaves = createBuffer(ctx, n * sizeof(gpu::BvhLeaf), "lbvh leaves");
        g.leafParent = createBuffer(ctx, n * sizeof(uint32_t), "lbvh leaf parents");
        g.leafKeys = createBuffer(ctx, n * sizeof(uint64_t), "lbvh leaf keys");
        g.arrivals = createBuffer(ctx, n * sizeof(uint32_t), "lbvh arrivals");
        g.leafIndex = createBuffer(ctx, n * sizeof(uint32_t), "lbvh leaf index");
        g.header = createBuffer(ctx, sizeof(gpu::LbvhHeader), "lbvh header");
        g.scan = createPrefixScan(ctx, maxTriangles);
    } catch (...) {
        destroyGpuLbvh(ctx, g);
        throw;
    }
    return g;
}

void destroyGpuLbvh(const VulkanContext& ctx, GpuLbvh& g) {
    destroyLbvhPrograms(ctx, g.programs);
    destroyPrefixScan(ctx, g.scan);
    for (GpuBuffer* b : {&g.nodes, &g.leaves, &g.leafParent, &g.leafKeys, &g.arrivals, &g.leafIndex, &g.header})
        destroyBuffer(ctx, *b);
    g = GpuLbvh{};
}

reference::LbvhOptions normalisedLbvhOptions(const reference::LbvhOptions& o) {
    reference::LbvhOptions r;
    r.mortonBits = 3u * (std::clamp(o.mortonBits, 3u, 63u) / 3u);
    r.leafBits = std::clamp(o.leafBits, 1u, r.mortonBits);
    r.maxLeafSize = std::max(o.maxLeafSize, 1u);
    return r;
}

void recordLbvhTopology(const VulkanContext& ctx, VkCommandBuffer cmd, PassTimer& timer, GpuLbvh& lbvh,
                        VkDeviceAddress codes, VkDeviceAddress prims, VkDeviceAddress triangles, uint32_t count,
                        const reference::LbvhOptions& options, uint32_t codeBytes) {
    if (count > lbvh.maxTriangles)
        throw Error("LBVH build of " + std::to_string(count) + " triangles: buffers sized for " +
                    std::to_string(lbvh.maxTriangles));
    const reference::LbvhOptions o = normalisedLbvhOptions(options);
    recordLeaves(ctx, cmd, timer, lbvh, codes, prims, triangles, count, o, codeBytes);
    recordHierarchy(ctx, cmd, timer, lbvh, count, o);
    recordBounds(ctx, cmd, timer, lbvh, count);
}

gpu::LbvhHeader readLbvhHeader(const VulkanContext& ctx, const GpuLbvh& lbvh) {
    gpu::LbvhHeader h{};
    readbackBuffer(ctx, lbvh.header, &h, sizeof(h));
    return h;
}

reference::Bvh readbackLbvh(const VulkanContext& ctx, const GpuLbvh& lbvh, const GpuBuffer& codes,
                            const GpuBuffer& prims, uint32_t count, uint32_t codeBytes) {
    const gpu::LbvhHeader h = readLbvhHeader(ctx, lbvh);
    if (h.leafCount > count || h.primCount != count)
        throw Error("LBVH header reads " + std::to_string(h.leafCount) + " leaves of " + std::to_string(h.primCount) +
                    " primitives, expected at most " + std::to_string(count) + " of " + std::to_string(count));
    reference::Bvh bvh;
    const size_t leaves = h.leafCount;
    bvh.nodes = readbackVector<gpu::BvhNode>(ctx, lbvh.nodes, leaves >= 2 ? leaves - 1 : 0);
    bvh.leaves = readbackVector<gpu::BvhLeaf>(ctx, lbvh.leaves, leaves);
    bvh.leafParent = readbackVector<uint32_t>(ctx, lbvh.leafParent, leaves);
    bvh.primIndices = readbackVector<uint32_t>(ctx, prims, count);
    if (codeBytes == 4) {
        std::vector<uint32_t> narrow = readbackVector<uint32_t>(ctx, codes, count);
        bvh.mortonCodes.assign(narrow.begin(), narrow.end());
    } else {
        bvh.mortonCodes = readbackVector<uint64_t>(ctx, codes, count);
    }
    bvh.root = h.root;
    bvh.boundsMin = h.boundsMin;
    bvh.boundsMax = h.boundsMax;
    return bvh;
}

} // namespace canopy
