// prefix_scan: GPU sum scans (exclusive or inclusive) of uint32 arrays of any length.
//
//   PrefixScan scan = createPrefixScan(ctx, maxCount);              // scratch sized once, here
//   recordScan(ctx, cmd, timer, scan, in, out, count, inclusive);   // in == out is allowed
//   destroyPrefixScan(ctx, scan);
//
// `in` and `out` are device addresses of uint32 arrays (count elements, 0 <= count <= maxCount).
// Sums wrap modulo 2^32. The whole scan is one timer pair (named "scan" unless told otherwise)
// and ends with a compute barrier, so the next pass may read `out`; the caller's previous pass
// must have ended with one (recordPass does). Nothing is allocated per call.
//
// Reduce-then-scan as in Merrill & Grimshaw, "Parallel Scan for Stream Architectures" (2009):
// per-tile sums (scan_reduce), the sums scanned recursively, then each tile scanned seeded with
// its prefix (scan_downsweep); the workgroup scan is two-level over subgroups (Harris, Sengupta &
// Owens, "Parallel Prefix Sum (Scan) with CUDA", GPU Gems 3, 2007, with subgroup operations for
// the warp level).
#pragma once
#include <cstdint>
#include <vector>
#include "core/compute_program.h"
#include "core/gpu_buffer.h"
#include "core/pass_timer.h"

namespace canopy {

struct PrefixScan {
    ComputeProgram reduce;        ///< shaders/scan_reduce.comp
    ComputeProgram downsweep;     ///< shaders/scan_downsweep.comp
    GpuBuffer tileSums;           ///< every level's tile sums, level after level
    uint32_t maxCount = 0;
    uint32_t tileSize = 0;        ///< elements per workgroup
};

/// Throws canopy::Error when the device lacks subgroup arithmetic or ballot in compute shaders.
PrefixScan createPrefixScan(const VulkanContext& ctx, uint32_t maxCount);
void destroyPrefixScan(const VulkanContext& ctx, PrefixScan& scan);

/// A count the GPU wrote, for recordScan: the scan covers count[0] elements, or with `tile` nonzero
/// `mul` x count[0]'s tiles of `tile` (the radix sort's table), at most its `count` argument.
struct GpuScanCount {
    VkDeviceAddress at = 0;
    uint32_t tile = 0, mul = 1;
};

/// Records out[i] = sum of in[0..i) (exclusive) or in[0..i] (inclusive). Throws canopy::Error when
/// count > scan.maxCount. With gpuCount, the grids are count's and the workgroups past the GPU's
/// count return at once.
void recordScan(const VulkanContext& ctx, VkCommandBuffer cmd, PassTimer& timer, PrefixScan& scan,
                VkDeviceAddress in, VkDeviceAddress out, uint32_t count, bool inclusive,
                const char* timerName = "scan", const GpuScanCount& gpuCount = {});

/// Throws canopy::Error naming `what` unless compute shaders have basic, arithmetic and ballot
/// subgroup operations (the scan and the radix sort need them).
void requireSubgroupOperations(const VulkanContext& ctx, const char* what);

} // namespace canopy
