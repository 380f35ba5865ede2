// The per-frame LBVH build on the GPU (the report's III.B): morton -> sort -> leaves ->
// hierarchy -> bounds, recorded into the frame's command buffer with no CPU round trip.
// Every buffer is sized once per scene for its triangle count.
#pragma once
#include "frame.h"
#include "passes/lbvh_build.h"
#include "passes/morton.h"
#include "passes/radix_sort.h"

namespace canopy {

struct BvhBuilder {
    uint32_t maxTriangles = 0;
    MortonPass morton;
    RadixSort sort;
    GpuLbvh lbvh;
    reference::LbvhOptions options;
};

BvhBuilder createBvhBuilder(const VulkanContext& ctx, uint32_t maxTriangles, const reference::LbvhOptions& options);
void destroyBvhBuilder(const VulkanContext& ctx, BvhBuilder& builder);

/// Records the whole build of `count` triangles (count <= maxTriangles).
void recordBvhBuild(const VulkanContext& ctx, VkCommandBuffer cmd, PassTimer& timer, BvhBuilder& builder,
                    VkDeviceAddress triangles, uint32_t count);

/// The built tree, for the traversals.
BvhView viewOf(const BvhBuilder& builder);

/// The built tree read back as a reference::Bvh (tests, stats), after the frame's fence.
reference::Bvh readbackBuiltBvh(const VulkanContext& ctx, const BvhBuilder& builder, uint32_t count);

} // namespace canopy
