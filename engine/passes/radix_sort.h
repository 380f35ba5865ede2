// radix_sort: Canopy's GPU LSD radix sort of (uint64 key, uint32 value) pairs, stable.
//
//   RadixSort sort = createRadixSort(ctx, maxCount, RadixSortOptions{});  // buffers sized once
//   (write count keys into sort.keys[0], count values into sort.values[0])
//   uint32_t r = recordRadixSort(ctx, cmd, timer, sort, count, keyBits);  // sorted: keys[r], values[r]
//   destroyRadixSort(ctx, sort);
//
// Only the low keyBits bits (1..64) are sorted; higher bits travel with the key. Stable: with
// values 0..n-1, equal keys keep index order (the LBVH's tie break, as in Karras 2012). Each of the
// ceil(keyBits / digitBits) passes records "sort.histogram", "sort.scan" and "sort.scatter"
// (3 timer pairs per pass). Nothing is allocated per call.
//
// The pass structure is the classic one of Satish, Harris & Garland, "Designing Efficient Sorting
// Algorithms for Manycore GPUs" (IPDPS 2009) and Merrill & Grimshaw, "High Performance and
// Scalable Radix Sorting" (2011): per-tile digit histograms, one scan of the digit-major table,
// a stable scatter; local ranks by subgroup ballots (Ashkiani et al., "GPU Multisplit", 2016).
#pragma once
#include <cstdint>
#include <optional>
#include <string>
#include <vector>
#include "core/compute_program.h"
#include "core/gpu_buffer.h"
#include "core/pass_timer.h"
#include "passes/prefix_scan.h"

namespace canopy {

/// Tunables of the sort, chosen by measurement (0 / unset = the default for the device; the
/// measurements behind the defaults are in radix_sort.cpp).
struct RadixSortOptions {
    uint32_t digitBits = 8;       ///< 1..8 bits per pass: fewer passes vs a bigger histogram table
    uint32_t workgroupSize = 0;   ///< 0: 256, halved until the scatter's shared memory fits
    uint32_t itemsPerThread = 0;  ///< keys per invocation (tile = workgroup x items); 0: by device
    std::optional<bool> reorder;  ///< the scatter sorts its tile in shared memory first, so global
                                  ///< writes are coalesced runs; unset: by device
};

struct RadixSort {
    ComputeProgram histogram;     ///< shaders/sort_histogram.comp
    ComputeProgram scatter;       ///< shaders/sort_scatter.comp
    PrefixScan scan;              ///< over the digit-major histogram table
    GpuBuffer keys[2];            ///< uint64 ping-pong; the caller writes keys[0]
    GpuBuffer values[2];          ///< uint32 ping-pong; the caller writes values[0]
    GpuBuffer digitCounts;        ///< per-tile digit counts, digit-major: [digit * tiles + tile]
    uint32_t maxCount = 0;
    uint32_t digitBits = 0;
    uint32_t tileSize = 0;        ///< keys per workgroup
    std::string timerPrefix = "sort"; ///< its passes are timed as PREFIX.histogram, PREFIX.scan, PREFIX.scatter
};

/// Throws canopy::Error for options out of range, a tile whose counters do not fit the device's
/// shared memory, or a device without the subgroup operations the sort needs.
RadixSort createRadixSort(const VulkanContext& ctx, uint32_t maxCount, const RadixSortOptions& options = {});
void destroyRadixSort(const VulkanContext& ctx, RadixSort& sort);

/// Sorts the first `count` pairs of keys[0]/values[0] by their low keyBits bits; returns the
/// index (0 or 1) of the buffers holding the result, radixSortResult(sort, keyBits). Starts with a
/// compute barrier (the caller's writes to keys[0]/values[0] by copy or shader become visible)
/// and ends with one. Throws canopy::Error for count > maxCount or keyBits outside 1..64.
uint32_t recordRadixSort(const VulkanContext& ctx, VkCommandBuffer cmd, PassTimer& timer, RadixSort& sort,
                         uint32_t count, uint32_t keyBits);

/// The same sort of a count that the GPU wrote (uint32 at `count`), its tiles dispatched by the
/// grid the GPU wrote for them (one workgroup per tileSize keys) and the table scanned at its
/// largest (entries past the count's tiles only follow the part that is used).
uint32_t recordRadixSort(const VulkanContext& ctx, VkCommandBuffer cmd, PassTimer& timer, RadixSort& sort,
                         VkDeviceAddress count, const IndirectGrid& tiles, uint32_t keyBits);

/// Which of keys[]/values[] holds the sorted pairs after a sort of keyBits bits.
uint32_t radixSortResult(const RadixSort& sort, uint32_t keyBits);

/// Timer pairs one recordRadixSort uses (size the caller's PassTimer with it).
uint32_t radixSortTimerPairs(const RadixSort& sort, uint32_t keyBits);

/// Benchmark helper: the median GPU time (timestamps around the whole sort, milliseconds) of
/// `repeats` sorts of `count` random keyBits-bit keys, after one warm-up sort. When perPass is
/// given, it receives the median of each named pass ("sort.histogram", ...).
double timeRadixSortMs(const VulkanContext& ctx, uint32_t count, uint32_t keyBits, const RadixSortOptions& options,
                       uint32_t repeats, std::vector<PassTime>* perPass = nullptr);

} // namespace canopy
