// The driver's own ray tracing as a traversal beside Canopy's (--traversal driver): the same
// world-space triangles in one bottom-level acceleration structure (one geometry, triangle i =
// primitive i) under a one-instance top level, rebuilt whenever Canopy would rebuild its LBVH,
// and a minimal ray tracing pipeline (shaders/driver_*) that reads Canopy's rays and writes
// Canopy's hit records, so that shading, stats and tests are shared. VK_KHR_acceleration_structure
// and VK_KHR_ray_tracing_pipeline; the baseline Canopy's own traversals are measured against.
#pragma once
#include <vulkan/vulkan.h>
#include "core/gpu_buffer.h"
#include "core/pass_timer.h"
#include "frame.h"

namespace canopy {

struct DriverTracer {
    bool fastBuild = false;   ///< PREFER_FAST_BUILD, else PREFER_FAST_TRACE
    bool flagged = false;     ///< alpha-masked or single-sided triangles: an any-hit stage, geometry not opaque
    /// Every triangle single-sided and none masked: opaque geometry, back faces culled by a ray flag
    /// (the any-hit stage cost the flagged scenes 12 to 52% of their eye-ray speed on an H100).
    bool cullByRayFlag = false;
    uint32_t triangleCount = 0;
    /// Launch ids per row of the ray-generation launch over the ray list (ray i = y * width + x);
    /// 0: one row (1D). How the driver groups launch ids into warps decides which rays share one:
    /// on an H100 (docs/benchmarks.md) a 1D launch traced Z-ordered eye rays 2.1 to 2.7 times as
    /// fast as rows of 32768 (StanfordBunny 7465 against 3499 M rays/s), rows of 1920 or 256 in
    /// between; incoherent rays alike within 3% (CANOPY_DRIVER_LAUNCH_WIDTH overrides).
    uint32_t launchWidth = 0;
    VkAccelerationStructureKHR blas = VK_NULL_HANDLE, tlas = VK_NULL_HANDLE;
    GpuBuffer blasStorage, tlasStorage, scratch, instance, sbt;
    VkDeviceAddress blasScratch = 0, tlasScratch = 0;
    uint64_t blasBytes = 0, tlasBytes = 0; ///< the structures' sizes (the driver's report)
    VkDescriptorSetLayout setLayout = VK_NULL_HANDLE;
    VkDescriptorPool pool = VK_NULL_HANDLE;
    VkDescriptorSet set = VK_NULL_HANDLE;
    VkPipelineLayout layout = VK_NULL_HANDLE;
    VkPipeline pipeline = VK_NULL_HANDLE;
    VkStridedDeviceAddressRegionKHR raygen{}, miss{}, hit{}, callable{};
};

/// Throws canopy::Error with rayTracingUnsupported's line where the context has no ray tracing.
DriverTracer createDriverTracer(const VulkanContext& ctx, const GpuScene& scene, bool fastBuild);
void destroyDriverTracer(const VulkanContext& ctx, DriverTracer& tracer);

/// Records the build of both levels from scene.triangles as they are now (after the animate pass):
/// passes "as_blas" and "as_tlas".
void recordDriverBuild(const VulkanContext& ctx, VkCommandBuffer cmd, PassTimer& timer, DriverTracer& tracer,
                       const GpuScene& scene);

/// Records the trace of `rays` (closest hit, or with anyHit the first hit found): pass "traverse"
/// or "traverse_shadow", as the stack traversal names them. The ray stack's live slots launch
/// indirectly, by the size live_dispatch wrote.
void recordDriverTrace(const VulkanContext& ctx, VkCommandBuffer cmd, PassTimer& timer, const DriverTracer& tracer,
                       const GpuScene& scene, const TraceRays& rays);

} // namespace canopy
