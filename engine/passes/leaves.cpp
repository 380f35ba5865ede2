// leaves: the LBVH's leaves from runs of equal truncated Morton codes, cut at maxLeafSize
// (cpu_lbvh.cpp rule 5), after the report seed/realtime-gpu-raytracing.md, section III.B.2:
// one thread per primitive flags leaf starts (leaves_flags), an inclusive scan numbers the leaves
// (the shared prefix scan, engine/passes/prefix_scan.h), each leaf start records its position
// (leaves_starts), one thread per leaf gathers its count, box and key (leaves_bounds). On
// T. Karras, "Maximizing Parallelism in the Construction of BVHs, Octrees, and k-d Trees" (HPG 2012).
// All of it is timed as "leaves" (three timer pairs of that name, which the timer adds up).
#include "lbvh_build.h"
#include "passes.h"

namespace canopy {

void recordLeaves(const VulkanContext& ctx, VkCommandBuffer cmd, PassTimer& timer, GpuLbvh& lbvh,
                  VkDeviceAddress codes, VkDeviceAddress prims, VkDeviceAddress triangles, uint32_t count,
                  const reference::LbvhOptions& o, uint32_t codeBytes) {
    if (codeBytes != 8 && (codeBytes != 4 || o.mortonBits > 32))
        throw Error("LBVH leaves: " + std::to_string(codeBytes) + "-byte codes of " + std::to_string(o.mortonBits) + " bits");
    const LbvhPrograms& p = lbvh.programs;
    const uint32_t shift = o.mortonBits - o.leafBits;

    // The header starts as the empty tree: all that an empty build leaves behind.
    gpu::LbvhHeader header{};
    header.root = gpu::kInvalid;
    header.primCount = count;
    vkCmdUpdateBuffer(cmd, lbvh.header.buffer, 0, sizeof(header), &header);
    computeBarrier(cmd);
    if (count == 0) return;

    gpu::LeavesFlagsArgs f{};
    f.codes = codes;
    f.flags = lbvh.leafIndex.address;
    f.count = count;
    f.shift = shift;
    f.maxLeafSize = o.maxLeafSize;
    f.narrowCodes = codeBytes == 4 ? 1u : 0u;
    recordPass(ctx, cmd, timer, "leaves", p.flags, count, f);

    recordScan(ctx, cmd, timer, lbvh.scan, lbvh.leafIndex.address, lbvh.leafIndex.address, count, true, "leaves");

    uint32_t pair = beginPass(ctx, cmd, timer, "leaves");
    gpu::LeavesStartsArgs s{};
    s.scan = lbvh.leafIndex.address;
    s.leaves = lbvh.leaves.address;
    s.header = lbvh.header.address;
    s.count = count;
    dispatch(cmd, p.starts, count, s);
    computeBarrier(cmd);

    gpu::LeavesBoundsArgs b{};
    b.codes = codes;
    b.prims = prims;
    b.triangles = triangles;
    b.leaves = lbvh.leaves.address;
    b.leafKeys = lbvh.leafKeys.address;
    b.header = lbvh.header.address;
    b.count = count;
    b.shift = shift;
    b.narrowCodes = f.narrowCodes;
    dispatch(cmd, p.leafBounds, count, b);
    endPass(ctx, cmd, timer, pair, 2);
    computeBarrier(cmd);
}

} // namespace canopy
