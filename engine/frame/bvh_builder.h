// The per-frame tree build on the GPU, recorded into the frame's command buffer with no CPU round
// trip: morton -> sort -> leaves, then the LBVH's hierarchy -> bounds (the report's III.B), or
// PLOC's clustering of the same leaves (--bvh ploc, engine/passes/ploc_build.h) into the same
// buffers and layout. Every buffer is sized once per scene for its triangle count (PLOC's own on
// its first build).
#pragma once
#include "frame.h"
#include "passes/lbvh_build.h"
#include "passes/morton.h"
#include "passes/hploc_build.h"
#include "passes/ploc_build.h"
#include "passes/radix_sort.h"

namespace canopy {

struct BvhBuilder {
    uint32_t maxTriangles = 0;
    MortonPass morton;
    RadixSort sort;
    GpuLbvh lbvh;
    GpuPloc ploc;             ///< made on the first PLOC build (maxTriangles 0 until then)
    GpuHploc hploc;           ///< made on the first H-PLOC build (maxTriangles 0 until then)
    reference::LbvhOptions options;
    TreeKind built = TreeKind::Lbvh; ///< what the last build made: Lbvh, Ploc or Hploc
};

BvhBuilder createBvhBuilder(const VulkanContext& ctx, uint32_t maxTriangles, const reference::LbvhOptions& options);
void destroyBvhBuilder(const VulkanContext& ctx, BvhBuilder& builder);

/// Records the whole build of `count` triangles (count <= maxTriangles): the LBVH, or with
/// tree == TreeKind::Ploc (Hploc) the PLOC (H-PLOC) tree over the same leaves.
void recordBvhBuild(const VulkanContext& ctx, VkCommandBuffer cmd, PassTimer& timer, BvhBuilder& builder,
                    VkDeviceAddress triangles, uint32_t count, TreeKind tree = TreeKind::Lbvh);

/// The built tree, for the traversals.
BvhView viewOf(const BvhBuilder& builder);

/// The built tree read back as a reference::Bvh (tests, stats), after the frame's fence.
reference::Bvh readbackBuiltBvh(const VulkanContext& ctx, const BvhBuilder& builder, uint32_t count);

} // namespace canopy
