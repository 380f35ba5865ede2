// shade: a hit per ray slot -> emission, ambient, shadow rays, the next ray of the slot's ray
// stack (shaders/shade.comp), in the variant the scene's features select; live_dispatch: the
// grids of the next iteration over the slots shade listed (shaders/live_dispatch.comp).
#include "passes.h"

namespace canopy {

void recordShade(const VulkanContext& ctx, VkCommandBuffer cmd, PassTimer& timer, FramePrograms& p,
                 const ShadeVariant& variant, const gpu::ShadeArgs& args, const IndirectGrid& grid) {
    recordPass(ctx, cmd, timer, "shade", programVariant(ctx, p.shade, variant.constants()), args.slotCount, args, grid);
}

void recordLiveDispatch(const VulkanContext& ctx, VkCommandBuffer cmd, PassTimer& timer, const FramePrograms& p,
                        const gpu::LiveDispatchArgs& args) {
    recordPass(ctx, cmd, timer, "live_dispatch", p.liveDispatch, 1, args);
}

} // namespace canopy
