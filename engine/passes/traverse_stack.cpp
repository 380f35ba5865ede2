// traverse_stack: per-ray stack traversal of the whole BVH, closest or any hit
// (shaders/traverse_stack.comp). The baseline of every other traversal.
#include "passes.h"

namespace canopy {

void recordTraverseStack(const VulkanContext& ctx, VkCommandBuffer cmd, PassTimer& timer, FramePrograms& p,
                         bool anyHit, const gpu::TraverseArgs& args, bool countVisits, bool triangleFlags,
                         const IndirectGrid& grid) {
    const ComputeProgram& program =
        programVariant(ctx, p.traverseStack, {anyHit ? 1u : 0u, countVisits ? 1u : 0u, triangleFlags ? 1u : 0u});
    recordPass(ctx, cmd, timer, anyHit ? "traverse_shadow" : "traverse", program, args.rayCount, args, grid);
}

} // namespace canopy
