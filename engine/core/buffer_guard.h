// Buffer guards (CANOPY_BUFFER_GUARD=1, or CANOPY_VALIDATION=1 as the tests run): on a device whose buffers live in
// mapped host memory (lavapipe), a shader that writes past the end of a buffer, or into a buffer
// already destroyed, writes into the process's own heap and corrupts it silently, to crash far
// away and only now and then. With guards on, every mapped buffer gets a tail of a known pattern
// past its end, destroyed buffers of up to 1 MiB keep their memory (filled with the pattern) in a bounded
// quarantine, and every host wait checks both: a stray write becomes an error naming the buffer.
#pragma once
#include <vulkan/vulkan.h>
#include <string>

namespace canopy {

struct VulkanContext;

bool bufferGuardsOn();
/// Bytes of guard to add past a buffer of `size` bytes (0 when guards are off).
VkDeviceSize bufferGuardBytes();
/// Fills [size, allocated) of a mapped allocation with the pattern and registers it.
void guardBuffer(const VulkanContext& ctx, VkDeviceMemory memory, void* mapped, VkDeviceSize size,
                 VkDeviceSize allocated, const std::string& name);
/// Takes a guarded allocation into quarantine (true) instead of freeing it; false: not guarded or
/// too large to keep (its tail checked, the caller frees it).
/// Never throws: what it finds is reported by the next check.
bool quarantineBuffer(VkDeviceMemory memory);
/// Throws canopy::Error naming each buffer whose guard or quarantined memory changed.
void checkBufferGuards(const VulkanContext& ctx, const char* after);
/// Frees the device's quarantine (before the device is destroyed).
void releaseBufferGuards(const VulkanContext& ctx);

} // namespace canopy
