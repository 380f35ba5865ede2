// shade: a hit per ray slot -> emission, ambient, shadow rays, the next ray of the slot's ray
// stack (shaders/shade.comp), in the variant the scene's features select.
#include "passes.h"

namespace canopy {

void recordShade(const VulkanContext& ctx, VkCommandBuffer cmd, PassTimer& timer, FramePrograms& p,
                 const ShadeVariant& variant, const gpu::ShadeArgs& args) {
    recordPass(ctx, cmd, timer, "shade", programVariant(ctx, p.shade, variant.constants()), args.slotCount, args);
}

} // namespace canopy
