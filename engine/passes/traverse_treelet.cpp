// traverse_treelet: one workgroup per work queue, or persistent workgroups pulling the queues, the
// treelet in shared memory, the stackless bit-trail traversal in while-while form
// (shaders/traverse_treelet.comp).
#include "treelet_passes.h"

namespace canopy {

void recordTraverseTreelet(const VulkanContext& ctx, VkCommandBuffer cmd, PassTimer& timer, const ComputeProgram& program,
                           const QueueBuffers& b, bool anyHit, const gpu::TraverseTreeletArgs& args, uint32_t persistentGroups) {
    if (persistentGroups > 0) { // a fixed grid: the workgroups take the queues from control.cursor
        uint32_t pair = beginPass(ctx, cmd, timer, anyHit ? "traverse_shadow.persistent" : "traverse.persistent");
        const uint32_t y = (persistentGroups + 65534u) / 65535u;
        dispatchGroups(cmd, program, (persistentGroups + y - 1) / y, y, &args, sizeof(args));
        endPass(ctx, cmd, timer, pair);
        computeBarrier(cmd);
        return;
    }
    uint32_t pair = beginPass(ctx, cmd, timer, anyHit ? "traverse_shadow" : "traverse");
    dispatchIndirect(cmd, program, b.control.buffer, offsetof(gpu::QueueControl, groupsX), &args, sizeof(args));
    endPass(ctx, cmd, timer, pair);
    computeBarrier(cmd);
}

} // namespace canopy
