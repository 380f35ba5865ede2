// accumulate: a sample's radiance per slot, its last unblocked shadow rays folded in, written or
// added to its pixel's sum (shaders/accumulate.comp); resolve divides by the samples.
#include "passes.h"

namespace canopy {

void recordAccumulate(const VulkanContext& ctx, VkCommandBuffer cmd, PassTimer& timer, const FramePrograms& p,
                      const gpu::AccumulateArgs& args) {
    recordPass(ctx, cmd, timer, "accumulate", p.accumulate, args.slotCount, args);
}

} // namespace canopy
