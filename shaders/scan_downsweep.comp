#version 460
// scan_downsweep: scans one tile of gl_WorkGroupSize.x * kScanItemsPerThread elements, seeded with
// the tile's exclusive prefix from the scanned tile sums (engine/passes/prefix_scan.cpp). The tile
// goes through shared memory so global loads and stores stay coalesced while each invocation scans
// kScanItemsPerThread consecutive elements. Each workgroup reads its whole tile before writing
// any of it, so dst may equal src.
#extension GL_GOOGLE_include_directive : require
#extension GL_KHR_shader_subgroup_arithmetic : require
#extension GL_KHR_shader_subgroup_ballot : require
#include "shared/compute.glsl"
#include "shared/scan_args.h"
#include "shared/workgroup_scan.glsl"

layout(push_constant, scalar) uniform Push { ScanArgs args; };
#include "shared/scan_count.glsl"

const uint kTileSize = gl_WorkGroupSize.x * kScanItemsPerThread;
// One pad word per 32 keeps the per-invocation runs of consecutive elements on distinct banks.
shared uint tileData[kTileSize + kTileSize / 32u];

uint padded(uint i) { return i + (i >> 5u); }

void main() {
    const uint count = scanCount();
    uint tile = gl_WorkGroupID.y * gl_NumWorkGroups.x + gl_WorkGroupID.x;
    if (count == 0u || tile > (count - 1u) / kTileSize) return;
    uint base = tile * kTileSize;
    for (uint i = 0u; i < kScanItemsPerThread; ++i) {
        uint local = i * gl_WorkGroupSize.x + gl_LocalInvocationID.x;
        uint g = base + local;
        tileData[padded(local)] = g < count ? args.src.v[g] : 0u;
    }
    barrier();

    uint first = workgroupRank() * kScanItemsPerThread;
    uint sum = 0u;
    for (uint k = 0u; k < kScanItemsPerThread; ++k) sum += tileData[padded(first + k)];
    uint total;
    uint running = workgroupExclusiveAdd(sum, total);
    if (args.hasTileSums != 0u) running += args.tileSums.v[tile];
    for (uint k = 0u; k < kScanItemsPerThread; ++k) {
        uint p = padded(first + k);
        uint v = tileData[p];
        if (args.inclusive != 0u) running += v;
        tileData[p] = running;
        if (args.inclusive == 0u) running += v;
    }
    barrier();

    for (uint i = 0u; i < kScanItemsPerThread; ++i) {
        uint local = i * gl_WorkGroupSize.x + gl_LocalInvocationID.x;
        uint g = base + local;
        if (g < count) args.dst.v[g] = tileData[padded(local)];
    }
}
