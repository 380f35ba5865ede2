// The window's swapchain: images the frame is blitted into and the overlay drawn over, one
// framebuffer and one "rendering done" semaphore per image. Plain struct, free create/destroy;
// recreated on resize, VK_ERROR_OUT_OF_DATE_KHR and VK_SUBOPTIMAL_KHR.
#pragma once
#include <cstdint>
#include <vector>
#include <vulkan/vulkan.h>
#include "engine/core/vk_context.h"

namespace canopy::viewer {

struct Swapchain {
    VkSwapchainKHR handle = VK_NULL_HANDLE;
    VkExtent2D extent{};
    uint32_t minImageCount = 2;
    bool readable = false;               ///< images allow TRANSFER_SRC (screenshots of the window)
    std::vector<VkImage> images;
    std::vector<VkImageView> views;
    std::vector<VkFramebuffer> framebuffers;
    std::vector<VkSemaphore> renderDone; ///< signalled by the frame's submit, waited by its present
};

/// An 8-bit UNORM format where the surface has one (the engine's pixels are sRGB-encoded
/// already), B8G8R8A8 or R8G8B8A8 first; else the surface's first format.
VkSurfaceFormatKHR chooseSurfaceFormat(VkPhysicalDevice physical, VkSurfaceKHR surface);
bool isSrgbFormat(VkFormat format);
bool isBgrFormat(VkFormat format);

/// The overlay's render pass: one colour attachment, loaded (the frame is already there) and
/// stored, in COLOR_ATTACHMENT_OPTIMAL before and after.
VkRenderPass createOverlayRenderPass(const VulkanContext& ctx, VkFormat format);

/// A swapchain of the surface's current extent (or `framebuffer` where the surface leaves it to
/// the window). Returns an empty Swapchain (handle null) when that extent is 0 x 0 (minimised).
/// `old` is retired by the new one (the caller destroys it after).
Swapchain createSwapchain(const VulkanContext& ctx, VkSurfaceKHR surface, VkSurfaceFormatKHR format,
                          VkRenderPass renderPass, VkExtent2D framebuffer, bool vsync, VkSwapchainKHR old);
void destroySwapchain(const VulkanContext& ctx, Swapchain& swapchain);

} // namespace canopy::viewer
