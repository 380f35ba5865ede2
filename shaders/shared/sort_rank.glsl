// The tile ranking of the radix sort's scatter and local passes (shaders/sort_scatter.comp,
// sort_local.comp): each invocation holds SORT_ITEMS keys in registers; rankKeys gives every key its
// rank among the tile's earlier keys of the same digit, so a pass is stable. Ranks come from
// subgroup ballots that find the lanes holding the same digit (warp-level multisplit, Ashkiani et
// al., "GPU Multisplit", 2016) plus per-subgroup digit counters in shared memory; subgroup s owns
// tile positions [s * SORT_ITEMS * gl_SubgroupSize, ...), taken gl_SubgroupSize at a time, so tile
// order = (subgroup, round, lane) order.
//
// The includer declares SORT_ITEMS, SORT_DIGIT_BITS, SORT_POOL_WORDS, SORT_KEY64 (specialization
// constants, sort_args.h) and includes workgroup_scan.glsl first; the two variants' constants are
// declared here (sort_args.h: SORT_RANK_ATOMIC, SORT_KEY_WORDS).
#ifndef CANOPY_SORT_RANK_GLSL
#define CANOPY_SORT_RANK_GLSL
#extension GL_KHR_shader_subgroup_shuffle : require

layout(constant_id = 8) const uint SORT_RANK_ATOMIC = 0;
layout(constant_id = 9) const uint SORT_KEY_WORDS = 0;

const uint kRadix = 1u << SORT_DIGIT_BITS;
const uint kTileSize = gl_WorkGroupSize.x * SORT_ITEMS;

// [subgroup * radix + digit] counters: first the subgroup's count of each digit, then the position
// of the subgroup's first key of that digit (from the digit's first key, or with rankLocalStarts
// from the tile's start). Aliased by the callers with the tile sorted by digit in shared memory.
shared uint pool[SORT_POOL_WORDS];
shared uint digitCount[kRadix];  // the tile's keys of each digit
shared uint digitStart[kRadix];  // rankLocalStarts: the digit's first position in the digit-sorted tile

// The keys: uint64 registers (SORT_KEY_WORDS 0, uint32 keys widened), or 32-bit words (SORT_KEY_WORDS
// 1: rKeyLo alone for uint32 keys, so a uint32 sort holds no 64-bit register and shifts no pair).
// Read and written only through rankSetKey, rankKeyLo, rankKeyHi and rankDigitOf.
uint64_t rKeys[SORT_ITEMS];
uint rKeyLo[SORT_ITEMS];
uint rKeyHi[SORT_ITEMS];
uint rValues[SORT_ITEMS];
uint rDigits[SORT_ITEMS];
uint rRanks[SORT_ITEMS]; // among the subgroup's earlier keys of the same digit

void rankSetKey(uint i, uint lo, uint hi) {
    if (SORT_KEY_WORDS == 0u) rKeys[i] = uint64_t(lo) | (SORT_KEY64 != 0u ? uint64_t(hi) << 32 : 0ul);
    else {
        rKeyLo[i] = lo;
        if (SORT_KEY64 != 0u) rKeyHi[i] = hi;
    }
}
uint rankKeyLo(uint i) { return SORT_KEY_WORDS == 0u ? uint(rKeys[i]) : rKeyLo[i]; }
uint rankKeyHi(uint i) { return SORT_KEY64 == 0u ? 0u : SORT_KEY_WORDS == 0u ? uint(rKeys[i] >> 32) : rKeyHi[i]; }
// (key >> shift) & mask of key i; uint32 keys only ever have shift < 32.
uint rankDigitOf(uint i, uint shift, uint mask) {
    if (SORT_KEY_WORDS == 0u) return uint(rKeys[i] >> shift) & mask;
    if (SORT_KEY64 == 0u) return (rKeyLo[i] >> shift) & mask;
    uint lo = rKeyLo[i], hi = rKeyHi[i];
    uint d = shift >= 32u ? hi >> (shift - 32u) : shift == 0u ? lo : (lo >> shift) | (hi << (32u - shift));
    return d & mask;
}

