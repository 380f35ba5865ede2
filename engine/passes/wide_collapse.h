// wide_collapse: the binary tree collapsed into the 8-wide compressed BVH on the GPU (Ylitie,
// Karras & Laine 2017; shaders/wide_collapse.comp, its CPU oracle engine/reference/wide_bvh.h).
// Level 0 (the root) is a dispatch of one workgroup; levels 1 .. levels-1 are indirect dispatches
// whose grids the level before wrote; then one workgroup finishes whatever levels are left. The
// whole collapse is one timed pass, "wide_collapse"; nothing is read back.
#pragma once
#include <cstdint>
#include "core/compute_program.h"
#include "core/gpu_buffer.h"
#include "core/pass_timer.h"
#include "reference/wide_bvh.h"
#include "shaders/shared/pass_args.h"
#include "shaders/shared/wide_bvh.h"

namespace canopy {

struct WideCollapse {
    uint32_t capacity = 0; ///< nodes and triangles the buffers hold: max(triangles, 1)
    ComputeProgram program;
    GpuBuffer nodes;       ///< gpu::WideNode
    GpuBuffer triangles;   ///< gpu::WideTriangle, leaf order
    GpuBuffer tasks;       ///< uvec2 per node: its binary source while it waits for its level
    GpuBuffer header;      ///< gpu::WideHeader
    GpuBuffer levels;      ///< gpu::WideLevel, kWideMaxLevels + 1
};

WideCollapse createWideCollapse(const VulkanContext& ctx, uint32_t maxTriangles);
void destroyWideCollapse(const VulkanContext& ctx, WideCollapse& collapse);

/// The binary tree a collapse reads (device addresses; the root and counts in its LbvhHeader).
struct BinaryTreeRefs {
    VkDeviceAddress nodes = 0, leaves = 0, prims = 0, header = 0, triangles = 0;
};

/// Records the collapse of `tree`: `levels` dispatches of one level each (1..kWideMaxLevels), then
/// the tail. A tree of at most `levels` wide levels leaves the tail nothing to do.
void recordWideCollapse(const VulkanContext& ctx, VkCommandBuffer cmd, PassTimer& timer, WideCollapse& collapse,
                        const BinaryTreeRefs& tree, uint32_t levels);

/// The collapsed tree read back (tests, stats), after the fence.
reference::WideBvh readbackWide(const VulkanContext& ctx, const WideCollapse& collapse);

} // namespace canopy
