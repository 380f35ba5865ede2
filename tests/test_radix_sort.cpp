// The GPU prefix scan and radix sort against CPU oracles, on lavapipe with the validation layer
// on: scans against a CPU scan, the sort against std::stable_sort of (key, index) pairs, keys and
// the permutation of values both checked.
#include <gtest/gtest.h>
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <numeric>
#include <random>
#include "engine/passes/prefix_scan.h"
#include "engine/passes/radix_sort.h"
#include "support/test_support.h"

using namespace canopy;
using namespace canopy::test;

namespace {

std::vector<uint32_t> cpuScan(const std::vector<uint32_t>& in, bool inclusive) {
    std::vector<uint32_t> out(in.size());
    uint32_t running = 0;
    for (size_t i = 0; i < in.size(); ++i) {
        if (inclusive) running += in[i];
        out[i] = running;
        if (!inclusive) running += in[i];
    }
    return out;
}

std::vector<uint32_t> gpuScan(VulkanContext& ctx, PrefixScan& scan, const std::vector<uint32_t>& in, bool inclusive,
                              bool inPlace) {
    GpuBuffer src = createBuffer(ctx, in.size() * 4, "test.scanIn");
    GpuBuffer dst = createBuffer(ctx, in.size() * 4, "test.scanOut");
    uploadVector(ctx, src, in);
    PassTimer timer = createPassTimer(ctx, 4);
    VkCommandBuffer cmd = beginCommands(ctx);
    resetPassTimer(cmd, timer);
    recordScan(ctx, cmd, timer, scan, src.address, inPlace ? src.address : dst.address, uint32_t(in.size()), inclusive);
    submitAndWait(ctx, cmd);
    std::vector<uint32_t> out = readbackVector<uint32_t>(ctx, inPlace ? src : dst, in.size());
    destroyPassTimer(ctx, timer);
    destroyBuffer(ctx, dst);
    destroyBuffer(ctx, src);
    return out;
}

// First index where two arrays differ, as text for the failure message ("" when equal).
template <class T>
std::string firstDifference(const std::vector<T>& got, const std::vector<T>& want) {
    if (got.size() != want.size()) return "sizes " + std::to_string(got.size()) + " vs " + std::to_string(want.size());
    for (size_t i = 0; i < got.size(); ++i)
        if (got[i] != want[i])
            return "index " + std::to_string(i) + ": got " + std::to_string(got[i]) + ", want " + std::to_string(want[i]);
    return "";
}

TEST(PrefixScan, MatchesTheCpuScan) {
    VulkanContext& ctx = lavapipe();
    const uint32_t big = (1u << 20) + 3;
    PrefixScan scan = createPrefixScan(ctx, big);
    std::mt19937 rng(7);
    for (uint32_t n : {0u, 1u, 7u, 64u, 1000u, 2048u, 2049u, 4097u, big}) {
        std::vector<uint32_t> in(n);
        // Small values keep sums readable; large ones check wrap-around modulo 2^32.
        for (auto& v : in) v = n == big ? rng() : rng() % 100;
        for (bool inclusive : {false, true})
            for (bool inPlace : {false, true}) {
                if (n == big && inPlace && !inclusive) continue; // the large case once each way is enough
                std::vector<uint32_t> got = gpuScan(ctx, scan, in, inclusive, inPlace);
                EXPECT_EQ(firstDifference(got, cpuScan(in, inclusive)), "")
                    << "n " << n << (inclusive ? " inclusive" : " exclusive") << (inPlace ? " in place" : "");
            }
    }
    destroyPrefixScan(ctx, scan);
    EXPECT_EQ(validationMessageCount(), 0u);
}

TEST(PrefixScan, ThreeLevelsOfTileSums) {
    // More than tileSize^2 elements needs tile sums of tile sums; 0/1 flags as the LBVH uses.
    VulkanContext& ctx = lavapipe();
    PrefixScan probe = createPrefixScan(ctx, 1);
    uint32_t n = probe.tileSize * probe.tileSize + 5;
    destroyPrefixScan(ctx, probe);
    PrefixScan scan = createPrefixScan(ctx, n);
    std::vector<uint32_t> in(n);
    std::mt19937 rng(3);
    for (auto& v : in) v = rng() & 1u;
    std::vector<uint32_t> got = gpuScan(ctx, scan, in, true, true);
    EXPECT_EQ(firstDifference(got, cpuScan(in, true)), "");
    destroyPrefixScan(ctx, scan);
    EXPECT_EQ(validationMessageCount(), 0u);
}

TEST(PrefixScan, RejectsMoreThanItsMaximum) {
    VulkanContext& ctx = lavapipe();
    PrefixScan scan = createPrefixScan(ctx, 10);
    PassTimer timer = createPassTimer(ctx, 2);
    VkCommandBuffer cmd = beginCommands(ctx);
    EXPECT_THROW(recordScan(ctx, cmd, timer, scan, scan.tileSums.address, scan.tileSums.address, 11, false), Error);
    submitAndWait(ctx, cmd);
    destroyPassTimer(ctx, timer);
    destroyPrefixScan(ctx, scan);
    EXPECT_EQ(validationMessageCount(), 0u);
}

// ---- radix sort ----

enum class Keys { Random, AllEqual, Sorted, Reversed, FewDistinct, HighBitsSet };

const char* keysName(Keys k) {
    switch (k) {
    case Keys::Random: return "random";
    case Keys::AllEqual: return "all-equal";
    case Keys::Sorted: return "sorted";
    case Keys::Reversed: return "reversed";
    case Keys::FewDistinct: return "few-distinct";
    case Keys::HighBitsSet: return "high-bits-set";
    }
    return "?";
}

uint64_t lowMask(uint32_t keyBits) { return keyBits >= 64 ? ~0ull : (1ull << keyBits) - 1; }

std::vector<uint64_t> makeKeys(Keys kind, uint32_t n, uint32_t keyBits, uint64_t seed) {
    std::mt19937_64 rng(seed);
    uint64_t mask = lowMask(keyBits);
    std::vector<uint64_t> keys(n);
    for (auto& k : keys) k = rng() & mask;
    switch (kind) {
    case Keys::Random: break;
    case Keys::AllEqual: std::fill(keys.begin(), keys.end(), 0x2A5A5A5Aull & mask); break;
    case Keys::Sorted: std::sort(keys.begin(), keys.end()); break;
    case Keys::Reversed: std::sort(keys.rbegin(), keys.rend()); break;
    case Keys::FewDistinct: {
        uint64_t few[5] = {rng() & mask, rng() & mask, rng() & mask, rng() & mask, rng() & mask};
        for (auto& k : keys) k = few[rng() % 5];
        break;
    }
    case Keys::HighBitsSet: // bits above keyBits must not take part in the order, but travel along
        for (auto& k : keys) k |= rng() & ~mask;
        break;
    }
    return keys;
}

struct Pairs {
    std::vector<uint64_t> keys;
    std::vector<uint32_t> values;
};

// The oracle: std::stable_sort of (key, index) by the low keyBits bits.
Pairs cpuSort(const std::vector<uint64_t>& keys, uint32_t keyBits) {
    uint64_t mask = lowMask(keyBits);
    Pairs out;
    out.values.resize(keys.size());
    std::iota(out.values.begin(), out.values.end(), 0u);
    std::stable_sort(out.values.begin(), out.values.end(),
                     [&](uint32_t a, uint32_t b) { return (keys[a] & mask) < (keys[b] & mask); });
    for (uint32_t v : out.values) out.keys.push_back(keys[v]);
    return out;
}

// keys[] as the sort takes them: uint64, or uint32 for a narrowKeys sort of at most 32 bits.
void uploadKeys(VulkanContext& ctx, RadixSort& sort, const std::vector<uint64_t>& keys, uint32_t keyBits) {
    if (radixSortKeyBytes(sort, keyBits) == 4) uploadVector(ctx, sort.keys[0], std::vector<uint32_t>(keys.begin(), keys.end()));
    else uploadVector(ctx, sort.keys[0], keys);
}

std::vector<uint64_t> readbackKeys(VulkanContext& ctx, RadixSort& sort, uint32_t r, size_t n, uint32_t keyBits) {
    if (radixSortKeyBytes(sort, keyBits) == 8) return readbackVector<uint64_t>(ctx, sort.keys[r], n);
    std::vector<uint32_t> k = readbackVector<uint32_t>(ctx, sort.keys[r], n);
    return std::vector<uint64_t>(k.begin(), k.end());
}

Pairs gpuSort(VulkanContext& ctx, RadixSort& sort, const std::vector<uint64_t>& keys, uint32_t keyBits,
              std::vector<PassTime>* passes = nullptr) {
    std::vector<uint32_t> values(keys.size());
    std::iota(values.begin(), values.end(), 0u);
    uploadKeys(ctx, sort, keys, keyBits);
    uploadVector(ctx, sort.values[0], values);
    PassTimer timer = createPassTimer(ctx, radixSortTimerPairs(sort, keyBits));
    VkCommandBuffer cmd = beginCommands(ctx);
    resetPassTimer(cmd, timer);
    uint32_t r = recordRadixSort(ctx, cmd, timer, sort, uint32_t(keys.size()), keyBits);
    submitAndWait(ctx, cmd);
    if (passes) *passes = readPassTimes(ctx, timer);
    destroyPassTimer(ctx, timer);
    EXPECT_EQ(r, radixSortResult(sort, keyBits));
    return {readbackKeys(ctx, sort, r, keys.size(), keyBits), readbackVector<uint32_t>(ctx, sort.values[r], keys.size())};
}

void expectSorted(VulkanContext& ctx, RadixSort& sort, Keys kind, uint32_t n, uint32_t keyBits, uint64_t seed) {
    std::vector<uint64_t> keys = makeKeys(kind, n, keyBits, seed);
    // uint32 keys carry no bits above 32.
    if (radixSortKeyBytes(sort, keyBits) == 4)
        for (auto& k : keys) k &= 0xFFFFFFFFull;
    Pairs want = cpuSort(keys, keyBits);
    Pairs got = gpuSort(ctx, sort, keys, keyBits);
    std::string where = std::string(keysName(kind)) + " n " + std::to_string(n) + " keyBits " + std::to_string(keyBits) +
                        " digitBits " + std::to_string(sort.digitBits) + " key bytes " +
                        std::to_string(radixSortKeyBytes(sort, keyBits)) + " tile " + std::to_string(sort.tileSize) +
                        " local tile " + std::to_string(sort.localTileSize);
    EXPECT_EQ(firstDifference(got.values, want.values), "") << "values (the permutation), " << where;
    EXPECT_EQ(firstDifference(got.keys, want.keys), "") << "keys, " << where;
}

TEST(RadixSort, MatchesStableSortForEveryKeyPattern) {
    VulkanContext& ctx = lavapipe();
    const uint32_t big = (1u << 20) + 1;
    RadixSort sort = createRadixSort(ctx, big);
    uint64_t seed = 1;
    for (uint32_t n : {0u, 1u, 2u, 3u, 1000u, 65537u, big})
        for (Keys kind : {Keys::Random, Keys::AllEqual, Keys::Sorted, Keys::Reversed, Keys::FewDistinct})
            for (uint32_t keyBits : {30u, 63u}) {
                if (n == big && keyBits == 63 && kind != Keys::Random) continue; // 8 passes: once is enough
                expectSorted(ctx, sort, kind, n, keyBits, seed++);
            }
    destroyRadixSort(ctx, sort);
    EXPECT_EQ(validationMessageCount(), 0u);
}

TEST(RadixSort, AnyKeyWidthAndBitsAboveItIgnored) {
    VulkanContext& ctx = lavapipe();
    RadixSort sort = createRadixSort(ctx, 5000);
    uint64_t seed = 100;
    for (uint32_t keyBits : {1u, 7u, 8u, 9u, 17u, 32u, 33u, 64u}) {
        expectSorted(ctx, sort, Keys::Random, 5000, keyBits, seed++);
        if (keyBits < 64) expectSorted(ctx, sort, Keys::HighBitsSet, 4999, keyBits, seed++);
    }
    destroyRadixSort(ctx, sort);
    EXPECT_EQ(validationMessageCount(), 0u);
}

TEST(RadixSort, EveryKeyWidthUint64AndUint32Keys) {
    // Every keyBits 1..64, over several tiles (the look-back path) and within one (the local sort),
    // with uint64 keys and with narrowKeys (uint32 keys up to 32 bits, uint64 above).
    VulkanContext& ctx = lavapipe();
    uint64_t seed = 400;
    for (bool narrow : {false, true}) {
        RadixSort sort = createRadixSort(ctx, 20000, RadixSortOptions{.narrowKeys = narrow});
        ASSERT_GT(sort.localTileSize, 16u);
        for (uint32_t keyBits = 1; keyBits <= 64; ++keyBits) {
            expectSorted(ctx, sort, Keys::HighBitsSet, 3 * sort.tileSize + 17, keyBits, seed++);
            expectSorted(ctx, sort, Keys::Random, sort.localTileSize - 3, keyBits, seed++);
        }
        destroyRadixSort(ctx, sort);
    }
    EXPECT_EQ(validationMessageCount(), 0u);
}

TEST(RadixSort, CountsAroundTheTilesAndEqualKeys) {
    VulkanContext& ctx = lavapipe();
    uint64_t seed = 500;
    for (bool narrow : {false, true})
        for (bool localSort : {true, false}) {
            RadixSort sort = createRadixSort(ctx, 40 * 4096, RadixSortOptions{.narrowKeys = narrow, .localSort = localSort});
            const uint32_t t = sort.tileSize, l = sort.localTileSize;
            EXPECT_EQ(l == 0, !localSort);
            std::vector<uint32_t> counts{0u, 1u, 2u, t - 1, t, t + 1, 2 * t - 1, 37 * t + 3};
            if (l) counts.insert(counts.end(), {l - 1, l, l + 1});
            for (uint32_t n : counts)
                for (uint32_t keyBits : {30u, 32u, 33u, 64u})
                    for (Keys kind : {Keys::Random, Keys::AllEqual}) expectSorted(ctx, sort, kind, n, keyBits, seed++);
            destroyRadixSort(ctx, sort);
        }
    EXPECT_EQ(validationMessageCount(), 0u);
}

TEST(RadixSort, LookBackFallbackCountsTheWaitedTile) {
    // One poll before the fallback: a tile whose predecessor has not published counts that tile's
    // keys of the digit itself (tile 0: from the histogram row), as often as the timing allows.
    VulkanContext& ctx = lavapipe();
    uint64_t seed = 800;
    for (bool narrow : {false, true}) {
        RadixSort sort = createRadixSort(ctx, 200000, RadixSortOptions{.narrowKeys = narrow, .fallbackPolls = 1});
        for (Keys kind : {Keys::Random, Keys::FewDistinct, Keys::AllEqual})
            for (uint32_t keyBits : {30u, 64u}) expectSorted(ctx, sort, kind, 200000, keyBits, seed++);
        destroyRadixSort(ctx, sort);
    }
    EXPECT_EQ(validationMessageCount(), 0u);
}

TEST(RadixSort, CountOnTheGpu) {
    // The indirect overload: the count and the tiles' grid written on the GPU side (here uploaded),
    // the sort sized for more; never the local sort, whatever the count.
    VulkanContext& ctx = lavapipe();
    const uint32_t maxCount = 50000;
    for (bool narrow : {false, true}) {
        RadixSort sort = createRadixSort(ctx, maxCount, RadixSortOptions{.narrowKeys = narrow});
        GpuBuffer control = createBuffer(ctx, 16, "test.sortControl");
        uint64_t seed = 600;
        for (uint32_t n : {0u, 1u, sort.tileSize + 1, 31111u})
            for (uint32_t keyBits : {30u, 63u}) {
                std::vector<uint64_t> keys = makeKeys(Keys::FewDistinct, n, keyBits, seed++);
                if (radixSortKeyBytes(sort, keyBits) == 4)
                    for (auto& k : keys) k &= 0xFFFFFFFFull;
                std::vector<uint32_t> values(n);
                std::iota(values.begin(), values.end(), 0u);
                uploadKeys(ctx, sort, keys, keyBits);
                uploadVector(ctx, sort.values[0], values);
                // count, then VkDispatchIndirectCommand {tiles, 1, 1}
                uploadVector(ctx, control, std::vector<uint32_t>{n, (n + sort.tileSize - 1) / sort.tileSize, 1u, 1u});
                PassTimer timer = createPassTimer(ctx, radixSortTimerPairs(sort, keyBits));
                VkCommandBuffer cmd = beginCommands(ctx);
                resetPassTimer(cmd, timer);
                uint32_t r = recordRadixSort(ctx, cmd, timer, sort, control.address, IndirectGrid{control.buffer, 4}, keyBits);
                submitAndWait(ctx, cmd);
                std::vector<PassTime> passes = readPassTimes(ctx, timer);
                destroyPassTimer(ctx, timer);
                ASSERT_EQ(passes.size(), 2u);
                EXPECT_EQ(passes[0].name, "sort.histogram");
                Pairs want = cpuSort(keys, keyBits);
                std::string where = "n " + std::to_string(n) + " keyBits " + std::to_string(keyBits) + (narrow ? " narrow" : "");
                EXPECT_EQ(firstDifference(readbackVector<uint32_t>(ctx, sort.values[r], n), want.values), "") << where;
                EXPECT_EQ(firstDifference(readbackKeys(ctx, sort, r, n, keyBits), want.keys), "") << where;
            }
        destroyBuffer(ctx, control);
        destroyRadixSort(ctx, sort);
    }
    EXPECT_EQ(validationMessageCount(), 0u);
}

TEST(RadixSort, DispatchesPerSort) {
    // What a sort records: one dispatch for a count within the local tile, else the histogram
    // and one scatter per pass.
    VulkanContext& ctx = lavapipe();
    RadixSort sort = createRadixSort(ctx, 100000, RadixSortOptions{.narrowKeys = true});
    std::vector<PassTime> passes;
    gpuSort(ctx, sort, makeKeys(Keys::Random, sort.localTileSize, 30, 700), 30, &passes);
    ASSERT_EQ(passes.size(), 1u);
    EXPECT_EQ(passes[0].name, "sort.local");
    EXPECT_EQ(passes[0].dispatches, 1u);
    for (uint32_t keyBits : {30u, 63u}) {
        gpuSort(ctx, sort, makeKeys(Keys::Random, 100000, keyBits, 701), keyBits, &passes);
        ASSERT_EQ(passes.size(), 2u);
        EXPECT_EQ(passes[0].name, "sort.histogram");
        EXPECT_EQ(passes[0].dispatches, 1u);
        EXPECT_EQ(passes[1].name, "sort.scatter");
        EXPECT_EQ(passes[1].dispatches, (keyBits + 7) / 8);
    }
    destroyRadixSort(ctx, sort);
    EXPECT_EQ(validationMessageCount(), 0u);
}

TEST(RadixSort, OtherDigitWidthsAndTiles) {
    VulkanContext& ctx = lavapipe();
    uint64_t seed = 200;
    using O = RadixSortOptions;
    for (O o : {O{.digitBits = 4, .reorder = true}, O{.digitBits = 6}, O{.digitBits = 1, .reorder = true},
                O{.digitBits = 8, .reorder = true}, O{.digitBits = 8, .reorder = false}, O{.digitBits = 4, .reorder = false},
                O{.digitBits = 8, .workgroupSize = 64, .itemsPerThread = 3, .reorder = true},
                O{.digitBits = 5, .workgroupSize = 128, .itemsPerThread = 7, .reorder = false}}) {
        RadixSort sort = createRadixSort(ctx, 70000, o);
        for (Keys kind : {Keys::Random, Keys::FewDistinct}) {
            expectSorted(ctx, sort, kind, 70000, 30, seed++);
            expectSorted(ctx, sort, kind, 777, 63, seed++);
        }
        destroyRadixSort(ctx, sort);
    }
    EXPECT_EQ(validationMessageCount(), 0u);
}

// ---- the variants under measurement (tools/gpu_bench_sort.sh): each through the same checks ----

struct SortVariant {
    const char* name;
    RadixSortOptions options;
};

std::vector<SortVariant> sortVariants() {
    using O = RadixSortOptions;
    return {
        {"AtomicRank", O{.atomicRank = true, .keyWords = false}},
        {"KeyWords", O{.atomicRank = false, .keyWords = true}},
        {"AtomicRankKeyWords", O{.atomicRank = true, .keyWords = true}},
        {"KeyWords16Items", O{.itemsPerThread = 16, .atomicRank = true, .keyWords = true}},
        {"KeyWords20Items", O{.itemsPerThread = 20, .atomicRank = true, .keyWords = true}},
        {"Digits10", O{.digitBits = 10, .atomicRank = false, .keyWords = false}},
        {"Digits10AtomicRankKeyWords", O{.digitBits = 10, .atomicRank = true, .keyWords = true}},
        {"Digits9NoReorderKeyWords", O{.digitBits = 9, .reorder = false, .atomicRank = true, .keyWords = true}},
        {"PollLoads", O{.atomicRank = false, .keyWords = false, .pollLoads = true}},
        {"AtomicRankKeyWordsPollLoads16Items", O{.itemsPerThread = 16, .atomicRank = true, .keyWords = true, .pollLoads = true}},
        {"Digits10Wg32AtomicRank", O{.digitBits = 10, .workgroupSize = 32, .itemsPerThread = 5, .atomicRank = true, .keyWords = false}},
    };
}

void PrintTo(const SortVariant& v, std::ostream* os) { *os << v.name; }

class RadixSortVariant : public ::testing::TestWithParam<SortVariant> {};

TEST_P(RadixSortVariant, MatchesStableSortAroundTheTiles) {
    // uint64 and uint32 keys (narrowKeys), counts around the tile and the local tile, key widths
    // around 32 and 64 bits, random, equal, few distinct keys and bits above keyBits.
    VulkanContext& ctx = lavapipe();
    uint64_t seed = 900;
    for (bool narrow : {false, true}) {
        RadixSortOptions o = GetParam().options;
        o.narrowKeys = narrow;
        RadixSort sort = createRadixSort(ctx, 40 * 4096, o);
        EXPECT_EQ(sort.atomicRank, *o.atomicRank);
        EXPECT_EQ(sort.keyWords, *o.keyWords);
        EXPECT_EQ(sort.pollLoads, o.pollLoads.value_or(false));
        if (o.digitBits) {
            EXPECT_EQ(sort.digitBits, o.digitBits);
        }
        const uint32_t t = sort.tileSize, l = sort.localTileSize;
        std::vector<uint32_t> counts{0u, 1u, 2u, t - 1, t, t + 1, 2 * t - 1, 5 * t + 3};
        if (l) counts.insert(counts.end(), {l - 1, l, l + 1});
        for (uint32_t n : counts)
            for (uint32_t keyBits : {30u, 32u, 33u, 64u})
                for (Keys kind : {Keys::Random, Keys::AllEqual}) expectSorted(ctx, sort, kind, n, keyBits, seed++);
        for (uint32_t keyBits : {1u, 9u, 17u, 21u, 63u}) {
            expectSorted(ctx, sort, Keys::HighBitsSet, 3 * t + 17, keyBits, seed++);
            expectSorted(ctx, sort, Keys::FewDistinct, l ? l - 3 : 100, keyBits, seed++);
        }
        expectSorted(ctx, sort, Keys::Random, 40 * 4096, 30, seed++);
        destroyRadixSort(ctx, sort);
    }
    EXPECT_EQ(validationMessageCount(), 0u);
}

TEST_P(RadixSortVariant, LookBackFallback) {
    VulkanContext& ctx = lavapipe();
    uint64_t seed = 1000;
    for (bool narrow : {false, true}) {
        RadixSortOptions o = GetParam().options;
        o.narrowKeys = narrow;
        o.fallbackPolls = 1;
        RadixSort sort = createRadixSort(ctx, 100000, o);
        for (Keys kind : {Keys::Random, Keys::FewDistinct})
            for (uint32_t keyBits : {30u, 64u}) expectSorted(ctx, sort, kind, 100000, keyBits, seed++);
        destroyRadixSort(ctx, sort);
    }
    EXPECT_EQ(validationMessageCount(), 0u);
}

INSTANTIATE_TEST_SUITE_P(Variants, RadixSortVariant, ::testing::ValuesIn(sortVariants()),
                         [](const ::testing::TestParamInfo<SortVariant>& p) { return std::string(p.param.name); });

TEST(RadixSort, VariantKnobsFromTheEnvironment) {
    // The bench script's knobs: CANOPY_SORT_RANK, CANOPY_SORT_WORDS, CANOPY_SORT_DIGIT_BITS, CANOPY_SORT_POLL pick
    // the variants where the options leave them unset; a bad value is a one-line error.
    VulkanContext& ctx = lavapipe();
    ::setenv("CANOPY_SORT_RANK", "atomic", 1);
    ::setenv("CANOPY_SORT_WORDS", "1", 1);
    ::setenv("CANOPY_SORT_DIGIT_BITS", "10", 1);
    ::setenv("CANOPY_SORT_POLL", "load", 1);
    RadixSort sort = createRadixSort(ctx, 20000, RadixSortOptions{.narrowKeys = true});
    EXPECT_TRUE(sort.atomicRank);
    EXPECT_TRUE(sort.keyWords);
    EXPECT_EQ(sort.digitBits, 10u);
    EXPECT_TRUE(sort.pollLoads);
    expectSorted(ctx, sort, Keys::Random, 20000, 30, 77);
    std::vector<PassTime> passes;
    gpuSort(ctx, sort, makeKeys(Keys::Random, 20000, 30, 78), 30, &passes);
    ASSERT_EQ(passes.size(), 2u);
    EXPECT_EQ(passes[1].dispatches, 3u); // 30 bits in 10-bit digits
    destroyRadixSort(ctx, sort);
    ::setenv("CANOPY_SORT_RANK", "fast", 1);
    EXPECT_THROW(createRadixSort(ctx, 10), Error);
    ::setenv("CANOPY_SORT_RANK", "ballot", 1);
    ::setenv("CANOPY_SORT_DIGIT_BITS", "11", 1);
    EXPECT_THROW(createRadixSort(ctx, 10), Error);
    ::unsetenv("CANOPY_SORT_RANK");
    ::unsetenv("CANOPY_SORT_WORDS");
    ::unsetenv("CANOPY_SORT_DIGIT_BITS");
    ::setenv("CANOPY_SORT_POLL", "relaxed", 1);
    EXPECT_THROW(createRadixSort(ctx, 10), Error);
    ::unsetenv("CANOPY_SORT_POLL");
    RadixSort plain = createRadixSort(ctx, 10);
    EXPECT_FALSE(plain.atomicRank);
    EXPECT_FALSE(plain.keyWords);
    EXPECT_FALSE(plain.pollLoads);
    EXPECT_EQ(plain.digitBits, 8u);
    destroyRadixSort(ctx, plain);
    EXPECT_EQ(validationMessageCount(), 0u);
}

TEST(RadixSort, FourMillionKeys) {
    VulkanContext& ctx = lavapipe();
    const uint32_t n = 1u << 22;
    RadixSort sort = createRadixSort(ctx, n);
    expectSorted(ctx, sort, Keys::Random, n, 30, 300);
    destroyRadixSort(ctx, sort);
    EXPECT_EQ(validationMessageCount(), 0u);
}

TEST(RadixSort, RejectsBadArguments) {
    VulkanContext& ctx = lavapipe();
    EXPECT_THROW(createRadixSort(ctx, 10, RadixSortOptions{.digitBits = 11}), Error);
    EXPECT_THROW(createRadixSort(ctx, 10, RadixSortOptions{.digitBits = 12}), Error);
    // A tile too large for shared memory is refused with a message, not left to the driver.
    EXPECT_THROW(createRadixSort(ctx, 10, RadixSortOptions{.workgroupSize = 1024, .itemsPerThread = 64}), Error);
    RadixSort sort = createRadixSort(ctx, 10);
    PassTimer timer = createPassTimer(ctx, 3 * 64);
    VkCommandBuffer cmd = beginCommands(ctx);
    EXPECT_THROW(recordRadixSort(ctx, cmd, timer, sort, 11, 30), Error);
    EXPECT_THROW(recordRadixSort(ctx, cmd, timer, sort, 10, 0), Error);
    EXPECT_THROW(recordRadixSort(ctx, cmd, timer, sort, 10, 65), Error);
    submitAndWait(ctx, cmd);
    destroyPassTimer(ctx, timer);
    destroyRadixSort(ctx, sort);
    EXPECT_EQ(validationMessageCount(), 0u);
}

TEST(RadixSort, TimingHelperReportsEveryPass) {
    VulkanContext& ctx = lavapipe();
    std::vector<PassTime> perPass;
    double ms = timeRadixSortMs(ctx, 100000, 30, RadixSortOptions{}, 3, &perPass);
    EXPECT_GT(ms, 0.0);
    ASSERT_EQ(perPass.size(), 2u);
    EXPECT_EQ(perPass[0].name, "sort.histogram");
    EXPECT_EQ(perPass[1].name, "sort.scatter");
    EXPECT_EQ(perPass[0].dispatches, 1u); // every pass's digits in one histogram pass
    EXPECT_EQ(perPass[1].dispatches, 4u); // 30 bits in 8-bit digits: 4 passes
    EXPECT_EQ(validationMessageCount(), 0u);
}

// CANOPY_SORT_BENCH_OPTIONS="digitBits/workgroupSize/itemsPerThread/reorder,..." (0, and reorder 2:
// the default for the device).
std::vector<RadixSortOptions> benchOptions() {
    std::vector<RadixSortOptions> out;
    const char* env = std::getenv("CANOPY_SORT_BENCH_OPTIONS");
    std::string text = env && *env ? env : "8/0/0/2,8/0/0/1,8/0/0/0,8/0/8/2,6/0/0/2,4/0/0/2";
    for (size_t at = 0; at < text.size();) {
        size_t end = text.find(',', at);
        if (end == std::string::npos) end = text.size();
        unsigned d = 8, w = 0, i = 0, r = 2; // r: 0 off, 1 on, 2 the device's default
        std::sscanf(text.substr(at, end - at).c_str(), "%u/%u/%u/%u", &d, &w, &i, &r);
        RadixSortOptions o{.digitBits = d, .workgroupSize = w, .itemsPerThread = i};
        if (r < 2) o.reorder = r != 0;
        out.push_back(o);
        at = end + 1;
    }
    return out;
}

// Not a check: prints sort timings for choosing the tunables. Run with
// --gtest_also_run_disabled_tests --gtest_filter=*Timings* (CANOPY_VALIDATION=0 for speed).
TEST(RadixSort, DISABLED_Timings) {
    VulkanContext& ctx = lavapipe();
    std::printf("device %s, subgroup %u\n", ctx.deviceName.c_str(), ctx.limits.subgroupSize);
    const char* sizes = std::getenv("CANOPY_SORT_BENCH_SIZES");
    std::vector<uint32_t> counts = {1u << 16, 1u << 20, 1u << 22};
    if (sizes && *sizes) {
        counts.clear();
        for (const char* p = sizes; *p;) {
            counts.push_back(uint32_t(std::strtoul(p, const_cast<char**>(&p), 10)));
            if (*p == ',') ++p;
        }
    }
    for (uint32_t n : counts)
        for (uint32_t keyBits : {30u, 63u})
            for (RadixSortOptions o : benchOptions()) {
                std::vector<PassTime> perPass;
                double ms = timeRadixSortMs(ctx, n, keyBits, o, 5, &perPass);
                std::printf("n %8u keyBits %2u digit %u wg %3u items %2u reorder %d: %9.3f ms (%7.1f Mkeys/s)", n, keyBits,
                            o.digitBits, o.workgroupSize, o.itemsPerThread, o.reorder ? int(*o.reorder) : 2, ms, n / ms / 1e3);
                for (auto& t : perPass) std::printf("  %s %.3f", t.name.c_str(), t.ms);
                std::printf("\n");
            }
}

} // namespace

