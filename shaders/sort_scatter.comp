#version 460
// sort_scatter: one LSD radix sort pass in one read of the keys (engine/passes/radix_sort.cpp), as
// in Adinets & Merrill, "Onesweep: A Faster Least Significant Digit Radix Sort for GPUs" (2022).
// Each tile ranks its keys locally (shared/sort_rank.glsl), publishes its per-digit counts and
// finds, per digit, the output position of its first key by decoupled look-back over the earlier
// tiles' published counts (Merrill & Garland, "Single-pass Parallel Prefix Scan with Decoupled
// Look-back", 2016); tile 0 starts every digit at its global start, the exclusive scan of this
// pass's row of the upfront histogram (sort_histogram.comp). Tiles take their index from an
// atomic counter in the order they start, so a tile only ever waits on tiles that have started:
// the look-back cannot deadlock, whatever order the device runs workgroups in (and with the
// fallback below it never waits unboundedly). With SORT_REORDER
// the tile is first sorted by digit in shared memory and written out in order, each digit's keys a
// run of consecutive addresses (the local shuffle of Satish et al. 2009 and Merrill & Grimshaw).
#extension GL_GOOGLE_include_directive : require
#extension GL_KHR_shader_subgroup_arithmetic : require
#extension GL_KHR_shader_subgroup_ballot : require
#extension GL_KHR_memory_scope_semantics : require
#include "shared/compute.glsl"
#include "shared/sort_args.h"
#include "shared/workgroup_scan.glsl"

layout(constant_id = 1) const uint SORT_ITEMS = 8;
layout(constant_id = 2) const uint SORT_DIGIT_BITS = 8;
layout(constant_id = 3) const uint SORT_SUBGROUPS = 32;
layout(constant_id = 4) const uint SORT_REORDER = 1;
layout(constant_id = 5) const uint SORT_POOL_WORDS = 8192;
layout(constant_id = 6) const uint SORT_KEY64 = 1;
layout(constant_id = 7) const uint SORT_FALLBACK_POLLS = 64;
// 8 SORT_RANK_ATOMIC and 9 SORT_KEY_WORDS: shared/sort_rank.glsl
layout(constant_id = 10) const uint SORT_POLL_LOAD = 0;

#include "shared/sort_rank.glsl"

layout(push_constant, scalar) uniform Push { SortScatterArgs args; };

shared uint digitDelta[kRadix]; // output address minus tile position of each digit's first key
shared uint tileIndex;

// Read-modify-write atomics, not atomicLoad/atomicStore: lavapipe (Mesa 22) returned stale
// values for the latter across workgroups, and the look-back then summed too little.
// SORT_POLL_LOAD 1 (a variant, for GPUs): the polls are relaxed atomic loads, which a GPU's L2
// serves without serialising the many tiles that poll one tile's words as RMW atomics do. A stale
// load can only return an earlier state of the word in this pass (the words were cleared a
// dispatch before): none (the poll waits, or falls back to counting) or the aggregate (the walk
// goes on further back), both correct.
uint statusLoad(uint i) {
    if (SORT_POLL_LOAD != 0u) return atomicLoad(args.status.v[i], gl_ScopeDevice, gl_StorageSemanticsBuffer, gl_SemanticsRelaxed);
    return atomicOr(args.status.v[i], 0u);
}
void statusStore(uint i, uint value) {
    atomicExchange(args.status.v[i], value);
}

// The fallback of the look-back (as in Smith, Levien & Owens, "Decoupled Fallback: A Portable
// Single-Pass GPU Scan", 2025): a tile that has not published after SORT_FALLBACK_POLLS polls has
// its count of digit d computed from its keys by the waiting invocation, so no tile waits
// unboundedly on another. lavapipe needs it: it caps every shader invocation's loop iterations
// (65535, Mesa's gallivm), and a predecessor's thread may not run for that long on a busy CPU;
// on a GPU, where started workgroups make progress, it is a safety net that rarely runs.
uint tileDigitCount(uint t, uint d, uint count) {
    uint base = t * kTileSize;
    uint n = min(kTileSize, count - base);
    uint radixMask = (1u << args.bits) - 1u;
    UintBuffer keys32 = UintBuffer(uint64_t(args.keysIn));
    uint c = 0u;
    for (uint i = 0u; i < n; i += 16u)
        for (uint k = 0u; k < 16u; ++k) { // 16 keys an iteration: lavapipe counts iterations
            uint g = base + i + k;
            if (i + k < n) {
                uint64_t key = SORT_KEY64 != 0u ? args.keysIn.v[g] : uint64_t(keys32.v[g]);
                c += (uint(key >> args.shift) & radixMask) == d ? 1u : 0u;
            }
        }
    return c;
}
// The first output position of digit d: the pass's histogram row summed below d.
uint globalStartOf(uint d) {
    uint s = 0u;
    for (uint i = 0u; i < d; i += 16u)
        for (uint k = 0u; k < 16u; ++k) s += i + k < d ? args.histogram.v[i + k] : 0u;
    return s;
}

