// The H-PLOC build on the GPU (C. Benthin, D. Meister, J. Barczak, R. Mehalwal, J. Tsakok,
// A. Kensler, "H-PLOC: Hierarchical Parallel Locally-Ordered Clustering for Bounding Volume
// Hierarchy Construction", HPG 2024): after the LBVH's Morton sort and its leaves pass, ONE
// dispatch (shaders/hploc.comp) climbs the Morton order's radix tree bottom-up and clusters every
// range of more than kHplocThreshold leaves with PLOC's nearest-neighbour rule on the way, into
// the LBVH's own node, leaf-parent and header buffers (the same traversal layout as the LBVH and
// PLOC trees). It equals engine/reference/cpu_hploc.cpp's tree bit for bit; nothing is read back.
#pragma once
#include <cstdint>
#include "lbvh_build.h"
#include "shaders/shared/hploc_args.h"

namespace canopy {

struct GpuHploc {
    uint32_t maxTriangles = 0;
    uint32_t radius = gpu::kHplocRadius; ///< the search radius the pass runs with (tests vary it)
    ComputeProgram program;   ///< hploc.comp, kHplocCapacity invocations per workgroup
    GpuBuffer clusters;       ///< gpu::PlocCluster, N: each range's clusters at its first leaf
    GpuBuffer counts;         ///< uint32, N: a merged range's cluster count at its first leaf
    GpuBuffer slots;          ///< uint32, N: per boundary, the first arrival's far end (kInvalid at the start)
};

GpuHploc createGpuHploc(const VulkanContext& ctx, uint32_t maxTriangles);
void destroyGpuHploc(const VulkanContext& ctx, GpuHploc& hploc);

/// Records the clustering of the leaves that recordLeaves wrote into `lbvh` (count primitives):
/// a fill of the slots and one dispatch, timed as "hploc". The tree is in lbvh's nodes,
/// leafParent and header afterwards (readbackLbvh reads it).
void recordHploc(const VulkanContext& ctx, VkCommandBuffer cmd, PassTimer& timer, GpuHploc& hploc, GpuLbvh& lbvh,
                 uint32_t count);

} // namespace canopy
