#version 460
// sort_scatter: the last step of one LSD radix sort pass (engine/passes/radix_sort.cpp). Every key
// of the tile goes to  scanned histogram[digit][tile] + its rank among the tile's keys of the same
// digit, so the pass is stable. Ranks come from subgroup ballots that find the lanes holding the
// same digit (warp-level multisplit, Ashkiani et al. 2016) plus per-subgroup digit counters in
// shared memory; subgroup s owns keys [s * SORT_ITEMS * gl_SubgroupSize, ...) of the tile, taken
// gl_SubgroupSize at a time, so tile order = (subgroup, round, lane) order. With SORT_REORDER the
// tile is first sorted by digit in shared memory and written out in order, each digit's keys a
// run of consecutive addresses (the local shuffle of Satish et al. 2009 and Merrill & Grimshaw).
#extension GL_GOOGLE_include_directive : require
#extension GL_KHR_shader_subgroup_arithmetic : require
#extension GL_KHR_shader_subgroup_ballot : require
#include "shared/compute.glsl"
#include "shared/sort_args.h"
#include "shared/workgroup_scan.glsl"

layout(constant_id = 1) const uint SORT_ITEMS = 8;
layout(constant_id = 2) const uint SORT_DIGIT_BITS = 8;
layout(constant_id = 3) const uint SORT_SUBGROUPS = 32;
layout(constant_id = 4) const uint SORT_REORDER = 1;
layout(constant_id = 5) const uint SORT_POOL_WORDS = 8192;

layout(push_constant, scalar) uniform Push { SortPassArgs args; };

const uint kRadix = 1u << SORT_DIGIT_BITS;
const uint kTileSize = gl_WorkGroupSize.x * SORT_ITEMS;
// Phase 1: [subgroup * radix + digit] counters: first the subgroup's count of each digit, then the
// position of the subgroup's first key of that digit. Phase 2 (SORT_REORDER): the tile sorted by
// digit, key low words, key high words, values, kTileSize words each.
shared uint pool[SORT_POOL_WORDS];
shared uint digitDelta[kRadix]; // output address minus tile position of each digit's first key

