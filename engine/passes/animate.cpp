// animate: morph targets, skinning or node transforms of the dynamic vertices, then their
// triangles (shaders/animate.comp, shaders/animate_triangles.comp).
#include "passes.h"

namespace canopy {

void recordAnimatePass(const VulkanContext& ctx, VkCommandBuffer cmd, PassTimer& timer, const FramePrograms& p,
                       const gpu::AnimateArgs& vertices, const gpu::AnimateTrianglesArgs& triangles) {
    uint32_t pair = beginPass(ctx, cmd, timer, "animate");
    dispatch(cmd, p.animate, vertices.vertexCount, vertices);
    computeBarrier(cmd);
    dispatch(cmd, p.animateTriangles, triangles.triangleCount, triangles);
    endPass(ctx, cmd, timer, pair);
    computeBarrier(cmd);
}

} // namespace canopy
