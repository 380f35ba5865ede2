#include "presenter.h"
#include <algorithm>
#include <cstring>
#include "engine/core/error.h"

namespace canopy::viewer {

static uint32_t memoryType(const VulkanContext& ctx, uint32_t bits, VkMemoryPropertyFlags want) {
    for (uint32_t i = 0; i < ctx.memory.memoryTypeCount; ++i)
        if ((bits & (1u << i)) && (ctx.memory.memoryTypes[i].propertyFlags & want) == want) return i;
    for (uint32_t i = 0; i < ctx.memory.memoryTypeCount; ++i)
        if (bits & (1u << i)) return i;
    throw Error("no memory type for the viewer's frame image");
}

static void destroyFrameImage(const VulkanContext& ctx, Presenter& p) {
    if (p.frame) vkDestroyImage(ctx.device, p.frame, nullptr);
    if (p.frameMemory) vkFreeMemory(ctx.device, p.frameMemory, nullptr);
    p.frame = VK_NULL_HANDLE;
    p.frameMemory = VK_NULL_HANDLE;
    p.frameExtent = {};
}

static void makeFrameImage(const VulkanContext& ctx, Presenter& p, VkExtent2D size) {
    destroyFrameImage(ctx, p);
    VkImageCreateInfo info{VK_STRUCTURE_TYPE_IMAGE_CREATE_INFO};
    info.imageType = VK_IMAGE_TYPE_2D;
    info.format = p.frameFormat;
    info.extent = {size.width, size.height, 1};
    info.mipLevels = 1;
    info.arrayLayers = 1;
    info.samples = VK_SAMPLE_COUNT_1_BIT;
    info.tiling = VK_IMAGE_TILING_OPTIMAL;
    info.usage = VK_IMAGE_USAGE_TRANSFER_DST_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT;
    info.initialLayout = VK_IMAGE_LAYOUT_UNDEFINED;
    vkCheck(vkCreateImage(ctx.device, &info, nullptr, &p.frame), "vkCreateImage (viewer frame)");
    VkMemoryRequirements req;
    vkGetImageMemoryRequirements(ctx.device, p.frame, &req);
    VkMemoryAllocateInfo alloc{VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO};
    alloc.allocationSize = req.size;
    alloc.memoryTypeIndex = memoryType(ctx, req.memoryTypeBits, VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT);
    vkCheck(vkAllocateMemory(ctx.device, &alloc, nullptr, &p.frameMemory), "vkAllocateMemory (viewer frame)");
    vkCheck(vkBindImageMemory(ctx.device, p.frame, p.frameMemory, 0), "vkBindImageMemory");
    p.frameExtent = size;
}

Presenter createPresenter(const VulkanContext& ctx, VkSurfaceKHR surface, VkExtent2D framebuffer, bool vsync) {
    Presenter p;
    p.surface = surface;
    p.vsync = vsync;
    try {
        p.surfaceFormat = chooseSurfaceFormat(ctx.physical, surface);
        // Same encoding on both sides of the blit: the engine's bytes arrive unchanged.
        p.frameFormat = isSrgbFormat(p.surfaceFormat.format) ? VK_FORMAT_R8G8B8A8_SRGB : VK_FORMAT_R8G8B8A8_UNORM;
        VkFormatProperties src, dst;
        vkGetPhysicalDeviceFormatProperties(ctx.physical, p.frameFormat, &src);
        vkGetPhysicalDeviceFormatProperties(ctx.physical, p.surfaceFormat.format, &dst);
        if (!(src.optimalTilingFeatures & VK_FORMAT_FEATURE_BLIT_SRC_BIT) ||
            !(dst.optimalTilingFeatures & VK_FORMAT_FEATURE_BLIT_DST_BIT))
            throw Error("device '" + ctx.deviceName + "' cannot blit into the window's format");
        p.renderPass = createOverlayRenderPass(ctx, p.surfaceFormat.format);
        VkCommandBufferAllocateInfo alloc{VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO};
        alloc.commandPool = ctx.commandPool;
        alloc.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
        alloc.commandBufferCount = 1;
        vkCheck(vkAllocateCommandBuffers(ctx.device, &alloc, &p.cmd), "vkAllocateCommandBuffers");
        VkFenceCreateInfo fence{VK_STRUCTURE_TYPE_FENCE_CREATE_INFO};
        fence.flags = VK_FENCE_CREATE_SIGNALED_BIT;
        vkCheck(vkCreateFence(ctx.device, &fence, nullptr, &p.done), "vkCreateFence");
        VkSemaphoreCreateInfo sem{VK_STRUCTURE_TYPE_SEMAPHORE_CREATE_INFO};
        vkCheck(vkCreateSemaphore(ctx.device, &sem, nullptr, &p.acquired), "vkCreateSemaphore");
        p.swapchain = createSwapchain(ctx, surface, p.surfaceFormat, p.renderPass, framebuffer, vsync, VK_NULL_HANDLE);
        p.framebuffer = framebuffer;
        p.swapchainsMade += p.swapchain.handle ? 1 : 0;
    } catch (...) {
        destroyPresenter(ctx, p);
        throw;
    }
    return p;
}

void destroyPresenter(const VulkanContext& ctx, Presenter& p) {
    if (!ctx.device) return;
    vkDeviceWaitIdle(ctx.device);
    destroySwapchain(ctx, p.swapchain);
    destroyFrameImage(ctx, p);
    destroyBuffer(ctx, p.readback);
    destroyBuffer(ctx, p.upload);
    if (p.acquired) vkDestroySemaphore(ctx.device, p.acquired, nullptr);
    if (p.done) vkDestroyFence(ctx.device, p.done, nullptr);
    if (p.cmd) vkFreeCommandBuffers(ctx.device, ctx.commandPool, 1, &p.cmd);
    if (p.renderPass) vkDestroyRenderPass(ctx.device, p.renderPass, nullptr);
    p = Presenter{};
}

void recreateSwapchain(const VulkanContext& ctx, Presenter& p, VkExtent2D framebuffer) {
    vkCheck(vkDeviceWaitIdle(ctx.device), "vkDeviceWaitIdle");
    Swapchain old = p.swapchain;
    p.swapchain = Swapchain{};
    try {
        p.swapchain = createSwapchain(ctx, p.surface, p.surfaceFormat, p.renderPass, framebuffer, p.vsync, old.handle);
    } catch (...) {
        destroySwapchain(ctx, old);
        throw;
    }
    destroySwapchain(ctx, old);
    p.framebuffer = framebuffer;
    p.swapchainsMade += p.swapchain.handle ? 1 : 0;
    p.outOfDate = false;
}

static void imageBarrier(VkCommandBuffer cmd, VkImage image, VkImageLayout from, VkImageLayout to, VkPipelineStageFlags srcStage,
                         VkAccessFlags srcAccess, VkPipelineStageFlags dstStage, VkAccessFlags dstAccess) {
    VkImageMemoryBarrier b{VK_STRUCTURE_TYPE_IMAGE_MEMORY_BARRIER};
    b.srcAccessMask = srcAccess;
    b.dstAccessMask = dstAccess;
    b.oldLayout = from;
    b.newLayout = to;
    b.srcQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
    b.dstQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
    b.image = image;
    b.subresourceRange = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 1};
    vkCmdPipelineBarrier(cmd, srcStage, dstStage, 0, 0, nullptr, 0, nullptr, 1, &b);
}

