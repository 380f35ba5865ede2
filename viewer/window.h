// The GLFW window: made once, its input gathered by callbacks between frames, its Vulkan surface.
#pragma once
#include <cstdint>
#include <string>
#include <vector>
#include <vulkan/vulkan.h>
#include "engine/core/error.h"

struct GLFWwindow;

namespace canopy::viewer {

/// No window system to open a window on (no DISPLAY, a display that does not answer).
struct NoDisplayError : Error {
    using Error::Error;
};

/// Input since the last takeInput(): key presses (GLFW key codes, in order), scroll steps and
/// the files dropped on the window (in order).
struct WindowEvents {
    std::vector<int> keysPressed;
    float scroll = 0.0f;
    std::vector<std::string> dropped;
};

struct Window {
    GLFWwindow* handle = nullptr;
    WindowEvents events;
};

/// Initialises GLFW and opens `window` (which must stay where it is: its callbacks write to it)
/// of width x height for Vulkan (no client API). Throws NoDisplayError ("no display: ...") when
/// there is no display, canopy::Error otherwise.
void createWindow(Window& window, uint32_t width, uint32_t height, const std::string& title);
void destroyWindow(Window& window);

/// The instance extensions the window system needs for a surface (VK_KHR_surface and its own).
std::vector<std::string> windowInstanceExtensions();
VkSurfaceKHR createWindowSurface(VkInstance instance, const Window& window);

/// What GLFW's drop callback does with the paths it is given (they go to events.dropped); the
/// viewer's --drop-at test hook calls it the same way.
void deliverDrop(Window& window, int count, const char** paths);

/// Events since the last call (and clears them).
WindowEvents takeEvents(Window& window);
bool windowShouldClose(const Window& window);
void framebufferSize(const Window& window, uint32_t& width, uint32_t& height);

} // namespace canopy::viewer
