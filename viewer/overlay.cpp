#include "overlay.h"
#include <filesystem>
#include <imgui.h>
#include <imgui_impl_glfw.h>
#include <imgui_impl_vulkan.h>
#include "engine/core/error.h"

namespace canopy::viewer {

static const char* kOverlayFont = "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf";
static bool gShuttingDown = false; // no exceptions out of the teardown (a lost device says so once, earlier)

static void checkImGuiVk(VkResult r) {
    if (r != VK_SUCCESS && !gShuttingDown) vkCheck(r, "Dear ImGui (Vulkan backend)");
}

Overlay createOverlay(const VulkanContext& ctx, const Window& window, VkRenderPass renderPass, const Swapchain& swapchain) {
    Overlay o;
    try {
        VkDescriptorPoolSize size{VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, 8};
        VkDescriptorPoolCreateInfo info{VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO};
        info.flags = VK_DESCRIPTOR_POOL_CREATE_FREE_DESCRIPTOR_SET_BIT;
        info.maxSets = 8;
        info.poolSizeCount = 1;
        info.pPoolSizes = &size;
        vkCheck(vkCreateDescriptorPool(ctx.device, &info, nullptr, &o.pool), "vkCreateDescriptorPool (overlay)");

        IMGUI_CHECKVERSION();
        ImGui::CreateContext();
        o.imgui = true;
        ImGuiIO& io = ImGui::GetIO();
        io.IniFilename = nullptr; // no imgui.ini in the working folder: every run starts the same
        ImGui::StyleColorsDark();
        ImGuiStyle& style = ImGui::GetStyle();
        style.WindowRounding = 0.0f;
        style.FrameRounding = 3.0f;
        style.GrabRounding = 3.0f;
        style.WindowBorderSize = 0.0f;
        style.Colors[ImGuiCol_WindowBg] = ImVec4(0.10f, 0.10f, 0.12f, 1.0f);
        // DejaVu Sans (fonts-dejavu-core, on every Debian desktop) reads better than ImGui's
        // built-in bitmap font; without it the built-in one stays.
        if (std::filesystem::exists(kOverlayFont)) io.Fonts->AddFontFromFileTTF(kOverlayFont, 15.0f);
        if (!ImGui_ImplGlfw_InitForVulkan(window.handle, true)) throw Error("Dear ImGui: the GLFW backend failed");
        o.glfw = true;

        ImGui_ImplVulkan_InitInfo vk{};
        vk.Instance = ctx.instance;
        vk.PhysicalDevice = ctx.physical;
        vk.Device = ctx.device;
        vk.QueueFamily = ctx.queueFamily;
        vk.Queue = ctx.queue;
        vk.DescriptorPool = o.pool;
        vk.Subpass = 0;
        vk.MinImageCount = std::max(swapchain.minImageCount, 2u);
        vk.ImageCount = std::max<uint32_t>(uint32_t(swapchain.images.size()), vk.MinImageCount);
        vk.MSAASamples = VK_SAMPLE_COUNT_1_BIT;
        vk.CheckVkResultFn = checkImGuiVk;
        if (!ImGui_ImplVulkan_Init(&vk, renderPass)) throw Error("Dear ImGui: the Vulkan backend failed");
        o.vulkan = true;

        VkCommandBuffer cmd = beginCommands(ctx);
        ImGui_ImplVulkan_CreateFontsTexture(cmd);
        submitAndWait(ctx, cmd);
        ImGui_ImplVulkan_DestroyFontUploadObjects();
    } catch (...) {
        destroyOverlay(ctx, o);
        throw;
    }
    return o;
}

void destroyOverlay(const VulkanContext& ctx, Overlay& o) {
    gShuttingDown = true;
    if (ctx.device) vkDeviceWaitIdle(ctx.device);
    if (o.vulkan) ImGui_ImplVulkan_Shutdown();
    if (o.glfw) ImGui_ImplGlfw_Shutdown();
    if (o.imgui) ImGui::DestroyContext();
    if (o.pool) vkDestroyDescriptorPool(ctx.device, o.pool, nullptr);
    o = Overlay{};
    gShuttingDown = false;
}

void overlaySwapchainChanged(const Swapchain& swapchain) {
    if (swapchain.handle) ImGui_ImplVulkan_SetMinImageCount(std::max(swapchain.minImageCount, 2u));
}

void beginOverlayFrame() {
    ImGui_ImplVulkan_NewFrame();
    ImGui_ImplGlfw_NewFrame();
    ImGui::NewFrame();
}

void endOverlayFrame() { ImGui::Render(); }

void recordOverlay(VkCommandBuffer cmd) { ImGui_ImplVulkan_RenderDrawData(ImGui::GetDrawData(), cmd); }

} // namespace canopy::viewer
