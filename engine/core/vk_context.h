// The Vulkan context: instance (with the validation layer when asked), the chosen physical
// device, one compute queue, and the device limits every pass sizes itself by.
#pragma once
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>
#include <vulkan/vulkan.h>

namespace canopy {

/// Limits read from the device, never assumed.
struct DeviceLimits {
    uint32_t subgroupSize = 0;
    uint32_t maxSharedMemory = 0;       ///< bytes per workgroup
    uint32_t maxWorkgroupSize = 0;      ///< invocations
    uint64_t maxLaunchWidth = 0;        ///< a dispatch's or ray launch's x extent: group count x group size
    uint32_t maxPushConstants = 0;      ///< bytes
    uint64_t maxStorageBufferRange = 0; ///< bytes (descriptor path; we use device addresses)
    uint64_t maxAllocation = 0;         ///< bytes per allocation
    uint64_t deviceLocalHeap = 0;       ///< bytes of the largest device-local heap
    double timestampPeriodNs = 0.0;
    uint32_t timestampValidBits = 0;
    /// Loop iterations a shader invocation may run in all before the driver ends its loops,
    /// silently (0: no such limit). llvmpipe: 65535 (LP_MAX_TGSI_LOOP_ITERATIONS in Mesa's gallivm).
    uint32_t shaderLoopLimit = 0;
};

struct ContextOptions {
    std::string device = "auto";    ///< auto | gpu | lavapipe | N (index in enumeration order)
    bool validation = false;        ///< VK_LAYER_KHRONOS_validation; also on with CANOPY_VALIDATION=1
    bool synchronizationValidation = false; ///< also on with CANOPY_VALIDATION=sync
    bool stagingOnly = false;       ///< never map device buffers (a GPU's path, testable on lavapipe)
    std::vector<std::string> instanceExtensions; ///< e.g. the window system's (viewer)
    std::vector<std::string> deviceExtensions;   ///< e.g. VK_KHR_swapchain (viewer)
    /// Enable the driver's ray tracing (VK_KHR_acceleration_structure + VK_KHR_ray_tracing_pipeline,
    /// --traversal driver) where the device has it; VulkanContext::rayTracing says whether it did.
    bool rayTracing = false;
    /// When set, only queue families it accepts are used (the viewer: families that can present to
    /// its window surface, which it makes from the instance on the first call). Headless: unset.
    std::function<bool(VkInstance, VkPhysicalDevice, uint32_t family)> queueFamilyFilter;
};

/// The driver's ray tracing (--traversal driver): its properties and entry points, loaded from
/// the device (the loader exports no extension commands).
struct RayTracingSupport {
    uint32_t handleSize = 0, handleAlignment = 0, baseAlignment = 0; ///< shader binding table
    uint32_t maxDispatchInvocations = 0;
    uint32_t scratchAlignment = 0;                                  ///< acceleration structure scratch offsets
    PFN_vkCreateAccelerationStructureKHR createAccelerationStructure = nullptr;
    PFN_vkDestroyAccelerationStructureKHR destroyAccelerationStructure = nullptr;
    PFN_vkGetAccelerationStructureBuildSizesKHR getBuildSizes = nullptr;
    PFN_vkGetAccelerationStructureDeviceAddressKHR getAddress = nullptr;
    PFN_vkCmdBuildAccelerationStructuresKHR cmdBuild = nullptr;
    PFN_vkCreateRayTracingPipelinesKHR createPipelines = nullptr;
    PFN_vkGetRayTracingShaderGroupHandlesKHR getGroupHandles = nullptr;
    PFN_vkCmdTraceRaysKHR cmdTraceRays = nullptr;
    PFN_vkCmdTraceRaysIndirectKHR cmdTraceRaysIndirect = nullptr;
};

/// What submitAndWait reuses from one submission to the next: idle command buffers and its fence,
/// made on first use and kept until the context goes (no allocation per submission).
struct SubmitResources {
    std::vector<VkCommandBuffer> idle;
    VkFence fence = VK_NULL_HANDLE;
    std::vector<VkFence> idleFences;  ///< submitNoWait's, made as needed (one per frame in flight)
    std::vector<VkFence> allFences;   ///< destroyed with the context
};

struct VulkanContext {
    VkInstance instance = VK_NULL_HANDLE;
    VkDebugUtilsMessengerEXT messenger = VK_NULL_HANDLE;
    VkPhysicalDevice physical = VK_NULL_HANDLE;
    VkDevice device = VK_NULL_HANDLE;
    VkQueue queue = VK_NULL_HANDLE;
    uint32_t queueFamily = 0;
    VkCommandPool commandPool = VK_NULL_HANDLE;
    std::shared_ptr<SubmitResources> submits; ///< shared by the context's copies
    uint32_t deviceIndex = 0;
    std::string deviceName, driverName, driverInfo;
    bool isCpu = false;             ///< lavapipe (or another CPU implementation)
    bool mapDeviceBuffers = false;  ///< CPU devices: buffers live in mapped memory, no staging copies
    bool validation = false;
    bool debugUtils = false;        ///< labels available
    DeviceLimits limits;
    bool rayTracing = false;        ///< the driver's ray tracing is enabled (ContextOptions::rayTracing and the device has it)
    RayTracingSupport rt;
    VkPhysicalDeviceMemoryProperties memory{};
    PFN_vkCmdBeginDebugUtilsLabelEXT cmdBeginLabel = nullptr;
    PFN_vkCmdEndDebugUtilsLabelEXT cmdEndLabel = nullptr;
    PFN_vkSetDebugUtilsObjectNameEXT setObjectName = nullptr;
};

/// Throws canopy::Error (no device, bad --device, missing features).
VulkanContext createContext(const ContextOptions& options);
void destroyContext(VulkanContext& context);

/// Why `context` cannot run --traversal driver ("" when it can): one line naming the device.
std::string rayTracingUnsupported(const VulkanContext& context);

/// Throws canopy::Error carrying the first validation message seen since the last call, if any.
void checkValidation(const VulkanContext& context);
/// Number of validation messages seen by this process (tests assert it stays 0).
uint32_t validationMessageCount();

/// Throws canopy::Error naming `what` when result is not VK_SUCCESS; a lost device says so.
void vkCheck(VkResult result, const char* what);

/// Command buffers for uploads and headless frames: begun from the context's idle ones (allocated
/// only when none is idle), and idle again once submitAndWait has waited for them.
VkCommandBuffer beginCommands(const VulkanContext& context);
void submitAndWait(const VulkanContext& context, VkCommandBuffer cmd);
/// Ends `cmd` (begun by beginCommands) unsubmitted and makes it idle again: recording failed part way.
void discardCommands(const VulkanContext& context, VkCommandBuffer cmd);
/// A submission the host has not waited for yet (a frame in flight).
struct InFlight {
    VkCommandBuffer cmd = VK_NULL_HANDLE;
    VkFence fence = VK_NULL_HANDLE;
    explicit operator bool() const { return fence != VK_NULL_HANDLE; }
};
/// Submits `cmd` (begun by beginCommands) with a fence of its own and returns at once: the host
/// records the next frame while the GPU runs this one.
InFlight submitNoWait(const VulkanContext& context, VkCommandBuffer cmd);
/// Waits for the submission (one host wait), then its command buffer and fence are idle again;
/// checks validation and the buffer guards as submitAndWait does. Empty: nothing to wait for.
void waitFor(const VulkanContext& context, InFlight& submission);
/// Submissions that the host waited for (submitAndWait, waitFor) in this process so far, and
/// every submission: tests count the submissions and waits of one frame with them.
uint64_t hostWaitCount();
uint64_t submissionCount();

} // namespace canopy
