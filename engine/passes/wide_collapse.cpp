// wide_collapse: the binary tree collapsed into the 8-wide compressed BVH (shaders/wide_collapse.comp).
#include "wide_collapse.h"
#include <algorithm>
#include "core/scope_exit.h"

namespace canopy {

WideCollapse createWideCollapse(const VulkanContext& ctx, uint32_t maxTriangles) {
    WideCollapse c;
    OnFailure release([&] { destroyWideCollapse(ctx, c); });
    c.capacity = std::max(maxTriangles, 1u);
    c.program = createProgram(ctx, "wide_collapse", sizeof(gpu::WideCollapseArgs), gpu::kWorkgroupSize);
    c.nodes = createBuffer(ctx, VkDeviceSize(c.capacity) * sizeof(gpu::WideNode), "wide nodes");
    c.triangles = createBuffer(ctx, VkDeviceSize(c.capacity) * sizeof(gpu::WideTriangle), "wide triangles");
    c.tasks = createBuffer(ctx, VkDeviceSize(c.capacity) * 8, "wide collapse tasks");
    c.header = createBuffer(ctx, sizeof(gpu::WideHeader), "wide header");
    c.levels = createBuffer(ctx, (gpu::kWideMaxLevels + 1) * sizeof(gpu::WideLevel), "wide collapse levels");
    return c;
}

void destroyWideCollapse(const VulkanContext& ctx, WideCollapse& c) {
    destroyProgram(ctx, c.program);
    for (GpuBuffer* b : {&c.nodes, &c.triangles, &c.tasks, &c.header, &c.levels}) destroyBuffer(ctx, *b);
}

void recordWideCollapse(const VulkanContext& ctx, VkCommandBuffer cmd, PassTimer& timer, WideCollapse& c,
                        const BinaryTreeRefs& tree, uint32_t levels) {
    levels = std::clamp(levels, 1u, gpu::kWideMaxLevels);
    gpu::WideCollapseArgs a{};
    a.binaryNodes = tree.nodes;
    a.binaryLeaves = tree.leaves;
    a.prims = tree.prims;
    a.triangles = tree.triangles;
    a.binaryHeader = tree.header;
    a.nodes = c.nodes.address;
    a.wideTriangles = c.triangles.address;
    a.tasks = c.tasks.address;
    a.header = c.header.address;
    a.levels = c.levels.address;
    a.capacity = c.capacity;
    a.localSize = c.program.localSize;
    const uint32_t pair = beginPass(ctx, cmd, timer, "wide_collapse");
    vkCmdFillBuffer(cmd, c.header.buffer, 0, VK_WHOLE_SIZE, 0);
    vkCmdFillBuffer(cmd, c.levels.buffer, 0, VK_WHOLE_SIZE, 0);
    computeBarrier(cmd);
    a.level = 0;
    dispatch(cmd, c.program, 1, a);
    computeBarrier(cmd);
    for (uint32_t level = 1; level < levels; ++level) {
        a.level = level;
        dispatchIndirect(cmd, c.program, c.levels.buffer, level * sizeof(gpu::WideLevel) + offsetof(gpu::WideLevel, gridX),
                         &a, sizeof(a));
        computeBarrier(cmd);
    }
    a.level = levels;
    a.tail = 1;
    dispatch(cmd, c.program, c.program.localSize, a);
    endPass(ctx, cmd, timer, pair, levels + 1);
    computeBarrier(cmd);
}

reference::WideBvh readbackWide(const VulkanContext& ctx, const WideCollapse& c) {
    gpu::WideHeader h{};
    readbackBuffer(ctx, c.header, &h, sizeof(h));
    reference::WideBvh w;
    w.root = h.root;
    w.depth = h.depth;
    if (h.root == gpu::kInvalid) return w;
    w.nodes = readbackVector<gpu::WideNode>(ctx, c.nodes, std::min(h.nodeCount, c.capacity));
    w.triangles = readbackVector<gpu::WideTriangle>(ctx, c.triangles, std::min(h.triangleCount, c.capacity));
    return w;
}

} // namespace canopy
