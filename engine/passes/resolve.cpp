// resolve: the pixels' mean radiance, exposure, the tone mapping operator, sRGB encode
// (shaders/resolve.comp), one variant per operator and per linear-image write.
#include "passes.h"

namespace canopy {

void recordResolve(const VulkanContext& ctx, VkCommandBuffer cmd, PassTimer& timer, FramePrograms& p,
                   const ResolveVariant& variant, const gpu::ResolveArgs& args) {
    recordPass(ctx, cmd, timer, "resolve", programVariant(ctx, p.resolve, variant.constants()), args.pixelCount, args);
}

} // namespace canopy
