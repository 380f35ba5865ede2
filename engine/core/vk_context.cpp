#include "vk_context.h"
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <mutex>
#include <type_traits>
#include "buffer_guard.h"
#include "error.h"

namespace canopy {
namespace {

std::atomic<uint32_t> gValidationMessages{0};
std::mutex gValidationMutex;
std::string gFirstValidationMessage; // since the last checkValidation

VKAPI_ATTR VkBool32 VKAPI_CALL onDebugMessage(VkDebugUtilsMessageSeverityFlagBitsEXT severity,
                                              VkDebugUtilsMessageTypeFlagsEXT,
                                              const VkDebugUtilsMessengerCallbackDataEXT* data, void*) {
    if (severity < VK_DEBUG_UTILS_MESSAGE_SEVERITY_WARNING_BIT_EXT) return VK_FALSE;
    const char* text = data && data->pMessage ? data->pMessage : "(no text)";
    std::fprintf(stderr, "vulkan validation: %s\n", text);
    gValidationMessages++;
    std::lock_guard<std::mutex> lock(gValidationMutex);
    if (gFirstValidationMessage.empty()) gFirstValidationMessage = text;
    return VK_FALSE;
}

bool hasLayer(const char* name) {
    uint32_t n = 0;
    vkEnumerateInstanceLayerProperties(&n, nullptr);
    std::vector<VkLayerProperties> layers(n);
    vkEnumerateInstanceLayerProperties(&n, layers.data());
    for (auto& l : layers)
        if (!std::strcmp(l.layerName, name)) return true;
    return false;
}

bool hasInstanceExtension(const char* name) {
    uint32_t n = 0;
    vkEnumerateInstanceExtensionProperties(nullptr, &n, nullptr);
    std::vector<VkExtensionProperties> exts(n);
    vkEnumerateInstanceExtensionProperties(nullptr, &n, exts.data());
    for (auto& e : exts)
        if (!std::strcmp(e.extensionName, name)) return true;
    return false;
}

bool hasDeviceExtension(VkPhysicalDevice pd, const char* name) {
    uint32_t n = 0;
    vkEnumerateDeviceExtensionProperties(pd, nullptr, &n, nullptr);
    std::vector<VkExtensionProperties> exts(n);
    vkEnumerateDeviceExtensionProperties(pd, nullptr, &n, exts.data());
    for (auto& e : exts)
        if (!std::strcmp(e.extensionName, name)) return true;
    return false;
}

VkInstance makeInstance(const ContextOptions& options, bool validation, bool sync, bool& debugUtils) {
    VkApplicationInfo app{VK_STRUCTURE_TYPE_APPLICATION_INFO};
    app.pApplicationName = "canopy";
    app.pEngineName = "canopy";
    app.apiVersion = VK_API_VERSION_1_2;

    std::vector<const char*> layers, exts;
    for (auto& e : options.instanceExtensions) exts.push_back(e.c_str());
    if (validation) {
        if (!hasLayer("VK_LAYER_KHRONOS_validation"))
            throw Error("validation requested but VK_LAYER_KHRONOS_validation is not installed "
                        "(apt-get install vulkan-validationlayers)");
        layers.push_back("VK_LAYER_KHRONOS_validation");
    }
    debugUtils = hasInstanceExtension(VK_EXT_DEBUG_UTILS_EXTENSION_NAME) || validation;
    if (debugUtils) exts.push_back(VK_EXT_DEBUG_UTILS_EXTENSION_NAME);

    VkValidationFeatureEnableEXT syncFeature = VK_VALIDATION_FEATURE_ENABLE_SYNCHRONIZATION_VALIDATION_EXT;
    VkValidationFeaturesEXT features{VK_STRUCTURE_TYPE_VALIDATION_FEATURES_EXT};
    features.enabledValidationFeatureCount = 1;
    features.pEnabledValidationFeatures = &syncFeature;

    VkInstanceCreateInfo info{VK_STRUCTURE_TYPE_INSTANCE_CREATE_INFO};
    info.pApplicationInfo = &app;
    info.enabledLayerCount = uint32_t(layers.size());
    info.ppEnabledLayerNames = layers.data();
    info.enabledExtensionCount = uint32_t(exts.size());
    info.ppEnabledExtensionNames = exts.data();
    if (validation && sync) info.pNext = &features;
    VkInstance instance = VK_NULL_HANDLE;
    VkResult r = vkCreateInstance(&info, nullptr, &instance);
    if (r == VK_ERROR_INCOMPATIBLE_DRIVER)
        throw Error("no Vulkan driver found (apt-get install mesa-vulkan-drivers for lavapipe)");
    vkCheck(r, "vkCreateInstance");
    return instance;
}

std::string deviceSelectionHelp(const std::vector<VkPhysicalDevice>& devices) {
    std::string s;
    for (size_t i = 0; i < devices.size(); ++i) {
        VkPhysicalDeviceProperties p;
        vkGetPhysicalDeviceProperties(devices[i], &p);
        s += (i ? ", " : "") + std::to_string(i) + ": " + p.deviceName;
    }
    return s;
}

uint32_t pickDevice(const std::vector<VkPhysicalDevice>& devices, const std::string& want) {
    auto type = [&](size_t i) {
        VkPhysicalDeviceProperties p;
        vkGetPhysicalDeviceProperties(devices[i], &p);
        return p.deviceType;
    };
    if (devices.empty()) throw Error("no Vulkan device found (apt-get install mesa-vulkan-drivers for lavapipe)");
    if (want == "auto" || want == "gpu") {
        for (auto t : {VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU, VK_PHYSICAL_DEVICE_TYPE_INTEGRATED_GPU,
                       VK_PHYSICAL_DEVICE_TYPE_VIRTUAL_GPU})
            for (size_t i = 0; i < devices.size(); ++i)
                if (type(i) == t) return uint32_t(i);
        if (want == "gpu")
            throw Error("option --device gpu: no GPU among the Vulkan devices (" + deviceSelectionHelp(devices) + ")");
        for (size_t i = 0; i < devices.size(); ++i)
            if (type(i) == VK_PHYSICAL_DEVICE_TYPE_CPU) return uint32_t(i);
        return 0;
    }
    if (want == "lavapipe" || want == "cpu") {
        for (size_t i = 0; i < devices.size(); ++i)
            if (type(i) == VK_PHYSICAL_DEVICE_TYPE_CPU) return uint32_t(i);
        throw Error("option --device lavapipe: no CPU Vulkan device (apt-get install mesa-vulkan-drivers); have " +
                    deviceSelectionHelp(devices));
    }
    char* end = nullptr;
    long index = std::strtol(want.c_str(), &end, 10);
    if (want.empty() || *end != '\0')
        throw Error("option --device: '" + want + "' is not auto, gpu, lavapipe or a device index");
    if (index < 0 || size_t(index) >= devices.size())
        throw Error("option --device: index " + want + " out of range (" + deviceSelectionHelp(devices) + ")");
    return uint32_t(index);
}

} // namespace

void vkCheck(VkResult result, const char* what) {
    if (result == VK_SUCCESS) return;
    if (result == VK_ERROR_DEVICE_LOST)
        throw Error(std::string(what) + ": the Vulkan device was lost (driver reset or GPU fault)");
    if (result == VK_ERROR_OUT_OF_DEVICE_MEMORY || result == VK_ERROR_OUT_OF_HOST_MEMORY)
        throw Error(std::string(what) + ": out of memory (VkResult " + std::to_string(int(result)) + ")");
    throw Error(std::string(what) + " failed (VkResult " + std::to_string(int(result)) + ")");
}

uint32_t validationMessageCount() { return gValidationMessages.load(); }

void checkValidation(const VulkanContext&) {
    std::lock_guard<std::mutex> lock(gValidationMutex);
    if (gFirstValidationMessage.empty()) return;
    std::string first = gFirstValidationMessage;
    gFirstValidationMessage.clear();
    if (auto nl = first.find('\n'); nl != std::string::npos) first = first.substr(0, nl);
    throw Error("Vulkan validation message: " + first);
}

static void initContext(VulkanContext& ctx, const ContextOptions& options);

VulkanContext createContext(const ContextOptions& options) {
    VulkanContext ctx;
    try {
        initContext(ctx, options);
    } catch (...) {
        destroyContext(ctx); // whatever was made before the failure
        throw;
    }
    return ctx;
}

static void initContext(VulkanContext& ctx, const ContextOptions& options) {
    const char* env = std::getenv("CANOPY_VALIDATION");
    bool envOn = env && *env && std::strcmp(env, "0") != 0;
    // CANOPY_SYNC_VALIDATION=1 adds synchronization validation wherever validation is on (ctest's
    // per-test CANOPY_VALIDATION=1 would otherwise hide an outer CANOPY_VALIDATION=sync).
    const char* syncEnv = std::getenv("CANOPY_SYNC_VALIDATION");
    bool sync = options.synchronizationValidation || (env && !std::strcmp(env, "sync")) ||
                (syncEnv && !std::strcmp(syncEnv, "1"));
    ctx.validation = options.validation || envOn;
    ctx.instance = makeInstance(options, ctx.validation, sync, ctx.debugUtils);

    if (ctx.debugUtils) {
        auto createMessenger = (PFN_vkCreateDebugUtilsMessengerEXT)vkGetInstanceProcAddr(
            ctx.instance, "vkCreateDebugUtilsMessengerEXT");
        ctx.cmdBeginLabel = (PFN_vkCmdBeginDebugUtilsLabelEXT)vkGetInstanceProcAddr(ctx.instance, "vkCmdBeginDebugUtilsLabelEXT");
        ctx.cmdEndLabel = (PFN_vkCmdEndDebugUtilsLabelEXT)vkGetInstanceProcAddr(ctx.instance, "vkCmdEndDebugUtilsLabelEXT");
        ctx.setObjectName = (PFN_vkSetDebugUtilsObjectNameEXT)vkGetInstanceProcAddr(ctx.instance, "vkSetDebugUtilsObjectNameEXT");
        if (ctx.validation && createMessenger) {
            VkDebugUtilsMessengerCreateInfoEXT info{VK_STRUCTURE_TYPE_DEBUG_UTILS_MESSENGER_CREATE_INFO_EXT};
            info.messageSeverity = VK_DEBUG_UTILS_MESSAGE_SEVERITY_WARNING_BIT_EXT | VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT;
            info.messageType = VK_DEBUG_UTILS_MESSAGE_TYPE_GENERAL_BIT_EXT | VK_DEBUG_UTILS_MESSAGE_TYPE_VALIDATION_BIT_EXT |
                               VK_DEBUG_UTILS_MESSAGE_TYPE_PERFORMANCE_BIT_EXT;
            info.pfnUserCallback = onDebugMessage;
            vkCheck(createMessenger(ctx.instance, &info, nullptr, &ctx.messenger), "vkCreateDebugUtilsMessengerEXT");
        }
    }

    uint32_t n = 0;
    vkEnumeratePhysicalDevices(ctx.instance, &n, nullptr);
    std::vector<VkPhysicalDevice> devices(n);
    vkEnumeratePhysicalDevices(ctx.instance, &n, devices.data());
    ctx.deviceIndex = pickDevice(devices, options.device);
    ctx.physical = devices[ctx.deviceIndex];

    // Properties and limits.
    VkPhysicalDeviceSubgroupProperties subgroup{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_SUBGROUP_PROPERTIES};
    VkPhysicalDeviceDriverProperties driver{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_DRIVER_PROPERTIES};
    driver.pNext = &subgroup;
    VkPhysicalDeviceProperties2 props{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_PROPERTIES_2};
    props.pNext = &driver;
    vkGetPhysicalDeviceProperties2(ctx.physical, &props);
    const VkPhysicalDeviceLimits& lim = props.properties.limits;
    if (props.properties.apiVersion < VK_API_VERSION_1_2)
        throw Error(std::string("device '") + props.properties.deviceName + "' supports only Vulkan " +
                    std::to_string(VK_API_VERSION_MAJOR(props.properties.apiVersion)) + "." +
                    std::to_string(VK_API_VERSION_MINOR(props.properties.apiVersion)) + "; Canopy needs 1.2");
    ctx.deviceName = props.properties.deviceName;
    ctx.driverName = driver.driverName;
    ctx.driverInfo = driver.driverInfo;
    ctx.isCpu = props.properties.deviceType == VK_PHYSICAL_DEVICE_TYPE_CPU;
    // On a GPU, host-visible VRAM is small (without resizable BAR) and reads from it are uncached
    // and slow: buffers stay device-local and copies go through staging buffers.
    ctx.mapDeviceBuffers = ctx.isCpu && !options.stagingOnly;
    ctx.limits.shaderLoopLimit = driver.driverID == VK_DRIVER_ID_MESA_LLVMPIPE ? 65535u : 0u;
    ctx.limits.subgroupSize = subgroup.subgroupSize;
    ctx.limits.maxSharedMemory = lim.maxComputeSharedMemorySize;
    ctx.limits.maxWorkgroupSize = lim.maxComputeWorkGroupInvocations;
    ctx.limits.maxLaunchWidth = uint64_t(lim.maxComputeWorkGroupCount[0]) * lim.maxComputeWorkGroupSize[0];
    ctx.limits.maxPushConstants = lim.maxPushConstantsSize;
    ctx.limits.maxStorageBufferRange = lim.maxStorageBufferRange;
    ctx.limits.timestampPeriodNs = lim.timestampPeriod;
    VkPhysicalDeviceMaintenance3Properties m3{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_MAINTENANCE_3_PROPERTIES};
    VkPhysicalDeviceProperties2 props2{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_PROPERTIES_2};
    props2.pNext = &m3;
    vkGetPhysicalDeviceProperties2(ctx.physical, &props2);
    ctx.limits.maxAllocation = m3.maxMemoryAllocationSize;
    vkGetPhysicalDeviceMemoryProperties(ctx.physical, &ctx.memory);
    for (uint32_t i = 0; i < ctx.memory.memoryHeapCount; ++i)
        if (ctx.memory.memoryHeaps[i].flags & VK_MEMORY_HEAP_DEVICE_LOCAL_BIT)
            ctx.limits.deviceLocalHeap = std::max<uint64_t>(ctx.limits.deviceLocalHeap, ctx.memory.memoryHeaps[i].size);

    // A queue family with compute and timestamps.
    uint32_t qn = 0;
    vkGetPhysicalDeviceQueueFamilyProperties(ctx.physical, &qn, nullptr);
    std::vector<VkQueueFamilyProperties> families(qn);
    vkGetPhysicalDeviceQueueFamilyProperties(ctx.physical, &qn, families.data());
    auto usable = [&](uint32_t i) {
        return !options.queueFamilyFilter || options.queueFamilyFilter(ctx.instance, ctx.physical, i);
    };
    bool found = false;
    for (uint32_t i = 0; i < qn && !found; ++i)
        if ((families[i].queueFlags & VK_QUEUE_COMPUTE_BIT) && (families[i].queueFlags & VK_QUEUE_GRAPHICS_BIT) && usable(i)) {
            ctx.queueFamily = i;
            found = true;
        }
    for (uint32_t i = 0; i < qn && !found; ++i)
        if ((families[i].queueFlags & VK_QUEUE_COMPUTE_BIT) && usable(i)) {
            ctx.queueFamily = i;
            found = true;
        }
    if (!found)
        throw Error("device '" + ctx.deviceName + "' has no compute queue" +
                    (options.queueFamilyFilter ? " that can present to the window" : ""));
    ctx.limits.timestampValidBits = families[ctx.queueFamily].timestampValidBits;

    // Features: device addresses and the scalar layout carry every buffer; fp64 is the fallback
    // of the watertight triangle test.
    VkPhysicalDeviceVulkan12Features have12{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_2_FEATURES};
    VkPhysicalDeviceFeatures2 have{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2};
    have.pNext = &have12;
    vkGetPhysicalDeviceFeatures2(ctx.physical, &have);
    auto need = [&](VkBool32 ok, const char* name) {
        if (!ok) throw Error("device '" + ctx.deviceName + "' lacks the feature " + name + " that Canopy needs");
    };
    need(have12.bufferDeviceAddress, "bufferDeviceAddress");
    need(have12.scalarBlockLayout, "scalarBlockLayout");
    need(have.features.shaderInt64, "shaderInt64");
    need(have.features.shaderFloat64, "shaderFloat64");

    VkPhysicalDeviceVulkan12Features on12{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_2_FEATURES};
    on12.bufferDeviceAddress = VK_TRUE;
    on12.scalarBlockLayout = VK_TRUE;
    on12.shaderInt8 = have12.shaderInt8;
    on12.storageBuffer8BitAccess = have12.storageBuffer8BitAccess;
    VkPhysicalDeviceFeatures2 on{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2};
    on.pNext = &on12;
    on.features.shaderInt64 = VK_TRUE;
    on.features.shaderFloat64 = VK_TRUE;

    // The driver's ray tracing, only where asked and present (the extensions and both features).
    VkPhysicalDeviceAccelerationStructureFeaturesKHR onAs{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_ACCELERATION_STRUCTURE_FEATURES_KHR};
    VkPhysicalDeviceRayTracingPipelineFeaturesKHR onRt{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_RAY_TRACING_PIPELINE_FEATURES_KHR};
    std::vector<const char*> devExts;
    if (options.rayTracing && hasDeviceExtension(ctx.physical, VK_KHR_ACCELERATION_STRUCTURE_EXTENSION_NAME) &&
        hasDeviceExtension(ctx.physical, VK_KHR_RAY_TRACING_PIPELINE_EXTENSION_NAME) &&
        hasDeviceExtension(ctx.physical, VK_KHR_DEFERRED_HOST_OPERATIONS_EXTENSION_NAME)) {
        VkPhysicalDeviceAccelerationStructureFeaturesKHR hasAs{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_ACCELERATION_STRUCTURE_FEATURES_KHR};
        VkPhysicalDeviceRayTracingPipelineFeaturesKHR hasRt{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_RAY_TRACING_PIPELINE_FEATURES_KHR};
        hasRt.pNext = &hasAs;
        VkPhysicalDeviceFeatures2 f{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2};
        f.pNext = &hasRt;
        vkGetPhysicalDeviceFeatures2(ctx.physical, &f);
        // Indirect launches: the ray stack's iterations trace as many rays as the GPU counted.
        if (hasAs.accelerationStructure && hasRt.rayTracingPipeline && hasRt.rayTracingPipelineTraceRaysIndirect) {
            ctx.rayTracing = true;
            onAs.accelerationStructure = VK_TRUE;
            onRt.rayTracingPipeline = VK_TRUE;
            onRt.rayTracingPipelineTraceRaysIndirect = VK_TRUE;
            onRt.pNext = &onAs;
            on12.pNext = &onRt;
            for (const char* e : {VK_KHR_ACCELERATION_STRUCTURE_EXTENSION_NAME, VK_KHR_RAY_TRACING_PIPELINE_EXTENSION_NAME,
                                  VK_KHR_DEFERRED_HOST_OPERATIONS_EXTENSION_NAME})
                devExts.push_back(e);
            VkPhysicalDeviceAccelerationStructurePropertiesKHR asProps{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_ACCELERATION_STRUCTURE_PROPERTIES_KHR};
            VkPhysicalDeviceRayTracingPipelinePropertiesKHR rtProps{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_RAY_TRACING_PIPELINE_PROPERTIES_KHR};
            rtProps.pNext = &asProps;
            VkPhysicalDeviceProperties2 p{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_PROPERTIES_2};
            p.pNext = &rtProps;
            vkGetPhysicalDeviceProperties2(ctx.physical, &p);
            ctx.rt.handleSize = rtProps.shaderGroupHandleSize;
            ctx.rt.handleAlignment = rtProps.shaderGroupHandleAlignment;
            ctx.rt.baseAlignment = rtProps.shaderGroupBaseAlignment;
            ctx.rt.maxDispatchInvocations = rtProps.maxRayDispatchInvocationCount;
            ctx.rt.scratchAlignment = asProps.minAccelerationStructureScratchOffsetAlignment;
        }
    }
    for (auto& e : options.deviceExtensions) {
        if (!hasDeviceExtension(ctx.physical, e.c_str()))
            throw Error("device '" + ctx.deviceName + "' lacks the extension " + e);
        devExts.push_back(e.c_str());
    }

    float priority = 1.0f;
    VkDeviceQueueCreateInfo queueInfo{VK_STRUCTURE_TYPE_DEVICE_QUEUE_CREATE_INFO};
    queueInfo.queueFamilyIndex = ctx.queueFamily;
    queueInfo.queueCount = 1;
    queueInfo.pQueuePriorities = &priority;
    VkDeviceCreateInfo info{VK_STRUCTURE_TYPE_DEVICE_CREATE_INFO};
    info.pNext = &on;
    info.queueCreateInfoCount = 1;
    info.pQueueCreateInfos = &queueInfo;
    info.enabledExtensionCount = uint32_t(devExts.size());
    info.ppEnabledExtensionNames = devExts.data();
    vkCheck(vkCreateDevice(ctx.physical, &info, nullptr, &ctx.device), "vkCreateDevice");
    vkGetDeviceQueue(ctx.device, ctx.queueFamily, 0, &ctx.queue);
    if (ctx.rayTracing) {
        auto load = [&](auto& fn, const char* name) {
            fn = reinterpret_cast<std::remove_reference_t<decltype(fn)>>(vkGetDeviceProcAddr(ctx.device, name));
            if (!fn) throw Error("device '" + ctx.deviceName + "' lists ray tracing but lacks " + name);
        };
        load(ctx.rt.createAccelerationStructure, "vkCreateAccelerationStructureKHR");
        load(ctx.rt.destroyAccelerationStructure, "vkDestroyAccelerationStructureKHR");
        load(ctx.rt.getBuildSizes, "vkGetAccelerationStructureBuildSizesKHR");
        load(ctx.rt.getAddress, "vkGetAccelerationStructureDeviceAddressKHR");
        load(ctx.rt.cmdBuild, "vkCmdBuildAccelerationStructuresKHR");
        load(ctx.rt.createPipelines, "vkCreateRayTracingPipelinesKHR");
        load(ctx.rt.getGroupHandles, "vkGetRayTracingShaderGroupHandlesKHR");
        load(ctx.rt.cmdTraceRays, "vkCmdTraceRaysKHR");
        load(ctx.rt.cmdTraceRaysIndirect, "vkCmdTraceRaysIndirectKHR");
    }

    VkCommandPoolCreateInfo poolInfo{VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO};
    poolInfo.flags = VK_COMMAND_POOL_CREATE_RESET_COMMAND_BUFFER_BIT;
    poolInfo.queueFamilyIndex = ctx.queueFamily;
    vkCheck(vkCreateCommandPool(ctx.device, &poolInfo, nullptr, &ctx.commandPool), "vkCreateCommandPool");
    ctx.submits = std::make_shared<SubmitResources>();
    VkFenceCreateInfo fenceInfo{VK_STRUCTURE_TYPE_FENCE_CREATE_INFO};
    vkCheck(vkCreateFence(ctx.device, &fenceInfo, nullptr, &ctx.submits->fence), "vkCreateFence");
    checkValidation(ctx);
}

std::string rayTracingUnsupported(const VulkanContext& ctx) {
    if (ctx.rayTracing) return "";
    return "--traversal driver: not supported on this device ('" + ctx.deviceName + "', " + ctx.driverName + " " +
           ctx.driverInfo + ": no VK_KHR_acceleration_structure and VK_KHR_ray_tracing_pipeline with indirect launches)";
}

void destroyContext(VulkanContext& ctx) {
    if (ctx.device) {
        vkDeviceWaitIdle(ctx.device);
        releaseBufferGuards(ctx);
        if (ctx.submits && ctx.submits->fence) vkDestroyFence(ctx.device, ctx.submits->fence, nullptr);
        if (ctx.submits)
            for (VkFence f : ctx.submits->allFences) vkDestroyFence(ctx.device, f, nullptr);
        if (ctx.commandPool) vkDestroyCommandPool(ctx.device, ctx.commandPool, nullptr); // frees its command buffers
        vkDestroyDevice(ctx.device, nullptr);
    }
    if (ctx.messenger) {
        auto destroyMessenger = (PFN_vkDestroyDebugUtilsMessengerEXT)vkGetInstanceProcAddr(
            ctx.instance, "vkDestroyDebugUtilsMessengerEXT");
        if (destroyMessenger) destroyMessenger(ctx.instance, ctx.messenger, nullptr);
    }
    if (ctx.instance) vkDestroyInstance(ctx.instance, nullptr);
    ctx = VulkanContext{};
}

VkCommandBuffer beginCommands(const VulkanContext& ctx) {
    VkCommandBuffer cmd = VK_NULL_HANDLE;
    if (!ctx.submits->idle.empty()) {
        cmd = ctx.submits->idle.back(); // the pool resets it at vkBeginCommandBuffer
        ctx.submits->idle.pop_back();
    } else {
        VkCommandBufferAllocateInfo alloc{VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO};
        alloc.commandPool = ctx.commandPool;
        alloc.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
        alloc.commandBufferCount = 1;
        vkCheck(vkAllocateCommandBuffers(ctx.device, &alloc, &cmd), "vkAllocateCommandBuffers");
    }
    VkCommandBufferBeginInfo begin{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
    begin.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
    vkCheck(vkBeginCommandBuffer(cmd, &begin), "vkBeginCommandBuffer");
    return cmd;
}

void discardCommands(const VulkanContext& ctx, VkCommandBuffer cmd) {
    vkEndCommandBuffer(cmd); // its result does not matter: the next vkBeginCommandBuffer resets it
    ctx.submits->idle.push_back(cmd);
}

static std::atomic<uint64_t> hostWaits{0}, submissions{0};

uint64_t hostWaitCount() { return hostWaits.load(); }
uint64_t submissionCount() { return submissions.load(); }

/// Ends `cmd` after a barrier that makes everything it wrote visible to host reads after its
/// fence (read-back copies, mapped buffers on lavapipe, the live counts): a fence alone orders, it
/// does not make device writes visible to the host. Then submits it with `fence`.
static VkResult endAndSubmit(const VulkanContext& ctx, VkCommandBuffer cmd, VkFence fence) {
    ++submissions;
    VkMemoryBarrier toHost{VK_STRUCTURE_TYPE_MEMORY_BARRIER};
    toHost.srcAccessMask = VK_ACCESS_MEMORY_WRITE_BIT;
    toHost.dstAccessMask = VK_ACCESS_HOST_READ_BIT;
    vkCmdPipelineBarrier(cmd, VK_PIPELINE_STAGE_ALL_COMMANDS_BIT, VK_PIPELINE_STAGE_HOST_BIT, 0, 1, &toHost, 0, nullptr, 0,
                         nullptr);
    vkCheck(vkEndCommandBuffer(cmd), "vkEndCommandBuffer");
    VkSubmitInfo submit{VK_STRUCTURE_TYPE_SUBMIT_INFO};
    submit.commandBufferCount = 1;
    submit.pCommandBuffers = &cmd;
    return vkQueueSubmit(ctx.queue, 1, &submit, fence);
}

/// Polls briefly before blocking: a driver's blocking wait may sleep for a scheduler tick, which
/// costs more than a short submission itself (the treelet rounds submit many short ones).
static VkResult waitForFence(const VulkanContext& ctx, VkFence fence) {
    ++hostWaits;
    auto start = std::chrono::steady_clock::now();
    VkResult r;
    do r = vkGetFenceStatus(ctx.device, fence);
    while (r == VK_NOT_READY && std::chrono::steady_clock::now() - start < std::chrono::milliseconds(2));
    if (r == VK_NOT_READY) r = vkWaitForFences(ctx.device, 1, &fence, VK_TRUE, UINT64_MAX);
    return r;
}

InFlight submitNoWait(const VulkanContext& ctx, VkCommandBuffer cmd) {
    InFlight s{cmd, VK_NULL_HANDLE};
    if (!ctx.submits->idleFences.empty()) {
        s.fence = ctx.submits->idleFences.back();
        ctx.submits->idleFences.pop_back();
    } else {
        VkFenceCreateInfo info{VK_STRUCTURE_TYPE_FENCE_CREATE_INFO};
        VkResult made = vkCreateFence(ctx.device, &info, nullptr, &s.fence);
        if (made != VK_SUCCESS) ctx.submits->idle.push_back(cmd);
        vkCheck(made, "vkCreateFence");
        ctx.submits->allFences.push_back(s.fence);
    }
    VkResult r = endAndSubmit(ctx, cmd, s.fence);
    if (r != VK_SUCCESS) {
        ctx.submits->idle.push_back(cmd);
        ctx.submits->idleFences.push_back(s.fence);
        vkCheck(r, "vkQueueSubmit");
    }
    return s;
}

void waitFor(const VulkanContext& ctx, InFlight& s) {
    if (!s) return;
    VkResult r = waitForFence(ctx, s.fence);
    if (r == VK_SUCCESS && ctx.validation) r = vkQueueWaitIdle(ctx.queue); // as submitAndWait, below
    if (r == VK_SUCCESS) r = vkResetFences(ctx.device, 1, &s.fence);
    ctx.submits->idle.push_back(s.cmd);
    ctx.submits->idleFences.push_back(s.fence);
    s = InFlight{};
    vkCheck(r, "vkWaitForFences");
    checkValidation(ctx);
    checkBufferGuards(ctx, "a submission");
}

void submitAndWait(const VulkanContext& ctx, VkCommandBuffer cmd) {
    VkFence fence = ctx.submits->fence;
    VkResult r = endAndSubmit(ctx, cmd, fence);
    if (r == VK_SUCCESS) r = waitForFence(ctx, fence);
    // With the validation layer (1.3.239), a submission is retired on the layer's own thread. A
    // command buffer freed before that thread is done is destroyed there later, and the layer then
    // erases the debug labels kept under its handle: by then, those of the next command buffer,
    // which the driver gives the same handle, while this thread records into them (a heap
    // use-after-free, found with valgrind: the treelet rounds' many short submissions). Command
    // buffers are therefore never freed while the context lives (they go back to the idle list),
    // and waiting for the queue lets the layer retire a submission before its command buffer is
    // begun again; without the layer this costs nothing.
    if (r == VK_SUCCESS && ctx.validation) r = vkQueueWaitIdle(ctx.queue);
    if (r == VK_SUCCESS) r = vkResetFences(ctx.device, 1, &fence);
    ctx.submits->idle.push_back(cmd); // after a failure too: the next begin resets it
    vkCheck(r, "vkQueueSubmit");
    checkValidation(ctx);
    checkBufferGuards(ctx, "a submission");
}

} // namespace canopy
