#include "bvh_builder.h"
#include "core/error.h"
#include "core/scope_exit.h"

namespace canopy {

BvhBuilder createBvhBuilder(const VulkanContext& ctx, uint32_t maxTriangles, const reference::LbvhOptions& options) {
    BvhBuilder b;
    OnFailure release([&] { destroyBvhBuilder(ctx, b); });
    b.maxTriangles = maxTriangles;
    b.options = normalisedLbvhOptions(options);
    b.morton = createMortonPass(ctx);
    // 30-bit codes (the default) sort and travel as uint32: half the traffic of uint64.
    b.sort = createRadixSort(ctx, maxTriangles, RadixSortOptions{.narrowKeys = true});
    b.lbvh = createGpuLbvh(ctx, maxTriangles);
    return b;
}

void destroyBvhBuilder(const VulkanContext& ctx, BvhBuilder& b) {
    destroyMortonPass(ctx, b.morton);
    destroyRadixSort(ctx, b.sort);
    destroyGpuLbvh(ctx, b.lbvh);
    destroyGpuPloc(ctx, b.ploc);
    destroyGpuHploc(ctx, b.hploc);
    b = BvhBuilder{};
}

void recordBvhBuild(const VulkanContext& ctx, VkCommandBuffer cmd, PassTimer& timer, BvhBuilder& b,
                    VkDeviceAddress triangles, uint32_t count, TreeKind tree) {
    const uint32_t codeBytes = radixSortKeyBytes(b.sort, b.options.mortonBits);
    recordMorton(ctx, cmd, timer, b.morton, triangles, count, b.options.mortonBits, b.sort.keys[0].address,
                 b.sort.values[0].address, codeBytes);
    uint32_t r = recordRadixSort(ctx, cmd, timer, b.sort, count, b.options.mortonBits);
    if (!clusteredTree(tree)) {
        recordLbvhTopology(ctx, cmd, timer, b.lbvh, b.sort.keys[r].address, b.sort.values[r].address, triangles, count,
                           b.options, codeBytes);
        b.built = TreeKind::Lbvh;
        return;
    }
    if (count > b.lbvh.maxTriangles)
        throw Error(std::string(treeName(tree)) + " build of " + std::to_string(count) + " triangles: buffers sized for " +
                    std::to_string(b.lbvh.maxTriangles));
    if (tree == TreeKind::Ploc && b.ploc.init.pipeline == VK_NULL_HANDLE) {
        destroyGpuPloc(ctx, b.ploc);
        b.ploc = createGpuPloc(ctx, b.maxTriangles);
    }
    if (tree == TreeKind::Hploc && b.hploc.program.pipeline == VK_NULL_HANDLE) {
        destroyGpuHploc(ctx, b.hploc);
        b.hploc = createGpuHploc(ctx, b.maxTriangles);
    }
    recordLeaves(ctx, cmd, timer, b.lbvh, b.sort.keys[r].address, b.sort.values[r].address, triangles, count, b.options,
                 codeBytes);
    if (tree == TreeKind::Ploc) recordPloc(ctx, cmd, timer, b.ploc, b.lbvh, count);
    else recordHploc(ctx, cmd, timer, b.hploc, b.lbvh, count);
    b.built = tree;
}

BvhView viewOf(const BvhBuilder& b) {
    uint32_t r = radixSortResult(b.sort, b.options.mortonBits);
    return BvhView{b.lbvh.nodes.address, b.lbvh.leaves.address, b.sort.values[r].address, b.lbvh.header.address,
                   b.maxTriangles, b.options.maxLeafSize};
}

reference::Bvh readbackBuiltBvh(const VulkanContext& ctx, const BvhBuilder& b, uint32_t count) {
    uint32_t r = radixSortResult(b.sort, b.options.mortonBits);
    return readbackLbvh(ctx, b.lbvh, b.sort.keys[r], b.sort.values[r], count, radixSortKeyBytes(b.sort, b.options.mortonBits));
}

} // namespace canopy