static void memoryBarrier(VkCommandBuffer cmd, VkPipelineStageFlags srcStage, VkAccessFlags srcAccess,
                          VkPipelineStageFlags dstStage, VkAccessFlags dstAccess) {
    VkMemoryBarrier b{VK_STRUCTURE_TYPE_MEMORY_BARRIER};
    b.srcAccessMask = srcAccess;
    b.dstAccessMask = dstAccess;
    vkCmdPipelineBarrier(cmd, srcStage, dstStage, 0, 1, &b, 0, nullptr, 0, nullptr);
}

static void recordFrame(Presenter& p, uint32_t index, const GpuBuffer& pixels, VkExtent2D size, VkRect2D area,
                        const std::function<void(VkCommandBuffer)>& overlay, bool capture) {
    VkCommandBuffer cmd = p.cmd;
    VkImage target = p.swapchain.images[index];
    VkExtent2D extent = p.swapchain.extent;
    // The frame's compute passes wrote the pixels in an earlier submission (host writes to the
    // upload buffer are made visible by the submission itself).
    memoryBarrier(cmd, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_ACCESS_SHADER_WRITE_BIT, VK_PIPELINE_STAGE_TRANSFER_BIT,
                  VK_ACCESS_TRANSFER_READ_BIT);
    imageBarrier(cmd, p.frame, VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, VK_PIPELINE_STAGE_TRANSFER_BIT, 0,
                 VK_PIPELINE_STAGE_TRANSFER_BIT, VK_ACCESS_TRANSFER_WRITE_BIT);
    VkBufferImageCopy copy{};
    copy.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
    copy.imageExtent = {size.width, size.height, 1};
    vkCmdCopyBufferToImage(cmd, pixels.buffer, p.frame, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, 1, &copy);
    imageBarrier(cmd, p.frame, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL,
                 VK_PIPELINE_STAGE_TRANSFER_BIT, VK_ACCESS_TRANSFER_WRITE_BIT, VK_PIPELINE_STAGE_TRANSFER_BIT,
                 VK_ACCESS_TRANSFER_READ_BIT);
    // The acquire semaphore is waited at the transfer stage: the layout change comes after it.
    imageBarrier(cmd, target, VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, VK_PIPELINE_STAGE_TRANSFER_BIT, 0,
                 VK_PIPELINE_STAGE_TRANSFER_BIT, VK_ACCESS_TRANSFER_WRITE_BIT);
    // The render area within the window (clamped to it); beside it the overlay's background.
    if (area.extent.width == 0 || area.extent.height == 0) area = {{0, 0}, extent};
    area.offset.x = std::clamp(area.offset.x, 0, int32_t(extent.width) - 1);
    area.offset.y = std::clamp(area.offset.y, 0, int32_t(extent.height) - 1);
    area.extent.width = std::min(area.extent.width, extent.width - uint32_t(area.offset.x));
    area.extent.height = std::min(area.extent.height, extent.height - uint32_t(area.offset.y));
    if (area.extent.width != extent.width || area.extent.height != extent.height) {
        VkClearColorValue background{{0.06f, 0.06f, 0.07f, 1.0f}};
        VkImageSubresourceRange range{VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 1};
        vkCmdClearColorImage(cmd, target, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, &background, 1, &range);
        memoryBarrier(cmd, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_ACCESS_TRANSFER_WRITE_BIT, VK_PIPELINE_STAGE_TRANSFER_BIT,
                      VK_ACCESS_TRANSFER_WRITE_BIT);
    }
    VkImageBlit blit{};
    blit.srcSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
    blit.srcOffsets[1] = {int32_t(size.width), int32_t(size.height), 1};
    blit.dstSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
    blit.dstOffsets[0] = {area.offset.x, area.offset.y, 0};
    blit.dstOffsets[1] = {area.offset.x + int32_t(area.extent.width), area.offset.y + int32_t(area.extent.height), 1};
    bool same = size.width == area.extent.width && size.height == area.extent.height;
    vkCmdBlitImage(cmd, p.frame, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, target, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, 1, &blit,
                   same ? VK_FILTER_NEAREST : VK_FILTER_LINEAR);
    imageBarrier(cmd, target, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL,
                 VK_PIPELINE_STAGE_TRANSFER_BIT, VK_ACCESS_TRANSFER_WRITE_BIT, VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT,
                 VK_ACCESS_COLOR_ATTACHMENT_READ_BIT | VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT);

    VkRenderPassBeginInfo pass{VK_STRUCTURE_TYPE_RENDER_PASS_BEGIN_INFO};
    pass.renderPass = p.renderPass;
    pass.framebuffer = p.swapchain.framebuffers[index];
    pass.renderArea = {{0, 0}, extent};
    vkCmdBeginRenderPass(cmd, &pass, VK_SUBPASS_CONTENTS_INLINE);
    if (overlay) overlay(cmd);
    vkCmdEndRenderPass(cmd);

    if (capture) {
        imageBarrier(cmd, target, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL,
                     VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT, VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT,
                     VK_PIPELINE_STAGE_TRANSFER_BIT, VK_ACCESS_TRANSFER_READ_BIT);
        VkBufferImageCopy back{};
        back.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
        back.imageExtent = {extent.width, extent.height, 1};
        vkCmdCopyImageToBuffer(cmd, target, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, p.readback.buffer, 1, &back);
        memoryBarrier(cmd, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_ACCESS_TRANSFER_WRITE_BIT, VK_PIPELINE_STAGE_HOST_BIT,
                      VK_ACCESS_HOST_READ_BIT);
        imageBarrier(cmd, target, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, VK_IMAGE_LAYOUT_PRESENT_SRC_KHR,
                     VK_PIPELINE_STAGE_TRANSFER_BIT, 0, VK_PIPELINE_STAGE_BOTTOM_OF_PIPE_BIT, 0);
    } else {
        imageBarrier(cmd, target, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL, VK_IMAGE_LAYOUT_PRESENT_SRC_KHR,
                     VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT, VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT,
                     VK_PIPELINE_STAGE_BOTTOM_OF_PIPE_BIT, 0);
    }
}

