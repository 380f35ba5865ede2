#include "window.h"
#define GLFW_INCLUDE_NONE
#define GLFW_INCLUDE_VULKAN
#include <GLFW/glfw3.h>

namespace canopy::viewer {

static std::string gLastGlfwError;

static void onGlfwError(int, const char* text) { gLastGlfwError = text ? text : "(no message)"; }

static void onKey(GLFWwindow* w, int key, int, int action, int) {
    auto* window = static_cast<Window*>(glfwGetWindowUserPointer(w));
    if (window && action == GLFW_PRESS) window->events.keysPressed.push_back(key);
}

static void onScroll(GLFWwindow* w, double, double dy) {
    auto* window = static_cast<Window*>(glfwGetWindowUserPointer(w));
    if (window) window->events.scroll += float(dy);
}

void deliverDrop(Window& window, int count, const char** paths) {
    for (int i = 0; i < count; ++i)
        if (paths[i]) window.events.dropped.emplace_back(paths[i]);
}

static void onDrop(GLFWwindow* w, int count, const char** paths) {
    auto* window = static_cast<Window*>(glfwGetWindowUserPointer(w));
    if (window) deliverDrop(*window, count, paths);
}

void createWindow(Window& window, uint32_t width, uint32_t height, const std::string& title) {
    glfwSetErrorCallback(onGlfwError);
    if (!glfwInit()) throw NoDisplayError("no display: " + gLastGlfwError);
    if (!glfwVulkanSupported()) {
        glfwTerminate();
        throw Error("GLFW finds no Vulkan loader for windows (" + gLastGlfwError + ")");
    }
    glfwWindowHint(GLFW_CLIENT_API, GLFW_NO_API);
    glfwWindowHint(GLFW_RESIZABLE, GLFW_TRUE);
    window = Window{};
    window.handle = glfwCreateWindow(int(width), int(height), title.c_str(), nullptr, nullptr);
    if (!window.handle) {
        glfwTerminate();
        throw NoDisplayError("no display: cannot open a window (" + gLastGlfwError + ")");
    }
    glfwSetWindowUserPointer(window.handle, &window);
    glfwSetKeyCallback(window.handle, onKey);
    glfwSetScrollCallback(window.handle, onScroll);
    glfwSetDropCallback(window.handle, onDrop);
}

void destroyWindow(Window& window) {
    if (window.handle) {
        glfwDestroyWindow(window.handle);
        glfwTerminate();
    }
    window = Window{};
}

std::vector<std::string> windowInstanceExtensions() {
    uint32_t n = 0;
    const char** names = glfwGetRequiredInstanceExtensions(&n);
    if (!names) throw Error("GLFW names no Vulkan instance extensions for windows (" + gLastGlfwError + ")");
    std::vector<std::string> exts(names, names + n);
    return exts;
}

VkSurfaceKHR createWindowSurface(VkInstance instance, const Window& window) {
    VkSurfaceKHR surface = VK_NULL_HANDLE;
    VkResult r = glfwCreateWindowSurface(instance, window.handle, nullptr, &surface);
    if (r != VK_SUCCESS) throw Error("cannot make a Vulkan surface for the window (" + gLastGlfwError + ")");
    return surface;
}

WindowEvents takeEvents(Window& window) {
    WindowEvents e = std::move(window.events);
    window.events = WindowEvents{};
    return e;
}

bool windowShouldClose(const Window& window) { return glfwWindowShouldClose(window.handle); }

void framebufferSize(const Window& window, uint32_t& width, uint32_t& height) {
    int w = 0, h = 0;
    glfwGetFramebufferSize(window.handle, &w, &h);
    width = uint32_t(w > 0 ? w : 0);
    height = uint32_t(h > 0 ? h : 0);
}

} // namespace canopy::viewer
