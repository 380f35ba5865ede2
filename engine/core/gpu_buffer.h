// Storage buffers addressed by device address (VK_KHR_buffer_device_address, core in 1.2):
// shaders reach every buffer through a 64-bit address in their push constants, so no
// descriptor sets are needed for compute passes. Plain struct, free create/destroy.
#pragma once
#include <cstdint>
#include <string>
#include <vector>
#include <vulkan/vulkan.h>
#include "vk_context.h"

namespace canopy {

struct GpuBuffer {
    VkBuffer buffer = VK_NULL_HANDLE;
    VkDeviceMemory memory = VK_NULL_HANDLE;
    VkDeviceSize size = 0;
    VkDeviceAddress address = 0;
    void* mapped = nullptr;  ///< non-null when the memory is host visible (lavapipe, ReBAR)
    std::string name;
};

/// Creates a device-local storage buffer of at least `size` bytes (0 is rounded up to 16 so an
/// empty scene still has valid addresses). Throws canopy::Error naming the buffer when the size
/// exceeds the device's limits, before any allocation is attempted.
GpuBuffer createBuffer(const VulkanContext& ctx, VkDeviceSize size, const std::string& name);
void destroyBuffer(const VulkanContext& ctx, GpuBuffer& buffer);

/// A small host-visible, mapped buffer that command buffers copy results into, read on the host
/// after the fence without another submission (the treelet rounds' live-ray count).
GpuBuffer createReadbackBuffer(const VulkanContext& ctx, VkDeviceSize size, const std::string& name);

/// Host <-> device copies (through a staging buffer when the memory is not host visible).
void uploadBuffer(const VulkanContext& ctx, GpuBuffer& dst, const void* data, VkDeviceSize bytes, VkDeviceSize offset = 0);
void readbackBuffer(const VulkanContext& ctx, const GpuBuffer& src, void* data, VkDeviceSize bytes, VkDeviceSize offset = 0);

template <class T>
void uploadVector(const VulkanContext& ctx, GpuBuffer& dst, const std::vector<T>& v) {
    if (!v.empty()) uploadBuffer(ctx, dst, v.data(), v.size() * sizeof(T));
}
/// A buffer made for `v` and filled with it; none (address 0) when `v` is empty (optional arrays).
template <class T>
void uploadIfAny(const VulkanContext& ctx, GpuBuffer& dst, const std::vector<T>& v, const std::string& name) {
    if (v.empty()) return;
    dst = createBuffer(ctx, v.size() * sizeof(T), name);
    uploadVector(ctx, dst, v);
}
template <class T>
std::vector<T> readbackVector(const VulkanContext& ctx, const GpuBuffer& src, size_t count) {
    std::vector<T> v(count);
    if (count) readbackBuffer(ctx, src, v.data(), count * sizeof(T));
    return v;
}

/// A compute-to-compute (and transfer) memory barrier: everything written before is visible after.
void computeBarrier(VkCommandBuffer cmd);

} // namespace canopy
