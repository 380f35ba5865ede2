// bounds: the LBVH's boxes bottom-up by one atomic arrival flag per internal node
// (shaders/bounds.comp), the report seed/realtime-gpu-raytracing.md, section III.B.3 and Fig. 3,
// on T. Karras, "Maximizing Parallelism in the Construction of BVHs, Octrees, and k-d Trees"
// (HPG 2012). The arrival counts were cleared by the hierarchy pass of the same build.
#include "lbvh_build.h"
#include "passes.h"

namespace canopy {

void recordBounds(const VulkanContext& ctx, VkCommandBuffer cmd, PassTimer& timer, GpuLbvh& lbvh, uint32_t count) {
    gpu::BoundsArgs a{};
    a.leaves = lbvh.leaves.address;
    a.nodes = lbvh.nodes.address;
    a.leafParent = lbvh.leafParent.address;
    a.arrivals = lbvh.arrivals.address;
    a.header = lbvh.header.address;
    a.count = count;   // one thread per leaf; threads past leafCount exit
    recordPass(ctx, cmd, timer, "bounds", lbvh.programs.bounds, count, a);
}

} // namespace canopy
