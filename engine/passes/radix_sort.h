// radix_sort: Canopy's GPU LSD radix sort of (key, uint32 value) pairs, stable.
//
//   RadixSort sort = createRadixSort(ctx, maxCount, RadixSortOptions{});  // buffers sized once
//   (write count keys into sort.keys[0], count values into sort.values[0])
//   uint32_t r = recordRadixSort(ctx, cmd, timer, sort, count, keyBits);  // sorted: keys[r], values[r]
//   destroyRadixSort(ctx, sort);
//
// Keys are uint64, except in a sort created with narrowKeys, whose sorts of at most 32 bits take
// uint32 keys (half the traffic): radixSortKeyBytes says which. Only the low keyBits bits (1..64)
// are sorted; higher bits travel with the key. Stable: with values 0..n-1, equal keys keep index
// order (the LBVH's tie break, as in Karras 2012). Nothing is allocated per call.
//
// The passes are those of Adinets & Merrill, "Onesweep: A Faster Least Significant Digit Radix
// Sort for GPUs" (2022): one upfront histogram pass counts the digits of every pass at once
// ("sort.histogram"), then each of the ceil(keyBits / digitBits) passes reads the keys once
// ("sort.scatter"): a tile ranks its keys locally by subgroup ballots (Ashkiani et al., "GPU
// Multisplit", 2016) and finds its digits' output positions by decoupled look-back over the
// earlier tiles' counts (Merrill & Garland, "Single-pass Parallel Prefix Scan with Decoupled
// Look-back", 2016), tiles numbered by an atomic counter in the order they start so that none
// waits on a tile that has not started, and with the counting fallback of Smith, Levien & Owens,
// "Decoupled Fallback: A Portable Single-Pass GPU Scan" (2025), none waits unboundedly (lavapipe
// caps a shader's loop iterations). A count of at most localTileSize keys is sorted whole by
// one workgroup in shared memory, one dispatch ("sort.local"). Before them: Satish, Harris &
// Garland, "Designing Efficient Sorting Algorithms for Manycore GPUs" (IPDPS 2009) and Merrill &
// Grimshaw, "High Performance and Scalable Radix Sorting" (2011), whose per-pass histogram, scan
// and scatter this sort replaced. Variants under measurement (RadixSortOptions' atomicRank,
// keyWords, pollLoads, digitBits up to 10; docs/benchmarks.md): on a GPU with subgroup shuffles the
// atomic ranking and 32-bit key words are the default (measured fastest); the others are off unless
// asked for.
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
    uint32_t digitBits = 0;       ///< 1..10 bits per pass: fewer passes vs bigger tables; 0: 8, or
                                  ///< $CANOPY_SORT_DIGIT_BITS (a measurement knob)
    uint32_t workgroupSize = 0;   ///< 0: 256, halved until the scatter's shared memory fits
    uint32_t itemsPerThread = 0;  ///< keys per invocation (tile = workgroup x items); 0: by device,
                                  ///< or $CANOPY_SORT_ITEMS (a measurement knob)
    std::optional<bool> reorder;  ///< the scatter sorts its tile in shared memory first, so global
                                  ///< writes are coalesced runs; unset: by device
    bool narrowKeys = false;      ///< sorts of keyBits <= 32 take uint32 keys in keys[] (the caller
                                  ///< writes and reads them so); wider ones uint64 keys
    bool localSort = true;        ///< counts up to localTileSize: one workgroup, one dispatch
    // Variants under measurement (tools/gpu_bench_sort.sh; sort_args.h's SORT_RANK_ATOMIC and
    // SORT_KEY_WORDS, SORT_POLL_LOAD); unset: $CANOPY_SORT_RANK (ballot | atomic),
    // $CANOPY_SORT_WORDS (0 | 1), $CANOPY_SORT_POLL (atomic | load), else the device's default
    // (atomic ranking and key words on a GPU with subgroup shuffles, off on lavapipe; no polling loads).
    std::optional<bool> atomicRank; ///< the ranking bumps counters by atomics and shuffles, no subgroup barriers
    std::optional<bool> keyWords; ///< keys in 32-bit registers; uint64 keys reordered keys then values
    std::optional<bool> pollLoads;///< the look-back polls by relaxed atomic loads ($CANOPY_SORT_POLL: atomic | load)
    uint32_t fallbackPolls = 0;   ///< polls of an unpublished tile before the look-back counts its
                                  ///< keys itself; 0: by device (tests force the fallback with 1)
};

