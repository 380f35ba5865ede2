// radix_sort: LSD radix sort passes (shaders/sort_histogram.comp, sort_scatter.comp) around the
// prefix scan of the digit-major histogram table. See radix_sort.h.
#include "radix_sort.h"
#include <algorithm>
#include <cstring>
#include <numeric>
#include <random>
#include "core/error.h"
#include "core/scope_exit.h"
#include "passes/passes.h"
#include "shaders/shared/sort_args.h"

namespace canopy {
namespace {

// Defaults by measurement (the bench test RadixSort.DISABLED_Timings; median of 5 after a warm-up).
// GPU, NVIDIA H200 (subgroup 32), 30-bit keys at 2^20 / 2^22 / 2^24, workgroup 256:
//   4 keys per invocation, reorder   0.26 / 0.67 / 5.7 ms   <- default
//   8 keys per invocation, reorder   0.28 / 0.82 / 8.1 ms
//   16 keys (workgroup 128), reorder 0.32 / 0.95 / 12.2 ms
//   8 keys per invocation, no reorder 0.33 / 1.12 / 17.4 ms
//   6-bit digits, 8 keys, reorder    0.32 / 0.90 / 10.1 ms
// lavapipe (2 shared CPU cores, noisy): 16 keys per invocation and no reorder ran fastest, about
// 2x over 8 keys, 1.3x over the reorder (its shared memory is ordinary cache: reordering is only
// extra work there).
constexpr uint32_t kDefaultWorkgroupSize = 256;
constexpr uint32_t kCpuItemsPerThread = 16;
constexpr bool kCpuReorder = false;
constexpr uint32_t kGpuItemsPerThread = 4;
constexpr bool kGpuReorder = true;

uint32_t tilesOf(uint32_t count, uint32_t tileSize) { return count == 0 ? 0 : (count - 1) / tileSize + 1; }

// The smallest subgroup the device may run a compute shader with: the scatter keeps one row of
// digit counters per subgroup, so its table is sized for the most subgroups a workgroup can have.
uint32_t minSubgroupSize(const VulkanContext& ctx) {
    uint32_t n = 0;
    vkEnumerateDeviceExtensionProperties(ctx.physical, nullptr, &n, nullptr);
    std::vector<VkExtensionProperties> exts(n);
    vkEnumerateDeviceExtensionProperties(ctx.physical, nullptr, &n, exts.data());
    bool sizeControl = std::any_of(exts.begin(), exts.end(), [](const VkExtensionProperties& e) {
        return !std::strcmp(e.extensionName, VK_EXT_SUBGROUP_SIZE_CONTROL_EXTENSION_NAME);
    });
    if (!sizeControl) return ctx.limits.subgroupSize;
    VkPhysicalDeviceSubgroupSizeControlPropertiesEXT control{
        VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_SUBGROUP_SIZE_CONTROL_PROPERTIES_EXT};
    VkPhysicalDeviceProperties2 props{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_PROPERTIES_2};
    props.pNext = &control;
    vkGetPhysicalDeviceProperties2(ctx.physical, &props);
    return std::max(1u, std::min(control.minSubgroupSize, ctx.limits.subgroupSize));
}

uint32_t passesOf(uint32_t keyBits, uint32_t digitBits) { return (keyBits + digitBits - 1) / digitBits; }

} // namespace

RadixSort createRadixSort(const VulkanContext& ctx, uint32_t maxCount, const RadixSortOptions& options) {
    requireSubgroupOperations(ctx, "radix sort");
    if (options.digitBits < 1 || options.digitBits > gpu::kSortMaxDigitBits)
        throw Error("radix sort: digitBits " + std::to_string(options.digitBits) + " outside 1.." +
                    std::to_string(gpu::kSortMaxDigitBits));
    if (maxCount > (1u << 31))
        throw Error("radix sort: maxCount " + std::to_string(maxCount) + " beyond 2^31");
    const uint32_t radix = 1u << options.digitBits;
    const uint32_t subgroup = std::max(ctx.limits.subgroupSize, 1u);
    const uint32_t minSubgroup = minSubgroupSize(ctx);
    const uint32_t items = options.itemsPerThread ? options.itemsPerThread : ctx.isCpu ? kCpuItemsPerThread : kGpuItemsPerThread;
    const bool reorder = options.reorder.value_or(ctx.isCpu ? kCpuReorder : kGpuReorder);
    if (items > 64) throw Error("radix sort: itemsPerThread " + std::to_string(items) + " beyond 64");
    auto slotsOf = [&](uint32_t wg) { return std::max(1u, wg / minSubgroup); };
    // The scatter's pool: its counters, aliased with the reordered tile (3 words a key).
    auto poolWordsOf = [&](uint32_t wg) {
        uint32_t counters = slotsOf(wg) * radix;
        return reorder ? std::max(counters, 3 * wg * items) : counters;
    };
    // Pool, digitDelta and the workgroup scan's partials and total (shaders/sort_scatter.comp).
    auto sharedBytesOf = [&](uint32_t wg) { return (uint64_t(poolWordsOf(wg)) + radix + wg + 1) * 4; };

    uint32_t wg = options.workgroupSize;
    if (wg == 0) {
        wg = std::min(kDefaultWorkgroupSize, ctx.limits.maxWorkgroupSize);
        while (wg > subgroup && sharedBytesOf(wg) > ctx.limits.maxSharedMemory) wg /= 2;
    }
    if (wg % subgroup != 0 || wg > ctx.limits.maxWorkgroupSize)
        throw Error("radix sort: workgroup size " + std::to_string(wg) + " is not a multiple of the subgroup size " +
                    std::to_string(subgroup) + " within the device's " + std::to_string(ctx.limits.maxWorkgroupSize));
    if (sharedBytesOf(wg) > ctx.limits.maxSharedMemory)
        throw Error("radix sort: the scatter needs " + std::to_string(sharedBytesOf(wg)) + " bytes of shared memory (workgroup " +
                    std::to_string(wg) + ", " + std::to_string(items) + " keys per invocation, " +
                    std::to_string(options.digitBits) + "-bit digits), more than the device's " +
                    std::to_string(ctx.limits.maxSharedMemory));

    RadixSort sort;
    sort.maxCount = maxCount;
    sort.digitBits = options.digitBits;
    sort.tileSize = wg * items;
    const uint64_t tableWords = uint64_t(tilesOf(maxCount, sort.tileSize)) * radix;
    if (tableWords > UINT32_MAX) throw Error("radix sort: histogram table beyond 2^32 entries; use a larger tile");
    try {
        std::vector<uint32_t> spec{items, options.digitBits, slotsOf(wg), reorder ? 1u : 0u, poolWordsOf(wg)};
        sort.histogram = createProgram(ctx, "sort_histogram", sizeof(gpu::SortPassArgs), wg, spec);
        sort.scatter = createProgram(ctx, "sort_scatter", sizeof(gpu::SortPassArgs), wg, spec);
        sort.scan = createPrefixScan(ctx, uint32_t(tableWords));
        for (int i = 0; i < 2; ++i) {
            sort.keys[i] = createBuffer(ctx, uint64_t(maxCount) * 8, "sort.keys" + std::to_string(i));
            sort.values[i] = createBuffer(ctx, uint64_t(maxCount) * 4, "sort.values" + std::to_string(i));
        }
        sort.digitCounts = createBuffer(ctx, tableWords * 4, "sort.digitCounts");
    } catch (...) {
        destroyRadixSort(ctx, sort);
        throw;
    }
    return sort;
}

void destroyRadixSort(const VulkanContext& ctx, RadixSort& sort) {
    destroyProgram(ctx, sort.histogram);
    destroyProgram(ctx, sort.scatter);
    destroyPrefixScan(ctx, sort.scan);
    for (int i = 0; i < 2; ++i) {
        destroyBuffer(ctx, sort.keys[i]);
        destroyBuffer(ctx, sort.values[i]);
    }
    destroyBuffer(ctx, sort.digitCounts);
    sort = RadixSort{};
}

uint32_t radixSortResult(const RadixSort& sort, uint32_t keyBits) { return passesOf(keyBits, sort.digitBits) % 2; }

uint32_t radixSortTimerPairs(const RadixSort& sort, uint32_t keyBits) { return 3 * passesOf(keyBits, sort.digitBits); }

namespace {
/// The passes of one sort: `count` keys, or with gpuCount a count on the GPU and `grid` its tiles'.
uint32_t recordSortPasses(const VulkanContext& ctx, VkCommandBuffer cmd, PassTimer& timer, RadixSort& sort,
                          uint32_t count, VkDeviceAddress gpuCount, const IndirectGrid& grid, uint32_t keyBits) {
    if (keyBits < 1 || keyBits > 64) throw Error("radix sort: keyBits " + std::to_string(keyBits) + " outside 1..64");
    if (count > sort.maxCount)
        throw Error("radix sort: " + std::to_string(count) + " pairs, more than the " + std::to_string(sort.maxCount) +
                    " it was created for");
    const uint32_t passes = passesOf(keyBits, sort.digitBits);
    if (count == 0) return passes % 2;
    const uint32_t tiles = tilesOf(count, sort.tileSize);
    computeBarrier(cmd);
    for (uint32_t pass = 0; pass < passes; ++pass) {
        uint32_t from = pass % 2, to = 1 - from;
        gpu::SortPassArgs args{};
        args.keysIn = sort.keys[from].address;
        args.valuesIn = sort.values[from].address;
        args.keysOut = sort.keys[to].address;
        args.valuesOut = sort.values[to].address;
        args.histogram = sort.digitCounts.address;
        args.countRef = gpuCount;
        args.count = count;
        args.shift = pass * sort.digitBits;
        args.bits = std::min(sort.digitBits, keyBits - args.shift);
        // Only the 2^bits digits of this pass are in the table: the last pass may be narrower.
        uint32_t tableCount = (1u << args.bits) * tiles;
        recordPass(ctx, cmd, timer, (sort.timerPrefix + ".histogram").c_str(), sort.histogram, tiles * sort.histogram.localSize, args, grid);
        // A count on the GPU: its table is 2^bits digits per tile of its keys.
        recordScan(ctx, cmd, timer, sort.scan, args.histogram, args.histogram, tableCount, false, (sort.timerPrefix + ".scan").c_str(),
                   GpuScanCount{gpuCount, gpuCount ? sort.tileSize : 0u, 1u << args.bits});
        recordPass(ctx, cmd, timer, (sort.timerPrefix + ".scatter").c_str(), sort.scatter, tiles * sort.scatter.localSize, args, grid);
    }
    return passes % 2;
}
} // namespace

uint32_t recordRadixSort(const VulkanContext& ctx, VkCommandBuffer cmd, PassTimer& timer, RadixSort& sort,
                         uint32_t count, uint32_t keyBits) {
    return recordSortPasses(ctx, cmd, timer, sort, count, 0, {}, keyBits);
}

uint32_t recordRadixSort(const VulkanContext& ctx, VkCommandBuffer cmd, PassTimer& timer, RadixSort& sort,
                         VkDeviceAddress count, const IndirectGrid& tiles, uint32_t keyBits) {
    // Sized for the most keys: the shaders read the count and the tiles it has.
    return recordSortPasses(ctx, cmd, timer, sort, sort.maxCount, count, tiles, keyBits);
}

double timeRadixSortMs(const VulkanContext& ctx, uint32_t count, uint32_t keyBits, const RadixSortOptions& options,
                       uint32_t repeats, std::vector<PassTime>* perPass) {
    RadixSort sort = createRadixSort(ctx, count, options);
    GpuBuffer srcKeys, srcValues;
    PassTimer timer;
    ScopeExit cleanup([&] {
        destroyPassTimer(ctx, timer);
        destroyBuffer(ctx, srcKeys);
        destroyBuffer(ctx, srcValues);
        destroyRadixSort(ctx, sort);
    });
    // Pristine random input, copied in before each timed sort (outside the timed range).
    std::mt19937_64 rng(12345);
    uint64_t mask = keyBits >= 64 ? ~0ull : (1ull << keyBits) - 1;
    std::vector<uint64_t> keys(count);
    for (auto& k : keys) k = rng() & mask;
    std::vector<uint32_t> values(count);
    std::iota(values.begin(), values.end(), 0u);
    srcKeys = createBuffer(ctx, uint64_t(count) * 8, "bench.keys");
    srcValues = createBuffer(ctx, uint64_t(count) * 4, "bench.values");
    uploadVector(ctx, srcKeys, keys);
    uploadVector(ctx, srcValues, values);
    timer = createPassTimer(ctx, 1 + radixSortTimerPairs(sort, keyBits));

    std::vector<double> totals;
    std::vector<std::vector<PassTime>> runs;
    for (uint32_t r = 0; r <= repeats; ++r) {
        VkCommandBuffer cmd = beginCommands(ctx);
        resetPassTimer(cmd, timer);
        if (count) {
            VkBufferCopy k{0, 0, uint64_t(count) * 8}, v{0, 0, uint64_t(count) * 4};
            vkCmdCopyBuffer(cmd, srcKeys.buffer, sort.keys[0].buffer, 1, &k);
            vkCmdCopyBuffer(cmd, srcValues.buffer, sort.values[0].buffer, 1, &v);
        }
        uint32_t whole = beginPass(ctx, cmd, timer, "sort");
        recordRadixSort(ctx, cmd, timer, sort, count, keyBits);
        endPass(ctx, cmd, timer, whole);
        submitAndWait(ctx, cmd);
        if (r == 0) continue; // warm-up: pipelines, caches, clocks
        std::vector<PassTime> times = readPassTimes(ctx, timer);
        for (auto& t : times)
            if (t.name == "sort") totals.push_back(t.ms);
        runs.push_back(std::move(times));
    }

    auto median = [](std::vector<double> v) {
        if (v.empty()) return 0.0;
        std::sort(v.begin(), v.end());
        size_t m = v.size() / 2;
        return v.size() % 2 ? v[m] : 0.5 * (v[m - 1] + v[m]);
    };
    if (perPass) {
        perPass->clear();
        if (!runs.empty())
            for (const PassTime& first : runs[0]) {
                if (first.name == "sort") continue;
                std::vector<double> ms;
                for (auto& run : runs)
                    for (auto& t : run)
                        if (t.name == first.name) ms.push_back(t.ms);
                perPass->push_back({first.name, median(ms), first.dispatches});
            }
    }
    return median(totals);
}

} // namespace canopy
