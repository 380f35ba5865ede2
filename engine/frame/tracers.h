// The session's tracers (the GPU-driven frame issue's tracer interface): one implementation per
// traversal, each owning its structure, when that structure is stale, its build and its stats:
//   StackTracer    the stack traversal of the GPU-built LBVH (or, --bvh ploc, of the GPU's PLOC tree)
//   TreeletTracing the treelet rounds over treelets cut on the host from that LBVH
//   DriverTracing  the driver's ray tracing over its own acceleration structure
// The session holds one, made for the settings' traversal (makeTracer), and never asks which: the
// frame (engine/frame/frame.cpp) hands each trace to it (recordTrace) and reads what it counted
// when the frame's fence signals (readResults). The LBVH is the session's (LbvhState): the stack
// and treelet tracers share its tree.
#pragma once
#include <memory>
#include <nlohmann/json.hpp>
#include "bvh_builder.h"
#include "frame.h"

namespace canopy {

/// The GPU-built tree (the LBVH, or the PLOC tree in the same buffers: builder.built says which)
/// and whether it matches the scene's triangles as they are now.
struct LbvhState {
    BvhBuilder builder;
    bool built = false;   ///< built for the scene as it is now
    uint64_t builds = 0;  ///< builds so far (a treelet cut remembers the build it was cut from)
};

/// What a tracer reaches: owned by the session, alive as long as the tracer.
struct TracerInputs {
    const VulkanContext* ctx = nullptr;
    Renderer* renderer = nullptr;
    const GpuScene* scene = nullptr;
    LbvhState* lbvh = nullptr;
    bool animated = false;  ///< the scene's triangles move: every frame builds again
};

class Tracer {
public:
    virtual ~Tracer() = default;
    virtual Traversal traversal() const = 0;
    /// The tree it walks (--bvh).
    virtual TreeKind tree() const { return TreeKind::Lbvh; }
    /// Remakes what depends on the settings and needs no built tree (the driver's build flag).
    virtual void fit(const FrameSettings&) {}
    /// The next trace needs a build first: never built, or an animated scene.
    virtual bool stale() const = 0;
    /// Whether the build may go in the frame's own command buffer; else the session submits it
    /// alone before the frame (the treelet cut reads the built tree back).
    virtual bool buildsInFrame() const { return true; }
    /// Records the structure's build from the scene's triangles as they are now (after animate).
    virtual void recordBuild(VkCommandBuffer cmd) = 0;
    /// Fits the tracer to the settings and to traces of at most maxRays rays, after the build (the
    /// treelet cut and its queues, made here when they change; the host time of a cut goes into
    /// stats.treeletCpuMs, that of a CPU tree build into stats.sahCpuMs). Before the frame or query is recorded.
    virtual void prepare(const FrameSettings& settings, uint32_t maxRays, FrameStats& stats) = 0;
    /// Before a frame's or query's first trace: the tracer's counters cleared.
    virtual void recordBegin(VkCommandBuffer) {}
    /// Records the trace of `rays` (timed as "traverse" or "traverse_shadow"); never submits or waits.
    virtual void recordTrace(VkCommandBuffer cmd, const TraceRays& rays) = 0;
    /// After the last trace: what the tracer counted, copied into `results` at `offset`
    /// (kTracerResultBytes at most).
    virtual void recordResults(VkCommandBuffer, const GpuBuffer& /*results*/, VkDeviceSize /*offset*/) {}
    /// When that frame's fence has signalled: its counts (stats.counters, stats.queueRounds).
    virtual void readResults(const void* /*results*/, FrameStats&) {}
    /// The stats' "bvh" object of the structure; `treelets` as the frame counted them.
    virtual nlohmann::json treeJson(uint32_t treelets) const = 0;
    /// The tree's shape and SAH cost (the LBVH read back; empty for the driver's structure).
    virtual reference::BvhStats treeStats() const { return {}; }
    /// Treelets of the current cut (0: no treelets).
    virtual uint32_t treelets() const { return 0; }
    /// Bytes of a structure the driver made (0: Canopy's LBVH, whose size the overlay reads back).
    virtual uint64_t driverBytes() const { return 0; }
};

/// The tree the settings ask for on a scene (animated or not): Auto resolved.
TreeKind treeFor(const FrameSettings& settings, bool animated);

/// The tracer for `traversal` over `tree`. Throws canopy::Error naming the device where the
/// driver's ray tracing is asked for and the context has none, for --bvh sah with another
/// traversal than the stack one or on an animated scene, and for --bvh ploc with the treelet or
/// driver traversal.
std::unique_ptr<Tracer> makeTracer(const TracerInputs& inputs, Traversal traversal, TreeKind tree = TreeKind::Lbvh);

struct TreeletTracer;
struct TreeletLayout;
struct DriverTracer;
/// The treelet traversal's own tracer and its layout inside `tracer` (their knobs and data, for
/// tests and measurements), or nullptr: another traversal, or not prepared yet.
TreeletTracer* treeletTracerOf(Tracer& tracer);
const TreeletLayout* treeletLayoutOf(Tracer& tracer);
/// The driver's tracer inside `tracer`, or nullptr.
DriverTracer* driverTracerOf(Tracer& tracer);

/// The stack traversal of a tree made elsewhere (an uploaded CPU tree in the tests): never stale,
/// nothing to build. `view` must outlive the tracer.
std::unique_ptr<Tracer> makeStackTracer(const VulkanContext& ctx, Renderer& renderer, const GpuScene& scene,
                                        const BvhView& view);

} // namespace canopy
