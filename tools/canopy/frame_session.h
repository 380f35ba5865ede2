// What every rendering subcommand holds for one scene: the Vulkan context, the frame's programs,
// the scene on the GPU, its LBVH builder and the frame's buffers, made in order and released in
// reverse (also when a step throws).
#pragma once
#include <functional>
#include "engine/frame/bvh_builder.h"
#include "frame_options.h"

namespace canopy::cli {

class FrameSession {
public:
    FrameSession(const FrameOptions& options, const Scene& scene);
    ~FrameSession();
    FrameSession(const FrameSession&) = delete;
    FrameSession& operator=(const FrameSession&) = delete;

    /// Records the LBVH build of the scene (the per-frame rebuild).
    void recordBuild(VkCommandBuffer cmd);
    /// One frame that rebuilds the LBVH first, then traces it.
    FrameStats renderWithRebuild(const gpu::CameraGpu& camera, const FrameSettings& settings);

    VulkanContext ctx;
    Renderer renderer;
    GpuScene scene;
    BvhBuilder builder;
    FrameTargets targets;

private:
    void release();
};

} // namespace canopy::cli
