#version 460
// sort_histogram: the upfront histogram of the radix sort (engine/passes/radix_sort.cpp), as in
// Adinets & Merrill, "Onesweep: A Faster Least Significant Digit Radix Sort for GPUs" (2022): one
// read of the keys counts the digits of every pass at once, each workgroup in shared memory over
// tilesPerGroup tiles, then added into the global histogram[pass][digit] (zeroed by a fill
// before). It also readies the look-back state of the first
// scatter pass: its tiles' status rows cleared, every pass's tile counter set to 0.
#extension GL_GOOGLE_include_directive : require
#include "shared/compute.glsl"
#include "shared/sort_args.h"

layout(constant_id = 1) const uint SORT_ITEMS = 8;
layout(constant_id = 2) const uint SORT_DIGIT_BITS = 8;
layout(constant_id = 6) const uint SORT_KEY64 = 1;

layout(push_constant, scalar) uniform Push { SortHistogramArgs args; };

const uint kRadix = 1u << SORT_DIGIT_BITS;
const uint kTileSize = gl_WorkGroupSize.x * SORT_ITEMS;
const uint kPasses = ((SORT_KEY64 != 0u ? 64u : 32u) + SORT_DIGIT_BITS - 1u) / SORT_DIGIT_BITS;
shared uint counts[kPasses * kRadix];

void main() {
    uint count = uint64_t(args.countRef) != 0ul ? args.countRef.v[0] : args.count;
    uint tiles = count == 0u ? 0u : (count - 1u) / kTileSize + 1u;
    uint group = gl_WorkGroupID.y * gl_NumWorkGroups.x + gl_WorkGroupID.x;
    uint firstTile = group * args.tilesPerGroup;
    if (firstTile >= tiles) return; // the grid's fold into Y overshoots
    uint passes = (args.keyBits + SORT_DIGIT_BITS - 1u) / SORT_DIGIT_BITS;
    if (group == 0u)
        for (uint p = gl_LocalInvocationID.x; p < passes; p += gl_WorkGroupSize.x) args.tileCounters.v[p] = 0u;
    uint endTile = min(firstTile + args.tilesPerGroup, tiles);
    for (uint i = firstTile * kRadix + gl_LocalInvocationID.x; i < endTile * kRadix; i += gl_WorkGroupSize.x)
        args.status.v[i] = 0u;
    for (uint i = gl_LocalInvocationID.x; i < passes * kRadix; i += gl_WorkGroupSize.x) counts[i] = 0u;
    barrier();

    UintBuffer keys32 = UintBuffer(uint64_t(args.keys));
    uint end = min(endTile * kTileSize, count);
    for (uint g = firstTile * kTileSize + gl_LocalInvocationID.x; g < end; g += gl_WorkGroupSize.x) {
        uint64_t key = SORT_KEY64 != 0u ? args.keys.v[g] : uint64_t(keys32.v[g]);
        for (uint p = 0u; p < passes; ++p) {
            uint shift = p * SORT_DIGIT_BITS;
            uint bits = min(SORT_DIGIT_BITS, args.keyBits - shift);
            atomicAdd(counts[p * kRadix + (uint(key >> shift) & ((1u << bits) - 1u))], 1u);
        }
    }
    barrier();
    for (uint i = gl_LocalInvocationID.x; i < passes * kRadix; i += gl_WorkGroupSize.x) {
        uint c = counts[i];
        if (c != 0u) atomicAdd(args.histogram.v[i], c);
    }
}