void main() {
    // The keys to sort: the push constant's count, or one the GPU wrote (the treelet rounds').
    uint count = uint64_t(args.countRef) != 0ul ? args.countRef.v[0] : args.count;
    uint tiles = count == 0u ? 0u : (count - 1u) / kTileSize + 1u;
    // The grid's fold into Y overshoots: those workgroups leave before taking a tile index.
    if (gl_WorkGroupID.y * gl_NumWorkGroups.x + gl_WorkGroupID.x >= tiles) return;
    uint radix = 1u << args.bits;
    if (gl_LocalInvocationIndex == 0u) tileIndex = atomicAdd(args.tileCounter.v[0], 1u);
    rankClear(radix);
    barrier();
    uint tile = tileIndex;
    for (uint d = gl_LocalInvocationID.x; d < kRadix; d += gl_WorkGroupSize.x)
        args.nextStatus.v[tile * kRadix + d] = 0u;

    // All loads first: the ranking loop's subgroup barriers also order global memory, so loads
    // inside it would wait one memory latency per round.
    uint tileBase = tile * kTileSize;
    uint tileCount = min(kTileSize, count - tileBase);
    UintBuffer keys32 = UintBuffer(uint64_t(args.keysIn));
    for (uint i = 0u; i < SORT_ITEMS; ++i) {
        uint p = rankPosition(i);
        bool valid = p < tileCount;
        if (SORT_KEY64 != 0u) {
            uvec2 k = valid ? unpackUint2x32(args.keysIn.v[tileBase + p]) : uvec2(0u);
            rankSetKey(i, k.x, k.y);
        } else
            rankSetKey(i, valid ? keys32.v[tileBase + p] : 0u, 0u);
        rValues[i] = valid ? args.valuesIn.v[tileBase + p] : 0u;
    }
    rankKeys(tileCount, args.shift, args.bits);

    // Publish the tile's counts at once, so that later tiles' look-backs can pass over this one.
    if (tile != 0u)
        for (uint d = gl_LocalInvocationID.x; d < radix; d += gl_WorkGroupSize.x)
            statusStore(tile * kRadix + d, kSortStatusAggregate | digitCount[d]);
    else {
        // Tile 0: each digit's global start, the exclusive scan of the pass's histogram row.
        uint perThread = (radix + gl_WorkGroupSize.x - 1u) / gl_WorkGroupSize.x;
        uint d0 = workgroupRank() * perThread;
        uint sum = 0u;
        for (uint k = 0u; k < perThread; ++k)
            if (d0 + k < radix) sum += args.histogram.v[d0 + k];
        uint total;
        uint start = workgroupExclusiveAdd(sum, total);
        for (uint k = 0u; k < perThread; ++k) {
            uint d = d0 + k;
            if (d < radix) {
                uint c = args.histogram.v[d];
                digitDelta[d] = start;
                start += c;
            }
        }
        barrier();
    }
    if (SORT_REORDER != 0u) rankLocalStarts(radix);

    // The look-back, one digit per invocation: walk back over the earlier tiles, adding their
    // counts, until one has published its inclusive position; then publish this tile's.
    for (uint d = gl_LocalInvocationID.x; d < radix; d += gl_WorkGroupSize.x) {
        uint prefix = tile == 0u ? digitDelta[d] : 0u;
        uint j = tile; // the next tile to look at is j - 1
        bool done = tile == 0u;
        uint polls = 0u;
        while (!done) {
            uint s = statusLoad((j - 1u) * kRadix + d);
            // Tile j - 1 has started but not published: wait, or after SORT_FALLBACK_POLLS polls
            // count its keys of the digit here (tile 0: from the digit's global start).
            if (s == kSortStatusNone && ++polls >= SORT_FALLBACK_POLLS)
                s = j == 1u ? kSortStatusInclusive | (globalStartOf(d) + tileDigitCount(0u, d, count))
                            : kSortStatusAggregate | tileDigitCount(j - 1u, d, count);
            bool ready = s != kSortStatusNone;
            prefix += ready ? s & kSortStatusValueMask : 0u;
            done = ready && s >= kSortStatusInclusive;
            j -= ready ? 1u : 0u;
            polls = ready ? 0u : polls;
        }
        statusStore(tile * kRadix + d, kSortStatusInclusive | (prefix + digitCount[d]));
        digitDelta[d] = SORT_REORDER != 0u ? prefix - digitStart[d] : prefix;
    }
    barrier();

    UintBuffer keysOut32 = UintBuffer(uint64_t(args.keysOut));
    if (SORT_REORDER == 0u) {
        for (uint i = 0u; i < SORT_ITEMS; ++i) {
            if (rankPosition(i) < tileCount) {
                uint dst = digitDelta[rDigits[i]] + pool[gl_SubgroupID * radix + rDigits[i]] + rRanks[i];
                if (SORT_KEY64 != 0u) args.keysOut.v[dst] = packUint2x32(uvec2(rankKeyLo(i), rankKeyHi(i)));
                else keysOut32.v[dst] = rankKeyLo(i);
                args.valuesOut.v[dst] = rValues[i];
            }
        }
        return;
    }

    uint local[SORT_ITEMS];
    for (uint i = 0u; i < SORT_ITEMS; ++i) local[i] = rankLocalPosition(i, radix);
    barrier(); // the counters are read: the pool becomes the tile
    if (SORT_KEY_WORDS != 0u && SORT_KEY64 != 0u) {
        // The variant's uint64 keys pass through the pool in two rounds, keys then values, so that
        // it holds 2 words a key (the tile of more keys per invocation fits).
        for (uint i = 0u; i < SORT_ITEMS; ++i) {
            if (rankPosition(i) < tileCount) {
                pool[local[i]] = rankKeyLo(i);
                pool[kTileSize + local[i]] = rankKeyHi(i);
            }
        }
        barrier();
        uint dsts[SORT_ITEMS];
        for (uint k = 0u; k < SORT_ITEMS; ++k) {
            uint p = gl_LocalInvocationID.x + k * gl_WorkGroupSize.x;
            if (p < tileCount) {
                uint lo = pool[p], hi = pool[kTileSize + p];
                uint shift = args.shift;
                uint d = shift >= 32u ? hi >> (shift - 32u) : shift == 0u ? lo : (lo >> shift) | (hi << (32u - shift));
                dsts[k] = digitDelta[d & (radix - 1u)] + p;
                args.keysOut.v[dsts[k]] = packUint2x32(uvec2(lo, hi));
            }
        }
        barrier(); // the keys are read: the pool takes the values
        for (uint i = 0u; i < SORT_ITEMS; ++i)
            if (rankPosition(i) < tileCount) pool[local[i]] = rValues[i];
        barrier();
        for (uint k = 0u; k < SORT_ITEMS; ++k) {
            uint p = gl_LocalInvocationID.x + k * gl_WorkGroupSize.x;
            if (p < tileCount) args.valuesOut.v[dsts[k]] = pool[p];
        }
        return;
    }
    const uint valueWords = SORT_KEY64 != 0u ? 2u * kTileSize : kTileSize;
    for (uint i = 0u; i < SORT_ITEMS; ++i) {
        if (rankPosition(i) < tileCount) {
            pool[local[i]] = rankKeyLo(i);
            if (SORT_KEY64 != 0u) pool[kTileSize + local[i]] = rankKeyHi(i);
            pool[valueWords + local[i]] = rValues[i];
        }
    }
    barrier();
    for (uint p = gl_LocalInvocationID.x; p < tileCount; p += gl_WorkGroupSize.x) {
        uint low = pool[p];
        uint dst;
        if (SORT_KEY64 != 0u) {
            uint64_t key = uint64_t(low) | (uint64_t(pool[kTileSize + p]) << 32);
            dst = digitDelta[uint(key >> args.shift) & (radix - 1u)] + p;
            args.keysOut.v[dst] = key;
        } else {
            dst = digitDelta[(low >> args.shift) & (radix - 1u)] + p;
            keysOut32.v[dst] = low;
        }
        args.valuesOut.v[dst] = pool[valueWords + p];
    }
}
