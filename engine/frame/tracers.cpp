#include "tracers.h"
#include <algorithm>
#include <chrono>
#include "core/error.h"
#include "driver_tracer.h"
#include "stats_json.h"
#include "treelet_tracer.h"
#include "treelets.h"

namespace canopy {
namespace {

/// The stack and treelet tracers: the session's LBVH, built here.
class LbvhTracer : public Tracer {
public:
    explicit LbvhTracer(const TracerInputs& in) : in_(in) {}
    bool stale() const override { return !in_.lbvh->built || in_.animated; }
    void recordBuild(VkCommandBuffer cmd) override {
        recordBvhBuild(*in_.ctx, cmd, in_.renderer->timer, in_.lbvh->builder, in_.scene->triangles.address,
                       in_.scene->triangleCount);
        in_.lbvh->built = true;
        ++in_.lbvh->builds;
    }
    nlohmann::json treeJson(uint32_t treelets) const override {
        return bvhJson(reference::bvhStats(readbackBuiltBvh(*in_.ctx, in_.lbvh->builder, in_.scene->triangleCount)), treelets);
    }

protected:
    TracerInputs in_;
};

class StackTracer final : public LbvhTracer {
public:
    using LbvhTracer::LbvhTracer;
    Traversal traversal() const override { return Traversal::Stack; }
    BvhView view(const FrameSettings&, uint32_t, FrameStats&) override { return viewOf(in_.lbvh->builder); }
};

class TreeletTracing final : public LbvhTracer {
public:
    using LbvhTracer::LbvhTracer;
    ~TreeletTracing() override { release(); }
    Traversal traversal() const override { return Traversal::Treelet; }
    bool buildsInFrame() const override { return false; }
    uint32_t treelets() const override { return uint32_t(layout_.treelets.size()); }

    BvhView view(const FrameSettings& settings, uint32_t maxRays, FrameStats& stats) override {
        const VulkanContext& ctx = *in_.ctx;
        BvhView view = viewOf(in_.lbvh->builder);
        // A batch larger than the rays of the pass is all of them.
        maxRays = std::max(settings.treelet.batch ? std::min(settings.treelet.batch, maxRays) : maxRays, 1u);
        const TreeletSettings& want = settings.treelet;
        // The cut depends on the tree and the treelet shape only; the tracer also on the batch, the
        // hash and the counters (a stats frame in bench must not cut the tree again).
        bool recut = !cut_ || cutOf_ != in_.lbvh->builds || made_.depth != want.depth || made_.minNodes != want.minNodes;
        bool remake = recut || !tracer_ || tracer_->queues.maxRays != maxRays || stats_ != settings.stats ||
                      made_.rayHash != want.rayHash;
        if (remake) {
            vkDeviceWaitIdle(ctx.device);
            release();
            auto start = std::chrono::steady_clock::now();
            if (recut) {
                reference::Bvh bvh = readbackBuiltBvh(ctx, in_.lbvh->builder, in_.scene->triangleCount);
                layout_ = buildTreelets(bvh, TreeletOptions{want.depth, want.minNodes, treeletSharedBytes(ctx)});
                cut_ = true;
                cutOf_ = in_.lbvh->builds;
            }
            tracer_ = std::make_unique<TreeletTracer>(createTreeletTracer(
                ctx, layout_, maxRays, want, settings.stats, view.maxLeafSize,
                in_.scene->features.alphaMask || in_.scene->features.cullBack));
            made_ = want;
            stats_ = settings.stats;
            stats.treeletCpuMs = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
        }
        view.treelets = tracer_.get();
        return view;
    }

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
    BvhView view(const FrameSettings&, uint32_t, FrameStats&) override { // fit() made driver_
        BvhView view;
        view.driver = driver_.get();
        return view;
    }
    nlohmann::json treeJson(uint32_t) const override {
        return {{"structure", "driver"},
                {"blas_bytes", driver_ ? driver_->blasBytes : 0},
                {"tlas_bytes", driver_ ? driver_->tlasBytes : 0},
                {"build", driver_ && driver_->fastBuild ? "fast-build" : "fast-trace"}};
    }
    uint64_t driverBytes() const override { return driver_ ? driver_->blasBytes + driver_->tlasBytes : 0; }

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

std::unique_ptr<Tracer> makeTracer(const TracerInputs& inputs, Traversal traversal) {
    switch (traversal) {
    case Traversal::Stack: return std::make_unique<StackTracer>(inputs);
    case Traversal::Treelet: return std::make_unique<TreeletTracing>(inputs);
    case Traversal::Driver: return std::make_unique<DriverTracing>(inputs);
    }
    throw Error("makeTracer: unknown traversal");
}

} // namespace canopy
