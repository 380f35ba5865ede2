// Puts the engine's frame on the window: the frame's RGBA8 pixels are copied into an image of the
// render size, blitted onto the acquired swapchain image (scaled where the render size differs),
// the overlay drawn over it in a render pass, and presented. Optionally reads the window's image
// back (a screenshot of what is shown, overlay included). The pixels come from the frame's buffer
// when the engine renders on the presenter's own device, or from the host when it renders on a
// device of its own (lavapipe: see viewer_app.cpp).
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
    VkExtent2D framebuffer{};               ///< the window's size the swapchain was made for
    bool vsync = true;
    bool outOfDate = false;                 ///< recreate before the next frame
    uint32_t swapchainsMade = 0, outOfDateCount = 0; ///< over the presenter's life (printed on exit)

    VkCommandBuffer cmd = VK_NULL_HANDLE;
    VkFence done = VK_NULL_HANDLE;          ///< the last frame's submission
    VkSemaphore acquired = VK_NULL_HANDLE;

    VkImage frame = VK_NULL_HANDLE;         ///< the engine's pixels as an image (the blit's source)
    VkDeviceMemory frameMemory = VK_NULL_HANDLE;
    VkFormat frameFormat = VK_FORMAT_R8G8B8A8_UNORM;
    VkExtent2D frameExtent{};
    GpuBuffer readback;                     ///< window screenshots
    GpuBuffer upload;                       ///< host pixels on their way to `frame`
};

/// The frame to show: RGBA8, row-major, size.width x size.height, blitted into `area` of the
/// window (an empty area: the whole window); the rest of the window is cleared for the overlay.
struct FrameSource {
    const GpuBuffer* buffer = nullptr; ///< on the presenter's device, written by its compute passes
    const Image8* image = nullptr;     ///< on the host (rendered on another device)
    VkExtent2D size{};
    VkRect2D area{};
};

Presenter createPresenter(const VulkanContext& ctx, VkSurfaceKHR surface, VkExtent2D framebuffer, bool vsync);
void destroyPresenter(const VulkanContext& ctx, Presenter& presenter);

/// Waits for the device, then makes the swapchain again for the window's framebuffer size.
/// Leaves it empty (handle null) while the window is 0 x 0.
void recreateSwapchain(const VulkanContext& ctx, Presenter& presenter, VkExtent2D framebuffer);

enum class PresentResult { Presented, Skipped };

/// One frame: `source` onto the next swapchain image, `overlay` recorded inside the render pass,
/// then presented. With `capture`, fills it with the window's image as presented. Skipped
/// (nothing drawn) when the swapchain is out of date or empty: the caller recreates it and tries
/// again next frame.
PresentResult presentFrame(const VulkanContext& ctx, Presenter& presenter, const FrameSource& source,
                           const std::function<void(VkCommandBuffer)>& overlay, Image8* capture);

} // namespace canopy::viewer
