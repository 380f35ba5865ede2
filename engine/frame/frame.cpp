#include "frame.h"
#include <algorithm>
#include <cmath>
#include <cstring>
#include "core/error.h"
#include "core/scope_exit.h"
#include "scene/emissive_lights.h"
#include "shaders/shared/lbvh_args.h"
#include "tracers.h"
#include "zorder.h"

namespace canopy {

GpuScene createGpuScene(const VulkanContext& ctx, const Scene& scene) {
    GpuScene g;
    try {
        g.triangleCount = uint32_t(scene.triangles.size());
        g.lightCount = uint32_t(scene.lights.size());
        g.features = scene.features;
        g.triangles = createBuffer(ctx, scene.triangles.size() * sizeof(gpu::Triangle), "triangles");
        g.materials = createBuffer(ctx, scene.materials.size() * sizeof(gpu::Material), "materials");
        uploadVector(ctx, g.triangles, scene.triangles);
        uploadVector(ctx, g.materials, scene.materials);
        uploadIfAny(ctx, g.lights, scene.lights, "lights"); // none with --environment none or a map, where the scene has none
        uploadIfAny(ctx, g.normals, scene.normals, "vertex normals");
        uploadIfAny(ctx, g.uv0, scene.uv0, "texcoords 0");
        uploadIfAny(ctx, g.uv1, scene.uv1, "texcoords 1");
        uploadIfAny(ctx, g.colors, scene.colors, "vertex colours");
        if (scene.features.normalTextures) uploadIfAny(ctx, g.tangents, scene.tangents, "vertex tangents");
        uploadIfAny(ctx, g.textures, scene.textures, "textures");
        uploadIfAny(ctx, g.texels, scene.texels, "texels");
        g.environmentKind = scene.environment.kind;
        if (scene.environment.kind == EnvironmentKind::Map) {
            uploadIfAny(ctx, g.environment, scene.environment.radiance, "environment map");
            uploadIfAny(ctx, g.environmentRows, scene.environment.rowCdf, "environment row CDF");
            uploadIfAny(ctx, g.environmentTexels, scene.environment.texelCdf, "environment texel CDF");
        }
        const std::vector<gpu::EmissiveTriangle> emissive = emissiveLightTable(scene);
        g.emissiveCount = uint32_t(emissive.size());
        uploadIfAny(ctx, g.emissiveTriangles, emissive, "emissive triangles");
        g.shadowsPerSlot = g.lightCount + (g.environmentKind != EnvironmentKind::None ? 1u : 0u) + (g.emissiveCount ? 1u : 0u);
        gpu::SceneRefs refs{};
        refs.triangles = g.triangles.address;
        refs.materials = g.materials.address;
        refs.lights = g.lights.address;
        refs.normals = g.normals.address;
        refs.uv0 = g.uv0.address;
        refs.uv1 = g.uv1.address;
        refs.colors = g.colors.address;
        refs.textures = g.textures.address;
        refs.texels = g.texels.address;
        refs.tangents = g.tangents.address;
        refs.triangleCount = g.triangleCount;
        refs.lightCount = g.lightCount;
        refs.environment = g.environment.address;
        refs.environmentRows = g.environmentRows.address;
        refs.environmentTexels = g.environmentTexels.address;
        refs.emissiveTriangles = g.emissiveTriangles.address;
        refs.environmentWidth = scene.environment.kind == EnvironmentKind::Map ? scene.environment.width : 0;
        refs.environmentHeight = scene.environment.kind == EnvironmentKind::Map ? scene.environment.height : 0;
        refs.emissiveCount = g.emissiveCount;
        g.refs = createBuffer(ctx, sizeof(refs), "scene refs");
        uploadBuffer(ctx, g.refs, &refs, sizeof(refs));
    } catch (...) {
        destroyGpuScene(ctx, g);
        throw;
    }
    return g;
}

void destroyGpuScene(const VulkanContext& ctx, GpuScene& g) {
    for (GpuBuffer* b : {&g.triangles, &g.materials, &g.lights, &g.normals, &g.uv0, &g.uv1, &g.colors, &g.textures,
                         &g.texels, &g.tangents, &g.environment, &g.environmentRows, &g.environmentTexels,
                         &g.emissiveTriangles, &g.refs})
        destroyBuffer(ctx, *b);
    g = GpuScene{};
}

ShadeVariant shadeVariant(const GpuScene& s) {
    ShadeVariant v;
    v.textures = s.features.textures;
    v.vertexColors = s.features.vertexColors;
    v.normals = s.features.normals;
    v.reflection = s.features.reflection;
    v.transmission = s.features.transmission;
    v.emissive = s.features.emissive;
    v.normalTextures = s.features.normalTextures;
    v.occlusion = s.features.occlusion;
    v.specular = s.features.specular;
    v.clearcoat = s.features.clearcoat;
    v.volume = s.features.volume;
    v.blend = s.features.alphaBlend;
    v.shadows = s.features.shadowTransmit ? 1u : 0u;
    v.lightCount = s.lightCount;
    v.environment = s.environmentKind;
    v.emissiveLights = s.emissiveCount > 0;
    v.shadowsPerSlot = s.shadowsPerSlot;
    return v;
}

bool triangleFlags(const GpuScene& s) { return s.features.alphaMask || s.features.cullBack || s.features.shadowTransmit; }

UploadedBvh uploadBvh(const VulkanContext& ctx, const reference::Bvh& bvh) {
    UploadedBvh u;
    OnFailure release([&] { destroyUploadedBvh(ctx, u); });
    u.triangles = uint32_t(bvh.primIndices.size());
    for (const gpu::BvhLeaf& leaf : bvh.leaves) u.maxLeafSize = std::max(u.maxLeafSize, leaf.count);
    u.nodes = createBuffer(ctx, bvh.nodes.size() * sizeof(gpu::BvhNode), "bvh nodes");
    u.leaves = createBuffer(ctx, bvh.leaves.size() * sizeof(gpu::BvhLeaf), "bvh leaves");
    u.prims = createBuffer(ctx, bvh.primIndices.size() * sizeof(uint32_t), "bvh prim indices");
    u.header = createBuffer(ctx, sizeof(gpu::LbvhHeader), "bvh header");
    uploadVector(ctx, u.nodes, bvh.nodes);
    uploadVector(ctx, u.leaves, bvh.leaves);
    uploadVector(ctx, u.prims, bvh.primIndices);
    gpu::LbvhHeader h{};
    h.leafCount = uint32_t(bvh.leaves.size());
    h.nodeCount = uint32_t(bvh.nodes.size());
    h.root = bvh.root;
    h.primCount = u.triangles;
    h.boundsMin = bvh.boundsMin;
    h.boundsMax = bvh.boundsMax;
    uploadBuffer(ctx, u.header, &h, sizeof(h));
    return u;
}

void destroyUploadedBvh(const VulkanContext& ctx, UploadedBvh& u) {
    for (GpuBuffer* b : {&u.nodes, &u.leaves, &u.prims, &u.header}) destroyBuffer(ctx, *b);
    u = UploadedBvh{};
}

BvhView viewOf(const UploadedBvh& u) {
    return BvhView{u.nodes.address, u.leaves.address, u.prims.address, u.header.address, u.triangles, u.maxLeafSize};
}

FrameTargets createFrameTargets(const VulkanContext& ctx, uint32_t width, uint32_t height, uint32_t lightCount) {
    FrameTargets t;
    OnFailure release([&] { destroyFrameTargets(ctx, t); });
    t.width = width;
    t.height = height;
    t.lightCount = lightCount;
    // At least one entry, so that a scene with no light still has its (always inactive) shadow buffers.
    uint64_t pixels = uint64_t(width) * height, shadows = pixels * std::max(lightCount, 1u);
    if (shadows > 0xFFFFFFFFull) throw Error("image of " + std::to_string(width) + "x" + std::to_string(height) +
                                             " with " + std::to_string(lightCount) + " lights: too many shadow rays for one frame");
    t.rays = createBuffer(ctx, pixels * sizeof(gpu::Ray), "eye rays");
    t.hits = createBuffer(ctx, pixels * sizeof(gpu::Hit), "eye hits");
    t.shadowRays = createBuffer(ctx, shadows * sizeof(gpu::Ray), "shadow rays");
    t.shadowHits = createBuffer(ctx, shadows * sizeof(gpu::Hit), "shadow hits");
    t.shadowContribution = createBuffer(ctx, shadows * sizeof(glm::vec3), "shadow contributions");
    t.image = createBuffer(ctx, pixels * sizeof(uint32_t), "image");
    t.sum = createBuffer(ctx, 2 * pixels * sizeof(glm::vec3), "radiance sum"); // sums, then their compensations (accumulate.comp)
    t.counters = createBuffer(ctx, sizeof(gpu::FrameCounters), "frame counters");
    t.states = createBuffer(ctx, pixels * sizeof(gpu::PathState), "ray slots");
    t.live = createBuffer(ctx, kMaxShadeIterations * sizeof(uint32_t), "live slots per iteration");
    t.liveSlots = createBuffer(ctx, 2 * pixels * sizeof(uint32_t), "live slot lists");
    t.liveGrids = createBuffer(ctx, kMaxShadeIterations * gpu::kLiveGridWords * sizeof(uint32_t), "live slot grids");
    t.pixelOfRayHost = zorderPixels(width, height);
    t.pixelOfRay = createBuffer(ctx, pixels * sizeof(uint32_t), "pixel of eye ray (z-order)");
    uploadVector(ctx, t.pixelOfRay, t.pixelOfRayHost);
    return t;
}

void destroyFrameTargets(const VulkanContext& ctx, FrameTargets& t) {
    for (GpuBuffer* b : {&t.rays, &t.hits, &t.shadowRays, &t.shadowHits, &t.shadowContribution, &t.image, &t.counters,
                         &t.pixelOfRay, &t.states, &t.pending, &t.live, &t.liveSlots, &t.liveGrids, &t.bounceRays, &t.bounceHits,
                         &t.linear, &t.sum})
        destroyBuffer(ctx, *b);
    t = FrameTargets{};
}

// The slot's read-back: the frame's counters, then the tracer's, then the live count per iteration.
constexpr VkDeviceSize kTracerAt = sizeof(gpu::FrameCounters);
constexpr VkDeviceSize kLiveAt = kTracerAt + kTracerResultBytes;

// Pairs of a frame of the stack traversal at depth 4; a frame that times more passes (the treelet
// rounds, a deeper ray stack) grows its timer once (engine/core/pass_timer.h).
static PassTimer createFrameTimer(const VulkanContext& ctx) { return createPassTimer(ctx, 256); }

FrameSlot createFrameSlot(const VulkanContext& ctx) {
    FrameSlot s;
    OnFailure release([&] { destroyFrameSlot(ctx, s); });
    s.timer = createFrameTimer(ctx);
    if (s.timer.timestamps) {
        VkQueryPoolCreateInfo info{VK_STRUCTURE_TYPE_QUERY_POOL_CREATE_INFO};
        info.queryType = VK_QUERY_TYPE_TIMESTAMP;
        info.queryCount = 2;
        vkCheck(vkCreateQueryPool(ctx.device, &info, nullptr, &s.span), "vkCreateQueryPool");
    }
    s.results = createReadbackBuffer(ctx, kLiveAt + kMaxShadeIterations * sizeof(uint32_t), "frame results readback");
    return s;
}

void destroyFrameSlot(const VulkanContext& ctx, FrameSlot& s) {
    if (s.submission) {
        try { // a frame still in flight: its results are dropped, its command buffer and fence kept
            waitFor(ctx, s.submission);
        } catch (const std::exception&) {
        }
    }
    destroyBuffer(ctx, s.results);
    destroyBuffer(ctx, s.image);
    if (s.span) vkDestroyQueryPool(ctx.device, s.span, nullptr);
    destroyPassTimer(ctx, s.timer);
    s = FrameSlot{};
}

Renderer createRenderer(const VulkanContext& ctx) {
    Renderer r;
    OnFailure release([&] { destroyRenderer(ctx, r); });
    r.programs = createFramePrograms(ctx);
    r.timer = createFrameTimer(ctx);
    r.visitCounters = createBuffer(ctx, sizeof(gpu::TraversalCounters), "visit counters");
    r.single = createFrameSlot(ctx);
    return r;
}

void destroyRenderer(const VulkanContext& ctx, Renderer& r) {
    destroyFrameSlot(ctx, r.single);
    destroyBuffer(ctx, r.visitCounters);
    destroyFramePrograms(ctx, r.programs);
    destroyPassTimer(ctx, r.timer);
}

uint32_t loopSafeSteps(const VulkanContext& ctx, uint32_t maxLeafSize) {
    if (ctx.limits.shaderLoopLimit == 0) return UINT32_MAX;
    // Lanes of a subgroup run their loops together: the loop count is the busiest lane's, each of
    // its steps at most one node iteration, one of an enclosing loop (the treelet kernel's
    // while-while) and maxLeafSize triangle iterations; 64 to spare.
    return (ctx.limits.shaderLoopLimit - 64) / (2 + std::max(maxLeafSize, 1u));
}

uint32_t traversalStepCap(const VulkanContext& ctx, const BvhView& bvh) {
    // The stack traversal enters every node and leaf at most once per ray; a tree over N
    // triangles has at most N leaves and N-1 nodes.
    return std::min(4u * bvh.maxTriangles + 16u, loopSafeSteps(ctx, bvh.maxLeafSize));
}

static void throwOnErrorFlags(const VulkanContext& ctx, const gpu::FrameCounters& out) {
    if (out.errorFlags & gpu::kErrorStepCap)
        throw Error(ctx.limits.shaderLoopLimit
                        ? "traversal ran past its step cap, which this driver's shader loop limit sets (" +
                              std::to_string(ctx.limits.shaderLoopLimit) +
                              " iterations per invocation; lavapipe); --traversal treelet splits the work; frame abandoned"
                        : std::string("traversal ran past its step cap (a malformed BVH?); frame abandoned"));
    if (out.errorFlags & gpu::kErrorStackOverflow)
        throw Error("traversal stack overflowed (BVH deeper than " + std::to_string(gpu::kStackSize) + ")");
    if (out.errorFlags & gpu::kErrorTreeletBounds)
        throw Error("treelet traversal: a work queue, ray id, treelet index or round count outside its range (a "
                    "malformed treelet layout?); frame abandoned");
    if (out.errorFlags & gpu::kErrorTreeletUnfinished)
        throw Error("treelet traversal: rays still unfinished after every recorded round and tail dispatch (a "
                    "malformed treelet layout?); frame abandoned");
}

static void checkErrorFlags(const VulkanContext& ctx, const GpuBuffer& counters, gpu::FrameCounters& out) {
    readbackBuffer(ctx, counters, &out, sizeof(out));
    throwOnErrorFlags(ctx, out);
}

/// The ray stack's levels a frame needs: only transmission and BLEND store a ray (the refraction or
/// continuation waits while the reflection goes first), at most one per depth below the maximum.
static uint32_t pendingLevelsFor(const ShadeVariant& v, uint32_t depth) { return v.stack() ? depth : 0u; }

/// Iterations that no slot can outlast: one per ray of the slot's tree (a chain without
/// transmission, a binary tree with it).
static uint32_t iterationBound(const ShadeVariant& v, uint32_t depth) {
    if (!v.reflection && !v.stack()) return 1;
    if (!v.stack()) return depth + 1;
    return std::min<uint32_t>((2u << depth) - 1u, kMaxShadeIterations);
}

void submitFrame(const VulkanContext& ctx, Renderer& r, const GpuScene& s, Tracer& tracer, FrameTargets& t,
                 const gpu::CameraGpu& camera, const FrameSettings& settings, FrameSlot& slot,
                 const std::function<void(VkCommandBuffer)>& build) {
    if (slot.submission) throw Error("submitFrame: the frame slot still has a frame in flight");
    if (camera.width != t.width || camera.height != t.height) throw Error("renderFrame: camera and targets differ in size");
    if (s.shadowsPerSlot != t.lightCount) throw Error("renderFrame: targets sized for another light count");
    if (settings.depth > kMaxDepth) throw Error("--depth " + std::to_string(settings.depth) + ": at most " + std::to_string(kMaxDepth));
    if (settings.spp < 1 || settings.spp > kMaxSamplesPerPixel)
        throw Error("--spp " + std::to_string(settings.spp) + ": outside [1, " + std::to_string(kMaxSamplesPerPixel) + "]");
    const uint32_t pixels = t.width * t.height;
    ShadeVariant variant = shadeVariant(s);
    if (variant.shadows != 0 && settings.opaqueShadows) variant.shadows = 2;
    const uint32_t levels = pendingLevelsFor(variant, settings.depth);
    const bool bounces = variant.reflection || variant.stack();
    if (bounces && !t.bounceRays.buffer) t.bounceRays = createBuffer(ctx, uint64_t(pixels) * sizeof(gpu::Ray), "bounce rays");
    // Bounce hits; also the eye hits of samples after the first, so that t.hits keeps the first
    // sample's (the pixel centres' when the frame starts the sum: what the AOVs write).
    if ((bounces || settings.spp > 1) && !t.bounceHits.buffer)
        t.bounceHits = createBuffer(ctx, uint64_t(pixels) * sizeof(gpu::Hit), "bounce hits");
    if (levels > t.pendingLevels) {
        destroyBuffer(ctx, t.pending);
        t.pending = createBuffer(ctx, uint64_t(levels) * pixels * sizeof(gpu::PendingRay), "ray stack");
        t.pendingLevels = levels;
    }
    // The frame records into its slot's timer (the passes and the tracer take the renderer's).
    std::swap(r.timer, slot.timer);
    ScopeExit restoreTimer([&] { std::swap(r.timer, slot.timer); });
    VkCommandBuffer cmd = beginCommands(ctx);
    bool submitted = false; // a failure while recording gives the command buffer back
    ScopeExit dropCommands([&] { if (!submitted) discardCommands(ctx, cmd); });
    // Behind the frame before (frames in flight share the targets): everything it did is done and
    // visible before this one starts.
    VkMemoryBarrier behind{VK_STRUCTURE_TYPE_MEMORY_BARRIER};
    behind.srcAccessMask = VK_ACCESS_MEMORY_WRITE_BIT;
    behind.dstAccessMask = VK_ACCESS_MEMORY_READ_BIT | VK_ACCESS_MEMORY_WRITE_BIT;
    vkCmdPipelineBarrier(cmd, VK_PIPELINE_STAGE_ALL_COMMANDS_BIT, VK_PIPELINE_STAGE_ALL_COMMANDS_BIT, 0, 1, &behind, 0, nullptr,
                         0, nullptr);
    resetPassTimer(cmd, r.timer);
    if (slot.span) {
        vkCmdResetQueryPool(cmd, slot.span, 0, 2);
        vkCmdWriteTimestamp(cmd, VK_PIPELINE_STAGE_TOP_OF_PIPE_BIT, slot.span, 0);
    }
    vkCmdFillBuffer(cmd, t.counters.buffer, 0, VK_WHOLE_SIZE, 0);
    vkCmdFillBuffer(cmd, t.live.buffer, 0, VK_WHOLE_SIZE, 0);
    tracer.recordBegin(cmd);
    computeBarrier(cmd);
    if (build) build(cmd);

    gpu::RaygenArgs raygen{};
    raygen.camera = camera;
    raygen.rays = t.rays.address;
    raygen.pixelOfRay = settings.zorder ? t.pixelOfRay.address : 0;
    raygen.states = t.states.address;
    t.zorder = settings.zorder;

    gpu::ShadeArgs shade{};
    shade.scene = s.refs.address;
    shade.states = t.states.address;
    shade.nextRays = bounces ? t.bounceRays.address : 0;
    shade.pending = levels ? t.pending.address : 0;
    shade.shadowRays = t.shadowRays.address;
    shade.shadowHits = t.shadowHits.address;
    shade.shadowContribution = t.shadowContribution.address;
    shade.counters = t.counters.address;
    shade.live = t.live.address;
    shade.slotCount = pixels;
    shade.maxDepth = settings.depth;
    shade.minWeight = settings.minWeight;
    shade.ambient = settings.ambient;
    shade.slotLists = t.liveSlots.address;
    // Ray cones: the angle one pixel subtends at the eye (Akenine-Moller et al. 2019, eq. 30);
    // none for the parallel rays of an orthographic camera.
    shade.coneSpread = camera.orthographic ? 0.0f : std::atan(2.0f * camera.tanHalfFov / float(t.height));

    gpu::AccumulateArgs accumulate{};
    accumulate.states = t.states.address;
    accumulate.shadowHits = t.shadowHits.address;
    accumulate.shadowContribution = t.shadowContribution.address;
    accumulate.pixelOfRay = raygen.pixelOfRay;
    accumulate.sum = t.sum.address;
    accumulate.slotCount = pixels;
    accumulate.lightCount = s.shadowsPerSlot;
    accumulate.shadows = variant.shadows;

    // The sum goes on from the samples of the frames before (recorded before this one, so run
    // before it) or restarts; a sum of slot.accumulationCap samples takes no more.
    if (!slot.accumulate) t.samplesInSum = 0;
    const uint32_t firstSample = t.samplesInSum;
    const uint32_t samples = std::min(settings.spp, slot.accumulationCap - std::min(firstSample, slot.accumulationCap));

    // Bulk synchronous and driven by the GPU: every live slot's ray is traced, shaded (which
    // writes its shadow rays and its next ray, and lists the slot when it has one), its shadow
    // rays traced; live_dispatch sizes the next iteration's grids and launches from the list's
    // length. The host records `bound` iterations without waiting; one past the last live ray
    // dispatches empty grids. Each sample runs the whole ray stack again from its own eye rays,
    // then adds its radiance to the pixels' sums.
    const uint32_t bound = iterationBound(variant, settings.depth);
    const VkDeviceSize gridBytes = gpu::kLiveGridWords * sizeof(uint32_t);
    for (uint32_t sample = 0; sample < samples; ++sample) {
        if (sample > 0) { // the live counts start again (the sample before has read its own)
            vkCmdFillBuffer(cmd, t.live.buffer, 0, VK_WHOLE_SIZE, 0);
            computeBarrier(cmd);
        }
        raygen.sampleIndex = firstSample + sample;
        recordRaygen(ctx, cmd, r.timer, r.programs, raygen);
        for (uint32_t iteration = 0; iteration < bound; ++iteration) {
            TraceRays rays{iteration == 0 ? t.rays.address : t.bounceRays.address,
                           iteration == 0 && sample == 0 ? t.hits.address : t.bounceHits.address, pixels};
            rays.counters = t.counters.address;
            rays.trace = 2 * iteration;
            if (iteration > 0) { // the slots iteration - 1 listed
                rays.ids = t.liveSlots.address + ((iteration - 1) & 1u) * uint64_t(pixels) * sizeof(uint32_t);
                rays.liveCount = t.live.address + (iteration - 1) * sizeof(uint32_t);
                rays.grid = {t.liveGrids.buffer, iteration * gridBytes};
                rays.launch = {t.liveGrids.buffer, iteration * gridBytes + 6 * sizeof(uint32_t)};
            }
            TraceRays shadows = rays;
            shadows.rays = t.shadowRays.address;
            shadows.hits = t.shadowHits.address;
            shadows.count = pixels * s.shadowsPerSlot;
            shadows.raysPerId = s.shadowsPerSlot;
            shadows.anyHit = true;
            shadows.trace = 2 * iteration + 1;
            if (iteration > 0) {
                shadows.grid.offset += 3 * sizeof(uint32_t);
                shadows.launch.offset += 3 * sizeof(uint32_t);
            }
            tracer.recordTrace(cmd, rays);
            shade.rays = rays.rays;
            shade.hits = rays.hits;
            shade.iteration = iteration;
            shade.foldShadows = iteration > 0 ? 1u : 0u;
            recordShade(ctx, cmd, r.timer, r.programs, variant, shade, rays.grid);
            if (iteration + 1 < bound) {
                gpu::LiveDispatchArgs next{t.live.address, t.liveGrids.address, iteration, s.shadowsPerSlot, gpu::kWorkgroupSize,
                                           uint32_t(std::min<uint64_t>(ctx.limits.maxLaunchWidth, UINT32_MAX))};
                recordLiveDispatch(ctx, cmd, r.timer, r.programs, next);
            }
            if (s.shadowsPerSlot > 0) tracer.recordTrace(cmd, shadows); // no light at all: no shadow ray
        }
        accumulate.restart = firstSample + sample == 0 ? 1u : 0u;
        recordAccumulate(ctx, cmd, r.timer, r.programs, accumulate);
    }
    t.samplesInSum = firstSample + samples;

    gpu::ResolveArgs resolve{};
    resolve.sum = t.sum.address;
    resolve.image = t.image.address;
    resolve.counters = t.counters.address;
    resolve.pixelCount = pixels;
    resolve.sampleScale = sampleScale(t.samplesInSum);
    resolve.exposureScale = exposureScale(settings.exposure);
    if (settings.linearImage && !t.linear.buffer)
        t.linear = createBuffer(ctx, uint64_t(pixels) * sizeof(glm::vec3), "linear image");
    resolve.linear = settings.linearImage ? t.linear.address : 0;
    recordResolve(ctx, cmd, r.timer, r.programs, ResolveVariant{settings.toneMap, settings.linearImage}, resolve);
    if (slot.span) vkCmdWriteTimestamp(cmd, VK_PIPELINE_STAGE_BOTTOM_OF_PIPE_BIT, slot.span, 1);

    // The frame's results come back with it: no readback submission after the frame.
    if (bound > 1) { // the iterations that had live rays
        VkBufferCopy region{0, kLiveAt, (bound - 1) * sizeof(uint32_t)};
        vkCmdCopyBuffer(cmd, t.live.buffer, slot.results.buffer, 1, &region);
    }
    VkBufferCopy countersRegion{0, 0, sizeof(gpu::FrameCounters)};
    vkCmdCopyBuffer(cmd, t.counters.buffer, slot.results.buffer, 1, &countersRegion);
    tracer.recordResults(cmd, slot.results, kTracerAt);
    if (slot.keepImage) {
        const VkDeviceSize bytes = VkDeviceSize(pixels) * sizeof(uint32_t);
        if (slot.image.size < bytes) {
            destroyBuffer(ctx, slot.image);
            slot.image = createReadbackBuffer(ctx, bytes, "frame image readback");
        }
        VkBufferCopy imageRegion{0, 0, bytes};
        vkCmdCopyBuffer(cmd, t.image.buffer, slot.image.buffer, 1, &imageRegion);
        slot.imageWidth = t.width;
        slot.imageHeight = t.height;
    }
    slot.partial = FrameStats{};
    slot.partial.primaryRays = uint64_t(pixels) * samples;
    slot.partial.samples = t.samplesInSum;
    slot.bound = bound;
    slot.tracer = &tracer;
    submitted = true;
    slot.submission = submitNoWait(ctx, cmd);
}

FrameStats collectFrame(const VulkanContext& ctx, FrameSlot& slot) {
    waitFor(ctx, slot.submission);
    FrameStats stats = slot.partial;
    const char* results = static_cast<const char*>(slot.results.mapped);
    // Iteration k + 1 ran when live[k] > 0.
    const uint32_t* live = reinterpret_cast<const uint32_t*>(results + kLiveAt);
    stats.shadeIterations = 1;
    while (stats.shadeIterations < slot.bound && live[stats.shadeIterations - 1] > 0) ++stats.shadeIterations;
    if (slot.tracer) slot.tracer->readResults(results + kTracerAt, stats);
    slot.tracer = nullptr;
    stats.passes = slot.prefix.passes;
    stats.gpuMs = slot.prefix.gpuMs;
    stats.treeletCpuMs = slot.prefix.treeletCpuMs;
    stats.sahCpuMs = slot.prefix.sahCpuMs;
    stats.treelets = slot.prefix.treelets;
    stats.recentres = slot.prefix.recentres;
    stats.recordMs = slot.prefix.recordMs;
    const double prefixMs = slot.prefix.gpuMs; // a build run before the frame, alone
    slot.prefix = FrameStats{};
    for (const PassTime& p : readPassTimes(ctx, slot.timer)) {
        stats.passes.push_back(p);
        stats.gpuMs += p.ms;
    }
    if (slot.span) {
        uint64_t stamps[2] = {0, 0};
        vkCheck(vkGetQueryPoolResults(ctx.device, slot.span, 0, 2, sizeof(stamps), stamps, 8,
                                      VK_QUERY_RESULT_64_BIT | VK_QUERY_RESULT_WAIT_BIT),
                "vkGetQueryPoolResults");
        stats.gpuSpanMs = prefixMs + timestampMs(ctx, stamps[0], stamps[1]);
    }
    if (slot.keepImage) {
        auto image = std::make_shared<Image8>();
        image->width = slot.imageWidth;
        image->height = slot.imageHeight;
        image->rgba.resize(size_t(slot.imageWidth) * slot.imageHeight * 4);
        std::memcpy(image->rgba.data(), slot.image.mapped, image->rgba.size());
        stats.image = std::move(image);
    }
    gpu::FrameCounters counters{};
    std::memcpy(&counters, results, sizeof(counters));
    throwOnErrorFlags(ctx, counters);
    stats.shadowRays = counters.shadowRays;
    stats.reflectionRays = counters.reflectionRays;
    stats.refractionRays = counters.refractionRays;
    stats.nanPixels = counters.nanPixels;
    return stats;
}

FrameStats renderFrame(const VulkanContext& ctx, Renderer& r, const GpuScene& s, Tracer& tracer, FrameTargets& t,
                       const gpu::CameraGpu& camera, const FrameSettings& settings,
                       const std::function<void(VkCommandBuffer)>& build) {
    submitFrame(ctx, r, s, tracer, t, camera, settings, r.single, build);
    return collectFrame(ctx, r.single);
}

Image8 readFrameImage(const VulkanContext& ctx, const FrameTargets& t) {
    Image8 img;
    img.width = t.width;
    img.height = t.height;
    img.rgba.resize(size_t(t.width) * t.height * 4);
    readbackBuffer(ctx, t.image, img.rgba.data(), img.rgba.size());
    return img;
}

ImageF readFrameLinear(const VulkanContext& ctx, const FrameTargets& t) {
    if (!t.linear.buffer) throw Error("readFrameLinear: no frame ran with FrameSettings::linearImage");
    ImageF img;
    img.width = t.width;
    img.height = t.height;
    img.channels = 3;
    img.data.resize(size_t(t.width) * t.height * 3);
    readbackBuffer(ctx, t.linear, img.data.data(), img.data.size() * sizeof(float));
    return img;
}

/// Ray order to row-major pixel order: ray i's entry goes to pixel pixelOfRay[i].
template <class T>
static std::vector<T> readPerPixel(const VulkanContext& ctx, const FrameTargets& t, const GpuBuffer& perRay) {
    std::vector<T> rays = readbackVector<T>(ctx, perRay, size_t(t.width) * t.height);
    if (!t.zorder) return rays;
    std::vector<T> pixels(rays.size());
    for (size_t i = 0; i < rays.size(); ++i) pixels[t.pixelOfRayHost[i]] = rays[i];
    return pixels;
}

std::vector<gpu::Hit> readPrimaryHits(const VulkanContext& ctx, const FrameTargets& t) {
    return readPerPixel<gpu::Hit>(ctx, t, t.hits);
}

std::vector<gpu::Ray> readPrimaryRays(const VulkanContext& ctx, const FrameTargets& t) {
    return readPerPixel<gpu::Ray>(ctx, t, t.rays);
}

RayQuery createRayQuery(const VulkanContext& ctx, uint32_t count) {
    RayQuery q;
    q.count = count;
    q.rays = createBuffer(ctx, uint64_t(count) * sizeof(gpu::Ray), "query rays");
    q.hits = createBuffer(ctx, uint64_t(count) * sizeof(gpu::Hit), "query hits");
    q.counters = createBuffer(ctx, sizeof(gpu::FrameCounters), "query counters");
    q.results = createReadbackBuffer(ctx, kTracerResultBytes, "query results readback");
    return q;
}

void destroyRayQuery(const VulkanContext& ctx, RayQuery& q) {
    for (GpuBuffer* b : {&q.rays, &q.hits, &q.counters, &q.results}) destroyBuffer(ctx, *b);
    q = RayQuery{};
}

void traceQuery(const VulkanContext& ctx, Renderer& r, Tracer& tracer, RayQuery& q, bool anyHit, FrameStats* stats) {
    uint32_t n = q.count;
    VkCommandBuffer cmd = beginCommands(ctx);
    bool submitted = false; // a failure while recording gives the command buffer back
    ScopeExit dropCommands([&] { if (!submitted) discardCommands(ctx, cmd); });
    resetPassTimer(cmd, r.timer);
    vkCmdFillBuffer(cmd, q.counters.buffer, 0, VK_WHOLE_SIZE, 0);
    tracer.recordBegin(cmd);
    computeBarrier(cmd);
    TraceRays rays{q.rays.address, q.hits.address, n};
    rays.anyHit = anyHit;
    rays.counters = q.counters.address;
    tracer.recordTrace(cmd, rays);
    tracer.recordResults(cmd, q.results, 0);
    submitted = true;
    submitAndWait(ctx, cmd);
    FrameStats read;
    tracer.readResults(q.results.mapped, read);
    if (stats) {
        stats->passes = readPassTimes(ctx, r.timer);
        stats->gpuMs = 0.0;
        for (auto& p : stats->passes) stats->gpuMs += p.ms;
        stats->primaryRays = n;
        stats->queueRounds = read.queueRounds;
        stats->counters = read.counters;
    }
    gpu::FrameCounters c{};
    checkErrorFlags(ctx, q.counters, c);
}

std::vector<gpu::Hit> traceRays(const VulkanContext& ctx, Renderer& r, Tracer& tracer, const std::vector<gpu::Ray>& rays,
                                bool anyHit, FrameStats* stats) {
    RayQuery q = createRayQuery(ctx, uint32_t(rays.size()));
    ScopeExit release([&] { destroyRayQuery(ctx, q); });
    uploadVector(ctx, q.rays, rays);
    traceQuery(ctx, r, tracer, q, anyHit, stats);
    return readbackVector<gpu::Hit>(ctx, q.hits, rays.size());
}

} // namespace canopy