// The tile position of the invocation's key i.
uint rankPosition(uint i) {
    return gl_SubgroupID * SORT_ITEMS * gl_SubgroupSize + i * gl_SubgroupSize + gl_SubgroupInvocationID;
}

// Zeroes the counters; the caller's barrier follows.
void rankClear(uint radix) {
    for (uint i = gl_LocalInvocationID.x; i < gl_NumSubgroups * radix; i += gl_WorkGroupSize.x) pool[i] = 0u;
}

// Ranks rKeys (those at positions below tileCount) by the digit (key >> shift) & (2^bits - 1).
// After it (it ends with a barrier): digitCount, and pool[s * radix + d] = subgroup s's first key of
// digit d counted from the tile's first key of d.
void rankKeys(uint tileCount, uint shift, uint bits) {
    uint radix = 1u << bits;
    uint row = gl_SubgroupID * radix;
    for (uint i = 0u; i < SORT_ITEMS; ++i) {
        bool valid = rankPosition(i) < tileCount;
        uint digit = rankDigitOf(i, shift, radix - 1u);
        rDigits[i] = digit;
        // Lanes with the same digit: intersect the ballots of each digit bit (or their complement).
        uvec4 peers = subgroupBallot(valid);
        for (uint b = 0u; b < bits; ++b) {
            bool set = ((digit >> b) & 1u) != 0u;
            uvec4 ballot = subgroupBallot(set);
            peers &= set ? ballot : ~ballot;
        }
        if (SORT_RANK_ATOMIC != 0u) {
            // The variant: each peer group's leader bumps its counter by an atomic add and hands the
            // old value to its peers by a shuffle; no subgroup barrier. A leader's add has returned
            // before the shuffle does, so the next key's adds come after it.
            uint leader = valid ? subgroupBallotFindLSB(peers) : gl_SubgroupInvocationID;
            uint before = 0u;
            if (valid && leader == gl_SubgroupInvocationID) before = atomicAdd(pool[row + digit], subgroupBallotBitCount(peers));
            before = subgroupShuffle(before, leader);
            rRanks[i] = before + subgroupBallotExclusiveBitCount(peers);
        } else {
            uint before = valid ? pool[row + digit] : 0u;
            subgroupBarrier(); // every peer has read the counter before its leader bumps it
            if (valid && subgroupBallotFindLSB(peers) == gl_SubgroupInvocationID)
                pool[row + digit] = before + subgroupBallotBitCount(peers);
            subgroupBarrier();
            rRanks[i] = before + subgroupBallotExclusiveBitCount(peers);
        }
    }
    barrier();
    // Per digit, an exclusive scan over subgroups.
    for (uint d = gl_LocalInvocationID.x; d < radix; d += gl_WorkGroupSize.x) {
        uint running = 0u;
        for (uint s = 0u; s < gl_NumSubgroups; ++s) {
            uint c = pool[s * radix + d];
            pool[s * radix + d] = running;
            running += c;
        }
        digitCount[d] = running;
    }
    barrier();
}

// Each digit's start in the digit-sorted tile (an exclusive scan of digitCount, each invocation
// taking a run of consecutive digits) into digitStart, and added to the counters, so that
// pool[row + digit] + rank is the key's position in the digit-sorted tile. Ends with a barrier.
void rankLocalStarts(uint radix) {
    uint perThread = (radix + gl_WorkGroupSize.x - 1u) / gl_WorkGroupSize.x;
    uint d0 = workgroupRank() * perThread;
    uint sum = 0u;
    for (uint k = 0u; k < perThread; ++k)
        if (d0 + k < radix) sum += digitCount[d0 + k];
    uint total;
    uint start = workgroupExclusiveAdd(sum, total);
    for (uint k = 0u; k < perThread; ++k) {
        uint d = d0 + k;
        if (d < radix) {
            digitStart[d] = start;
            for (uint s = 0u; s < gl_NumSubgroups; ++s) pool[s * radix + d] += start;
            start += digitCount[d];
        }
    }
    barrier();
}

// Key i's position in the digit-sorted tile (after rankLocalStarts).
uint rankLocalPosition(uint i, uint radix) { return pool[gl_SubgroupID * radix + rDigits[i]] + rRanks[i]; }

#endif
