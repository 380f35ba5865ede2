// The tests' Vulkan context (test_support.h's lavapipe() and its options): in the GPU half of the
// test support, so that the CPU tests (the sanitizer run) link without the engine's GPU side.
#include <cstdlib>
#include <string>
#include "test_support.h"

namespace canopy::test {

ContextOptions testContextOptions() {
    ContextOptions o;
    // CANOPY_TEST_DEVICE=gpu runs the same checks on a GPU (the device tool's machine).
    const char* device = std::getenv("CANOPY_TEST_DEVICE");
    o.device = device && *device ? device : "lavapipe";
    const char* validation = std::getenv("CANOPY_VALIDATION");
    o.validation = !(validation && std::string(validation) == "0");
    // CANOPY_TEST_STAGING=1: buffers unmapped, copies through staging, as on a GPU.
    const char* staging = std::getenv("CANOPY_TEST_STAGING");
    o.stagingOnly = staging && std::string(staging) == "1";
    o.rayTracing = true; // where the device has it (Mesa 25's lavapipe, the GPU): test_driver_gpu
    return o;
}

VulkanContext& lavapipe() {
    static VulkanContext ctx = createContext(testContextOptions());
    return ctx;
}

} // namespace canopy::test
