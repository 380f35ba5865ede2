#version 460
// sort_histogram: the first step of one LSD radix sort pass (engine/passes/radix_sort.cpp): the
// digit counts of each tile, written digit-major so that one exclusive scan of the whole table
// gives every (digit, tile) its first output position (Satish, Harris & Garland 2009).
#extension GL_GOOGLE_include_directive : require
#extension GL_KHR_shader_subgroup_basic : require
#include "shared/compute.glsl"
#include "shared/sort_args.h"

layout(constant_id = 1) const uint SORT_ITEMS = 8;
layout(constant_id = 2) const uint SORT_DIGIT_BITS = 8;

layout(push_constant, scalar) uniform Push { SortPassArgs args; };

const uint kRadix = 1u << SORT_DIGIT_BITS;
const uint kTileSize = gl_WorkGroupSize.x * SORT_ITEMS;
shared uint digitCounts[kRadix];

void main() {
    // The keys to sort: the push constant's count, or one the GPU wrote (the treelet rounds').
    uint count = uint64_t(args.countRef) != 0ul ? args.countRef.v[0] : args.count;
    uint tile = gl_WorkGroupID.y * gl_NumWorkGroups.x + gl_WorkGroupID.x;
    uint tiles = count == 0u ? 0u : (count - 1u) / kTileSize + 1u;
    if (tile >= tiles) return; // the grid's fold into Y overshoots
    uint radix = 1u << args.bits;
    for (uint d = gl_LocalInvocationID.x; d < radix; d += gl_WorkGroupSize.x) digitCounts[d] = 0u;
    barrier();
    uint base = tile * kTileSize;
    for (uint i = 0u; i < SORT_ITEMS; ++i) {
        uint g = base + i * gl_WorkGroupSize.x + gl_LocalInvocationID.x;
        if (g < count) {
            uint digit = uint(args.keysIn.v[g] >> args.shift) & (radix - 1u);
            atomicAdd(digitCounts[digit], 1u);
        }
    }
    barrier();
    for (uint d = gl_LocalInvocationID.x; d < radix; d += gl_WorkGroupSize.x)
        args.histogram.v[d * tiles + tile] = digitCounts[d];
}
