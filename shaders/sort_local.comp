#version 460
// sort_local: the whole radix sort of at most one tile of keys in one workgroup, for small counts
// (engine/passes/radix_sort.cpp): the keys are read once into registers, every LSD pass ranks them
// (shared/sort_rank.glsl) and reorders them through shared memory, and only the last pass writes
// to memory. One dispatch instead of the histogram and one scatter per pass.
#extension GL_GOOGLE_include_directive : require
#extension GL_KHR_shader_subgroup_arithmetic : require
#extension GL_KHR_shader_subgroup_ballot : require
#include "shared/compute.glsl"
#include "shared/sort_args.h"
#include "shared/workgroup_scan.glsl"

layout(constant_id = 1) const uint SORT_ITEMS = 8;
layout(constant_id = 2) const uint SORT_DIGIT_BITS = 8;
layout(constant_id = 3) const uint SORT_SUBGROUPS = 32;
layout(constant_id = 4) const uint SORT_REORDER = 1;   // unused: the local sort always reorders
layout(constant_id = 5) const uint SORT_POOL_WORDS = 8192;
layout(constant_id = 6) const uint SORT_KEY64 = 1;

#include "shared/sort_rank.glsl"

layout(push_constant, scalar) uniform Push { SortLocalArgs args; };

void main() {
    uint count = min(args.count, kTileSize);
    UintBuffer keys32 = UintBuffer(uint64_t(args.keysIn));
    for (uint i = 0u; i < SORT_ITEMS; ++i) {
        uint p = rankPosition(i);
        bool valid = p < count;
        if (SORT_KEY64 != 0u) {
            uvec2 k = valid ? unpackUint2x32(args.keysIn.v[p]) : uvec2(0u);
            rankSetKey(i, k.x, k.y);
        } else
            rankSetKey(i, valid ? keys32.v[p] : 0u, 0u);
        rValues[i] = valid ? args.valuesIn.v[p] : 0u;
    }
    const uint valueWords = SORT_KEY64 != 0u ? 2u * kTileSize : kTileSize;
    uint passes = (args.keyBits + SORT_DIGIT_BITS - 1u) / SORT_DIGIT_BITS;
    for (uint pass = 0u; pass < passes; ++pass) {
        uint shift = pass * SORT_DIGIT_BITS;
        uint bits = min(SORT_DIGIT_BITS, args.keyBits - shift);
        uint radix = 1u << bits;
        rankClear(radix);
        barrier();
        rankKeys(count, shift, bits);
        rankLocalStarts(radix);
        uint local[SORT_ITEMS];
        for (uint i = 0u; i < SORT_ITEMS; ++i) local[i] = rankLocalPosition(i, radix);
        barrier(); // the counters are read: the pool becomes the tile
        if (SORT_KEY_WORDS != 0u && SORT_KEY64 != 0u) {
            // The variant's uint64 keys: keys, then values through the pool (2 words a key).
            for (uint i = 0u; i < SORT_ITEMS; ++i) {
                if (rankPosition(i) < count) {
                    pool[local[i]] = rankKeyLo(i);
                    pool[kTileSize + local[i]] = rankKeyHi(i);
                }
            }
            barrier();
            for (uint i = 0u; i < SORT_ITEMS; ++i) {
                uint p = rankPosition(i);
                if (p < count) rankSetKey(i, pool[p], pool[kTileSize + p]);
            }
            barrier();
            for (uint i = 0u; i < SORT_ITEMS; ++i)
                if (rankPosition(i) < count) pool[local[i]] = rValues[i];
            barrier();
            for (uint i = 0u; i < SORT_ITEMS; ++i) {
                uint p = rankPosition(i);
                if (p < count) rValues[i] = pool[p];
            }
            barrier(); // the tile is read: the pool becomes the counters
            continue;
        }
        for (uint i = 0u; i < SORT_ITEMS; ++i) {
            if (rankPosition(i) < count) {
                pool[local[i]] = rankKeyLo(i);
                if (SORT_KEY64 != 0u) pool[kTileSize + local[i]] = rankKeyHi(i);
                pool[valueWords + local[i]] = rValues[i];
            }
        }
        barrier();
        for (uint i = 0u; i < SORT_ITEMS; ++i) {
            uint p = rankPosition(i);
            if (p < count) {
                rankSetKey(i, pool[p], SORT_KEY64 != 0u ? pool[kTileSize + p] : 0u);
                rValues[i] = pool[valueWords + p];
            }
        }
        barrier(); // the tile is read: the pool becomes the counters
    }
    UintBuffer keysOut32 = UintBuffer(uint64_t(args.keysOut));
    for (uint i = 0u; i < SORT_ITEMS; ++i) {
        uint p = rankPosition(i);
        if (p < count) {
            if (SORT_KEY64 != 0u) args.keysOut.v[p] = packUint2x32(uvec2(rankKeyLo(i), rankKeyHi(i)));
            else keysOut32.v[p] = rankKeyLo(i);
            args.valuesOut.v[p] = rValues[i];
        }
    }
}
