#include "session.h"
#include <algorithm>
#include <chrono>
#include "core/error.h"
#include "stats_json.h"

namespace canopy {

FrameSession::FrameSession(const SessionOptions& options, const Scene& s) {
    ContextOptions contextOptions = options.context;
    contextOptions.rayTracing = contextOptions.rayTracing || options.traversal == Traversal::Driver;
    ctx = createContext(contextOptions);
    try {
        if (options.traversal == Traversal::Driver) requireDriver();
        renderer = createRenderer(ctx);
        scene = createGpuScene(ctx, s);
        builder = createBvhBuilder(ctx, scene.triangleCount, options.lbvh);
        targets = createFrameTargets(ctx, options.width, options.height, scene.lightCount);
        animated = s.animated;
        if (animated) {
            animation = createGpuAnimation(ctx, s);
            sceneAnimation = &s.animation;
            animationIndex = options.animation;
            time = options.time;
        }
    } catch (...) {
        release(); // the destroy functions take the parts never made as empty
        throw;
    }
}

FrameSession::~FrameSession() { release(); }

void FrameSession::release() {
    if (!ctx.device) return;
    vkDeviceWaitIdle(ctx.device);
    if (tracer) destroyTreeletTracer(ctx, *tracer);
    tracer.reset();
    if (driver) destroyDriverTracer(ctx, *driver);
    driver.reset();
    destroyRayQuery(ctx, query);
    destroyFrameTargets(ctx, targets);
    destroyBvhBuilder(ctx, builder);
    destroyGpuAnimation(ctx, animation);
    destroyGpuScene(ctx, scene);
    destroyRenderer(ctx, renderer);
    destroyContext(ctx);
}

void FrameSession::resize(uint32_t width, uint32_t height) {
    if (width == targets.width && height == targets.height) return;
    vkDeviceWaitIdle(ctx.device);
    uint32_t lights = targets.lightCount;
    destroyFrameTargets(ctx, targets);
    targets = createFrameTargets(ctx, width, height, lights);
}

void FrameSession::requireDriver() const {
    if (std::string why = rayTracingUnsupported(ctx); !why.empty()) throw Error(why);
}

nlohmann::json FrameSession::treeJson(const FrameSettings& settings, uint32_t treelets) const {
    if (settings.traversal == Traversal::Driver)
        return {{"structure", "driver"},
                {"blas_bytes", driver ? driver->blasBytes : 0},
                {"tlas_bytes", driver ? driver->tlasBytes : 0},
                {"build", settings.driverFastBuild ? "fast-build" : "fast-trace"}};
    return bvhJson(reference::bvhStats(readbackBuiltBvh(ctx, builder, scene.triangleCount)), treelets);
}

void FrameSession::prepareDriver(const FrameSettings& settings) {
    requireDriver();
    if (driver && driver->fastBuild == settings.driverFastBuild) return;
    vkDeviceWaitIdle(ctx.device);
    if (driver) destroyDriverTracer(ctx, *driver);
    driver.reset();
    driver = std::make_unique<DriverTracer>(createDriverTracer(ctx, scene, settings.driverFastBuild));
    driverBuilt = false;
}

void FrameSession::recordBuild(VkCommandBuffer cmd, const FrameSettings& settings) {
    const bool useDriver = settings.traversal == Traversal::Driver;
    if (useDriver) prepareDriver(settings);
    if (animation.active())
        recordAnimate(ctx, cmd, renderer.timer, renderer.programs, animation, scene, *sceneAnimation,
                      evaluatePose(*sceneAnimation, animationIndex, time));
    // The scene moved (or was never built): whichever tree is not rebuilt now is stale.
    if (useDriver) {
        recordDriverBuild(ctx, cmd, renderer.timer, *driver, scene);
        driverBuilt = true;
        if (animated) built = layoutValid = false;
    } else {
        recordBvhBuild(ctx, cmd, renderer.timer, builder, scene.triangles.address, scene.triangleCount);
        built = true;
        layoutValid = false;
        if (animated) driverBuilt = false;
    }
}

FrameStats FrameSession::buildAlone(const FrameSettings& settings) {
    VkCommandBuffer cmd = beginCommands(ctx);
    resetPassTimer(cmd, renderer.timer);
    recordBuild(cmd, settings);
    submitAndWait(ctx, cmd);
    FrameStats stats;
    stats.passes = readPassTimes(ctx, renderer.timer);
    for (auto& p : stats.passes) stats.gpuMs += p.ms;
    return stats;
}

BvhView FrameSession::prepareTree(const FrameSettings& settings, uint32_t maxRays, FrameStats& buildStats) {
    bool rebuild = !built || animated;
    if (rebuild) buildStats = buildAlone(settings); // a new tree: the treelets are cut again
    BvhView view = viewOf(builder);
    if (settings.traversal == Traversal::Stack) return view;
    // Treelets are cut on the host from the built tree (hence the build's own submission).
    // A batch larger than the rays of the pass is all of them.
    maxRays = std::max(settings.treelet.batch ? std::min(settings.treelet.batch, maxRays) : maxRays, 1u);
    const TreeletSettings& want = settings.treelet;
    // The cut depends on the tree and the treelet shape only; the tracer also on the batch, the
    // hash and the counters (a stats frame in bench must not cut the tree again).
    bool recut = rebuild || !layoutValid || tracerSettings.depth != want.depth || tracerSettings.minNodes != want.minNodes;
    bool remake = recut || !tracer || tracer->queues.maxRays != maxRays || tracerStats != settings.stats ||
                  tracerSettings.rayHash != want.rayHash;
    if (remake) {
        vkDeviceWaitIdle(ctx.device);
        if (tracer) destroyTreeletTracer(ctx, *tracer);
        tracer.reset();
        auto start = std::chrono::steady_clock::now();
        if (recut) {
            reference::Bvh bvh = readbackBuiltBvh(ctx, builder, scene.triangleCount);
            treeletLayout = buildTreelets(bvh, TreeletOptions{want.depth, want.minNodes, treeletSharedBytes(ctx)});
            layoutValid = true;
        }
        tracer = std::make_unique<TreeletTracer>(createTreeletTracer(ctx, treeletLayout, maxRays, want, settings.stats,
                                                                     view.maxLeafSize,
                                                                     scene.features.alphaMask || scene.features.cullBack));
        tracerSettings = want;
        tracerStats = settings.stats;
        buildStats.treeletCpuMs =
            std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    }
    view.treelets = tracer.get();
    return view;
}

static void mergeBuild(FrameStats& stats, const FrameStats& build, uint32_t treelets) {
    stats.passes.insert(stats.passes.begin(), build.passes.begin(), build.passes.end());
    stats.gpuMs += build.gpuMs;
    stats.treeletCpuMs = build.treeletCpuMs;
    stats.treelets = treelets;
}

BvhView FrameSession::driverView(const FrameSettings& settings) {
    prepareDriver(settings);
    BvhView view;
    view.driver = driver.get();
    return view;
}

FrameStats FrameSession::render(const gpu::CameraGpu& camera, const FrameSettings& settings) {
    if (settings.traversal == Traversal::Stack || settings.traversal == Traversal::Driver) {
        // The build, when needed, goes into the frame's own command buffer.
        const bool useDriver = settings.traversal == Traversal::Driver;
        BvhView view = useDriver ? driverView(settings) : viewOf(builder);
        bool rebuild = (useDriver ? !driverBuilt : !built) || animated;
        if (!rebuild) return renderFrame(ctx, renderer, scene, view, targets, camera, settings);
        return renderFrame(ctx, renderer, scene, view, targets, camera, settings,
                           [&](VkCommandBuffer cmd) { recordBuild(cmd, settings); });
    }
    uint32_t pixels = targets.width * targets.height;
    FrameStats build;
    BvhView view = prepareTree(settings, std::max(pixels, pixels * scene.lightCount), build);
    FrameStats stats = renderFrame(ctx, renderer, scene, view, targets, camera, settings);
    mergeBuild(stats, build, uint32_t(treeletLayout.treelets.size()));
    return stats;
}

FrameStats FrameSession::trace(const std::vector<gpu::Ray>& rays, const FrameSettings& settings) {
    FrameStats build;
    BvhView view;
    if (settings.traversal == Traversal::Driver) {
        view = driverView(settings);
        if (!driverBuilt || animated) build = buildAlone(settings);
    } else {
        view = prepareTree(settings, uint32_t(rays.size()), build);
    }
    if (query.count != rays.size() || queryRays != &rays) { // upload once per ray set
        vkDeviceWaitIdle(ctx.device);
        destroyRayQuery(ctx, query);
        query = createRayQuery(ctx, uint32_t(rays.size()));
        uploadVector(ctx, query.rays, rays);
        queryRays = &rays;
    }
    FrameStats stats;
    traceQuery(ctx, renderer, scene, view, query, false, &stats, settings.stats);
    if (settings.traversal == Traversal::Treelet) stats.treelets = uint32_t(treeletLayout.treelets.size());
    stats.treeletCpuMs = build.treeletCpuMs;
    return stats;
}

} // namespace canopy
