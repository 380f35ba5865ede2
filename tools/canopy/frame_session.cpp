#include "frame_session.h"

namespace canopy::cli {

FrameSession::FrameSession(const FrameOptions& options, const Scene& s) {
    ContextOptions contextOptions;
    contextOptions.device = options.device;
    contextOptions.validation = options.validate;
    ctx = createContext(contextOptions);
    try {
        renderer = createRenderer(ctx);
        scene = createGpuScene(ctx, s);
        builder = createBvhBuilder(ctx, scene.triangleCount, options.lbvh);
        targets = createFrameTargets(ctx, options.width, options.height, scene.lightCount);
    } catch (...) {
        release(); // the destroy functions take the parts never made as empty
        throw;
    }
}

FrameSession::~FrameSession() { release(); }

void FrameSession::release() {
    if (!ctx.device) return;
    vkDeviceWaitIdle(ctx.device);
    destroyFrameTargets(ctx, targets);
    destroyBvhBuilder(ctx, builder);
    destroyGpuScene(ctx, scene);
    destroyRenderer(ctx, renderer);
    destroyContext(ctx);
}

void FrameSession::recordBuild(VkCommandBuffer cmd) {
    recordBvhBuild(ctx, cmd, renderer.timer, builder, scene.triangles.address, scene.triangleCount);
}

FrameStats FrameSession::renderWithRebuild(const gpu::CameraGpu& camera, const FrameSettings& settings) {
    return renderFrame(ctx, renderer, scene, viewOf(builder), targets, camera, settings,
                       [&](VkCommandBuffer cmd) { recordBuild(cmd); });
}

} // namespace canopy::cli
