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

/// Pools of `chunk` timestamp pairs: a frame that times more passes than it has gets one more
/// pool as it records (kept for the frames after), so no frame reads its timestamps early.
struct PassTimer {
    std::vector<VkQueryPool> pools;
    uint32_t chunk = 0;             ///< timestamp pairs per pool
    uint32_t capacity = 0;          ///< timestamp pairs of every pool
    uint32_t used = 0;
    std::vector<std::string> names; ///< per pair
    std::vector<uint32_t> dispatches;
    bool timestamps = false;        ///< false when the queue has no timestamp bits
};

PassTimer createPassTimer(const VulkanContext& ctx, uint32_t maxPasses);
void destroyPassTimer(const VulkanContext& ctx, PassTimer& timer);

/// Resets the pool at the start of a frame's command buffer.
void resetPassTimer(VkCommandBuffer cmd, PassTimer& timer);
/// Opens a pass: debug label + top timestamp. Returns the pair index for endPass.
uint32_t beginPass(const VulkanContext& ctx, VkCommandBuffer cmd, PassTimer& timer, const std::string& name);
void endPass(const VulkanContext& ctx, VkCommandBuffer cmd, PassTimer& timer, uint32_t pair, uint32_t dispatchCount = 1);
/// After the fence: per-name times in first-seen order.
std::vector<PassTime> readPassTimes(const VulkanContext& ctx, const PassTimer& timer);
/// Milliseconds between two timestamps of the context's queue (its valid bits and period).
double timestampMs(const VulkanContext& ctx, uint64_t begin, uint64_t end);

} // namespace canopy
