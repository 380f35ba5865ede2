// Puts the engine's frame on the window: the frame's RGBA8 buffer is copied into an image of the
// render size, blitted onto the acquired swapchain image (scaled where the render size differs),
// the overlay drawn over it in a render pass, and presented. Optionally reads the window's image
// back (a screenshot of what is shown, overlay included).
#pragma once
#include <functional>
#include "engine/core/gpu_buffer.h"
#include "engine/image/image.h"
#include "swapchain.h"

namespace canopy::viewer {

struct Presenter {
    VkSurfaceKHR surface = VK_NULL_HANDLE;  ///< owned by the caller
    VkSurfaceFormatKHR surfaceFormat{};
    VkRenderPass renderPass = VK_NULL_HANDLE;
    Swapchain swapchain;
    bool vsync = true;
    bool outOfDate = false;                 ///< recreate before the next frame

    VkCommandBuffer cmd = VK_NULL_HANDLE;
    VkFence done = VK_NULL_HANDLE;          ///< the last frame's submission
    VkSemaphore acquired = VK_NULL_HANDLE;

    VkImage frame = VK_NULL_HANDLE;         ///< the engine's pixels as an image (the blit's source)
    VkDeviceMemory frameMemory = VK_NULL_HANDLE;
    VkFormat frameFormat = VK_FORMAT_R8G8B8A8_UNORM;
    VkExtent2D frameExtent{};
    GpuBuffer readback;                     ///< window screenshots
};

Presenter createPresenter(const VulkanContext& ctx, VkSurfaceKHR surface, VkExtent2D framebuffer, bool vsync);
void destroyPresenter(const VulkanContext& ctx, Presenter& presenter);

/// Waits for the device, then makes the swapchain again for the window's framebuffer size.
/// Leaves it empty (handle null) while the window is 0 x 0.
void recreateSwapchain(const VulkanContext& ctx, Presenter& presenter, VkExtent2D framebuffer);

enum class PresentResult { Presented, Skipped };

/// One frame: `pixels` (RGBA8, row-major, width x height, written by the frame's compute passes)
/// onto the next swapchain image, `overlay` recorded inside the render pass, then presented.
/// With `capture`, fills it with the window's image as presented. Skipped (nothing drawn) when
/// the swapchain is out of date or empty: the caller recreates it and tries again next frame.
PresentResult presentFrame(const VulkanContext& ctx, Presenter& presenter, const GpuBuffer& pixels, VkExtent2D size,
                           const std::function<void(VkCommandBuffer)>& overlay, Image8* capture);

} // namespace canopy::viewer
