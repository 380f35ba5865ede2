// The animated part of a scene on the GPU (engine/scene/animation.h): the dynamic instances' rest
// geometry uploaded once, the pose (node and joint matrices, morph weights) written into the
// frame's command buffer, and the `animate` pass that rewrites those instances' triangles in the
// scene's triangle buffer before the LBVH rebuild. Static scenes have none of it.
#pragma once
#include <cstdint>
#include <vector>
#include "frame.h"

namespace canopy {

struct GpuAnimation {
    GpuBuffer instances, positions, normals, positionDeltas, normalDeltas, joints0, weights0, joints1, weights1, corners;
    GpuBuffer matrices, weights;            ///< the pose, rewritten every frame
    GpuBuffer worldPositions, worldNormals; ///< per dynamic vertex, the animate kernel's output
    uint32_t vertexCount = 0, triangleCount = 0, instanceCount = 0;
    uint32_t matrixCount = 0, weightCount = 0;
    std::vector<uint32_t> matrixBase, weightBase; ///< per instance, as uploaded in AnimInstance
    /// recordAnimate's host copies of the frame's matrices and weights, kept between frames.
    mutable std::vector<glm::mat4> hostMatrices;
    mutable std::vector<float> hostWeights;
    bool active() const { return instanceCount > 0; }
};

/// Empty (inactive) for a scene without dynamic instances.
GpuAnimation createGpuAnimation(const VulkanContext& ctx, const Scene& scene);
void destroyGpuAnimation(const VulkanContext& ctx, GpuAnimation& animation);

/// Records the pose upload and the animate pass (two kernels: vertices, then triangles) into
/// `cmd`; the scene's triangle buffer (and its normals) then holds the frame's triangles. The
/// node and joint matrices are moved to the scene's `origin` in double before they become float,
/// so the triangles come out relative to it, as the importer stores them.
void recordAnimate(const VulkanContext& ctx, VkCommandBuffer cmd, PassTimer& timer, FramePrograms& programs,
                   const GpuAnimation& animation, const GpuScene& scene, const SceneAnimation& anim,
                   const AnimationPose& pose, const glm::dvec3& origin = glm::dvec3(0.0));

} // namespace canopy
