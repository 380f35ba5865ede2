// resolve: unoccluded contributions, sky, sRGB encode (shaders/resolve.comp).
#include "passes.h"

namespace canopy {

void recordResolve(const VulkanContext& ctx, VkCommandBuffer cmd, PassTimer& timer, const FramePrograms& p,
                   const gpu::ResolveArgs& args) {
    recordPass(ctx, cmd, timer, "resolve", p.resolve, args.slotCount, args);
}

} // namespace canopy
