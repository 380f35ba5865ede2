// prefix_scan: reduce-then-scan over tiles, recursive over the tile sums
// (shaders/scan_reduce.comp, shaders/scan_downsweep.comp). See prefix_scan.h.
#include "prefix_scan.h"
#include <algorithm>
#include "core/error.h"
#include "shaders/shared/scan_args.h"

namespace canopy {
namespace {

uint32_t tilesOf(uint32_t count, uint32_t tileSize) { return count == 0 ? 0 : (count - 1) / tileSize + 1; }

// Scratch words for every level below a scan of `count` elements.
uint64_t scratchWords(uint32_t count, uint32_t tileSize) {
    uint64_t words = 0;
    for (uint32_t n = tilesOf(count, tileSize); n > 1; n = tilesOf(n, tileSize)) words += n;
    return words;
}

void recordLevel(VkCommandBuffer cmd, const PrefixScan& scan, VkDeviceAddress in, VkDeviceAddress out,
                 uint32_t count, bool inclusive, uint64_t scratchOffset, uint32_t& dispatches,
                 const GpuScanCount& gpuCount, uint32_t level) {
    uint32_t tiles = tilesOf(count, scan.tileSize);
    gpu::ScanArgs args{};
    args.src = in;
    args.dst = out;
    args.countRef = gpuCount.at;
    args.count = count;
    args.inclusive = inclusive ? 1u : 0u;
    args.countTile = gpuCount.tile;
    args.countMul = gpuCount.mul;
    args.level = level;
    if (tiles > 1) {
        // Tile sums, scanned exclusively in place one level down, seed the tiles of this level.
        args.tileSums = scan.tileSums.address + scratchOffset * 4;
        args.hasTileSums = 1;
        dispatch(cmd, scan.reduce, tiles * scan.reduce.localSize, args);
        computeBarrier(cmd);
        recordLevel(cmd, scan, args.tileSums, args.tileSums, tiles, false, scratchOffset + tiles, dispatches, gpuCount,
                    level + 1);
        dispatches += 1;
    }
    dispatch(cmd, scan.downsweep, tiles * scan.downsweep.localSize, args);
    computeBarrier(cmd);
    dispatches += 1;
}

} // namespace

void requireSubgroupOperations(const VulkanContext& ctx, const char* what) {
    VkPhysicalDeviceSubgroupProperties subgroup{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_SUBGROUP_PROPERTIES};
    VkPhysicalDeviceProperties2 props{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_PROPERTIES_2};
    props.pNext = &subgroup;
    vkGetPhysicalDeviceProperties2(ctx.physical, &props);
    const VkSubgroupFeatureFlags need =
        VK_SUBGROUP_FEATURE_BASIC_BIT | VK_SUBGROUP_FEATURE_ARITHMETIC_BIT | VK_SUBGROUP_FEATURE_BALLOT_BIT;
    if (!(subgroup.supportedStages & VK_SHADER_STAGE_COMPUTE_BIT) || (subgroup.supportedOperations & need) != need)
        throw Error(std::string(what) + ": device '" + ctx.deviceName +
                    "' lacks subgroup basic, arithmetic or ballot operations in compute shaders");
}

PrefixScan createPrefixScan(const VulkanContext& ctx, uint32_t maxCount) {
    requireSubgroupOperations(ctx, "prefix scan");
    PrefixScan scan;
    uint32_t localSize = std::min(gpu::kScanWorkgroupSize, ctx.limits.maxWorkgroupSize);
    if (localSize % std::max(ctx.limits.subgroupSize, 1u) != 0)
        throw Error("prefix scan: workgroup size " + std::to_string(localSize) + " is not a multiple of the subgroup size " +
                    std::to_string(ctx.limits.subgroupSize));
    scan.maxCount = maxCount;
    scan.tileSize = localSize * gpu::kScanItemsPerThread;
    try {
        scan.reduce = createProgram(ctx, "scan_reduce", sizeof(gpu::ScanArgs), localSize);
        scan.downsweep = createProgram(ctx, "scan_downsweep", sizeof(gpu::ScanArgs), localSize);
        scan.tileSums = createBuffer(ctx, scratchWords(maxCount, scan.tileSize) * 4, "scan.tileSums");
    } catch (...) {
        destroyPrefixScan(ctx, scan);
        throw;
    }
    return scan;
}

void destroyPrefixScan(const VulkanContext& ctx, PrefixScan& scan) {
    destroyProgram(ctx, scan.reduce);
    destroyProgram(ctx, scan.downsweep);
    destroyBuffer(ctx, scan.tileSums);
    scan = PrefixScan{};
}

void recordScan(const VulkanContext& ctx, VkCommandBuffer cmd, PassTimer& timer, PrefixScan& scan,
                VkDeviceAddress in, VkDeviceAddress out, uint32_t count, bool inclusive, const char* timerName,
                const GpuScanCount& gpuCount) {
    if (count > scan.maxCount)
        throw Error("prefix scan: " + std::to_string(count) + " elements, more than the " + std::to_string(scan.maxCount) +
                    " it was created for");
    if (count == 0) return;
    uint32_t dispatches = 0;
    uint32_t pair = beginPass(ctx, cmd, timer, timerName);
    recordLevel(cmd, scan, in, out, count, inclusive, 0, dispatches, gpuCount, 0);
    endPass(ctx, cmd, timer, pair, dispatches);
}

} // namespace canopy
