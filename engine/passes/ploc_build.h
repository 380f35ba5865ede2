// The PLOC build on the GPU (D. Meister and J. Bittner, "Parallel Locally-Ordered Clustering for
// Bounding Volume Hierarchy Construction", IEEE TVCG 2018): after the LBVH's Morton sort and its
// leaves pass, the leaves are clustered bottom-up by mutual nearest neighbours in Morton order,
// into the LBVH's own node, leaf-parent and header buffers, so that the result is the same
// traversal layout (node 0 the root, leaves in Morton order over the sorted primitives) and every
// traversal and the wide collapse walk it unchanged. It equals engine/reference/cpu_ploc.cpp's
// tree bit for bit. Nothing is read back: the cluster count lives on the GPU.
#pragma once
#include <cstdint>
#include "lbvh_build.h"
#include "shaders/shared/ploc_args.h"

namespace canopy {

struct GpuPloc {
    uint32_t maxTriangles = 0;
    uint32_t gridIterations = 0;  ///< grid iterations recorded before the tail (plocGridIterations)
    ComputeProgram init, nearest, flags, merge, tail;
    GpuBuffer clusters[2];        ///< gpu::PlocCluster, N each: an iteration reads one, writes the other
    GpuBuffer neighbours;         ///< uint32, N: each cluster's nearest
    GpuBuffer offsets;            ///< uint32, N: survivor flags, scanned in place
    GpuBuffer state;              ///< uint32 words (ploc_args.h: kPlocCount, kPlocLive, per iteration)
    GpuBuffer grids;              ///< VkDispatchIndirectCommand per grid iteration
};

/// Grid iterations the build records for up to maxTriangles leaves (see ploc_build.cpp).
uint32_t plocGridIterations(uint32_t maxTriangles);

GpuPloc createGpuPloc(const VulkanContext& ctx, uint32_t maxTriangles);
void destroyGpuPloc(const VulkanContext& ctx, GpuPloc& ploc);

/// Records the clustering of the leaves that recordLeaves wrote into `lbvh` (count primitives):
/// init, the grid iterations, the tail, all timed as "ploc". The tree is in lbvh's nodes,
/// leafParent and header afterwards (readbackLbvh reads it).
void recordPloc(const VulkanContext& ctx, VkCommandBuffer cmd, PassTimer& timer, GpuPloc& ploc, GpuLbvh& lbvh,
                uint32_t count);

} // namespace canopy
