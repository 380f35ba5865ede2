// The LBVH rebuilt on the GPU after the sort: leaves -> hierarchy -> bounds, three named passes.
// This work is based on: T. Karras, "Maximizing Parallelism in the Construction of BVHs, Octrees,
// and k-d Trees" (HPG 2012), and the report seed/realtime-gpu-raytracing.md, section III.B
// (leaves from truncated Morton codes and an inclusive scan; bounds bottom-up by atomic flags).
// The result equals engine/reference/cpu_lbvh.cpp's tree (rules 5-8) bit for bit.
//
// Input: the sorted codes and primitive indices (the sort's output) and the triangles, all by
// device address. Every buffer is sized once for the scene's largest triangle count; a build
// allocates nothing and reads nothing back: the leaf count and the root stay in a GPU header.
#pragma once
#include <cstdint>
#include "core/compute_program.h"
#include "core/gpu_buffer.h"
#include "core/pass_timer.h"
#include "prefix_scan.h"
#include "reference/cpu_lbvh.h"
#include "shaders/shared/lbvh_args.h"

namespace canopy {

/// The build's programs (pipelines), created once.
struct LbvhPrograms {
    ComputeProgram flags;       ///< leaves_flags
    ComputeProgram starts;      ///< leaves_starts
    ComputeProgram leafBounds;  ///< leaves_bounds
    ComputeProgram hierarchy;
    ComputeProgram bounds;
};

/// Everything one build writes, sized for maxTriangles. nodes/leaves are the traversal layout
/// (gpu::BvhNode, gpu::BvhLeaf) and together with the sorted prims they are the tree the frame
/// traverses; header holds leafCount, nodeCount, root and the root box.
struct GpuLbvh {
    uint32_t maxTriangles = 0;
    LbvhPrograms programs;
    GpuBuffer nodes;        ///< gpu::BvhNode, max(N-1, 1)
    GpuBuffer leaves;       ///< gpu::BvhLeaf, N
    GpuBuffer leafParent;   ///< uint32, N
    GpuBuffer leafKeys;     ///< uint64, N: truncated code of each leaf's first primitive
    GpuBuffer arrivals;     ///< uint32, N: arrival count per internal node (cleared by hierarchy)
    GpuBuffer leafIndex;    ///< uint32, N: leaf-start flags, scanned in place (leaves up to i)
    GpuBuffer header;       ///< gpu::LbvhHeader
    PrefixScan scan;        ///< the shared GPU scan, sized for N
};

/// Creates the programs (and the prefix scan's) and every buffer for up to maxTriangles. Throws
/// canopy::Error when the device cannot hold the buffers or lacks the scan's subgroup operations.
GpuLbvh createGpuLbvh(const VulkanContext& ctx, uint32_t maxTriangles);
void destroyGpuLbvh(const VulkanContext& ctx, GpuLbvh& lbvh);

/// The options as the CPU reference normalises them (cpu_lbvh.cpp, rule 0).
reference::LbvhOptions normalisedLbvhOptions(const reference::LbvhOptions& options);

/// Records leaves -> hierarchy -> bounds for count (<= maxTriangles) sorted primitives: codes
/// (full-width Morton codes, uint64 or with codeBytes 4 uint32), prims (uint32 triangle indices),
/// triangles (gpu::Triangle).
/// Each pass is timed under its name; a barrier follows each, so the tree is ready after the call.
void recordLbvhTopology(const VulkanContext& ctx, VkCommandBuffer cmd, PassTimer& timer, GpuLbvh& lbvh,
                        VkDeviceAddress codes, VkDeviceAddress prims, VkDeviceAddress triangles, uint32_t count,
                        const reference::LbvhOptions& options, uint32_t codeBytes = 8);

/// The passes one by one (recordLbvhTopology calls them in this order).
void recordLeaves(const VulkanContext& ctx, VkCommandBuffer cmd, PassTimer& timer, GpuLbvh& lbvh,
                  VkDeviceAddress codes, VkDeviceAddress prims, VkDeviceAddress triangles, uint32_t count,
                  const reference::LbvhOptions& normalised, uint32_t codeBytes = 8);
void recordHierarchy(const VulkanContext& ctx, VkCommandBuffer cmd, PassTimer& timer, GpuLbvh& lbvh,
                     uint32_t count, const reference::LbvhOptions& normalised);
void recordBounds(const VulkanContext& ctx, VkCommandBuffer cmd, PassTimer& timer, GpuLbvh& lbvh, uint32_t count);

/// Reads the header after the build's fence.
gpu::LbvhHeader readLbvhHeader(const VulkanContext& ctx, const GpuLbvh& lbvh);

/// Reads the built tree back as a reference::Bvh (for tests, stats and validateBvh): nodes,
/// leaves, leafParent, root and bounds from lbvh; mortonCodes and primIndices from the build's
/// input buffers (count entries each; codes of codeBytes each, widened to uint64).
reference::Bvh readbackLbvh(const VulkanContext& ctx, const GpuLbvh& lbvh, const GpuBuffer& codes,
                            const GpuBuffer& prims, uint32_t count, uint32_t codeBytes = 8);

} // namespace canopy
