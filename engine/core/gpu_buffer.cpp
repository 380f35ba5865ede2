#include "gpu_buffer.h"
#include "buffer_guard.h"
#include "scope_exit.h"
#include <cstring>
#include "error.h"

namespace canopy {
namespace {

uint32_t findMemoryType(const VulkanContext& ctx, uint32_t bits, VkMemoryPropertyFlags want) {
    for (uint32_t i = 0; i < ctx.memory.memoryTypeCount; ++i)
        if ((bits & (1u << i)) && (ctx.memory.memoryTypes[i].propertyFlags & want) == want) return i;
    return UINT32_MAX;
}

std::string mib(VkDeviceSize bytes) { return std::to_string((bytes + (1u << 20) - 1) >> 20) + " MiB"; }

GpuBuffer createWithProperties(const VulkanContext& ctx, VkDeviceSize size, const std::string& name,
                               VkMemoryPropertyFlags preferred, VkMemoryPropertyFlags fallback, bool map) {
    GpuBuffer b;
    OnFailure release([&] { destroyBuffer(ctx, b); });
    b.name = name;
    b.size = std::max<VkDeviceSize>(size, 16);
    if (b.size > ctx.limits.maxAllocation)
        throw Error("buffer '" + name + "' needs " + mib(b.size) + ", more than the device's largest allocation (" +
                    mib(ctx.limits.maxAllocation) + ") on " + ctx.deviceName);
    VkBufferCreateInfo info{VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO};
    info.size = b.size;
    info.usage = VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_TRANSFER_SRC_BIT | VK_BUFFER_USAGE_TRANSFER_DST_BIT |
                 VK_BUFFER_USAGE_SHADER_DEVICE_ADDRESS_BIT | VK_BUFFER_USAGE_INDIRECT_BUFFER_BIT;
    // With the driver's ray tracing on, any buffer may be a build input (the triangles), hold an
    // acceleration structure or a shader binding table.
    if (ctx.rayTracing)
        info.usage |= VK_BUFFER_USAGE_ACCELERATION_STRUCTURE_BUILD_INPUT_READ_ONLY_BIT_KHR |
                      VK_BUFFER_USAGE_ACCELERATION_STRUCTURE_STORAGE_BIT_KHR | VK_BUFFER_USAGE_SHADER_BINDING_TABLE_BIT_KHR;
    info.sharingMode = VK_SHARING_MODE_EXCLUSIVE;
    VkBuffer buffer = VK_NULL_HANDLE;
    vkCheck(vkCreateBuffer(ctx.device, &info, nullptr, &buffer), ("vkCreateBuffer '" + name + "'").c_str());
    b.buffer = buffer;
    VkMemoryRequirements req;
    vkGetBufferMemoryRequirements(ctx.device, b.buffer, &req);
    uint32_t type = findMemoryType(ctx, req.memoryTypeBits, preferred);
    if (type == UINT32_MAX) type = findMemoryType(ctx, req.memoryTypeBits, fallback);
    if (type == UINT32_MAX) throw Error("buffer '" + name + "': no suitable memory type");
    VkMemoryAllocateFlagsInfo flags{VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_FLAGS_INFO};
    flags.flags = VK_MEMORY_ALLOCATE_DEVICE_ADDRESS_BIT;
    VkMemoryAllocateInfo alloc{VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO};
    alloc.pNext = &flags;
    const bool guarded = map && bufferGuardsOn() && (ctx.memory.memoryTypes[type].propertyFlags & VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT);
    alloc.allocationSize = req.size + (guarded ? bufferGuardBytes() : 0);
    alloc.memoryTypeIndex = type;
    VkDeviceMemory memory = VK_NULL_HANDLE; // a failed allocation leaves its handle undefined
    if (vkAllocateMemory(ctx.device, &alloc, nullptr, &memory) != VK_SUCCESS)
        throw Error("buffer '" + name + "': cannot allocate " + mib(b.size) + " on " + ctx.deviceName +
                    " (scene too large for the device?)");
    b.memory = memory;
    vkCheck(vkBindBufferMemory(ctx.device, b.buffer, b.memory, 0), "vkBindBufferMemory");
    if (map && (ctx.memory.memoryTypes[type].propertyFlags & VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT))
        vkCheck(vkMapMemory(ctx.device, b.memory, 0, VK_WHOLE_SIZE, 0, &b.mapped), "vkMapMemory");
    if (guarded) guardBuffer(ctx, b.memory, b.mapped, b.size, alloc.allocationSize, name);
    VkBufferDeviceAddressInfo addr{VK_STRUCTURE_TYPE_BUFFER_DEVICE_ADDRESS_INFO};
    addr.buffer = b.buffer;
    b.address = vkGetBufferDeviceAddress(ctx.device, &addr);
    if (ctx.setObjectName) {
        VkDebugUtilsObjectNameInfoEXT n{VK_STRUCTURE_TYPE_DEBUG_UTILS_OBJECT_NAME_INFO_EXT};
        n.objectType = VK_OBJECT_TYPE_BUFFER;
        n.objectHandle = uint64_t(b.buffer);
        n.pObjectName = name.c_str();
        ctx.setObjectName(ctx.device, &n);
    }
    return b;
}

// Host-visible coherent staging; used only when the target is not mappable.
GpuBuffer createStaging(const VulkanContext& ctx, VkDeviceSize size) { return createReadbackBuffer(ctx, size, "staging"); }

void copy(const VulkanContext& ctx, VkBuffer src, VkDeviceSize srcOffset, VkBuffer dst, VkDeviceSize dstOffset, VkDeviceSize bytes) {
    VkCommandBuffer cmd = beginCommands(ctx);
    VkBufferCopy region{srcOffset, dstOffset, bytes};
    vkCmdCopyBuffer(cmd, src, dst, 1, &region);
    submitAndWait(ctx, cmd);
}

} // namespace

GpuBuffer createBuffer(const VulkanContext& ctx, VkDeviceSize size, const std::string& name) {
    // CPU devices: memory that is device local, host visible and coherent, mapped (no copies).
    // GPUs: plain device-local memory, reached through staging copies.
    if (ctx.mapDeviceBuffers)
        return createWithProperties(ctx, size, name,
                                    VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT | VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT |
                                        VK_MEMORY_PROPERTY_HOST_COHERENT_BIT,
                                    VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT, true);
    return createWithProperties(ctx, size, name, VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT, VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT,
                                false);
}

GpuBuffer createReadbackBuffer(const VulkanContext& ctx, VkDeviceSize size, const std::string& name) {
    return createWithProperties(ctx, size, name,
                                VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT |
                                    VK_MEMORY_PROPERTY_HOST_CACHED_BIT,
                                VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT, true);
}

void destroyBuffer(const VulkanContext& ctx, GpuBuffer& b) {
    if (b.buffer) vkDestroyBuffer(ctx.device, b.buffer, nullptr);
    if (b.memory && !quarantineBuffer(b.memory)) {
        if (b.mapped) vkUnmapMemory(ctx.device, b.memory);
        vkFreeMemory(ctx.device, b.memory, nullptr);
    }
    b = GpuBuffer{};
}

void uploadBuffer(const VulkanContext& ctx, GpuBuffer& dst, const void* data, VkDeviceSize bytes, VkDeviceSize offset) {
    if (bytes == 0) return;
    if (offset + bytes > dst.size) throw Error("upload past the end of buffer '" + dst.name + "'");
    if (dst.mapped) {
        std::memcpy(static_cast<char*>(dst.mapped) + offset, data, bytes);
        return;
    }
    GpuBuffer staging = createStaging(ctx, bytes);
    std::memcpy(staging.mapped, data, bytes);
    copy(ctx, staging.buffer, 0, dst.buffer, offset, bytes);
    destroyBuffer(ctx, staging);
}

void readbackBuffer(const VulkanContext& ctx, const GpuBuffer& src, void* data, VkDeviceSize bytes, VkDeviceSize offset) {
    if (bytes == 0) return;
    if (offset + bytes > src.size) throw Error("readback past the end of buffer '" + src.name + "'");
    if (src.mapped) {
        std::memcpy(data, static_cast<const char*>(src.mapped) + offset, bytes);
        return;
    }
    GpuBuffer staging = createStaging(ctx, bytes);
    copy(ctx, src.buffer, offset, staging.buffer, 0, bytes);
    std::memcpy(data, staging.mapped, bytes);
    destroyBuffer(ctx, staging);
}

void computeBarrier(VkCommandBuffer cmd) {
    VkMemoryBarrier barrier{VK_STRUCTURE_TYPE_MEMORY_BARRIER};
    barrier.srcAccessMask = VK_ACCESS_SHADER_WRITE_BIT | VK_ACCESS_TRANSFER_WRITE_BIT;
    barrier.dstAccessMask = VK_ACCESS_SHADER_READ_BIT | VK_ACCESS_SHADER_WRITE_BIT | VK_ACCESS_INDIRECT_COMMAND_READ_BIT |
                            VK_ACCESS_TRANSFER_READ_BIT | VK_ACCESS_TRANSFER_WRITE_BIT;
    vkCmdPipelineBarrier(cmd, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT | VK_PIPELINE_STAGE_TRANSFER_BIT,
                         VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT | VK_PIPELINE_STAGE_DRAW_INDIRECT_BIT |
                             VK_PIPELINE_STAGE_TRANSFER_BIT,
                         0, 1, &barrier, 0, nullptr, 0, nullptr);
}

} // namespace canopy
