// The baseline GPU frame: the scene and its (CPU-built) LBVH uploaded once, then per frame
// raygen -> traverse -> shade -> traverse_shadow -> resolve, timed pass by pass.
#pragma once
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>
#include "core/gpu_buffer.h"
#include "core/compute_program.h"
#include "core/pass_timer.h"
#include "image/image.h"
#include "image/tonemap.h"
#include "passes/passes.h"
#include "reference/cpu_lbvh.h"
#include "scene/scene.h"
#include "shaders/shared/treelet_args.h"

namespace canopy {

/// Scene buffers, sized once per scene; the attribute arrays only where the scene has them.
/// `refs` holds every address (gpu::SceneRefs) for the passes that read several.
struct GpuScene {
    GpuBuffer triangles, materials, lights;
    GpuBuffer normals, uv0, uv1, colors, textures, texels, tangents;
    GpuBuffer environment, environmentRows, environmentTexels, emissiveTriangles; ///< the sampled lights (where used)
    GpuBuffer refs;
    uint32_t triangleCount = 0, lightCount = 0;
    EnvironmentKind environmentKind = EnvironmentKind::Sky; ///< Scene::environment's kind
    uint32_t emissiveCount = 0;   ///< emissive triangles sampled as lights (emissiveLightTable)
    /// Shadow entries per ray slot: one per light, then one for the environment and one for the
    /// emissive triangles where the scene has them (FrameTargets are sized by it).
    uint32_t shadowsPerSlot = 0;
    SceneFeatures features;
};

GpuScene createGpuScene(const VulkanContext& ctx, const Scene& scene);
void destroyGpuScene(const VulkanContext& ctx, GpuScene& gpuScene);

class Tracer; // engine/frame/tracers.h: the traversal a frame traces through

/// A binary tree on the GPU: the GPU build's buffers or an uploaded CPU tree. The root and counts
/// live in the header on the GPU (gpu::LbvhHeader).
struct BvhView {
    VkDeviceAddress nodes = 0, leaves = 0, prims = 0, header = 0;
    uint32_t maxTriangles = 0; ///< bounds the tree's size, for the traversal's step cap
    uint32_t maxLeafSize = 1;  ///< triangles per leaf at most (bounds a step's loop iterations)
};

/// The rays of one trace: rays [0, count) of `rays`, or the ray stack's live slots (their list
/// `ids` and its length on the GPU; entry i stands for raysPerId rays: id * raysPerId + k), their
/// hits into `hits` at the same index. A tracer records it into the frame's command buffer.
struct TraceRays {
    VkDeviceAddress rays = 0, hits = 0;
    uint32_t count = 0;               ///< rays; with ids, the most the list can name (x raysPerId)
    VkDeviceAddress ids = 0, liveCount = 0;
    uint32_t raysPerId = 1;
    /// The trace's place in its sample (2k: iteration k's rays, 2k + 1: their shadow rays): a tracer
    /// that learns per trace from the last frame (the treelet rounds ahead) keys on it, so that
    /// every sample of a frame (--spp) reads what the same trace needed.
    uint32_t trace = 0;
    IndirectGrid grid;                ///< with ids: live_dispatch's workgroup grid over the rays
    IndirectGrid launch;              ///< with ids: live_dispatch's ray launch size of the same rays
    bool anyHit = false;              ///< shadow rays: any hit ends the ray
    VkDeviceAddress counters = 0;     ///< the frame's counters (the traversals' error flags)
};

/// Bytes of a frame slot's read-back that a tracer's counters may take (Tracer::recordResults).
constexpr VkDeviceSize kTracerResultBytes = 16384;

/// A CPU-built tree uploaded as it is (the baseline that tests compare the GPU build with).
struct UploadedBvh {
    GpuBuffer nodes, leaves, prims, header;
    uint32_t triangles = 0, maxLeafSize = 1;
};
UploadedBvh uploadBvh(const VulkanContext& ctx, const reference::Bvh& bvh);
void destroyUploadedBvh(const VulkanContext& ctx, UploadedBvh& bvh);
BvhView viewOf(const UploadedBvh& bvh);

/// Per-resolution buffers, sized once per (width, height, shadow entries per slot: GpuScene::shadowsPerSlot). Each pixel owns a ray slot
/// (docs/shading.md): its current ray, hit, path state, shadow rays and, with transmission, its
/// ray stack (pendingLevels levels, made on the first frame that needs them); the image is per
/// pixel (row-major). With FrameSettings::zorder slot i is pixel pixelOfRay[i]
/// (engine/frame/zorder.h), else pixel i.
struct FrameTargets {
    uint32_t width = 0, height = 0, lightCount = 0; ///< lightCount: shadow entries per slot (GpuScene::shadowsPerSlot)
    GpuBuffer rays, hits, shadowRays, shadowHits, shadowContribution, image, counters;
    GpuBuffer states;                      ///< gpu::PathState per slot
    GpuBuffer bounceRays, bounceHits;      ///< the slots' rays after the eye rays (rays/hits keep those;
                                           ///< hits those of the frame's first sample, the AOVs')
    GpuBuffer pending;                     ///< gpu::PendingRay per slot and level
    uint32_t pendingLevels = 0;
    GpuBuffer live;                        ///< slots with a next ray, per iteration
    GpuBuffer liveSlots;                   ///< two lists of live slots (shade's slotLists), 2 x pixels
    GpuBuffer liveGrids;                   ///< per iteration the grids live_dispatch wrote (6 uint32)
    GpuBuffer pixelOfRay;                  ///< uint32 per ray: zorderPixels(width, height)
    GpuBuffer linear;                      ///< vec3 per pixel, with FrameSettings::linearImage (made on first use)
    GpuBuffer sum;                         ///< vec3 per pixel: the radiance summed over the samples, then per pixel its Kahan compensation (accumulate.comp)
    /// Samples in `sum`, as the frames recorded so far leave it (frames run in the order they were
    /// recorded, so the host's count is the GPU's); 0: the next frame restarts the sum.
    uint32_t samplesInSum = 0;
    std::vector<uint32_t> pixelOfRayHost;  ///< the same table on the host (readPrimaryHits/Rays)
    bool zorder = false;                   ///< set by renderFrame: the last frame's rays are in Z-order
};

FrameTargets createFrameTargets(const VulkanContext& ctx, uint32_t width, uint32_t height, uint32_t lightCount);
void destroyFrameTargets(const VulkanContext& ctx, FrameTargets& targets);

/// Canopy's stack or treelet traversal of its LBVH, the wide traversal of the 8-wide BVH collapsed
/// from its tree (engine/frame/wide_tracer.h), or the driver's ray tracing pipeline over its own
/// acceleration structure (the baseline). Driver stays last (the viewer hides it without ray tracing).
enum class Traversal { Stack, Treelet, Wide, Driver };

/// The tree the stack traversal walks: the LBVH the GPU builds (every frame of an animated scene),
/// a binned SAH tree built once on the CPU for a static scene (engine/reference/cpu_sah.h), or the
/// PLOC tree the GPU builds over the LBVH's leaves (engine/passes/ploc_build.h, as often as the LBVH),
/// or the H-PLOC tree, PLOC's clustering in one dispatch (engine/passes/hploc_build.h), or the SAH
/// tree with spatial splits (engine/reference/cpu_sbvh.cpp, static scenes, the stack traversal);
/// Auto (treeFor): the SBVH for a static scene's stack traversal, the SAH tree for its wide one,
/// else the LBVH.
enum class TreeKind { Auto, Lbvh, Sah, Ploc, Sbvh, Hploc };

/// The GPU-built trees that are not the LBVH (traced by the stack and wide traversals only).
inline bool clusteredTree(TreeKind t) { return t == TreeKind::Ploc || t == TreeKind::Hploc; }
inline const char* treeName(TreeKind t) {
    return t == TreeKind::Sah ? "sah" : t == TreeKind::Ploc ? "ploc" : t == TreeKind::Hploc ? "hploc" : t == TreeKind::Sbvh ? "sbvh" : t == TreeKind::Lbvh ? "lbvh" : "auto";
}

/// Tunables of the treelet traversal (DESIGN.md: --treelet-depth, --treelet-min, --batch, --ray-hash).
struct TreeletSettings {
    uint32_t depth = 4;       ///< a treelet root every `depth` levels of the LBVH (1..8)
    uint32_t minNodes = 8;    ///< treelets with fewer internal nodes merge into the one above
    uint32_t batch = 0;       ///< rays in flight per traversal (0: all rays of the pass at once)
    bool rayHash = false;     ///< sort rays by a hash of origin and direction within each treelet
    bool persistent = false;  ///< a fixed grid of workgroups pulls the round's queues from an atomic cursor
    bool fusedQueues = false; ///< flags, slots and work queues in one dispatch (queues.build) after the sort
    bool leafShuffle = false; ///< the subgroup pools its lanes' leaf triangles and intersects them with every lane
    bool operator==(const TreeletSettings&) const = default;
};

/// Iterations of the ray stack a frame may take at most: beyond it the frame reports an error.
constexpr uint32_t kMaxShadeIterations = 1024;
constexpr uint32_t kMaxDepth = 8;
/// --treelet-depth's upper bound (the tracer checks the device's shared memory again).
constexpr uint32_t kMaxTreeletDepth = 8;
/// --frames-in-flight's upper bound.
constexpr uint32_t kMaxFramesInFlight = 4;
/// --spp's upper bound: samples per pixel that one frame records (each a full ray stack).
constexpr uint32_t kMaxSamplesPerPixel = 4096;
/// Samples a pixel's sum accumulates at most: later frames add none and resolve the sum again
/// (the image has converged; FrameStats::samples stays here). As --spp's bound, so that one
/// frame of --spp N renders any accumulated image again.
constexpr uint32_t kMaxAccumulatedSamples = kMaxSamplesPerPixel;

struct FrameSettings {
    float ambient = 0.05f; ///< fraction of the albedo added everywhere (stands in for indirect light)
    uint32_t depth = 4;    ///< --depth: bounces at most (a ray of depth k spawns rays only when k < depth)
    float minWeight = 1e-4f; ///< rays and shadow contributions below this are never traced
    float exposure = 0.0f; ///< --exposure EV: the radiance times 2^EV before the tone mapping
    ToneMap toneMap = ToneMap::KhrNeutral; ///< --tonemap: the operator before the sRGB encode (engine/image/tonemap.h)
    /// --shadows opaque: shadow rays stop at transmissive and BLEND surfaces (else they cross them,
    /// attenuated by their transmittance: docs/shading.md "Shadow rays").
    bool opaqueShadows = false;
    /// resolve also writes each pixel's linear radiance, before exposure (FrameTargets::linear; render -o X.hdr).
    bool linearImage = false;
    Traversal traversal = Traversal::Stack;
    TreeKind tree = TreeKind::Auto; ///< --bvh (tracers.h: treeFor resolves Auto; docs/benchmarks.md measures it)
    TreeletSettings treelet;
    bool driverFastBuild = false; ///< --driver-build fast-build (else fast-trace): the driver's build flag
    bool zorder = true;    ///< eye rays in Z-order (Morton) pixel order
    bool stats = false;    ///< compile in the traversal counters (warp occupancy, nodes, leaves per ray)
    /// --spp: samples per pixel in one frame, each an eye ray at its own sub-pixel offset through
    /// the whole ray stack; their radiance is averaged before exposure (docs/shading.md).
    uint32_t spp = 1;
    /// Frames the host may have submitted before it waits for the oldest (FrameSession::submit).
    /// Two: the host records frame k+1 while the GPU runs frame k (docs/benchmarks.md measures 1 to 3).
    uint32_t framesInFlight = 2;
    bool operator==(const FrameSettings&) const = default; ///< FrameSession's accumulation restarts on any change
};

struct FrameStats {
    std::vector<PassTime> passes;
    double gpuMs = 0.0;                ///< the passes' times summed
    /// From the frame's first command to its last on the GPU: the passes and the barriers and
    /// idle time between them (0 where the device has no timestamps).
    double gpuSpanMs = 0.0;
    /// Host time to pose, build-record and record the frame up to its submission (FrameSession;
    /// waits for an older frame excluded, the treelet traversal's waits inside the frame included).
    double recordMs = 0.0;
    /// The frame's image, where it was submitted to keep it (FrameSession::submit's keepImage):
    /// frames in flight share their targets, so a frame read after the next one started needs its copy.
    std::shared_ptr<const Image8> image;
    uint64_t primaryRays = 0, shadowRays = 0, reflectionRays = 0, refractionRays = 0;
    uint32_t shadeIterations = 0;      ///< trace -> shade -> shadow iterations of the ray stack (the frame's last sample)
    uint32_t samples = 0;              ///< samples per pixel in the frame's image: its own and those accumulated before it
    uint32_t nanPixels = 0;            ///< pixels whose sum was NaN (never expected)
    uint32_t queueRounds = 0;          ///< treelet traversal: rounds over every ray kind
    gpu::TraversalCounters counters{}; ///< treelet traversal with FrameSettings::stats
    uint32_t treelets = 0;             ///< treelet traversal: treelets of the layout traced
    double treeletCpuMs = 0.0;         ///< host time to cut the treelets, when this frame did
    double sahCpuMs = 0.0;             ///< host time to build the --bvh sah tree (read back, build, upload), when this frame did
    uint32_t recentres = 0;            ///< the session's re-centrings up to this frame (FrameSession::centre)
};

/// The scene has alpha-masked or single-sided triangles: the traversals' variant that tests them.
bool triangleFlags(const GpuScene& scene);

/// The shade variant a scene selects (its features, its light count).
ShadeVariant shadeVariant(const GpuScene& scene);

/// What one frame in flight owns until the host collects it: its submission, its pass timer and
/// the read-back of its results (counters, visit counters, the live count per iteration), and
/// what collecting it needs. The frame's other buffers (FrameTargets) are shared: each frame
/// begins with a barrier behind the one before, so the GPU runs them one after the other while
/// the host records the next.
struct FrameSlot {
    InFlight submission;      ///< empty: the slot is free
    PassTimer timer;
    VkQueryPool span = VK_NULL_HANDLE; ///< two timestamps: the frame's first command and its last
    GpuBuffer results;        ///< host-visible: FrameCounters, TraversalCounters, live counts
    bool keepImage = false;   ///< set by the caller: the frame copies its image into `image`
    /// Set by the caller: the frame adds its samples to the targets' sum (FrameTargets::samplesInSum),
    /// continuing their sample sequence; else the sum restarts with sample 0.
    bool accumulate = false;
    uint32_t accumulationCap = kMaxAccumulatedSamples; ///< set by the caller: the most samples the sum takes
    GpuBuffer image;          ///< host-visible copy of the frame's image (made on first use)
    uint32_t imageWidth = 0, imageHeight = 0;
    FrameStats partial;       ///< what the host knew when it submitted (treelet rounds, iterations)
    FrameStats prefix;        ///< set by the caller: a build run before the frame (its passes go first)
    uint32_t bound = 1;       ///< iterations recorded; they ran while live[k] > 0
    Tracer* tracer = nullptr; ///< reads its counters from the results when the frame is collected
};
FrameSlot createFrameSlot(const VulkanContext& ctx);
void destroyFrameSlot(const VulkanContext& ctx, FrameSlot& slot);

/// The per-frame engine state: programs and timer (nothing allocated per frame), and the slot of
/// the frames that renderFrame runs alone.
struct Renderer {
    FramePrograms programs;
    PassTimer timer;
    GpuBuffer visitCounters;  ///< the stack traversal's counters with FrameSettings::stats
    FrameSlot single;
};

Renderer createRenderer(const VulkanContext& ctx);
void destroyRenderer(const VulkanContext& ctx, Renderer& renderer);

/// Records one frame into a command buffer of its own and submits it into `slot` (which must be
/// free) without waiting: every iteration of the ray stack is recorded ahead, sized on the GPU by
/// the live slots of the one before. `tracer` has been prepared for the frame's rays.
/// `build`, when given, is recorded first in the same command buffer (the per-frame rebuild).
void submitFrame(const VulkanContext& ctx, Renderer& renderer, const GpuScene& scene, Tracer& tracer,
                 FrameTargets& targets, const gpu::CameraGpu& camera, const FrameSettings& settings, FrameSlot& slot,
                 const std::function<void(VkCommandBuffer)>& build = {});
/// Waits for the slot's frame, reads its timers and results, frees the slot. Throws canopy::Error
/// when a traversal reported an error flag (step cap, stack overflow).
FrameStats collectFrame(const VulkanContext& ctx, FrameSlot& slot);

/// submitFrame into the renderer's own slot, then collectFrame: one frame, run alone.
FrameStats renderFrame(const VulkanContext& ctx, Renderer& renderer, const GpuScene& scene, Tracer& tracer,
                       FrameTargets& targets, const gpu::CameraGpu& camera, const FrameSettings& settings,
                       const std::function<void(VkCommandBuffer)>& build = {});

Image8 readFrameImage(const VulkanContext& ctx, const FrameTargets& targets);
/// The last frame's linear radiance, RGB per pixel row-major, before exposure and tone mapping; the
/// frame must have run with FrameSettings::linearImage (else canopy::Error).
ImageF readFrameLinear(const VulkanContext& ctx, const FrameTargets& targets);
/// The last frame's eye hits and rays in row-major pixel order (un-permuted from ray order when the
/// frame ran in Z-order); read targets.hits / targets.rays directly for the ray order.
std::vector<gpu::Hit> readPrimaryHits(const VulkanContext& ctx, const FrameTargets& targets);
std::vector<gpu::Ray> readPrimaryRays(const VulkanContext& ctx, const FrameTargets& targets);

/// Traces arbitrary rays (tests, bench): closest hit or any hit, through `tracer` (prepared for
/// them). `stats`, when given, receives the pass times, the rounds and the tracer's counters
/// (with FrameSettings::stats at its prepare).
std::vector<gpu::Hit> traceRays(const VulkanContext& ctx, Renderer& renderer, Tracer& tracer,
                                const std::vector<gpu::Ray>& rays, bool anyHit, FrameStats* stats = nullptr);

/// Rays traced without shading (bench ray sets), sized once: upload the rays, trace as often as
/// wanted, read the hits.
struct RayQuery {
    GpuBuffer rays, hits, counters;
    GpuBuffer results; ///< host-visible: the tracer's counters
    uint32_t count = 0;
};
RayQuery createRayQuery(const VulkanContext& ctx, uint32_t count);
void destroyRayQuery(const VulkanContext& ctx, RayQuery& query);
/// traceRays on the query's buffers (no allocation, no copies).
void traceQuery(const VulkanContext& ctx, Renderer& renderer, Tracer& tracer, RayQuery& query, bool anyHit,
                FrameStats* stats = nullptr);

/// Traversal step cap: generous for any valid tree, finite so that lavapipe (no watchdog) never
/// hangs, and on a driver with a shader loop limit low enough that the driver never ends the loop
/// first (an error instead of a silently shortened traversal).
uint32_t traversalStepCap(const VulkanContext& ctx, const BvhView& bvh);

/// Node steps one invocation may take, with up to maxLeafSize triangle tests each, before a
/// driver's shader loop limit could end its loops (UINT32_MAX: no limit).
uint32_t loopSafeSteps(const VulkanContext& ctx, uint32_t maxLeafSize);

} // namespace canopy
