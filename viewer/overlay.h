// Dear ImGui on the window: its GLFW backend for input, its Vulkan backend drawing inside the
// presenter's render pass. The panel itself is overlay_panel.h.
#pragma once
#include <vulkan/vulkan.h>
#include "engine/core/vk_context.h"
#include "swapchain.h"
#include "window.h"

namespace canopy::viewer {

struct Overlay {
    VkDescriptorPool pool = VK_NULL_HANDLE;
    bool imgui = false, glfw = false, vulkan = false; ///< what has been initialised
};

/// Creates the ImGui context (no imgui.ini), its backends and the font texture (uploaded here).
Overlay createOverlay(const VulkanContext& ctx, const Window& window, VkRenderPass renderPass, const Swapchain& swapchain);
void destroyOverlay(const VulkanContext& ctx, Overlay& overlay);
/// After the swapchain was made again.
void overlaySwapchainChanged(const Swapchain& swapchain);

/// Starts an ImGui frame (input from GLFW, display size from the window).
void beginOverlayFrame();
/// Ends the ImGui frame (ImGui::Render); then recordOverlay draws it inside the render pass.
void endOverlayFrame();
void recordOverlay(VkCommandBuffer cmd);

} // namespace canopy::viewer
