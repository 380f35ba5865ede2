#include "session.h"
#include <algorithm>
#include <chrono>
#include <cstring>
#include "core/error.h"
#include "camera.h"
#include "scene/emissive_lights.h"
#include "scene/scene_pose.h"
#include "scene/scene_recentre.h"

namespace canopy {

FrameSession::FrameSession(const SessionOptions& options, const Scene& s) {
    ContextOptions contextOptions = options.context;
    contextOptions.rayTracing = contextOptions.rayTracing || options.traversal == Traversal::Driver;
    ctx = createContext(contextOptions);
    try {
        if (options.traversal == Traversal::Driver) requireDriver();
        renderer = createRenderer(ctx);
        scene = createGpuScene(ctx, s);
        lbvh.builder = createBvhBuilder(ctx, scene.triangleCount, options.lbvh);
        targets = createFrameTargets(ctx, options.width, options.height, scene.shadowsPerSlot);
        animated = s.animated;
        animatedLights = s.animatedLights;
        source_ = &s;
        if (animated) animation = createGpuAnimation(ctx, s);
        moving = sceneMoves(s);
        origin = s.origin;
        centre_ = s.origin;
        recentreOn_ = options.recentre;
        centredLights_ = s.lights;
        if (moving) {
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
    for (FrameSlot& slot : slots_) destroyFrameSlot(ctx, slot);
    slots_.clear();
    tracer_.reset();
    destroyRayQuery(ctx, query);
    destroyFrameTargets(ctx, targets);
    destroyBvhBuilder(ctx, lbvh.builder);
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
    targets = createFrameTargets(ctx, width, height, lights); // its sum holds no samples: accumulation restarts
}

void FrameSession::requireDriver() const {
    if (std::string why = rayTracingUnsupported(ctx); !why.empty()) throw Error(why);
}

void FrameSession::replaceBuilder(const reference::LbvhOptions& options) {
    vkDeviceWaitIdle(ctx.device);
    destroyBvhBuilder(ctx, lbvh.builder); // leaves it empty, so that release stays right if the next line throws
    lbvh.builder = createBvhBuilder(ctx, scene.triangleCount, options);
    lbvh.built = false;
    last_.reset(); // another tree: the image may differ where ties break otherwise
}

Tracer& FrameSession::tracerFor(const FrameSettings& settings) {
    const TreeKind tree = treeFor(settings, animated);
    if (!tracer_ || tracer_->traversal() != settings.traversal || tracer_->tree() != tree) {
        vkDeviceWaitIdle(ctx.device);
        tracer_.reset();
        tracer_ = makeTracer(TracerInputs{&ctx, &renderer, &scene, &lbvh, animated}, settings.traversal, tree);
    }
    tracer_->fit(settings);
    return *tracer_;
}

nlohmann::json FrameSession::treeJson(const FrameSettings& settings, uint32_t treelets) {
    return tracerFor(settings).treeJson(treelets);
}

void FrameSession::recordAnimateAndBuild(VkCommandBuffer cmd, Tracer& t) {
    if (animation.active()) {
        evaluatePoseInto(*sceneAnimation, animationIndex, time, pose_);
        recordAnimate(ctx, cmd, renderer.timer, renderer.programs, animation, scene, *sceneAnimation, pose_, centre_);
    }
    t.recordBuild(cmd);
}

void FrameSession::recordLights(VkCommandBuffer cmd) {
    // The lights at the frame's pose (in double from their nodes, relative to the origin), written
    // before raygen: no shade of this frame reads the buffer earlier.
    evaluatePoseInto(*sceneAnimation, animationIndex, time, pose_);
    posedLights(*source_, pose_, centredLights_, centre_, posedLights_);
    const size_t bytes = posedLights_.size() * sizeof(gpu::Light);
    const auto* data = reinterpret_cast<const uint8_t*>(posedLights_.data());
    for (size_t at = 0; at < bytes; at += 65536) // vkCmdUpdateBuffer's limit per call
        vkCmdUpdateBuffer(cmd, scene.lights.buffer, at, std::min<size_t>(65536, bytes - at), data + at);
    computeBarrier(cmd);
}

void FrameSession::recordBuild(VkCommandBuffer cmd, const FrameSettings& settings) {
    recordAnimateAndBuild(cmd, tracerFor(settings));
}

FrameStats FrameSession::buildAlone(Tracer& t) {
    VkCommandBuffer cmd = beginCommands(ctx);
    resetPassTimer(cmd, renderer.timer);
    recordAnimateAndBuild(cmd, t);
    submitAndWait(ctx, cmd);
    FrameStats stats;
    stats.passes = readPassTimes(ctx, renderer.timer);
    for (auto& p : stats.passes) stats.gpuMs += p.ms;
    return stats;
}

static double msSince(std::chrono::steady_clock::time_point start) {
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
}

bool FrameSession::sameAsLastFrame(const gpu::CameraGpu& camera, const FrameSettings& settings) const {
    if (!last_) return false;
    // A static scene looks the same at every time; an animated one only at the same time.
    const bool samePose = !(animated || animatedLights) || (last_->animationIndex == animationIndex && last_->time == time);
    return samePose && std::memcmp(&last_->camera, &camera, sizeof(camera)) == 0 && last_->settings == settings;
}

gpu::CameraGpu FrameSession::centredCamera(const gpu::CameraGpu& camera) {
    if (recentreOn_ && canRecentre(*source_)) {
        const glm::dvec3 wanted = recentreFor(*source_, centre_, cameraEye(camera, origin));
        if (wanted != centre_) recentreAt(wanted);
    }
    return cameraAbout(camera, origin, centre_);
}

void FrameSession::recentreAt(const glm::dvec3& centre) {
    drain(); // the frames in flight read the buffers rewritten here, and their tracer
    vkDeviceWaitIdle(ctx.device);
    std::vector<gpu::Triangle> triangles;
    reexpressTriangles(*source_, centre, triangles);
    uploadVector(ctx, scene.triangles, triangles);
    reexpressLights(*source_, centre, centredLights_);
    if (scene.lightCount && centredLights_.size() == scene.lightCount) uploadVector(ctx, scene.lights, centredLights_);
    if (scene.emissiveCount) {
        // Powers by area: the same triangles emit wherever the origin is, but their float areas
        // far from the old origin may have rounded differently. A table of another length (a
        // triangle whose area rounded to zero before) keeps the old one: its sampling stays unbiased.
        const std::vector<gpu::EmissiveTriangle> table = emissiveLightTable(*source_, triangles);
        if (table.size() == scene.emissiveCount) uploadVector(ctx, scene.emissiveTriangles, table);
    }
    // Every tracer's structure (LBVH, treelet cut, SAH tree, wide collapse, driver AS) came from
    // the old coordinates: the next frame makes the tracer again and builds from the new ones.
    tracer_.reset();
    lbvh.built = false;
    last_.reset(); // another image: accumulation restarts
    centre_ = centre;
    ++recentres_;
}

void FrameSession::record(const gpu::CameraGpu& given, const FrameSettings& settings, FrameSlot& slot) {
    const auto start = std::chrono::steady_clock::now();
    const gpu::CameraGpu camera = centredCamera(given);
    // Frames reach the GPU in the order they are recorded (each behind the one before), so the
    // frame recorded after this one sees the sum this one leaves.
    slot.accumulate = accumulate && sameAsLastFrame(camera, settings);
    slot.accumulationCap = accumulationCap;
    last_.reset(); // set again once the frame is submitted: a frame that fails restarts the sum
    Tracer& t = tracerFor(settings);
    FrameStats build;
    bool rebuild = t.stale();
    if (rebuild && !t.buildsInFrame()) { // the treelet cut needs the built tree first
        build = buildAlone(t);
        rebuild = false;
    }
    const uint32_t pixels = targets.width * targets.height;
    t.prepare(settings, std::max(pixels, pixels * scene.shadowsPerSlot), build);
    build.treelets = t.treelets();
    build.recentres = recentres_;
    slot.prefix = build;
    // Otherwise the build, when needed, goes into the frame's own command buffer.
    if (rebuild || animatedLights)
        submitFrame(ctx, renderer, scene, t, targets, camera, settings, slot, [&](VkCommandBuffer cmd) {
            if (rebuild) recordAnimateAndBuild(cmd, t);
            if (animatedLights) recordLights(cmd);
        });
    else
        submitFrame(ctx, renderer, scene, t, targets, camera, settings, slot);
    last_ = LastFrame{camera, settings, animationIndex, time};
    slot.prefix.recordMs = msSince(start);
}

FrameStats FrameSession::render(const gpu::CameraGpu& camera, const FrameSettings& settings) {
    drain();
    renderer.single.keepImage = false;
    record(camera, settings, renderer.single);
    return collectFrame(ctx, renderer.single);
}

void FrameSession::collectOldest() {
    const size_t i = inFlight_.front();
    inFlight_.pop_front();
    finished_.push_back(collectFrame(ctx, slots_[i]));
}

void FrameSession::submit(const gpu::CameraGpu& camera, const FrameSettings& settings, bool keepImage) {
    const size_t wanted = std::clamp<size_t>(settings.framesInFlight, 1, kMaxFramesInFlight);
    if (slots_.size() != wanted) { // made on the first frame, again when the setting changes
        drain();
        for (FrameSlot& slot : slots_) destroyFrameSlot(ctx, slot);
        slots_.clear();
        for (size_t i = 0; i < wanted; ++i) slots_.push_back(createFrameSlot(ctx));
    }
    // The slot after the newest in flight; its frame (the oldest) is collected first when busy.
    const size_t i = inFlight_.empty() ? 0 : (inFlight_.back() + 1) % slots_.size();
    while (slots_[i].submission) collectOldest();
    slots_[i].keepImage = keepImage;
    record(camera, settings, slots_[i]);
    inFlight_.push_back(i);
}

std::vector<FrameStats> FrameSession::finished() {
    std::vector<FrameStats> out;
    out.swap(finished_);
    return out;
}

void FrameSession::drain() {
    while (!inFlight_.empty()) collectOldest();
}

FrameStats FrameSession::trace(const std::vector<gpu::Ray>& rays, const FrameSettings& settings) {
    drain();
    if (centre_ != origin) recentreAt(origin); // the rays are relative to the scene's origin
    Tracer& t = tracerFor(settings);
    FrameStats build;
    if (t.stale()) build = buildAlone(t);
    t.prepare(settings, uint32_t(rays.size()), build);
    if (query.count != rays.size() || queryRays != &rays) { // upload once per ray set
        vkDeviceWaitIdle(ctx.device);
        destroyRayQuery(ctx, query);
        query = createRayQuery(ctx, uint32_t(rays.size()));
        uploadVector(ctx, query.rays, rays);
        queryRays = &rays;
    }
    FrameStats stats;
    traceQuery(ctx, renderer, t, query, false, &stats);
    stats.treelets = t.treelets();
    stats.treeletCpuMs = build.treeletCpuMs;
    stats.sahCpuMs = build.sahCpuMs;
    stats.recentres = recentres_;
    return stats;
}

std::vector<gpu::Hit> FrameSession::traceHits(const std::vector<gpu::Ray>& rays, const FrameSettings& settings) {
    trace(rays, settings);
    std::vector<gpu::Hit> hits = readbackVector<gpu::Hit>(ctx, query.hits, query.count);
    queryRays = nullptr; // `rays` may go before the next set comes at its address: upload that one anew
    return hits;
}

} // namespace canopy
