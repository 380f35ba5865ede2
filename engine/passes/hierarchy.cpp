// hierarchy: the LBVH topology on the GPU, one thread per internal node (shaders/hierarchy.comp),
// after T. Karras, "Maximizing Parallelism in the Construction of BVHs, Octrees, and k-d Trees"
// (HPG 2012) and the report seed/realtime-gpu-raytracing.md, section III.B.3.
#include "lbvh_build.h"
#include "passes.h"

namespace canopy {

void recordHierarchy(const VulkanContext& ctx, VkCommandBuffer cmd, PassTimer& timer, GpuLbvh& lbvh,
                     uint32_t count, const reference::LbvhOptions& o) {
    gpu::HierarchyArgs a{};
    a.leafKeys = lbvh.leafKeys.address;
    a.nodes = lbvh.nodes.address;
    a.leafParent = lbvh.leafParent.address;
    a.arrivals = lbvh.arrivals.address;
    a.header = lbvh.header.address;
    a.count = count;   // leafCount <= count internal nodes + 1: threads past leafCount - 2 exit
    a.leafBits = o.leafBits;
    recordPass(ctx, cmd, timer, "hierarchy", lbvh.programs.hierarchy, count, a);
}

} // namespace canopy
