// A scene on the GPU with its LBVH built there, as the frame does, for tests.
#pragma once
#include <memory>
#include "engine/frame/bvh_builder.h"
#include "engine/frame/camera.h"
#include "engine/frame/driver_tracer.h"
#include "engine/frame/treelet_tracer.h"

namespace canopy::test {

struct BuiltScene {
    VulkanContext* ctx = nullptr;
    Renderer renderer;
    GpuScene scene;
    BvhBuilder builder;
    TreeletLayout layout;               ///< with useTreelets
    std::unique_ptr<TreeletTracer> tracer;
    std::unique_ptr<DriverTracer> driver; ///< with useDriver
    ~BuiltScene();
    /// From now on, trace through the treelet traversal: the built tree read back, cut into
    /// treelets, the tracer made for batches of `batch` rays.
    void useTreelets(const TreeletSettings& settings, uint32_t batch, bool stats = false);
    /// From now on, trace through the driver's ray tracing: its structure built from the scene's
    /// triangles (one submit). Throws where the context has no ray tracing.
    void useDriver(bool fastBuild = false);
    /// Back to the stack traversal (the treelet or driver tracer released).
    void useStack();
    BvhView view() const {
        BvhView v = viewOf(builder);
        v.treelets = tracer.get();
        v.driver = driver.get();
        return v;
    }
    std::vector<gpu::Hit> trace(const std::vector<gpu::Ray>& rays, bool anyHit, FrameStats* stats = nullptr,
                                bool countVisits = false) {
        return traceRays(*ctx, renderer, scene, view(), rays, anyHit, stats, countVisits);
    }
};

/// The scene's first perspective camera (as `canopy render` picks it), else the default framing.
gpu::CameraGpu sceneCamera(const Scene& scene, uint32_t width, uint32_t height);

/// Uploads the scene and builds its tree on the GPU (one submit), on the test context.
std::unique_ptr<BuiltScene> buildOnGpu(const Scene& scene, const reference::LbvhOptions& options = {});

} // namespace canopy::test
