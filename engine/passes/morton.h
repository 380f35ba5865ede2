// morton: centroid bounds by a GPU reduction (morton_bounds), then one Morton code per triangle
// (morton) and the identity permutation for the sort. Codes equal engine/reference's bit for bit.
#pragma once
#include "core/compute_program.h"
#include "core/gpu_buffer.h"
#include "core/pass_timer.h"

namespace canopy {

struct MortonPass {
    ComputeProgram bounds, codes;
    GpuBuffer centroidBounds; ///< 6 order-preserving uints: min xyz, max xyz
};

MortonPass createMortonPass(const VulkanContext& ctx);
void destroyMortonPass(const VulkanContext& ctx, MortonPass& pass);

/// Writes codes[i] (uint64, or uint32 with codeBytes 4 for mortonBits <= 32: the radix sort's
/// narrow keys) and prims[i] = i for i < count.
void recordMorton(const VulkanContext& ctx, VkCommandBuffer cmd, PassTimer& timer, MortonPass& pass,
                  VkDeviceAddress triangles, uint32_t count, uint32_t mortonBits, VkDeviceAddress codes,
                  VkDeviceAddress prims, uint32_t codeBytes = 8);

} // namespace canopy