void main() {
    // The keys to sort: the push constant's count, or one the GPU wrote (the treelet rounds').
    uint count = uint64_t(args.countRef) != 0ul ? args.countRef.v[0] : args.count;
    uint tile = gl_WorkGroupID.y * gl_NumWorkGroups.x + gl_WorkGroupID.x;
    uint tiles = count == 0u ? 0u : (count - 1u) / kTileSize + 1u;
    if (tile >= tiles) return;
    uint radix = 1u << args.bits;
    for (uint i = gl_LocalInvocationID.x; i < gl_NumSubgroups * radix; i += gl_WorkGroupSize.x) pool[i] = 0u;
    barrier();

    uint row = gl_SubgroupID * radix;
    uint first = tile * kTileSize + gl_SubgroupID * SORT_ITEMS * gl_SubgroupSize + gl_SubgroupInvocationID;
    // All loads first: the ranking loop's subgroup barriers also order global memory, so loads
    // inside it would wait one memory latency per round (H200: 12% faster at 2^22 keys).
    uint64_t keys[SORT_ITEMS];
    for (uint i = 0u; i < SORT_ITEMS; ++i) {
        uint g = first + i * gl_SubgroupSize;
        keys[i] = g < count ? args.keysIn.v[g] : 0ul;
    }
    uint digits[SORT_ITEMS];
    uint ranks[SORT_ITEMS]; // among the subgroup's keys of the same digit
    for (uint i = 0u; i < SORT_ITEMS; ++i) {
        bool valid = first + i * gl_SubgroupSize < count;
        uint digit = uint(keys[i] >> args.shift) & (radix - 1u);
        digits[i] = digit;
        // Lanes with the same digit: intersect the ballots of each digit bit (or their complement).
        uvec4 peers = subgroupBallot(valid);
        for (uint b = 0u; b < args.bits; ++b) {
            bool set = ((digit >> b) & 1u) != 0u;
            uvec4 ballot = subgroupBallot(set);
            peers &= set ? ballot : ~ballot;
        }
        uint before = valid ? pool[row + digit] : 0u;
        subgroupBarrier(); // every peer has read the counter before its leader bumps it
        if (valid && subgroupBallotFindLSB(peers) == gl_SubgroupInvocationID)
            pool[row + digit] = before + subgroupBallotBitCount(peers);
        subgroupBarrier();
        ranks[i] = before + subgroupBallotExclusiveBitCount(peers);
    }
    barrier();

    // Per digit, an exclusive scan over subgroups: each subgroup's first key of the digit, counted
    // from the digit's first key in the tile; the digit's tile total is left in digitDelta.
    for (uint d = gl_LocalInvocationID.x; d < radix; d += gl_WorkGroupSize.x) {
        uint running = 0u;
        for (uint s = 0u; s < gl_NumSubgroups; ++s) {
            uint c = pool[s * radix + d];
            pool[s * radix + d] = running;
            running += c;
        }
        digitDelta[d] = running;
    }
    barrier();

    if (SORT_REORDER == 0u) {
        for (uint d = gl_LocalInvocationID.x; d < radix; d += gl_WorkGroupSize.x)
            digitDelta[d] = args.histogram.v[d * tiles + tile];
        barrier();
        for (uint i = 0u; i < SORT_ITEMS; ++i) {
            uint g = first + i * gl_SubgroupSize;
            if (g < count) {
                uint dst = digitDelta[digits[i]] + pool[row + digits[i]] + ranks[i];
                args.keysOut.v[dst] = keys[i];
                args.valuesOut.v[dst] = args.valuesIn.v[g];
            }
        }
        return;
    }

    // Each digit's start in the digit-sorted tile: an exclusive scan of the digit totals, each
    // invocation taking a run of consecutive digits.
    uint perThread = (radix + gl_WorkGroupSize.x - 1u) / gl_WorkGroupSize.x;
    uint d0 = workgroupRank() * perThread;
    uint sum = 0u;
    for (uint k = 0u; k < perThread; ++k)
        if (d0 + k < radix) sum += digitDelta[d0 + k];
    uint total;
    uint start = workgroupExclusiveAdd(sum, total); // ends with a barrier: digitDelta reads are done
    for (uint k = 0u; k < perThread; ++k) {
        uint d = d0 + k;
        if (d < radix) {
            uint c = digitDelta[d];
            digitDelta[d] = args.histogram.v[d * tiles + tile] - start;
            for (uint s = 0u; s < gl_NumSubgroups; ++s) pool[s * radix + d] += start;
            start += c;
        }
    }
    barrier();

    uint local[SORT_ITEMS];
    for (uint i = 0u; i < SORT_ITEMS; ++i) local[i] = pool[row + digits[i]] + ranks[i];
    barrier(); // the counters are read: the pool becomes the tile
    for (uint i = 0u; i < SORT_ITEMS; ++i) {
        uint g = first + i * gl_SubgroupSize;
        if (g < count) {
            pool[local[i]] = uint(keys[i]);
            pool[kTileSize + local[i]] = uint(keys[i] >> 32);
            pool[2u * kTileSize + local[i]] = args.valuesIn.v[g];
        }
    }
    barrier();
    uint tileCount = min(kTileSize, count - tile * kTileSize);
    for (uint p = gl_LocalInvocationID.x; p < tileCount; p += gl_WorkGroupSize.x) {
        uint64_t key = uint64_t(pool[p]) | (uint64_t(pool[kTileSize + p]) << 32);
        uint dst = digitDelta[uint(key >> args.shift) & (radix - 1u)] + p;
        args.keysOut.v[dst] = key;
        args.valuesOut.v[dst] = pool[2u * kTileSize + p];
    }
}