PresentResult presentFrame(const VulkanContext& ctx, Presenter& p, const FrameSource& source,
                           const std::function<void(VkCommandBuffer)>& overlay, Image8* capture) {
    if (!p.swapchain.handle || p.outOfDate) return PresentResult::Skipped;
    if (capture && !p.swapchain.readable) throw Error("the window's swapchain images cannot be read back (no TRANSFER_SRC usage)");
    vkCheck(vkWaitForFences(ctx.device, 1, &p.done, VK_TRUE, UINT64_MAX), "vkWaitForFences (viewer)");
    const VkExtent2D size = source.size;
    if (p.frameExtent.width != size.width || p.frameExtent.height != size.height) makeFrameImage(ctx, p, size);
    const GpuBuffer* pixels = source.buffer;
    if (source.image) {
        VkDeviceSize bytes = VkDeviceSize(size.width) * size.height * 4;
        if (source.image->width != size.width || source.image->height != size.height)
            throw Error("presentFrame: the frame image and its size differ");
        if (p.upload.size < bytes) {
            destroyBuffer(ctx, p.upload);
            p.upload = createReadbackBuffer(ctx, bytes, "viewer frame upload"); // host-visible, mapped
        }
        std::memcpy(p.upload.mapped, source.image->rgba.data(), bytes); // the last frame that read it is done
        pixels = &p.upload;
    }
    if (!pixels) throw Error("presentFrame: no frame to show");
    VkExtent2D extent = p.swapchain.extent;
    if (capture) {
        VkDeviceSize bytes = VkDeviceSize(extent.width) * extent.height * 4;
        if (p.readback.size < bytes) {
            destroyBuffer(ctx, p.readback);
            p.readback = createReadbackBuffer(ctx, bytes, "window screenshot");
        }
    }

    uint32_t index = 0;
    VkResult r = vkAcquireNextImageKHR(ctx.device, p.swapchain.handle, UINT64_MAX, p.acquired, VK_NULL_HANDLE, &index);
    if (r == VK_ERROR_OUT_OF_DATE_KHR) {
        p.outOfDate = true;
        p.outOfDateCount++;
        return PresentResult::Skipped;
    }
    if (r == VK_SUBOPTIMAL_KHR) p.outOfDate = true, p.outOfDateCount++; // signalled: draw this one, recreate after
    else vkCheck(r, "vkAcquireNextImageKHR");

    vkCheck(vkResetFences(ctx.device, 1, &p.done), "vkResetFences");
    vkCheck(vkResetCommandBuffer(p.cmd, 0), "vkResetCommandBuffer");
    VkCommandBufferBeginInfo begin{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
    begin.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
    vkCheck(vkBeginCommandBuffer(p.cmd, &begin), "vkBeginCommandBuffer");
    recordFrame(p, index, *pixels, size, source.area, overlay, capture != nullptr);
    vkCheck(vkEndCommandBuffer(p.cmd), "vkEndCommandBuffer");

    VkPipelineStageFlags waitStage = VK_PIPELINE_STAGE_TRANSFER_BIT;
    VkSubmitInfo submit{VK_STRUCTURE_TYPE_SUBMIT_INFO};
    submit.waitSemaphoreCount = 1;
    submit.pWaitSemaphores = &p.acquired;
    submit.pWaitDstStageMask = &waitStage;
    submit.commandBufferCount = 1;
    submit.pCommandBuffers = &p.cmd;
    submit.signalSemaphoreCount = 1;
    submit.pSignalSemaphores = &p.swapchain.renderDone[index];
    vkCheck(vkQueueSubmit(ctx.queue, 1, &submit, p.done), "vkQueueSubmit (viewer)");

    VkPresentInfoKHR present{VK_STRUCTURE_TYPE_PRESENT_INFO_KHR};
    present.waitSemaphoreCount = 1;
    present.pWaitSemaphores = &p.swapchain.renderDone[index];
    present.swapchainCount = 1;
    present.pSwapchains = &p.swapchain.handle;
    present.pImageIndices = &index;
    r = vkQueuePresentKHR(ctx.queue, &present);
    if (r == VK_ERROR_OUT_OF_DATE_KHR || r == VK_SUBOPTIMAL_KHR) p.outOfDate = true, p.outOfDateCount++;
    else vkCheck(r, "vkQueuePresentKHR");

    if (capture) {
        vkCheck(vkWaitForFences(ctx.device, 1, &p.done, VK_TRUE, UINT64_MAX), "vkWaitForFences (screenshot)");
        capture->width = extent.width;
        capture->height = extent.height;
        capture->rgba.resize(size_t(extent.width) * extent.height * 4);
        std::memcpy(capture->rgba.data(), p.readback.mapped, capture->rgba.size());
        bool bgr = isBgrFormat(p.surfaceFormat.format);
        for (size_t i = 0; i < capture->rgba.size(); i += 4) {
            if (bgr) std::swap(capture->rgba[i], capture->rgba[i + 2]);
            capture->rgba[i + 3] = 255;
        }
    }
    checkValidation(ctx);
    return PresentResult::Presented;
}

} // namespace canopy::viewer
