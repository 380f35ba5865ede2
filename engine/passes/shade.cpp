// shade: Lambert contributions and one shadow ray per light (shaders/shade.comp).
#include "passes.h"

namespace canopy {

void recordShade(const VulkanContext& ctx, VkCommandBuffer cmd, PassTimer& timer, const FramePrograms& p,
                 const gpu::ShadeArgs& args) {
    recordPass(ctx, cmd, timer, "shade", p.shade, args.pixelCount * args.lightCount, args);
}

} // namespace canopy