/// One key width's programs (the uint64 ones always, the uint32 ones with narrowKeys).
struct RadixSortPrograms {
    ComputeProgram histogram;     ///< shaders/sort_histogram.comp: every pass's digit counts at once
    ComputeProgram scatter;       ///< shaders/sort_scatter.comp: one pass, decoupled look-back
    ComputeProgram local;         ///< shaders/sort_local.comp: a whole sort of one tile (unset without localSort)
};

struct RadixSort {
    RadixSortPrograms programs[2];///< [0] uint32 keys (narrowKeys only), [1] uint64 keys
    GpuBuffer keys[2];            ///< ping-pong (uint64, or uint32: radixSortKeyBytes); the caller writes keys[0]
    GpuBuffer values[2];          ///< uint32 ping-pong; the caller writes values[0]
    GpuBuffer digitCounts;        ///< the upfront histogram, [pass * radix + digit] (filled with 0 by each sort)
    GpuBuffer status;             ///< look-back status words, two arrays of [tile * radix + digit]
    GpuBuffer tileCounters;       ///< per pass, the next tile index
    uint32_t maxCount = 0;
    uint32_t maxTiles = 0;
    uint32_t digitBits = 0;
    uint32_t radix = 0;           ///< 2^digitBits: words per tile in status, per pass in digitCounts
    bool atomicRank = false;      ///< the variants it was created with (RadixSortOptions)
    bool keyWords = false;
    bool pollLoads = false;
    uint32_t tileSize = 0;        ///< keys per workgroup
    uint32_t localTileSize = 0;   ///< the most keys sort_local sorts (0: never)
    bool narrowKeys = false;
    std::string timerPrefix = "sort"; ///< its passes are timed as PREFIX.histogram, PREFIX.scatter, PREFIX.local
};

/// Throws canopy::Error for options out of range, a tile whose counters do not fit the device's
/// shared memory, or a device without the subgroup operations the sort needs.
RadixSort createRadixSort(const VulkanContext& ctx, uint32_t maxCount, const RadixSortOptions& options = {});
void destroyRadixSort(const VulkanContext& ctx, RadixSort& sort);

/// Sorts the first `count` pairs of keys[0]/values[0] by their low keyBits bits; returns the
/// index (0 or 1) of the buffers holding the result, radixSortResult(sort, keyBits). Starts with a
/// compute barrier (the caller's writes to keys[0]/values[0] by copy or shader become visible)
/// and ends with one. Throws canopy::Error for count > maxCount or keyBits outside 1..64.
/// Records 1 + passes dispatches ("sort.histogram", then "sort.scatter" per pass), or one
/// ("sort.local") for a count of at most localTileSize.
uint32_t recordRadixSort(const VulkanContext& ctx, VkCommandBuffer cmd, PassTimer& timer, RadixSort& sort,
                         uint32_t count, uint32_t keyBits);

/// The same sort of a count that the GPU wrote (uint32 at `count`), its tiles dispatched by the
/// grid the GPU wrote for them (one workgroup per tileSize keys) for the histogram and every pass
/// (workgroups past the count's tiles return at once). Never the local sort.
uint32_t recordRadixSort(const VulkanContext& ctx, VkCommandBuffer cmd, PassTimer& timer, RadixSort& sort,
                         VkDeviceAddress count, const IndirectGrid& tiles, uint32_t keyBits);

/// Bytes of one key in keys[] for a sort of keyBits bits: 4 where the sort has narrowKeys and
/// keyBits <= 32, else 8.
uint32_t radixSortKeyBytes(const RadixSort& sort, uint32_t keyBits);

/// Which of keys[]/values[] holds the sorted pairs after a sort of keyBits bits.
uint32_t radixSortResult(const RadixSort& sort, uint32_t keyBits);

/// Timer pairs one recordRadixSort uses at most (size the caller's PassTimer with it).
uint32_t radixSortTimerPairs(const RadixSort& sort, uint32_t keyBits);

/// Benchmark helper: the median GPU time (timestamps around the whole sort, milliseconds) of
/// `repeats` sorts of `count` random keyBits-bit keys, after one warm-up sort. When perPass is
/// given, it receives the median of each named pass ("sort.histogram", ...) with its dispatches.
double timeRadixSortMs(const VulkanContext& ctx, uint32_t count, uint32_t keyBits, const RadixSortOptions& options,
                       uint32_t repeats, std::vector<PassTime>* perPass = nullptr);

} // namespace canopy
