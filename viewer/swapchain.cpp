#include "swapchain.h"
#include <algorithm>
#include "engine/core/error.h"

namespace canopy::viewer {

VkSurfaceFormatKHR chooseSurfaceFormat(VkPhysicalDevice physical, VkSurfaceKHR surface) {
    uint32_t n = 0;
    vkCheck(vkGetPhysicalDeviceSurfaceFormatsKHR(physical, surface, &n, nullptr), "vkGetPhysicalDeviceSurfaceFormatsKHR");
    std::vector<VkSurfaceFormatKHR> formats(n);
    vkCheck(vkGetPhysicalDeviceSurfaceFormatsKHR(physical, surface, &n, formats.data()), "vkGetPhysicalDeviceSurfaceFormatsKHR");
    if (formats.empty()) throw Error("the window surface offers no formats");
    for (VkFormat want : {VK_FORMAT_B8G8R8A8_UNORM, VK_FORMAT_R8G8B8A8_UNORM, VK_FORMAT_B8G8R8A8_SRGB, VK_FORMAT_R8G8B8A8_SRGB})
        for (auto& f : formats)
            if (f.format == want && f.colorSpace == VK_COLOR_SPACE_SRGB_NONLINEAR_KHR) return f;
    throw Error("the window surface offers no 8-bit RGBA or BGRA format (VkFormat " + std::to_string(int(formats[0].format)) + ")");
}

bool isSrgbFormat(VkFormat f) { return f == VK_FORMAT_B8G8R8A8_SRGB || f == VK_FORMAT_R8G8B8A8_SRGB; }
bool isBgrFormat(VkFormat f) { return f == VK_FORMAT_B8G8R8A8_UNORM || f == VK_FORMAT_B8G8R8A8_SRGB; }

VkRenderPass createOverlayRenderPass(const VulkanContext& ctx, VkFormat format) {
    VkAttachmentDescription color{};
    color.format = format;
    color.samples = VK_SAMPLE_COUNT_1_BIT;
    color.loadOp = VK_ATTACHMENT_LOAD_OP_LOAD;
    color.storeOp = VK_ATTACHMENT_STORE_OP_STORE;
    color.stencilLoadOp = VK_ATTACHMENT_LOAD_OP_DONT_CARE;
    color.stencilStoreOp = VK_ATTACHMENT_STORE_OP_DONT_CARE;
    color.initialLayout = VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL;
    color.finalLayout = VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL;
    VkAttachmentReference ref{0, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL};
    VkSubpassDescription subpass{};
    subpass.pipelineBindPoint = VK_PIPELINE_BIND_POINT_GRAPHICS;
    subpass.colorAttachmentCount = 1;
    subpass.pColorAttachments = &ref;
    // The blit before and the copy or present after are ordered by explicit barriers; these
    // dependencies say the same for the attachment's own accesses.
    VkSubpassDependency deps[2]{};
    deps[0].srcSubpass = VK_SUBPASS_EXTERNAL;
    deps[0].dstSubpass = 0;
    deps[0].srcStageMask = VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT;
    deps[0].dstStageMask = VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT;
    deps[0].srcAccessMask = VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT;
    deps[0].dstAccessMask = VK_ACCESS_COLOR_ATTACHMENT_READ_BIT | VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT;
    deps[1].srcSubpass = 0;
    deps[1].dstSubpass = VK_SUBPASS_EXTERNAL;
    deps[1].srcStageMask = VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT;
    deps[1].dstStageMask = VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT;
    deps[1].srcAccessMask = VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT;
    deps[1].dstAccessMask = VK_ACCESS_COLOR_ATTACHMENT_READ_BIT | VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT;
    VkRenderPassCreateInfo info{VK_STRUCTURE_TYPE_RENDER_PASS_CREATE_INFO};
    info.attachmentCount = 1;
    info.pAttachments = &color;
    info.subpassCount = 1;
    info.pSubpasses = &subpass;
    info.dependencyCount = 2;
    info.pDependencies = deps;
    VkRenderPass pass = VK_NULL_HANDLE;
    vkCheck(vkCreateRenderPass(ctx.device, &info, nullptr, &pass), "vkCreateRenderPass");
    return pass;
}

static VkPresentModeKHR choosePresentMode(const VulkanContext& ctx, VkSurfaceKHR surface, bool vsync) {
    if (vsync) return VK_PRESENT_MODE_FIFO_KHR; // always supported
    uint32_t n = 0;
    vkCheck(vkGetPhysicalDeviceSurfacePresentModesKHR(ctx.physical, surface, &n, nullptr), "vkGetPhysicalDeviceSurfacePresentModesKHR");
    std::vector<VkPresentModeKHR> modes(n);
    vkCheck(vkGetPhysicalDeviceSurfacePresentModesKHR(ctx.physical, surface, &n, modes.data()), "vkGetPhysicalDeviceSurfacePresentModesKHR");
    for (VkPresentModeKHR want : {VK_PRESENT_MODE_MAILBOX_KHR, VK_PRESENT_MODE_IMMEDIATE_KHR})
        if (std::find(modes.begin(), modes.end(), want) != modes.end()) return want;
    return VK_PRESENT_MODE_FIFO_KHR;
}

Swapchain createSwapchain(const VulkanContext& ctx, VkSurfaceKHR surface, VkSurfaceFormatKHR format,
                          VkRenderPass renderPass, VkExtent2D framebuffer, bool vsync, VkSwapchainKHR old) {
    VkSurfaceCapabilitiesKHR caps{};
    vkCheck(vkGetPhysicalDeviceSurfaceCapabilitiesKHR(ctx.physical, surface, &caps), "vkGetPhysicalDeviceSurfaceCapabilitiesKHR");
    VkExtent2D extent = caps.currentExtent;
    if (extent.width == 0xFFFFFFFFu) {
        extent.width = std::clamp(framebuffer.width, caps.minImageExtent.width, caps.maxImageExtent.width);
        extent.height = std::clamp(framebuffer.height, caps.minImageExtent.height, caps.maxImageExtent.height);
    }
    Swapchain sc;
    if (extent.width == 0 || extent.height == 0 || framebuffer.width == 0 || framebuffer.height == 0) return sc;
    if (!(caps.supportedUsageFlags & VK_IMAGE_USAGE_TRANSFER_DST_BIT))
        throw Error("the window's swapchain images cannot be copied into (no TRANSFER_DST usage)");
    sc.readable = (caps.supportedUsageFlags & VK_IMAGE_USAGE_TRANSFER_SRC_BIT) != 0;
    uint32_t count = std::max(caps.minImageCount + 1, 2u);
    if (caps.maxImageCount) count = std::min(count, caps.maxImageCount);
    VkCompositeAlphaFlagBitsKHR alpha = VK_COMPOSITE_ALPHA_OPAQUE_BIT_KHR;
    if (!(caps.supportedCompositeAlpha & alpha))
        for (VkCompositeAlphaFlagBitsKHR a : {VK_COMPOSITE_ALPHA_INHERIT_BIT_KHR, VK_COMPOSITE_ALPHA_PRE_MULTIPLIED_BIT_KHR,
                                              VK_COMPOSITE_ALPHA_POST_MULTIPLIED_BIT_KHR})
            if (caps.supportedCompositeAlpha & a) {
                alpha = a;
                break;
            }

    VkSwapchainCreateInfoKHR info{VK_STRUCTURE_TYPE_SWAPCHAIN_CREATE_INFO_KHR};
    info.surface = surface;
    info.minImageCount = count;
    info.imageFormat = format.format;
    info.imageColorSpace = format.colorSpace;
    info.imageExtent = extent;
    info.imageArrayLayers = 1;
    info.imageUsage = VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT |
                      (sc.readable ? VK_IMAGE_USAGE_TRANSFER_SRC_BIT : 0);
    info.imageSharingMode = VK_SHARING_MODE_EXCLUSIVE;
    info.preTransform = (caps.supportedTransforms & VK_SURFACE_TRANSFORM_IDENTITY_BIT_KHR)
                            ? VK_SURFACE_TRANSFORM_IDENTITY_BIT_KHR
                            : caps.currentTransform;
    info.compositeAlpha = alpha;
    info.presentMode = choosePresentMode(ctx, surface, vsync);
    info.clipped = VK_TRUE;
    info.oldSwapchain = old;
    try {
        vkCheck(vkCreateSwapchainKHR(ctx.device, &info, nullptr, &sc.handle), "vkCreateSwapchainKHR");
        sc.extent = extent;
        sc.minImageCount = count;
        uint32_t n = 0;
        vkCheck(vkGetSwapchainImagesKHR(ctx.device, sc.handle, &n, nullptr), "vkGetSwapchainImagesKHR");
        sc.images.resize(n);
        vkCheck(vkGetSwapchainImagesKHR(ctx.device, sc.handle, &n, sc.images.data()), "vkGetSwapchainImagesKHR");
        for (VkImage image : sc.images) {
            VkImageViewCreateInfo view{VK_STRUCTURE_TYPE_IMAGE_VIEW_CREATE_INFO};
            view.image = image;
            view.viewType = VK_IMAGE_VIEW_TYPE_2D;
            view.format = format.format;
            view.subresourceRange = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 1};
            VkImageView v = VK_NULL_HANDLE;
            vkCheck(vkCreateImageView(ctx.device, &view, nullptr, &v), "vkCreateImageView");
            sc.views.push_back(v);
            VkFramebufferCreateInfo fb{VK_STRUCTURE_TYPE_FRAMEBUFFER_CREATE_INFO};
            fb.renderPass = renderPass;
            fb.attachmentCount = 1;
            fb.pAttachments = &v;
            fb.width = extent.width;
            fb.height = extent.height;
            fb.layers = 1;
            VkFramebuffer f = VK_NULL_HANDLE;
            vkCheck(vkCreateFramebuffer(ctx.device, &fb, nullptr, &f), "vkCreateFramebuffer");
            sc.framebuffers.push_back(f);
            VkSemaphoreCreateInfo sem{VK_STRUCTURE_TYPE_SEMAPHORE_CREATE_INFO};
            VkSemaphore s = VK_NULL_HANDLE;
            vkCheck(vkCreateSemaphore(ctx.device, &sem, nullptr, &s), "vkCreateSemaphore");
            sc.renderDone.push_back(s);
        }
    } catch (...) {
        destroySwapchain(ctx, sc);
        throw;
    }
    return sc;
}

void destroySwapchain(const VulkanContext& ctx, Swapchain& sc) {
    for (VkSemaphore s : sc.renderDone) vkDestroySemaphore(ctx.device, s, nullptr);
    for (VkFramebuffer f : sc.framebuffers) vkDestroyFramebuffer(ctx.device, f, nullptr);
    for (VkImageView v : sc.views) vkDestroyImageView(ctx.device, v, nullptr);
    if (sc.handle) vkDestroySwapchainKHR(ctx.device, sc.handle, nullptr);
    sc = Swapchain{};
}

} // namespace canopy::viewer
