#include "built_scene.h"
#include "engine/scene/scene_pose.h"
#include "test_support.h"
#include "engine/core/scope_exit.h"

namespace canopy::test {

BuiltScene::~BuiltScene() {
    tracer.reset();
    destroyBvhBuilder(*ctx, lbvh.builder);
    destroyGpuScene(*ctx, scene);
    destroyRenderer(*ctx, renderer);
}

void BuiltScene::use(Traversal traversal) {
    tracer.reset();
    settings.traversal = traversal;
    tracer = makeTracer(TracerInputs{ctx, &renderer, &scene, &lbvh, false}, traversal);
    tracer->fit(settings);
    if (tracer->stale()) { // the driver's structure (the LBVH was built by buildOnGpu)
        VkCommandBuffer cmd = beginCommands(*ctx);
        resetPassTimer(cmd, renderer.timer);
        tracer->recordBuild(cmd);
        submitAndWait(*ctx, cmd);
    }
}

void BuiltScene::useStack() { use(Traversal::Stack); }

void BuiltScene::useDriver(bool fastBuild) {
    settings.driverFastBuild = fastBuild;
    use(Traversal::Driver);
}

void BuiltScene::useTreelets(const TreeletSettings& treelets, uint32_t batch, bool stats) {
    settings.treelet = treelets;
    settings.treelet.batch = batch;
    settings.stats = stats;
    use(Traversal::Treelet);
}

Tracer& BuiltScene::prepared(uint32_t maxRays, bool stats) {
    FrameSettings s = settings;
    s.stats = stats;
    FrameStats ignored;
    tracer->prepare(s, maxRays, ignored);
    return *tracer;
}

BuiltScene::Rendered BuiltScene::renderFresh(const gpu::CameraGpu& camera, const FrameSettings& frame,
                                             const std::function<void(const FrameTargets&)>& alsoRead) {
    FrameTargets t = createFrameTargets(*ctx, camera.width, camera.height, scene.shadowsPerSlot);
    ScopeExit release([&] { destroyFrameTargets(*ctx, t); });
    Rendered r;
    r.stats = render(t, camera, frame);
    r.image = readFrameImage(*ctx, t);
    if (alsoRead) alsoRead(t);
    return r;
}

SessionOptions lavapipeSession(const Scene& scene, uint32_t width, uint32_t height) {
    SessionOptions o;
    o.context = testContextOptions();
    o.width = width;
    o.height = height;
    o.animation = sceneMoves(scene) ? 0 : -1;
    return o;
}

gpu::CameraGpu sceneCamera(const Scene& scene, uint32_t width, uint32_t height) {
    for (const SceneCamera& c : scene.cameras)
        if (!c.orthographic) return cameraToGpu(poseFromSceneCamera(c), width, height, scene.origin);
    return cameraToGpu(defaultFraming(scene), width, height, scene.origin);
}

std::unique_ptr<BuiltScene> buildOnGpu(const Scene& scene, const reference::LbvhOptions& options) {
    auto b = std::make_unique<BuiltScene>();
    b->ctx = &lavapipe();
    b->renderer = createRenderer(*b->ctx);
    b->scene = createGpuScene(*b->ctx, scene);
    b->lbvh.builder = createBvhBuilder(*b->ctx, b->scene.triangleCount, options);
    VkCommandBuffer cmd = beginCommands(*b->ctx);
    resetPassTimer(cmd, b->renderer.timer);
    recordBvhBuild(*b->ctx, cmd, b->renderer.timer, b->lbvh.builder, b->scene.triangles.address, b->scene.triangleCount);
    submitAndWait(*b->ctx, cmd);
    b->lbvh.built = true;
    b->useStack();
    return b;
}

} // namespace canopy::test
