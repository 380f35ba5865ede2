// traverse_stack: per-ray stack traversal of the whole BVH, closest or any hit
// (shaders/traverse_stack.comp). The baseline of every other traversal.
#include "passes.h"

namespace canopy {

void recordTraverseStack(const VulkanContext& ctx, VkCommandBuffer cmd, PassTimer& timer, const FramePrograms& p,
                         bool anyHit, const gpu::TraverseArgs& args, bool countVisits) {
    const ComputeProgram& program = countVisits ? (anyHit ? p.traverseAnyStats : p.traverseClosestStats)
                                                : (anyHit ? p.traverseAny : p.traverseClosest);
    recordPass(ctx, cmd, timer, anyHit ? "traverse_shadow" : "traverse", program, args.rayCount, args);
}

} // namespace canopy
