#include "tracers.h"
#include <algorithm>
#include <chrono>
#include <cstring>
#include "core/error.h"
#include "driver_tracer.h"
#include "reference/cpu_sah.h"
#include "stats_json.h"
#include "treelet_tracer.h"
#include "treelets.h"
#include "wide_tracer.h"

namespace canopy {
namespace {

/// The stack traversal of one tree: its visit counters (with FrameSettings::stats) in the renderer's.
class StackTraversal {
public:
    StackTraversal(const VulkanContext& ctx, Renderer& renderer, const GpuScene& scene)
        : ctx_(ctx), renderer_(renderer), scene_(scene) {}
    void prepare(const FrameSettings& settings) { countVisits_ = settings.stats; }
    void recordBegin(VkCommandBuffer cmd) const {
        if (countVisits_) vkCmdFillBuffer(cmd, renderer_.visitCounters.buffer, 0, VK_WHOLE_SIZE, 0);
    }
    void recordTrace(VkCommandBuffer cmd, const BvhView& bvh, const TraceRays& rays) const {
        gpu::TraverseArgs a{};
        a.rays = rays.rays;
        a.hits = rays.hits;
        a.nodes = bvh.nodes;
        a.leaves = bvh.leaves;
        a.prims = bvh.prims;
        a.triangles = scene_.triangles.address;
        a.counters = rays.counters;
        a.header = bvh.header;
        a.stats = renderer_.visitCounters.address;
        a.scene = scene_.refs.address;
        a.rayCount = rays.count;
        a.stepCap = traversalStepCap(ctx_, bvh);
        a.rayIds = rays.ids;
        a.liveCount = rays.liveCount;
        a.raysPerId = rays.raysPerId;
        recordTraverseStack(ctx_, cmd, renderer_.timer, renderer_.programs, rays.anyHit, a, countVisits_,
                            triangleFlags(scene_), rays.grid);
    }
    void recordResults(VkCommandBuffer cmd, const GpuBuffer& results, VkDeviceSize offset) const {
        if (!countVisits_) return;
        VkBufferCopy region{0, offset, sizeof(gpu::TraversalCounters)};
        vkCmdCopyBuffer(cmd, renderer_.visitCounters.buffer, results.buffer, 1, &region);
    }
    void readResults(const void* results, FrameStats& stats) const {
        if (countVisits_) std::memcpy(&stats.counters, results, sizeof(stats.counters));
    }

private:
    const VulkanContext& ctx_;
    Renderer& renderer_;
    const GpuScene& scene_;
    bool countVisits_ = false;
};

/// The stack and treelet tracers: the session's GPU tree (the LBVH, or for the stack traversal
/// with --bvh ploc the PLOC tree in the same buffers), built here.
class LbvhTracer : public Tracer {
public:
    explicit LbvhTracer(const TracerInputs& in, TreeKind tree = TreeKind::Lbvh)
        : in_(in), stack_(*in.ctx, *in.renderer, *in.scene), tree_(tree) {}
    TreeKind tree() const override { return tree_; }
    bool stale() const override { return !in_.lbvh->built || in_.lbvh->builder.built != tree_ || in_.animated; }
    void recordBuild(VkCommandBuffer cmd) override {
        recordBvhBuild(*in_.ctx, cmd, in_.renderer->timer, in_.lbvh->builder, in_.scene->triangles.address,
                       in_.scene->triangleCount, tree_);
        in_.lbvh->built = true;
        ++in_.lbvh->builds;
    }
    nlohmann::json treeJson(uint32_t treelets) const override {
        nlohmann::json j = bvhJson(treeStats(), treelets);
        if (clusteredTree(tree_)) j["structure"] = treeName(tree_);
        return j;
    }
    reference::BvhStats treeStats() const override {
        return reference::bvhStats(readbackBuiltBvh(*in_.ctx, in_.lbvh->builder, in_.scene->triangleCount));
    }

protected:
    TracerInputs in_;
    StackTraversal stack_;
    TreeKind tree_;
};

class StackTracer final : public LbvhTracer {
public:
    using LbvhTracer::LbvhTracer;
    Traversal traversal() const override { return Traversal::Stack; }
    void prepare(const FrameSettings& settings, uint32_t, FrameStats&) override { stack_.prepare(settings); }
    void recordBegin(VkCommandBuffer cmd) override { stack_.recordBegin(cmd); }
    void recordTrace(VkCommandBuffer cmd, const TraceRays& rays) override {
        stack_.recordTrace(cmd, viewOf(in_.lbvh->builder), rays);
    }
    void recordResults(VkCommandBuffer cmd, const GpuBuffer& results, VkDeviceSize offset) override {
        stack_.recordResults(cmd, results, offset);
    }
    void readResults(const void* results, FrameStats& stats) override { stack_.readResults(results, stats); }
};

/// The stack traversal of a tree the caller made and keeps.
class FixedStackTracer final : public Tracer {
public:
    FixedStackTracer(const VulkanContext& ctx, Renderer& renderer, const GpuScene& scene, const BvhView& view)
        : view_(view), stack_(ctx, renderer, scene) {}
    Traversal traversal() const override { return Traversal::Stack; }
    bool stale() const override { return false; }
    void recordBuild(VkCommandBuffer) override {}
    void prepare(const FrameSettings& settings, uint32_t, FrameStats&) override { stack_.prepare(settings); }
    void recordBegin(VkCommandBuffer cmd) override { stack_.recordBegin(cmd); }
    void recordTrace(VkCommandBuffer cmd, const TraceRays& rays) override { stack_.recordTrace(cmd, view_, rays); }
    void recordResults(VkCommandBuffer cmd, const GpuBuffer& results, VkDeviceSize offset) override {
        stack_.recordResults(cmd, results, offset);
    }
    void readResults(const void* results, FrameStats& stats) override { stack_.readResults(results, stats); }
    nlohmann::json treeJson(uint32_t) const override { return {{"structure", "uploaded"}}; }

private:
    BvhView view_;
    StackTraversal stack_;
};

/// The stack traversal of a binned SAH tree (or with TreeKind::Sbvh the SBVH, whose leaves may
/// share triangles: the stack traversal reads them through primIndices, of any length) built once
/// on the CPU from the scene's triangles (read back from the GPU at the first prepare), for static
/// scenes.
class SahTracer final : public Tracer {
public:
    explicit SahTracer(const TracerInputs& in, TreeKind kind = TreeKind::Sah)
        : in_(in), stack_(*in.ctx, *in.renderer, *in.scene), kind_(kind) {
        if (in.animated)
            throw Error(std::string("--bvh ") + name() + ": the SAH tree is built once on the CPU, for static scenes; this scene is animated "
                        "(--bvh lbvh rebuilds on the GPU every frame)");
    }
    ~SahTracer() override { destroyUploadedBvh(*in_.ctx, uploaded_); }
    Traversal traversal() const override { return Traversal::Stack; }
    TreeKind tree() const override { return kind_; }
    bool stale() const override { return false; }
    void recordBuild(VkCommandBuffer) override {}
    void prepare(const FrameSettings& settings, uint32_t, FrameStats& stats) override {
        stack_.prepare(settings);
        if (built_) return;
        const auto start = std::chrono::steady_clock::now();
        const auto triangles = readbackVector<gpu::Triangle>(*in_.ctx, in_.scene->triangles, in_.scene->triangleCount);
        tree_ = reference::buildBinnedSah(triangles, kind_ == TreeKind::Sbvh ? reference::sbvhOptions() : reference::SahOptions{});
        uploaded_ = uploadBvh(*in_.ctx, tree_);
        view_ = viewOf(uploaded_);
        built_ = true;
        stats.sahCpuMs = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    }
    void recordBegin(VkCommandBuffer cmd) override { stack_.recordBegin(cmd); }
    void recordTrace(VkCommandBuffer cmd, const TraceRays& rays) override { stack_.recordTrace(cmd, view_, rays); }
    void recordResults(VkCommandBuffer cmd, const GpuBuffer& results, VkDeviceSize offset) override {
        stack_.recordResults(cmd, results, offset);
    }
    void readResults(const void* results, FrameStats& stats) override { stack_.readResults(results, stats); }
    nlohmann::json treeJson(uint32_t treelets) const override {
        nlohmann::json j = bvhJson(treeStats(), treelets);
        j["structure"] = name();
        j["references"] = tree_.primIndices.size();
        return j;
    }
    reference::BvhStats treeStats() const override { return reference::bvhStats(tree_); }

private:
    const char* name() const { return kind_ == TreeKind::Sbvh ? "sbvh" : "sah"; }
    TracerInputs in_;
    StackTraversal stack_;
    TreeKind kind_;
    bool built_ = false;
    reference::Bvh tree_;
    UploadedBvh uploaded_;
    BvhView view_;
};

class TreeletTracing final : public LbvhTracer {
public:
    using LbvhTracer::LbvhTracer;
    ~TreeletTracing() override { release(); }
    Traversal traversal() const override { return Traversal::Treelet; }
    bool buildsInFrame() const override { return false; }
    uint32_t treelets() const override { return uint32_t(layout_.treelets.size()); }

