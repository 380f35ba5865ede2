#include "built_scene.h"
#include "test_support.h"

namespace canopy::test {

BuiltScene::~BuiltScene() {
    if (tracer) destroyTreeletTracer(*ctx, *tracer);
    if (driver) destroyDriverTracer(*ctx, *driver);
    destroyBvhBuilder(*ctx, builder);
    destroyGpuScene(*ctx, scene);
    destroyRenderer(*ctx, renderer);
}

void BuiltScene::useStack() {
    if (tracer) destroyTreeletTracer(*ctx, *tracer);
    tracer.reset();
    if (driver) destroyDriverTracer(*ctx, *driver);
    driver.reset();
}

void BuiltScene::useDriver(bool fastBuild) {
    useStack();
    driver = std::make_unique<DriverTracer>(createDriverTracer(*ctx, scene, fastBuild));
    VkCommandBuffer cmd = beginCommands(*ctx);
    resetPassTimer(cmd, renderer.timer);
    recordDriverBuild(*ctx, cmd, renderer.timer, *driver, scene);
    submitAndWait(*ctx, cmd);
}

void BuiltScene::useTreelets(const TreeletSettings& settings, uint32_t batch, bool stats) {
    useStack();
    reference::Bvh bvh = readbackBuiltBvh(*ctx, builder, scene.triangleCount);
    layout = buildTreelets(bvh, TreeletOptions{settings.depth, settings.minNodes, treeletSharedBytes(*ctx)});
    tracer = std::make_unique<TreeletTracer>(
        createTreeletTracer(*ctx, layout, batch, settings, stats, viewOf(builder).maxLeafSize,
                            scene.features.alphaMask || scene.features.cullBack));
}

gpu::CameraGpu sceneCamera(const Scene& scene, uint32_t width, uint32_t height) {
    for (const SceneCamera& c : scene.cameras)
        if (!c.orthographic) return cameraToGpu(poseFromSceneCamera(c), width, height);
    return cameraToGpu(defaultFraming(scene), width, height);
}

std::unique_ptr<BuiltScene> buildOnGpu(const Scene& scene, const reference::LbvhOptions& options) {
    auto b = std::make_unique<BuiltScene>();
    b->ctx = &lavapipe();
    b->renderer = createRenderer(*b->ctx);
    b->scene = createGpuScene(*b->ctx, scene);
    b->builder = createBvhBuilder(*b->ctx, b->scene.triangleCount, options);
    VkCommandBuffer cmd = beginCommands(*b->ctx);
    resetPassTimer(cmd, b->renderer.timer);
    recordBvhBuild(*b->ctx, cmd, b->renderer.timer, b->builder, b->scene.triangles.address, b->scene.triangleCount);
    submitAndWait(*b->ctx, cmd);
    return b;
}

} // namespace canopy::test
