// A scene on the GPU with its LBVH built there, traced through the session's own tracers
// (engine/frame/tracers.h: makeTracer over the scene's LbvhState), for tests.
#pragma once
#include <functional>
#include <memory>
#include "engine/frame/bvh_builder.h"
#include "engine/frame/camera.h"
#include "engine/frame/driver_tracer.h"
#include "engine/frame/session.h"
#include "engine/frame/tracers.h"
#include "engine/frame/treelet_tracer.h"

namespace canopy::test {

struct BuiltScene {
    VulkanContext* ctx = nullptr;
    Renderer renderer;
    GpuScene scene;
    LbvhState lbvh;
    BvhBuilder& builder = lbvh.builder;
    std::unique_ptr<Tracer> tracer;     ///< the traversal of the last use*() (stack at first)
    FrameSettings settings;             ///< what the tracer is prepared with (traversal, treelets, stats)
    ~BuiltScene();
    /// From now on, trace through the treelet traversal: the built tree read back, cut into
    /// treelets, the tracer made for batches of `batch` rays (0: all rays of a trace at once).
    void useTreelets(const TreeletSettings& settings, uint32_t batch, bool stats = false);
    /// From now on, trace through the driver's ray tracing: its structure built from the scene's
    /// triangles (one submit). Throws where the context has no ray tracing.
    void useDriver(bool fastBuild = false);
    /// Back to the stack traversal.
    void useStack();
    /// The tracer fitted to traces of `maxRays` rays with `settings` (the stats flag as given).
    Tracer& prepared(uint32_t maxRays, bool stats);
    /// The treelet traversal's own tracer and layout (after useTreelets and a prepare), else nullptr.
    TreeletTracer* treelets() { return treeletTracerOf(*tracer); }
    /// The driver's (after useDriver), else nullptr.
    DriverTracer* driver() { return driverTracerOf(*tracer); }
    std::vector<gpu::Hit> trace(const std::vector<gpu::Ray>& rays, bool anyHit, FrameStats* stats = nullptr,
                                bool countVisits = false) {
        Tracer& t = prepared(uint32_t(rays.size()), countVisits || settings.stats);
        return traceRays(*ctx, renderer, t, rays, anyHit, stats);
    }
    /// One frame (render) into targets of its own, made and released here: its image and stats;
    /// `alsoRead`, when given, reads more from the targets before they go (eye hits, linear image).
    struct Rendered {
        Image8 image;
        FrameStats stats;
    };
    Rendered renderFresh(const gpu::CameraGpu& camera, const FrameSettings& frame,
                         const std::function<void(const FrameTargets&)>& alsoRead = {});
    /// One frame as the session renders it, through the tracer of the last use*().
    FrameStats render(FrameTargets& targets, const gpu::CameraGpu& camera, FrameSettings frame) {
        frame.traversal = settings.traversal;
        frame.treelet = settings.treelet;
        Tracer& t = prepared(std::max(targets.width * targets.height, targets.width * targets.height * scene.shadowsPerSlot),
                             frame.stats);
        return renderFrame(*ctx, renderer, scene, t, targets, camera, frame);
    }

private:
    void use(Traversal traversal);
};

/// A session on the tests' lavapipe context of width x height, playing animation 0 where the scene
/// has one.
SessionOptions lavapipeSession(const Scene& scene, uint32_t width, uint32_t height);

/// The scene's first perspective camera (as `canopy render` picks it), else the default framing.
gpu::CameraGpu sceneCamera(const Scene& scene, uint32_t width, uint32_t height);

/// Uploads the scene and builds its tree on the GPU (one submit), on the test context.
std::unique_ptr<BuiltScene> buildOnGpu(const Scene& scene, const reference::LbvhOptions& options = {});

} // namespace canopy::test