    void prepare(const FrameSettings& settings, uint32_t maxRays, FrameStats& stats) override {
        const VulkanContext& ctx = *in_.ctx;
        const BvhView view = viewOf(in_.lbvh->builder);
        maxRays = std::max(maxRays, 1u);
        // A batch larger than the rays of the pass is all of them.
        const uint32_t batch = settings.treelet.batch ? std::min(settings.treelet.batch, maxRays) : maxRays;
        const TreeletSettings& want = settings.treelet;
        // The cut depends on the tree and the treelet shape only; the tracer also on the batch, the
        // hash and the counters (a stats frame in bench must not cut the tree again).
        bool recut = !cut_ || cutOf_ != in_.lbvh->builds || made_.depth != want.depth || made_.minNodes != want.minNodes;
        bool remake = recut || !tracer_ || tracer_->queues.maxRays != batch || tracer_->rayCapacity < maxRays ||
                      stats_ != settings.stats || !(made_ == want);
        if (!remake) return;
        vkDeviceWaitIdle(ctx.device);
        release();
        auto start = std::chrono::steady_clock::now();
        if (recut) {
            reference::Bvh bvh = readbackBuiltBvh(ctx, in_.lbvh->builder, in_.scene->triangleCount);
            layout_ = buildTreelets(bvh, TreeletOptions{want.depth, want.minNodes, treeletSharedBytes(ctx)});
            cut_ = true;
            cutOf_ = in_.lbvh->builds;
        }
        tracer_ = std::make_unique<TreeletTracer>(createTreeletTracer(ctx, layout_, batch, maxRays, want, settings.stats,
                                                                      view.maxLeafSize, triangleFlags(*in_.scene)));
        made_ = want;
        stats_ = settings.stats;
        stats.treeletCpuMs = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    }
    void recordBegin(VkCommandBuffer cmd) override { recordTreeletBegin(cmd, *tracer_); }
    void recordTrace(VkCommandBuffer cmd, const TraceRays& rays) override {
        recordTreeletTrace(*in_.ctx, cmd, in_.renderer->timer, *tracer_, *in_.scene, viewOf(in_.lbvh->builder), rays);
    }
    void recordResults(VkCommandBuffer cmd, const GpuBuffer& results, VkDeviceSize offset) override {
        recordTreeletResults(cmd, *tracer_, results, offset);
    }
    void readResults(const void* results, FrameStats& stats) override {
        if (tracer_) readTreeletResults(*tracer_, results, stats);
    }
    /// The treelet tracer itself (tests and measurements set its knobs); nullptr before prepare.
    TreeletTracer* tracer() { return tracer_.get(); }
    const TreeletLayout& layout() const { return layout_; }

private:
    void release() {
        if (tracer_) destroyTreeletTracer(*in_.ctx, *tracer_);
        tracer_.reset();
    }
    TreeletLayout layout_;
    bool cut_ = false;
    uint64_t cutOf_ = 0; ///< the LBVH build the layout was cut from
    TreeletSettings made_;
    bool stats_ = false;
    std::unique_ptr<TreeletTracer> tracer_;
};

class DriverTracing final : public Tracer {
public:
    explicit DriverTracing(const TracerInputs& in) : in_(in) {
        if (std::string why = rayTracingUnsupported(*in_.ctx); !why.empty()) throw Error(why);
    }
    ~DriverTracing() override { release(); }
    Traversal traversal() const override { return Traversal::Driver; }
    void fit(const FrameSettings& settings) override {
        if (driver_ && driver_->fastBuild == settings.driverFastBuild) return;
        vkDeviceWaitIdle(in_.ctx->device);
        release();
        driver_ = std::make_unique<DriverTracer>(createDriverTracer(*in_.ctx, *in_.scene, settings.driverFastBuild));
        built_ = false;
    }
    bool stale() const override { return !built_ || in_.animated; }
    void recordBuild(VkCommandBuffer cmd) override {
        recordDriverBuild(*in_.ctx, cmd, in_.renderer->timer, *driver_, *in_.scene);
        built_ = true;
        if (in_.animated) in_.lbvh->built = false; // the triangles moved past the LBVH's tree
    }
    void prepare(const FrameSettings& settings, uint32_t, FrameStats&) override { fit(settings); }
    void recordTrace(VkCommandBuffer cmd, const TraceRays& rays) override {
        recordDriverTrace(*in_.ctx, cmd, in_.renderer->timer, *driver_, *in_.scene, rays);
    }
    nlohmann::json treeJson(uint32_t) const override {
        return {{"structure", "driver"},
                {"blas_bytes", driver_ ? driver_->blasBytes : 0},
                {"tlas_bytes", driver_ ? driver_->tlasBytes : 0},
                {"build", driver_ && driver_->fastBuild ? "fast-build" : "fast-trace"}};
    }
    uint64_t driverBytes() const override { return driver_ ? driver_->blasBytes + driver_->tlasBytes : 0; }
    DriverTracer* driver() { return driver_.get(); }

private:
    void release() {
        if (driver_) destroyDriverTracer(*in_.ctx, *driver_);
        driver_.reset();
    }
    TracerInputs in_;
    std::unique_ptr<DriverTracer> driver_;
    bool built_ = false;
};

} // namespace

TreeKind treeFor(const FrameSettings& settings, bool animated) {
    if (settings.tree != TreeKind::Auto) return settings.tree;
    // Measured (docs/benchmarks.md, "Spatial splits"): the SBVH traces fastest of every tree on every
    // static scene through the stack traversal (2CylinderEngine's incoherent rays 1.64x the SAH
    // tree's); the wide collapse stores each triangle once, so it takes the SAH tree. Animated
    // scenes rebuild every frame: the LBVH's build + trace beats PLOC's and H-PLOC's there.
    if (animated) return TreeKind::Lbvh;
    if (settings.traversal == Traversal::Stack) return TreeKind::Sbvh;
    return settings.traversal == Traversal::Wide ? TreeKind::Sah : TreeKind::Lbvh;
}

std::unique_ptr<Tracer> makeTracer(const TracerInputs& inputs, Traversal traversal, TreeKind tree) {
    if (tree == TreeKind::Sbvh) {
        if (traversal != Traversal::Stack)
            throw Error("--bvh sbvh: traced by --traversal stack only (its leaves share triangles, which the wide collapse "
                        "stores once each; the treelets are cut from the LBVH, the driver builds its own)");
        return std::make_unique<SahTracer>(inputs, TreeKind::Sbvh);
    }
    if (traversal == Traversal::Wide)
        return makeWideTracer(inputs, tree == TreeKind::Sah || clusteredTree(tree) ? tree : TreeKind::Lbvh);
    if (clusteredTree(tree)) {
        if (traversal != Traversal::Stack)
            throw Error(std::string("--bvh ") + treeName(tree) +
                        ": traced by --traversal stack or wide only (the treelets are cut from the LBVH, the driver builds its own)");
        return std::make_unique<StackTracer>(inputs, tree);
    }
    if (tree == TreeKind::Sah) {
        if (traversal != Traversal::Stack)
            throw Error("--bvh sah: traced by --traversal stack or wide only (the treelets are cut from the LBVH, the driver builds its own)");
        return std::make_unique<SahTracer>(inputs);
    }
    switch (traversal) {
    case Traversal::Stack: return std::make_unique<StackTracer>(inputs);
    case Traversal::Treelet: return std::make_unique<TreeletTracing>(inputs);
    case Traversal::Wide: break; // above
    case Traversal::Driver: return std::make_unique<DriverTracing>(inputs);
    }
    throw Error("makeTracer: unknown traversal");
}

std::unique_ptr<Tracer> makeStackTracer(const VulkanContext& ctx, Renderer& renderer, const GpuScene& scene,
                                        const BvhView& view) {
    return std::make_unique<FixedStackTracer>(ctx, renderer, scene, view);
}

DriverTracer* driverTracerOf(Tracer& tracer) {
    auto* t = dynamic_cast<DriverTracing*>(&tracer);
    return t ? t->driver() : nullptr;
}

TreeletTracer* treeletTracerOf(Tracer& tracer) {
    auto* t = dynamic_cast<TreeletTracing*>(&tracer);
    return t ? t->tracer() : nullptr;
}

const TreeletLayout* treeletLayoutOf(Tracer& tracer) {
    auto* t = dynamic_cast<TreeletTracing*>(&tracer);
    return t && t->tracer() ? &t->layout() : nullptr;
}

} // namespace canopy
