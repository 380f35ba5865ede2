// A scene on the GPU with its LBVH built there, as the frame does, for tests.
#pragma once
#include <memory>
#include "engine/frame/bvh_builder.h"

namespace canopy::test {

struct BuiltScene {
    VulkanContext* ctx = nullptr;
    Renderer renderer;
    GpuScene scene;
    BvhBuilder builder;
    ~BuiltScene();
    BvhView view() const { return viewOf(builder); }
    std::vector<gpu::Hit> trace(const std::vector<gpu::Ray>& rays, bool anyHit) {
        return traceRays(*ctx, renderer, scene, view(), rays, anyHit);
    }
};

/// Uploads the scene and builds its tree on the GPU (one submit), on the test context.
std::unique_ptr<BuiltScene> buildOnGpu(const Scene& scene, const reference::LbvhOptions& options = {});

} // namespace canopy::test
