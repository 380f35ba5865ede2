#include "driver_tracer.h"
#include <algorithm>
#include <cstdlib>
#include <cstring>
#include "core/compute_program.h"
#include "core/error.h"
#include "core/parse_unsigned.h"
#include "core/scope_exit.h"
#include "shaders/shared/driver_args.h"

namespace canopy {
namespace {

VkDeviceSize alignUp(VkDeviceSize v, VkDeviceSize a) { return a ? (v + a - 1) / a * a : v; }

/// The triangles as the driver reads them: Triangle is three (vec3 + one word) of 16 bytes, so
/// the vertices are a flat array of stride 16 and triangle i is vertices 3i, 3i+1, 3i+2.
VkAccelerationStructureGeometryKHR triangleGeometry(const GpuScene& scene, bool flagged) {
    static_assert(sizeof(gpu::Triangle) == 48, "three vertices of 16 bytes");
    VkAccelerationStructureGeometryKHR g{VK_STRUCTURE_TYPE_ACCELERATION_STRUCTURE_GEOMETRY_KHR};
    g.geometryType = VK_GEOMETRY_TYPE_TRIANGLES_KHR;
    // Opaque unless some triangle needs the alpha test or culling (the any-hit stage).
    g.flags = flagged ? VK_GEOMETRY_NO_DUPLICATE_ANY_HIT_INVOCATION_BIT_KHR : VK_GEOMETRY_OPAQUE_BIT_KHR;
    auto& t = g.geometry.triangles;
    t.sType = VK_STRUCTURE_TYPE_ACCELERATION_STRUCTURE_GEOMETRY_TRIANGLES_DATA_KHR;
    t.vertexFormat = VK_FORMAT_R32G32B32_SFLOAT;
    t.vertexData.deviceAddress = scene.triangles.address;
    t.vertexStride = 16;
    t.maxVertex = scene.triangleCount ? 3 * scene.triangleCount - 1 : 0;
    t.indexType = VK_INDEX_TYPE_NONE_KHR;
    return g;
}

VkAccelerationStructureGeometryKHR instanceGeometry(const DriverTracer& d) {
    VkAccelerationStructureGeometryKHR g{VK_STRUCTURE_TYPE_ACCELERATION_STRUCTURE_GEOMETRY_KHR};
    g.geometryType = VK_GEOMETRY_TYPE_INSTANCES_KHR;
    g.geometry.instances.sType = VK_STRUCTURE_TYPE_ACCELERATION_STRUCTURE_GEOMETRY_INSTANCES_DATA_KHR;
    g.geometry.instances.data.deviceAddress = d.instance.address;
    return g;
}

VkAccelerationStructureBuildGeometryInfoKHR buildInfo(VkAccelerationStructureTypeKHR type, bool fastBuild,
                                                      const VkAccelerationStructureGeometryKHR* geometry) {
    VkAccelerationStructureBuildGeometryInfoKHR b{VK_STRUCTURE_TYPE_ACCELERATION_STRUCTURE_BUILD_GEOMETRY_INFO_KHR};
    b.type = type;
    b.flags = fastBuild ? VK_BUILD_ACCELERATION_STRUCTURE_PREFER_FAST_BUILD_BIT_KHR
                        : VK_BUILD_ACCELERATION_STRUCTURE_PREFER_FAST_TRACE_BIT_KHR;
    b.mode = VK_BUILD_ACCELERATION_STRUCTURE_MODE_BUILD_KHR;
    b.geometryCount = 1;
    b.pGeometries = geometry;
    return b;
}

VkAccelerationStructureKHR createStructure(const VulkanContext& ctx, VkAccelerationStructureTypeKHR type,
                                           const GpuBuffer& storage, VkDeviceSize size) {
    VkAccelerationStructureCreateInfoKHR info{VK_STRUCTURE_TYPE_ACCELERATION_STRUCTURE_CREATE_INFO_KHR};
    info.buffer = storage.buffer;
    info.size = size;
    info.type = type;
    VkAccelerationStructureKHR as = VK_NULL_HANDLE;
    vkCheck(ctx.rt.createAccelerationStructure(ctx.device, &info, nullptr, &as), "vkCreateAccelerationStructureKHR");
    return as;
}

void memoryBarrier(VkCommandBuffer cmd, VkPipelineStageFlags src, VkAccessFlags srcAccess, VkPipelineStageFlags dst,
                   VkAccessFlags dstAccess) {
    VkMemoryBarrier b{VK_STRUCTURE_TYPE_MEMORY_BARRIER};
    b.srcAccessMask = srcAccess;
    b.dstAccessMask = dstAccess;
    vkCmdPipelineBarrier(cmd, src, dst, 0, 1, &b, 0, nullptr, 0, nullptr);
}

constexpr VkPipelineStageFlags kBuildStage = VK_PIPELINE_STAGE_ACCELERATION_STRUCTURE_BUILD_BIT_KHR;
constexpr VkPipelineStageFlags kTraceStage = VK_PIPELINE_STAGE_RAY_TRACING_SHADER_BIT_KHR;
constexpr VkPipelineStageFlags kComputeStages = VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT | VK_PIPELINE_STAGE_TRANSFER_BIT;
constexpr VkAccessFlags kAsAccess = VK_ACCESS_ACCELERATION_STRUCTURE_READ_BIT_KHR | VK_ACCESS_ACCELERATION_STRUCTURE_WRITE_BIT_KHR;

void createPipeline(const VulkanContext& ctx, DriverTracer& d) {
    VkDescriptorSetLayoutBinding binding{0, VK_DESCRIPTOR_TYPE_ACCELERATION_STRUCTURE_KHR, 1,
                                         VK_SHADER_STAGE_RAYGEN_BIT_KHR, nullptr};
    VkDescriptorSetLayoutCreateInfo setInfo{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO};
    setInfo.bindingCount = 1;
    setInfo.pBindings = &binding;
    vkCheck(vkCreateDescriptorSetLayout(ctx.device, &setInfo, nullptr, &d.setLayout), "vkCreateDescriptorSetLayout");
    VkPushConstantRange range{VK_SHADER_STAGE_RAYGEN_BIT_KHR | VK_SHADER_STAGE_ANY_HIT_BIT_KHR, 0,
                              sizeof(gpu::DriverTraceArgs)};
    VkPipelineLayoutCreateInfo layoutInfo{VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO};
    layoutInfo.setLayoutCount = 1;
    layoutInfo.pSetLayouts = &d.setLayout;
    layoutInfo.pushConstantRangeCount = 1;
    layoutInfo.pPushConstantRanges = &range;
    vkCheck(vkCreatePipelineLayout(ctx.device, &layoutInfo, nullptr, &d.layout), "vkCreatePipelineLayout");

    // Stages: ray generation, miss, closest hit, and the any-hit filter only where a triangle has flags.
    const char* names[] = {"driver_trace", "driver_miss", "driver_hit", "driver_flags"};
    const VkShaderStageFlagBits kinds[] = {VK_SHADER_STAGE_RAYGEN_BIT_KHR, VK_SHADER_STAGE_MISS_BIT_KHR,
                                           VK_SHADER_STAGE_CLOSEST_HIT_BIT_KHR, VK_SHADER_STAGE_ANY_HIT_BIT_KHR};
    const uint32_t stageCount = d.flagged ? 4u : 3u;
    VkShaderModule modules[4] = {};
    VkPipelineShaderStageCreateInfo stages[4] = {};
    ScopeExit release([&] { // the modules are needed only while the pipeline is made
        for (VkShaderModule m : modules)
            if (m) vkDestroyShaderModule(ctx.device, m, nullptr);
    });
    for (uint32_t i = 0; i < stageCount; ++i) {
        modules[i] = createShaderModule(ctx, names[i]);
        stages[i] = {VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO, nullptr, 0, kinds[i], modules[i], "main", nullptr};
    }
    VkRayTracingShaderGroupCreateInfoKHR groups[3] = {};
    for (auto& g : groups) {
        g.sType = VK_STRUCTURE_TYPE_RAY_TRACING_SHADER_GROUP_CREATE_INFO_KHR;
        g.generalShader = g.closestHitShader = g.anyHitShader = g.intersectionShader = VK_SHADER_UNUSED_KHR;
    }
    groups[0].type = groups[1].type = VK_RAY_TRACING_SHADER_GROUP_TYPE_GENERAL_KHR;
    groups[0].generalShader = 0;
    groups[1].generalShader = 1;
    groups[2].type = VK_RAY_TRACING_SHADER_GROUP_TYPE_TRIANGLES_HIT_GROUP_KHR;
    groups[2].closestHitShader = 2;
    if (d.flagged) groups[2].anyHitShader = 3;
    VkRayTracingPipelineCreateInfoKHR info{VK_STRUCTURE_TYPE_RAY_TRACING_PIPELINE_CREATE_INFO_KHR};
    info.stageCount = stageCount;
    info.pStages = stages;
    info.groupCount = 3;
    info.pGroups = groups;
    info.maxPipelineRayRecursionDepth = 1; // rays are traced from ray generation only
    info.layout = d.layout;
    vkCheck(ctx.rt.createPipelines(ctx.device, VK_NULL_HANDLE, VK_NULL_HANDLE, 1, &info, nullptr, &d.pipeline),
            "vkCreateRayTracingPipelinesKHR");

    // Shader binding table: one record per group (no data beyond the handle), each region on the
    // base alignment, the buffer's address rounded up to it.
    const VkDeviceSize handle = ctx.rt.handleSize, base = ctx.rt.baseAlignment;
    const VkDeviceSize stride = alignUp(handle, ctx.rt.handleAlignment);
    const VkDeviceSize region = alignUp(std::max(stride, alignUp(handle, base)), base);
    std::vector<uint8_t> handles(3 * handle);
    vkCheck(ctx.rt.getGroupHandles(ctx.device, d.pipeline, 0, 3, handles.size(), handles.data()),
            "vkGetRayTracingShaderGroupHandlesKHR");
    d.sbt = createBuffer(ctx, 3 * region + base, "shader binding table");
    const VkDeviceSize start = alignUp(d.sbt.address, base) - d.sbt.address;
    std::vector<uint8_t> table(3 * region, 0);
    for (int g = 0; g < 3; ++g) std::memcpy(table.data() + g * region, handles.data() + g * handle, handle);
    uploadBuffer(ctx, d.sbt, table.data(), table.size(), start);
    const VkDeviceAddress at = d.sbt.address + start;
    d.raygen = {at, alignUp(handle, base), alignUp(handle, base)}; // raygen: size == stride
    d.miss = {at + region, stride, stride};
    d.hit = {at + 2 * region, stride, stride};
    d.callable = {0, 0, 0};

    VkDescriptorPoolSize poolSize{VK_DESCRIPTOR_TYPE_ACCELERATION_STRUCTURE_KHR, 1};
    VkDescriptorPoolCreateInfo poolInfo{VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO};
    poolInfo.maxSets = 1;
    poolInfo.poolSizeCount = 1;
    poolInfo.pPoolSizes = &poolSize;
    vkCheck(vkCreateDescriptorPool(ctx.device, &poolInfo, nullptr, &d.pool), "vkCreateDescriptorPool");
    VkDescriptorSetAllocateInfo alloc{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO};
    alloc.descriptorPool = d.pool;
    alloc.descriptorSetCount = 1;
    alloc.pSetLayouts = &d.setLayout;
    vkCheck(vkAllocateDescriptorSets(ctx.device, &alloc, &d.set), "vkAllocateDescriptorSets");
    VkWriteDescriptorSetAccelerationStructureKHR asWrite{VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET_ACCELERATION_STRUCTURE_KHR};
    asWrite.accelerationStructureCount = 1;
    asWrite.pAccelerationStructures = &d.tlas;
    VkWriteDescriptorSet write{VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET};
    write.pNext = &asWrite;
    write.dstSet = d.set;
    write.dstBinding = 0;
    write.descriptorCount = 1;
    write.descriptorType = VK_DESCRIPTOR_TYPE_ACCELERATION_STRUCTURE_KHR;
    vkUpdateDescriptorSets(ctx.device, 1, &write, 0, nullptr);
}

} // namespace

DriverTracer createDriverTracer(const VulkanContext& ctx, const GpuScene& scene, bool fastBuild) {
    if (std::string why = rayTracingUnsupported(ctx); !why.empty()) throw Error(why);
    DriverTracer d;
    d.fastBuild = fastBuild;
    d.cullByRayFlag = scene.features.everyTriangleCullsBack;
    d.flagged = !d.cullByRayFlag && (scene.features.alphaMask || scene.features.cullBack || scene.features.shadowTransmit);
    d.triangleCount = scene.triangleCount;
    if (const char* env = std::getenv("CANOPY_DRIVER_LAUNCH_WIDTH")) {
        std::optional<uint64_t> width = parseUnsigned(env, 0xffffffffu);
        if (!width) throw Error(std::string("CANOPY_DRIVER_LAUNCH_WIDTH: '") + env + "' is not a number of launch ids (0: one row)");
        d.launchWidth = uint32_t(*width);
    }
    try {
        const VkDeviceSize scratchAlign = std::max<VkDeviceSize>(ctx.rt.scratchAlignment, 1);
        VkDeviceSize blasScratch = 0;
        if (d.triangleCount) { // an empty scene is a top level of no instance
            VkAccelerationStructureGeometryKHR g = triangleGeometry(scene, d.flagged);
            auto info = buildInfo(VK_ACCELERATION_STRUCTURE_TYPE_BOTTOM_LEVEL_KHR, fastBuild, &g);
            VkAccelerationStructureBuildSizesInfoKHR sizes{VK_STRUCTURE_TYPE_ACCELERATION_STRUCTURE_BUILD_SIZES_INFO_KHR};
            ctx.rt.getBuildSizes(ctx.device, VK_ACCELERATION_STRUCTURE_BUILD_TYPE_DEVICE_KHR, &info, &d.triangleCount, &sizes);
            d.blasBytes = sizes.accelerationStructureSize;
            d.blasStorage = createBuffer(ctx, sizes.accelerationStructureSize, "bottom-level acceleration structure");
            d.blas = createStructure(ctx, VK_ACCELERATION_STRUCTURE_TYPE_BOTTOM_LEVEL_KHR, d.blasStorage,
                                     sizes.accelerationStructureSize);
            blasScratch = alignUp(sizes.buildScratchSize, scratchAlign);
        }
        // One instance, identity transform. Culling off (a flagged scene culls per triangle, in the
        // any-hit stage), or, where every triangle is single-sided, on: with FRONT_COUNTERCLOCKWISE
        // Vulkan calls front facing what Canopy culls (surface.glsl's acceptFlaggedHit: where
        // dot(cross(v1 - v0, v2 - v0), dir) >= 0), so the rays cull front-facing triangles
        // (driver_trace.rgen). Checked against the oracle on Mesa 25's lavapipe and an H100
        // (test_driver_gpu); with the back-facing ray flag instead, every front face is lost.
        VkAccelerationStructureInstanceKHR instance{};
        instance.transform.matrix[0][0] = instance.transform.matrix[1][1] = instance.transform.matrix[2][2] = 1.0f;
        instance.mask = 0xFF;
        instance.flags = d.cullByRayFlag ? VK_GEOMETRY_INSTANCE_TRIANGLE_FRONT_COUNTERCLOCKWISE_BIT_KHR
                                         : VK_GEOMETRY_INSTANCE_TRIANGLE_FACING_CULL_DISABLE_BIT_KHR;
        if (d.blas) {
            VkAccelerationStructureDeviceAddressInfoKHR addressInfo{VK_STRUCTURE_TYPE_ACCELERATION_STRUCTURE_DEVICE_ADDRESS_INFO_KHR};
            addressInfo.accelerationStructure = d.blas;
            instance.accelerationStructureReference = ctx.rt.getAddress(ctx.device, &addressInfo);
        }
        d.instance = createBuffer(ctx, sizeof(instance), "top-level instance");
        uploadBuffer(ctx, d.instance, &instance, sizeof(instance));

        VkAccelerationStructureGeometryKHR g = instanceGeometry(d);
        auto info = buildInfo(VK_ACCELERATION_STRUCTURE_TYPE_TOP_LEVEL_KHR, fastBuild, &g);
        const uint32_t instances = d.blas ? 1u : 0u;
        VkAccelerationStructureBuildSizesInfoKHR sizes{VK_STRUCTURE_TYPE_ACCELERATION_STRUCTURE_BUILD_SIZES_INFO_KHR};
        ctx.rt.getBuildSizes(ctx.device, VK_ACCELERATION_STRUCTURE_BUILD_TYPE_DEVICE_KHR, &info, &instances, &sizes);
        d.tlasBytes = sizes.accelerationStructureSize;
        d.tlasStorage = createBuffer(ctx, sizes.accelerationStructureSize, "top-level acceleration structure");
        d.tlas = createStructure(ctx, VK_ACCELERATION_STRUCTURE_TYPE_TOP_LEVEL_KHR, d.tlasStorage, sizes.accelerationStructureSize);
        // One scratch buffer, the two levels in separate aligned parts.
        d.scratch = createBuffer(ctx, blasScratch + sizes.buildScratchSize + 2 * scratchAlign, "acceleration structure scratch");
        d.blasScratch = alignUp(d.scratch.address, scratchAlign);
        d.tlasScratch = alignUp(d.blasScratch + blasScratch, scratchAlign);
        createPipeline(ctx, d);
    } catch (...) {
        destroyDriverTracer(ctx, d);
        throw;
    }
    return d;
}

void destroyDriverTracer(const VulkanContext& ctx, DriverTracer& d) {
    if (d.pipeline) vkDestroyPipeline(ctx.device, d.pipeline, nullptr);
    if (d.layout) vkDestroyPipelineLayout(ctx.device, d.layout, nullptr);
    if (d.pool) vkDestroyDescriptorPool(ctx.device, d.pool, nullptr);
    if (d.setLayout) vkDestroyDescriptorSetLayout(ctx.device, d.setLayout, nullptr);
    if (d.tlas) ctx.rt.destroyAccelerationStructure(ctx.device, d.tlas, nullptr);
    if (d.blas) ctx.rt.destroyAccelerationStructure(ctx.device, d.blas, nullptr);
    for (GpuBuffer* b : {&d.blasStorage, &d.tlasStorage, &d.scratch, &d.instance, &d.sbt}) destroyBuffer(ctx, *b);
    d = DriverTracer{};
}

void recordDriverBuild(const VulkanContext& ctx, VkCommandBuffer cmd, PassTimer& timer, DriverTracer& d,
                       const GpuScene& scene) {
    // The triangles as the animate pass or an upload left them; the last frame's rays done with
    // both levels and the scratch.
    memoryBarrier(cmd, kComputeStages | kTraceStage | kBuildStage,
                  VK_ACCESS_SHADER_WRITE_BIT | VK_ACCESS_TRANSFER_WRITE_BIT | VK_ACCESS_ACCELERATION_STRUCTURE_WRITE_BIT_KHR,
                  kBuildStage, VK_ACCESS_SHADER_READ_BIT | kAsAccess);
    if (d.blas) {
        VkAccelerationStructureGeometryKHR g = triangleGeometry(scene, d.flagged);
        auto info = buildInfo(VK_ACCELERATION_STRUCTURE_TYPE_BOTTOM_LEVEL_KHR, d.fastBuild, &g);
        info.dstAccelerationStructure = d.blas;
        info.scratchData.deviceAddress = d.blasScratch;
        VkAccelerationStructureBuildRangeInfoKHR range{d.triangleCount, 0, 0, 0};
        const VkAccelerationStructureBuildRangeInfoKHR* ranges = &range;
        uint32_t pair = beginPass(ctx, cmd, timer, "as_blas");
        ctx.rt.cmdBuild(cmd, 1, &info, &ranges);
        endPass(ctx, cmd, timer, pair);
        memoryBarrier(cmd, kBuildStage, VK_ACCESS_ACCELERATION_STRUCTURE_WRITE_BIT_KHR, kBuildStage, kAsAccess);
    }
    // The top level reads the bottom level's bounds at its build: rebuilt after every bottom build.
    VkAccelerationStructureGeometryKHR g = instanceGeometry(d);
    auto info = buildInfo(VK_ACCELERATION_STRUCTURE_TYPE_TOP_LEVEL_KHR, d.fastBuild, &g);
    info.dstAccelerationStructure = d.tlas;
    info.scratchData.deviceAddress = d.tlasScratch;
    VkAccelerationStructureBuildRangeInfoKHR range{d.blas ? 1u : 0u, 0, 0, 0};
    const VkAccelerationStructureBuildRangeInfoKHR* ranges = &range;
    uint32_t pair = beginPass(ctx, cmd, timer, "as_tlas");
    ctx.rt.cmdBuild(cmd, 1, &info, &ranges);
    endPass(ctx, cmd, timer, pair);
    memoryBarrier(cmd, kBuildStage, VK_ACCESS_ACCELERATION_STRUCTURE_WRITE_BIT_KHR, kTraceStage,
                  VK_ACCESS_ACCELERATION_STRUCTURE_READ_BIT_KHR);
}

void recordDriverTrace(const VulkanContext& ctx, VkCommandBuffer cmd, PassTimer& timer, const DriverTracer& d,
                       const GpuScene& scene, const TraceRays& rays) {
    if (rays.count == 0) return;
    // Rays written by compute passes (or uploads) before; hits read by compute passes after; the
    // launch size written by live_dispatch.
    memoryBarrier(cmd, kComputeStages, VK_ACCESS_SHADER_WRITE_BIT | VK_ACCESS_TRANSFER_WRITE_BIT,
                  kTraceStage | VK_PIPELINE_STAGE_DRAW_INDIRECT_BIT,
                  VK_ACCESS_SHADER_READ_BIT | VK_ACCESS_SHADER_WRITE_BIT | VK_ACCESS_INDIRECT_COMMAND_READ_BIT);
    gpu::DriverTraceArgs args{};
    args.rays = rays.rays;
    args.hits = rays.hits;
    args.triangles = scene.triangles.address;
    args.scene = scene.refs.address;
    args.rayIds = rays.ids;
    args.liveCount = rays.liveCount;
    args.rayCount = rays.count;
    args.raysPerId = rays.raysPerId;
    args.anyHit = rays.anyHit ? 1u : 0u;
    args.cullBack = d.cullByRayFlag ? 1u : 0u;
    uint32_t pair = beginPass(ctx, cmd, timer, rays.anyHit ? "traverse_shadow" : "traverse");
    vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_RAY_TRACING_KHR, d.pipeline);
    vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_RAY_TRACING_KHR, d.layout, 0, 1, &d.set, 0, nullptr);
    vkCmdPushConstants(cmd, d.layout, VK_SHADER_STAGE_RAYGEN_BIT_KHR | VK_SHADER_STAGE_ANY_HIT_BIT_KHR, 0, sizeof(args), &args);
    if (rays.launch.buffer) {
        VkBufferDeviceAddressInfo at{VK_STRUCTURE_TYPE_BUFFER_DEVICE_ADDRESS_INFO};
        at.buffer = rays.launch.buffer;
        const VkDeviceAddress launch = vkGetBufferDeviceAddress(ctx.device, &at) + rays.launch.offset;
        ctx.rt.cmdTraceRaysIndirect(cmd, &d.raygen, &d.miss, &d.hit, &d.callable, launch);
    } else {
        // Rows of launchWidth ids (0: one row), within the device's launch width.
        const uint32_t width = uint32_t(std::min<uint64_t>({d.launchWidth ? d.launchWidth : rays.count, rays.count, ctx.limits.maxLaunchWidth}));
        ctx.rt.cmdTraceRays(cmd, &d.raygen, &d.miss, &d.hit, &d.callable, width, (rays.count + width - 1) / width, 1);
    }
    endPass(ctx, cmd, timer, pair);
    memoryBarrier(cmd, kTraceStage, VK_ACCESS_SHADER_WRITE_BIT, kComputeStages,
                  VK_ACCESS_SHADER_READ_BIT | VK_ACCESS_SHADER_WRITE_BIT | VK_ACCESS_TRANSFER_READ_BIT);
}

} // namespace canopy
