// raygen: eye rays by DESIGN.md's camera model (shaders/raygen.comp).
#include "passes.h"

namespace canopy {

void recordRaygen(const VulkanContext& ctx, VkCommandBuffer cmd, PassTimer& timer, const FramePrograms& p,
                  const gpu::RaygenArgs& args) {
    recordPass(ctx, cmd, timer, "raygen", p.raygen, args.camera.width * args.camera.height, args);
}

} // namespace canopy
