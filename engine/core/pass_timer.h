// GPU timestamps and debug labels per pass: begin/end pairs around each named pass, read back
// after the frame's fence as milliseconds. Passes of the same name (rounds) add up.
#pragma once
#include <cstdint>
#include <string>
#include <vector>
#include <vulkan/vulkan.h>
#include "vk_context.h"

namespace canopy {

struct PassTime {
    std::string name;
    double ms = 0.0;
    uint32_t dispatches = 0;
};

struct PassTimer {
    VkQueryPool pool = VK_NULL_HANDLE;
    uint32_t capacity = 0;          ///< timestamp pairs
    uint32_t used = 0;
    std::vector<std::string> names; ///< per pair
    std::vector<uint32_t> dispatches;
    bool timestamps = false;        ///< false when the queue has no timestamp bits
    std::vector<PassTime> folded;   ///< passes read back by foldPassTimes earlier in the frame
};

PassTimer createPassTimer(const VulkanContext& ctx, uint32_t maxPasses);
void destroyPassTimer(const VulkanContext& ctx, PassTimer& timer);

/// Resets the pool at the start of a frame's command buffer.
void resetPassTimer(VkCommandBuffer cmd, PassTimer& timer);
/// Opens a pass: debug label + top timestamp. Returns the pair index for endPass.
uint32_t beginPass(const VulkanContext& ctx, VkCommandBuffer cmd, PassTimer& timer, const std::string& name);
void endPass(const VulkanContext& ctx, VkCommandBuffer cmd, PassTimer& timer, uint32_t pair, uint32_t dispatchCount = 1);
/// Between two submissions of one frame (after the first's fence, before recording into `cmd`, the
/// next): reads the pairs so far, adds them to the frame's totals and frees the pairs for reuse, so
/// that a frame of many submissions (the treelet rounds) never runs out of pairs.
void foldPassTimes(const VulkanContext& ctx, VkCommandBuffer cmd, PassTimer& timer);
/// After the fence: per-name times in first-seen order (folded ones included).
std::vector<PassTime> readPassTimes(const VulkanContext& ctx, const PassTimer& timer);
/// Milliseconds between two timestamps of the context's queue (its valid bits and period).
double timestampMs(const VulkanContext& ctx, uint64_t begin, uint64_t end);

} // namespace canopy
