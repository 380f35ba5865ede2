// radix_sort: the upfront histogram (shaders/sort_histogram.comp), one decoupled look-back
// scatter per pass (sort_scatter.comp), or the one-workgroup sort of a small count
// (sort_local.comp). See radix_sort.h.
#include "radix_sort.h"
#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <numeric>
#include <random>
#include "core/error.h"
#include "core/parse_unsigned.h"
#include "core/scope_exit.h"
#include "passes/passes.h"
#include "shaders/shared/sort_args.h"

namespace canopy {
namespace {

// Defaults. The per-pass sort before Onesweep, measured on an NVIDIA H200 (subgroup 32), 30-bit
// keys at 2^20 / 2^22 / 2^24, workgroup 256 (the bench test RadixSort.DISABLED_Timings):
//   4 keys per invocation, reorder   0.26 / 0.67 / 5.7 ms
//   8 keys per invocation, reorder   0.28 / 0.82 / 8.1 ms
//   8 keys per invocation, no reorder 0.33 / 1.12 / 17.4 ms
// The look-back scatter pays per tile (256 status words published and read), so it wants larger
// tiles than that sort did. tools/gpu_bench_sort.sh's sweep on an NVIDIA H100 (30-bit codes,
// whole sort in ms, 4 / 8 / 12 / 16 keys per invocation): 4M keys 0.664 / 0.618 / 0.487 / 0.799,
// 16M keys 2.538 / 2.331 / 1.816 / 3.036: 12. lavapipe (2 shared CPU cores, noisy): 16 keys per invocation and no reorder ran
// fastest (its shared memory is ordinary cache: reordering is only extra work there).
constexpr uint32_t kDefaultWorkgroupSize = 256;
constexpr uint32_t kCpuItemsPerThread = 16;
constexpr bool kCpuReorder = false;
constexpr uint32_t kGpuItemsPerThread = 12;
// With the atomic ranking and 32-bit key words (fewer registers and less shared memory a key), the
// variant sweep on the same H100 (docs/benchmarks.md, "The variants measured"; whole sort in ms,
// 30-bit codes at 1M / 4M / 16M keys, CUB 0.133 / 0.320 / 0.962): 12 keys 0.158 / 0.486 / 1.770,
// 16 keys 0.141 / 0.439 / 1.544, 20 keys 0.151 / 0.416 / 1.450 (and 63-bit: 20 the best at 4M and
// 16M): 20. The relaxed-load polling was unstable at 16 keys (63-bit 16M: 9.1 ms): not taken.
constexpr uint32_t kGpuWordItemsPerThread = 20;
constexpr bool kGpuReorder = true;
// The histogram pass: at most this many workgroups (each then counts several tiles), enough to
// fill an H100 (132 SMs x 8 workgroups of 256), few enough that the global atomics stay cheap.
constexpr uint32_t kHistogramGroups = 1024;
// sort_local's most keys per invocation (its ranking loop runs them one after another).
constexpr uint32_t kLocalMaxItems = 16;
// Polls of an unpublished tile before the look-back counts its keys itself (sort_scatter.comp's
// fallback). A device that caps a shader's loop iterations (lavapipe: 65535 in all,
// DeviceLimits::shaderLoopLimit) on a busy CPU may not run the tile's thread for that long: few.
// A GPU runs started workgroups to completion: the fallback is only a safety net there.
constexpr uint32_t kLoopLimitedFallbackPolls = 64;
constexpr uint32_t kFallbackPolls = 1024;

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

// A variant's switch: the option where set, else the environment variable (one of two words), else off.
bool variantOf(const std::optional<bool>& option, const char* env, const char* off, const char* on, bool byDefault) {
    if (option) return *option;
    const char* v = std::getenv(env);
    if (!v || !*v) return byDefault;
    if (!std::strcmp(v, off)) return false;
    if (!std::strcmp(v, on)) return true;
    throw Error(std::string(env) + ": '" + v + "' is not " + off + " or " + on);
}

bool hasSubgroupShuffle(const VulkanContext& ctx) {
    VkPhysicalDeviceSubgroupProperties subgroup{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_SUBGROUP_PROPERTIES};
    VkPhysicalDeviceProperties2 props{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_PROPERTIES_2};
    props.pNext = &subgroup;
    vkGetPhysicalDeviceProperties2(ctx.physical, &props);
    return (subgroup.supportedOperations & VK_SUBGROUP_FEATURE_SHUFFLE_BIT) != 0;
}

void destroyPrograms(const VulkanContext& ctx, RadixSortPrograms& p) {
    destroyProgram(ctx, p.histogram);
    destroyProgram(ctx, p.scatter);
    destroyProgram(ctx, p.local);
}

} // namespace

RadixSort createRadixSort(const VulkanContext& ctx, uint32_t maxCount, const RadixSortOptions& options) {
    requireSubgroupOperations(ctx, "radix sort");
    uint32_t digitBits = options.digitBits ? options.digitBits : 8;
    // A measurement knob (tools/gpu_bench_sort.sh): the default digit width.
    if (const char* env = std::getenv("CANOPY_SORT_DIGIT_BITS"); env && *env && !options.digitBits) {
        std::optional<uint64_t> n = parseUnsigned(env, gpu::kSortMaxDigitBits);
        if (!n || *n == 0)
            throw Error(std::string("CANOPY_SORT_DIGIT_BITS: '") + env + "' is not a digit width in 1.." +
                        std::to_string(gpu::kSortMaxDigitBits));
        digitBits = uint32_t(*n);
    }
    if (digitBits < 1 || digitBits > gpu::kSortMaxDigitBits)
        throw Error("radix sort: digitBits " + std::to_string(digitBits) + " outside 1.." +
                    std::to_string(gpu::kSortMaxDigitBits));
    // GPUs rank by atomics and shuffles and hold keys in 32-bit words, 20 keys per invocation
    // (kGpuWordItemsPerThread); lavapipe keeps the ballot ranking (both are tested there).
    const bool gpuVariant = !ctx.isCpu && hasSubgroupShuffle(ctx);
    const bool atomicRank = variantOf(options.atomicRank, "CANOPY_SORT_RANK", "ballot", "atomic", gpuVariant);
    const bool keyWords = variantOf(options.keyWords, "CANOPY_SORT_WORDS", "0", "1", gpuVariant);
    const bool pollLoads = variantOf(options.pollLoads, "CANOPY_SORT_POLL", "atomic", "load", false);
    if (atomicRank && !hasSubgroupShuffle(ctx))
        throw Error("radix sort: the atomic ranking needs subgroup shuffles, which device '" + ctx.deviceName + "' lacks");
    // The look-back's status words hold positions in 30 bits.
    if (maxCount > gpu::kSortStatusValueMask)
        throw Error("radix sort: maxCount " + std::to_string(maxCount) + " beyond 2^30 - 1");
    const uint32_t radix = 1u << digitBits;
    const uint32_t subgroup = std::max(ctx.limits.subgroupSize, 1u);
    const uint32_t minSubgroup = minSubgroupSize(ctx);
    uint32_t items = options.itemsPerThread ? options.itemsPerThread
                     : ctx.isCpu                ? kCpuItemsPerThread
                     : keyWords                 ? kGpuWordItemsPerThread
                                                : kGpuItemsPerThread;
    // A measurement knob (tools/gpu_bench_sort.sh sweeps it): the default keys per invocation.
    if (const char* env = std::getenv("CANOPY_SORT_ITEMS"); env && !options.itemsPerThread) {
        std::optional<uint64_t> n = parseUnsigned(env, 64);
        if (!n || *n == 0) throw Error(std::string("CANOPY_SORT_ITEMS: '") + env + "' is not a number of keys per invocation in 1..64");
        items = uint32_t(*n);
    }
    const bool reorder = options.reorder.value_or(ctx.isCpu ? kCpuReorder : kGpuReorder);
    if (items > 64) throw Error("radix sort: itemsPerThread " + std::to_string(items) + " beyond 64");
    auto slotsOf = [&](uint32_t wg) { return std::max(1u, wg / minSubgroup); };
    // The ranking's pool: its counters, aliased with the reordered tile (3 words a uint64 key and
    // its value, sized for the wider keys; 2 with keyWords, whose uint64 keys go keys then values).
    const uint32_t tileWords = keyWords ? 2 : 3;
    auto poolWordsOf = [&](uint32_t wg, uint32_t keys, bool tile) {
        uint32_t counters = slotsOf(wg) * radix;
        return tile ? std::max(counters, tileWords * wg * keys) : counters;
    };
    // Pool, digitCount, digitStart, digitDelta, the workgroup scan's partials and total, the tile
    // index (shaders/shared/sort_rank.glsl, sort_scatter.comp).
    auto sharedBytesOf = [&](uint32_t wg, uint32_t keys, bool tile) {
        return (uint64_t(poolWordsOf(wg, keys, tile)) + 3 * radix + wg + 2) * 4;
    };

    uint32_t wg = options.workgroupSize;
    if (wg == 0) {
        wg = std::min(kDefaultWorkgroupSize, ctx.limits.maxWorkgroupSize);
        while (wg > subgroup && sharedBytesOf(wg, items, reorder) > ctx.limits.maxSharedMemory) wg /= 2;
    }
    if (wg % subgroup != 0 || wg > ctx.limits.maxWorkgroupSize)
        throw Error("radix sort: workgroup size " + std::to_string(wg) + " is not a multiple of the subgroup size " +
                    std::to_string(subgroup) + " within the device's " + std::to_string(ctx.limits.maxWorkgroupSize));
    if (sharedBytesOf(wg, items, reorder) > ctx.limits.maxSharedMemory)
        throw Error("radix sort: the scatter needs " + std::to_string(sharedBytesOf(wg, items, reorder)) +
                    " bytes of shared memory (workgroup " + std::to_string(wg) + ", " + std::to_string(items) +
                    " keys per invocation, " + std::to_string(digitBits) + "-bit digits), more than the device's " +
                    std::to_string(ctx.limits.maxSharedMemory));
    // The local sort always reorders: as many keys per invocation as its shared memory holds.
    uint32_t localItems = 0;
    if (options.localSort)
        for (uint32_t k = kLocalMaxItems; k >= 1 && !localItems; --k)
            if (sharedBytesOf(wg, k, true) <= ctx.limits.maxSharedMemory) localItems = k;

    RadixSort sort;
    OnFailure release([&] { destroyRadixSort(ctx, sort); });
    sort.maxCount = maxCount;
    sort.digitBits = digitBits;
    sort.radix = radix;
    sort.atomicRank = atomicRank;
    sort.keyWords = keyWords;
    sort.pollLoads = pollLoads;
    sort.tileSize = wg * items;
    sort.localTileSize = wg * localItems;
    sort.narrowKeys = options.narrowKeys;
    sort.maxTiles = tilesOf(maxCount, sort.tileSize);
    const uint64_t statusWords = 2 * uint64_t(std::max(sort.maxTiles, 1u)) * radix;
    for (uint32_t key64 = options.narrowKeys ? 0 : 1; key64 < 2; ++key64) {
        RadixSortPrograms& p = sort.programs[key64];
        std::vector<uint32_t> spec{items, digitBits, slotsOf(wg), reorder ? 1u : 0u, poolWordsOf(wg, items, reorder), key64,
                                   options.fallbackPolls       ? options.fallbackPolls
                                   : ctx.limits.shaderLoopLimit ? kLoopLimitedFallbackPolls
                                                                : kFallbackPolls,
                                   atomicRank ? 1u : 0u, keyWords ? 1u : 0u, pollLoads ? 1u : 0u};
        p.histogram = createProgram(ctx, "sort_histogram", sizeof(gpu::SortHistogramArgs), wg, spec);
        p.scatter = createProgram(ctx, "sort_scatter", sizeof(gpu::SortScatterArgs), wg, spec);
        if (localItems) {
            std::vector<uint32_t> local{localItems, digitBits, slotsOf(wg), 1u, poolWordsOf(wg, localItems, true), key64,
                                        0u, atomicRank ? 1u : 0u, keyWords ? 1u : 0u};
            p.local = createProgram(ctx, "sort_local", sizeof(gpu::SortLocalArgs), wg, local);
        }
    }
    for (int i = 0; i < 2; ++i) {
        sort.keys[i] = createBuffer(ctx, uint64_t(std::max(maxCount, 1u)) * 8, "sort.keys" + std::to_string(i));
        sort.values[i] = createBuffer(ctx, uint64_t(std::max(maxCount, 1u)) * 4, "sort.values" + std::to_string(i));
    }
    const VkDeviceSize histogramBytes = uint64_t(passesOf(64, digitBits)) * radix * 4;
    sort.digitCounts = createBuffer(ctx, histogramBytes, "sort.digitCounts");
    sort.status = createBuffer(ctx, statusWords * 4, "sort.status");
    sort.tileCounters = createBuffer(ctx, gpu::kSortMaxPasses * 4, "sort.tileCounters");
    return sort;
}

void destroyRadixSort(const VulkanContext& ctx, RadixSort& sort) {
    for (RadixSortPrograms& p : sort.programs) destroyPrograms(ctx, p);
    for (int i = 0; i < 2; ++i) {
        destroyBuffer(ctx, sort.keys[i]);
        destroyBuffer(ctx, sort.values[i]);
    }
    for (GpuBuffer* b : {&sort.digitCounts, &sort.status, &sort.tileCounters}) destroyBuffer(ctx, *b);
    sort = RadixSort{};
}

uint32_t radixSortKeyBytes(const RadixSort& sort, uint32_t keyBits) { return sort.narrowKeys && keyBits <= 32 ? 4 : 8; }

uint32_t radixSortResult(const RadixSort& sort, uint32_t keyBits) { return passesOf(keyBits, sort.digitBits) % 2; }

uint32_t radixSortTimerPairs(const RadixSort& sort, uint32_t keyBits) { return 1 + passesOf(keyBits, sort.digitBits); }

namespace {
/// The passes of one sort: `count` keys, or with gpuCount a count on the GPU and `grid` its tiles'.
uint32_t recordSortPasses(const VulkanContext& ctx, VkCommandBuffer cmd, PassTimer& timer, RadixSort& sort,
                          uint32_t count, VkDeviceAddress gpuCount, const IndirectGrid& grid, uint32_t keyBits) {
    if (keyBits < 1 || keyBits > 64) throw Error("radix sort: keyBits " + std::to_string(keyBits) + " outside 1..64");
    if (count > sort.maxCount)
        throw Error("radix sort: " + std::to_string(count) + " pairs, more than the " + std::to_string(sort.maxCount) +
                    " it was created for");
    const uint32_t passes = passesOf(keyBits, sort.digitBits);
    const uint32_t result = passes % 2;
    if (count == 0) return result;
    const RadixSortPrograms& p = sort.programs[radixSortKeyBytes(sort, keyBits) == 8 ? 1 : 0];
    const bool local = !gpuCount && count <= sort.localTileSize;
    // The histogram pass adds into zeroed rows (made visible by the barrier with the keys).
    if (!local) vkCmdFillBuffer(cmd, sort.digitCounts.buffer, 0, VkDeviceSize(passes) * sort.radix * 4, 0u);
    computeBarrier(cmd);
    if (local) {
        gpu::SortLocalArgs args{};
        args.keysIn = sort.keys[0].address;
        args.valuesIn = sort.values[0].address;
        args.keysOut = sort.keys[result].address;
        args.valuesOut = sort.values[result].address;
        args.count = count;
        args.keyBits = keyBits;
        recordPass(ctx, cmd, timer, (sort.timerPrefix + ".local").c_str(), p.local, p.local.localSize, args);
        return result;
    }
    const uint32_t tiles = tilesOf(count, sort.tileSize);
    const VkDeviceSize statusBytes = VkDeviceSize(std::max(sort.maxTiles, 1u)) * sort.radix * 4;
    gpu::SortHistogramArgs h{};
    h.keys = sort.keys[0].address;
    h.histogram = sort.digitCounts.address;
    h.status = sort.status.address;
    h.tileCounters = sort.tileCounters.address;
    h.countRef = gpuCount;
    h.count = count;
    h.keyBits = keyBits;
    // A count on the GPU: one workgroup per tile of the grid it wrote.
    h.tilesPerGroup = gpuCount ? 1 : (tiles + kHistogramGroups - 1) / kHistogramGroups;
    const uint32_t groups = (tiles + h.tilesPerGroup - 1) / h.tilesPerGroup;
    recordPass(ctx, cmd, timer, (sort.timerPrefix + ".histogram").c_str(), p.histogram, groups * p.histogram.localSize, h, grid);
    for (uint32_t pass = 0; pass < passes; ++pass) {
        uint32_t from = pass % 2, to = 1 - from;
        gpu::SortScatterArgs args{};
        args.keysIn = sort.keys[from].address;
        args.valuesIn = sort.values[from].address;
        args.keysOut = sort.keys[to].address;
        args.valuesOut = sort.values[to].address;
        args.histogram = sort.digitCounts.address + VkDeviceSize(pass) * sort.radix * 4;
        args.status = sort.status.address + from * statusBytes;
        args.nextStatus = sort.status.address + to * statusBytes;
        args.tileCounter = sort.tileCounters.address + pass * 4;
        args.countRef = gpuCount;
        args.count = count;
        args.shift = pass * sort.digitBits;
        args.bits = std::min(sort.digitBits, keyBits - args.shift);
        recordPass(ctx, cmd, timer, (sort.timerPrefix + ".scatter").c_str(), p.scatter, tiles * p.scatter.localSize, args, grid);
    }
    return result;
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
    const uint32_t keyBytes = radixSortKeyBytes(sort, keyBits);
    srcKeys = createBuffer(ctx, uint64_t(std::max(count, 1u)) * 8, "bench.keys");
    srcValues = createBuffer(ctx, uint64_t(std::max(count, 1u)) * 4, "bench.values");
    if (keyBytes == 4) uploadVector(ctx, srcKeys, std::vector<uint32_t>(keys.begin(), keys.end()));
    else uploadVector(ctx, srcKeys, keys);
    uploadVector(ctx, srcValues, values);
    timer = createPassTimer(ctx, 1 + radixSortTimerPairs(sort, keyBits));

    std::vector<double> totals;
    std::vector<std::vector<PassTime>> runs;
    for (uint32_t r = 0; r <= repeats; ++r) {
        VkCommandBuffer cmd = beginCommands(ctx);
        resetPassTimer(cmd, timer);
        if (count) {
            VkBufferCopy k{0, 0, uint64_t(count) * keyBytes}, v{0, 0, uint64_t(count) * 4};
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
