#include "wide_tracer.h"
#include <algorithm>
#include <chrono>
#include <cstring>
#include "core/error.h"
#include "passes/wide_collapse.h"
#include "reference/cpu_sah.h"
#include "stats_json.h"

namespace canopy {
namespace {

/// Level dispatches before the tail over the LBVH, whose depth the host never reads: a wide level
/// takes ~3 binary levels, so 16 cover the LBVH of any scene measured (docs/benchmarks.md); the
/// tail finishes deeper ones in one workgroup.
constexpr uint32_t kLbvhLevels = 16;

class WideTracing final : public Tracer {
public:
    WideTracing(const TracerInputs& in, TreeKind tree) : in_(in), tree_(tree) {
        if (tree == TreeKind::Sah && in.animated)
            throw Error("--bvh sah: the SAH tree is built once on the CPU, for static scenes; this scene is animated "
                        "(--bvh lbvh rebuilds on the GPU every frame)");
        collapse_ = createWideCollapse(*in.ctx, in.scene->triangleCount);
    }
    ~WideTracing() override {
        destroyWideCollapse(*in_.ctx, collapse_);
        destroyUploadedBvh(*in_.ctx, uploaded_);
        for (auto& [specs, program] : traverse_.made) destroyProgram(*in_.ctx, program);
    }
    Traversal traversal() const override { return Traversal::Wide; }
    TreeKind tree() const override { return tree_; }
    void fit(const FrameSettings&) override {
        if (tree_ != TreeKind::Sah || sahBuilt_) return;
        const auto start = std::chrono::steady_clock::now();
        const auto triangles = readbackVector<gpu::Triangle>(*in_.ctx, in_.scene->triangles, in_.scene->triangleCount);
        sah_ = reference::buildBinnedSah(triangles, wideSahOptions());
        uploaded_ = uploadBvh(*in_.ctx, sah_);
        sahBuilt_ = true;
        sahLevels_ = reference::bvhStats(sah_).depth + 2; // a wide level takes at least one binary level (+1: leaves cut)
        cpuMs_ = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    }
    bool stale() const override {
        if (!collapsed_) return true;
        if (tree_ == TreeKind::Sah) return false;
        return !gpuTreeBuilt() || in_.animated || collapsedOf_ != in_.lbvh->builds;
    }
    void recordBuild(VkCommandBuffer cmd) override {
        BinaryTreeRefs refs;
        uint32_t levels = levels_;
        if (tree_ != TreeKind::Sah) { // the GPU's tree: the LBVH or PLOC
            if (!gpuTreeBuilt() || in_.animated) {
                recordBvhBuild(*in_.ctx, cmd, in_.renderer->timer, in_.lbvh->builder, in_.scene->triangles.address,
                               in_.scene->triangleCount, tree_);
                in_.lbvh->built = true;
                ++in_.lbvh->builds;
            }
            const BvhView v = viewOf(in_.lbvh->builder);
            refs = {v.nodes, v.leaves, v.prims, v.header, in_.scene->triangles.address};
            if (!levels) levels = kLbvhLevels;
        } else {
            const BvhView v = viewOf(uploaded_);
            refs = {v.nodes, v.leaves, v.prims, v.header, in_.scene->triangles.address};
            if (!levels) levels = sahLevels_;
        }
        recordWideCollapse(*in_.ctx, cmd, in_.renderer->timer, collapse_, refs, levels);
        collapsed_ = true;
        collapsedOf_ = in_.lbvh->builds;
    }
    void prepare(const FrameSettings& settings, uint32_t, FrameStats& stats) override {
        countVisits_ = settings.stats;
        if (cpuMs_ > 0.0) stats.sahCpuMs = cpuMs_; // the CPU SAH build, reported by the frame after it
        cpuMs_ = 0.0;
    }
    void recordBegin(VkCommandBuffer cmd) override {
        if (countVisits_) vkCmdFillBuffer(cmd, in_.renderer->visitCounters.buffer, 0, VK_WHOLE_SIZE, 0);
    }
    void recordTrace(VkCommandBuffer cmd, const TraceRays& rays) override {
        gpu::WideTraverseArgs a{};
        a.rays = rays.rays;
        a.hits = rays.hits;
        a.nodes = collapse_.nodes.address;
        a.triangles = collapse_.triangles.address;
        a.counters = rays.counters;
        a.header = collapse_.header.address;
        a.stats = in_.renderer->visitCounters.address;
        a.scene = in_.scene->refs.address;
        a.rayIds = rays.ids;
        a.liveCount = rays.liveCount;
        a.rayCount = rays.count;
        a.stepCap = wideStepCap(*in_.ctx, in_.scene->triangleCount);
        a.raysPerId = rays.raysPerId;
        const ComputeProgram& program = programVariant(
            *in_.ctx, traverse_, {rays.anyHit ? 1u : 0u, countVisits_ ? 1u : 0u, triangleFlags(*in_.scene) ? 1u : 0u});
        recordPass(*in_.ctx, cmd, in_.renderer->timer, rays.anyHit ? "traverse_shadow" : "traverse", program, rays.count, a,
                   rays.grid);
    }
    void recordResults(VkCommandBuffer cmd, const GpuBuffer& results, VkDeviceSize offset) override {
        if (!countVisits_) return;
        VkBufferCopy region{0, offset, sizeof(gpu::TraversalCounters)};
        vkCmdCopyBuffer(cmd, in_.renderer->visitCounters.buffer, results.buffer, 1, &region);
    }
    void readResults(const void* results, FrameStats& stats) override {
        if (countVisits_) std::memcpy(&stats.counters, results, sizeof(stats.counters));
    }
    nlohmann::json treeJson(uint32_t treelets) const override {
        nlohmann::json j = bvhJson(treeStats(), treelets);
        j["structure"] = "wide";
        j["binary"] = treeName(tree_);
        const reference::WideStats w = reference::wideStats(readbackWide(*in_.ctx, collapse_));
        j["wide"] = {{"nodes", w.nodes}, {"leaves", w.leaves}, {"depth", w.depth},
                     {"children_per_node", w.childrenPerNode}, {"triangles_per_leaf", w.trianglesPerLeaf},
                     {"bytes", uint64_t(w.nodes) * sizeof(gpu::WideNode) + uint64_t(in_.scene->triangleCount) * sizeof(gpu::WideTriangle)}};
        return j;
    }
    reference::BvhStats treeStats() const override {
        if (tree_ == TreeKind::Sah) return reference::bvhStats(sah_);
        return reference::bvhStats(readbackBuiltBvh(*in_.ctx, in_.lbvh->builder, in_.scene->triangleCount));
    }
    const WideCollapse& collapse() const { return collapse_; }
    void setLevels(uint32_t levels) {
        levels_ = levels;
        collapsed_ = false;
    }

private:
    /// The session's GPU tree is built, as this tracer's kind (the LBVH or PLOC share its buffers).
    bool gpuTreeBuilt() const { return in_.lbvh->built && in_.lbvh->builder.built == tree_; }
    TracerInputs in_;
    TreeKind tree_;
    WideCollapse collapse_;
    ProgramVariants traverse_{"traverse_wide", sizeof(gpu::WideTraverseArgs), gpu::kWorkgroupSize, {}};
    bool collapsed_ = false;
    uint64_t collapsedOf_ = 0;   ///< the LBVH build the wide tree was collapsed from
    uint32_t levels_ = 0;        ///< level dispatches before the tail (0: the tracer's choice)
    bool countVisits_ = false;
    bool sahBuilt_ = false;
    uint32_t sahLevels_ = 1;
    double cpuMs_ = 0.0;
    reference::Bvh sah_;
    UploadedBvh uploaded_;
};

} // namespace

std::unique_ptr<Tracer> makeWideTracer(const TracerInputs& inputs, TreeKind tree) {
    return std::make_unique<WideTracing>(inputs, tree);
}

const WideCollapse* wideCollapseOf(Tracer& tracer) {
    auto* t = dynamic_cast<WideTracing*>(&tracer);
    return t ? &t->collapse() : nullptr;
}

void setWideCollapseLevels(Tracer& tracer, uint32_t levels) {
    if (auto* t = dynamic_cast<WideTracing*>(&tracer)) t->setLevels(levels);
}

reference::SahOptions wideSahOptions() { return {16, gpu::kWideLeafMax, 1.0f}; }

uint32_t wideStepCap(const VulkanContext& ctx, uint32_t maxTriangles) {
    const uint64_t everything = 2ull * maxTriangles + 64;
    const uint64_t loopSafe = ctx.limits.shaderLoopLimit ? (ctx.limits.shaderLoopLimit - 64) / 10 : UINT32_MAX;
    return uint32_t(std::min<uint64_t>({everything, loopSafe, UINT32_MAX}));
}

} // namespace canopy
