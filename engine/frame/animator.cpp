#include "animator.h"
#include <algorithm>
#include "core/error.h"

namespace canopy {

GpuAnimation createGpuAnimation(const VulkanContext& ctx, const Scene& scene) {
    GpuAnimation g;
    const SceneAnimation& anim = scene.animation;
    const AnimatedGeometry& geo = anim.geometry;
    if (!scene.animated || geo.instances.empty()) return g;
    try {
        // Pose layout: one matrix per unskinned instance (its node's world), then every skin's joints.
        std::vector<uint32_t> skinBase(anim.skins.size(), 0);
        uint32_t matrices = 0;
        for (const DynamicInstance& in : geo.instances)
            if (in.skin < 0) ++matrices;
        for (size_t s = 0; s < anim.skins.size(); ++s) {
            skinBase[s] = matrices;
            matrices += uint32_t(anim.skins[s].joints.size());
        }
        std::vector<gpu::AnimInstance> out;
        uint32_t nodeMatrix = 0, weights = 0, dynamicTriangles = 0;
        for (const DynamicInstance& in : geo.instances) {
            gpu::AnimInstance a{};
            a.firstVertex = in.firstVertex;
            a.vertexCount = in.vertexCount;
            a.firstTriangle = in.firstTriangle;
            a.triangleCount = in.triangleCount;
            a.firstCorner = in.firstCorner;
            a.targetCount = in.targetCount;
            a.firstDelta = in.firstDelta;
            a.jointSets = in.jointSets;
            a.skinned = in.skin >= 0 ? 1u : 0u;
            a.matrixBase = in.skin >= 0 ? skinBase[size_t(in.skin)] : nodeMatrix++;
            a.weightBase = weights;
            a.dynamicTriangleBase = dynamicTriangles;
            weights += in.targetCount;
            dynamicTriangles += in.triangleCount;
            g.matrixBase.push_back(a.matrixBase);
            g.weightBase.push_back(a.weightBase);
            out.push_back(a);
        }
        g.instanceCount = uint32_t(out.size());
        g.vertexCount = uint32_t(geo.positions.size());
        g.triangleCount = dynamicTriangles;
        g.matrixCount = matrices;
        g.weightCount = weights;
        uploadIfAny(ctx, g.instances, out, "anim instances");
        uploadIfAny(ctx, g.positions, geo.positions, "anim rest positions");
        uploadIfAny(ctx, g.normals, geo.normals, "anim rest normals");
        uploadIfAny(ctx, g.positionDeltas, geo.positionDeltas, "anim position deltas");
        uploadIfAny(ctx, g.normalDeltas, geo.normalDeltas, "anim normal deltas");
        uploadIfAny(ctx, g.joints0, geo.joints0, "anim joints 0");
        uploadIfAny(ctx, g.weights0, geo.weights0, "anim weights 0");
        uploadIfAny(ctx, g.joints1, geo.joints1, "anim joints 1");
        uploadIfAny(ctx, g.weights1, geo.weights1, "anim weights 1");
        uploadIfAny(ctx, g.corners, geo.corners, "anim corners");
        g.matrices = createBuffer(ctx, std::max<uint32_t>(matrices, 1) * sizeof(glm::mat4), "anim pose matrices");
        g.weights = createBuffer(ctx, std::max<uint32_t>(weights, 1) * sizeof(float), "anim pose weights");
        g.worldPositions = createBuffer(ctx, std::max<uint32_t>(g.vertexCount, 1) * sizeof(glm::vec3), "anim world positions");
        if (!geo.normals.empty())
            g.worldNormals = createBuffer(ctx, std::max<uint32_t>(g.vertexCount, 1) * sizeof(glm::vec3), "anim world normals");
    } catch (...) {
        destroyGpuAnimation(ctx, g);
        throw;
    }
    return g;
}

void destroyGpuAnimation(const VulkanContext& ctx, GpuAnimation& g) {
    for (GpuBuffer* b : {&g.instances, &g.positions, &g.normals, &g.positionDeltas, &g.normalDeltas, &g.joints0, &g.weights0,
                         &g.joints1, &g.weights1, &g.corners, &g.matrices, &g.weights, &g.worldPositions, &g.worldNormals})
        destroyBuffer(ctx, *b);
    g = GpuAnimation{};
}

/// vkCmdUpdateBuffer takes at most 65536 bytes, in multiples of 4.
static void updateBuffer(VkCommandBuffer cmd, const GpuBuffer& b, const void* data, size_t bytes) {
    const auto* p = static_cast<const uint8_t*>(data);
    for (size_t at = 0; at < bytes; at += 65536)
        vkCmdUpdateBuffer(cmd, b.buffer, at, std::min<size_t>(65536, bytes - at), p + at);
}

void recordAnimate(const VulkanContext& ctx, VkCommandBuffer cmd, PassTimer& timer, FramePrograms& programs,
                   const GpuAnimation& g, const GpuScene& scene, const SceneAnimation& anim, const AnimationPose& pose,
                   const glm::dvec3& origin) {
    if (!g.active()) return;
    const AnimatedGeometry& geo = anim.geometry;
    std::vector<glm::mat4>& matrices = g.hostMatrices;
    std::vector<float>& weights = g.hostWeights;
    matrices.assign(std::max<uint32_t>(g.matrixCount, 1), glm::mat4(1.0f));
    weights.assign(std::max<uint32_t>(g.weightCount, 1), 0.0f);
    // Translate(-origin) * M in double: only the translation column changes.
    auto relative = [&](glm::dmat4 m) {
        m[3] -= glm::dvec4(origin * m[3].w, 0.0);
        return glm::mat4(m);
    };
    for (size_t i = 0; i < geo.instances.size(); ++i) {
        const DynamicInstance& in = geo.instances[i];
        if (in.skin < 0) matrices[g.matrixBase[i]] = relative(pose.world[in.node]);
        const std::vector<double>& w = pose.weights[in.node];
        for (uint32_t t = 0; t < in.targetCount; ++t) weights[g.weightBase[i] + t] = t < w.size() ? float(w[t]) : 0.0f;
    }
    // Skin joints sit after the unskinned instances' matrices, in skin order (createGpuAnimation).
    uint32_t base = 0;
    for (const DynamicInstance& in : geo.instances)
        if (in.skin < 0) ++base;
    for (size_t s = 0; s < anim.skins.size(); ++s) {
        for (size_t j = 0; j < anim.skins[s].joints.size(); ++j)
            matrices[base + j] = relative(pose.jointMatrices[pose.skinJointOffset[s] + j]);
        base += uint32_t(anim.skins[s].joints.size());
    }
    updateBuffer(cmd, g.matrices, matrices.data(), matrices.size() * sizeof(glm::mat4));
    updateBuffer(cmd, g.weights, weights.data(), weights.size() * sizeof(float));
    computeBarrier(cmd);
    gpu::AnimateArgs a{};
    a.instances = g.instances.address;
    a.positions = g.positions.address;
    a.normals = g.normals.address;
    a.positionDeltas = g.positionDeltas.address;
    a.normalDeltas = g.normalDeltas.address;
    a.joints0 = g.joints0.address;
    a.weights0 = g.weights0.address;
    a.joints1 = g.joints1.address;
    a.weights1 = g.weights1.address;
    a.matrices = g.matrices.address;
    a.weights = g.weights.address;
    a.worldPositions = g.worldPositions.address;
    a.worldNormals = g.worldNormals.address;
    a.vertexCount = g.vertexCount;
    a.instanceCount = g.instanceCount;
    gpu::AnimateTrianglesArgs t{};
    t.instances = g.instances.address;
    t.corners = g.corners.address;
    t.worldPositions = g.worldPositions.address;
    t.worldNormals = g.worldNormals.address;
    t.triangles = scene.triangles.address;
    t.triangleNormals = scene.normals.address;
    t.triangleCount = g.triangleCount;
    t.instanceCount = g.instanceCount;
    recordAnimatePass(ctx, cmd, timer, programs, a, t);
}

} // namespace canopy
