#version 460
// scan_reduce: the upsweep of the reduce-then-scan prefix scan (engine/passes/prefix_scan.cpp):
// one sum per tile of gl_WorkGroupSize.x * kScanItemsPerThread elements. Order does not matter
// for a sum, so loads are strided across the workgroup (coalesced).
#extension GL_GOOGLE_include_directive : require
#extension GL_KHR_shader_subgroup_arithmetic : require
#extension GL_KHR_shader_subgroup_ballot : require
#include "shared/compute.glsl"
#include "shared/scan_args.h"
#include "shared/workgroup_scan.glsl"

layout(push_constant, scalar) uniform Push { ScanArgs args; };
#include "shared/scan_count.glsl"

void main() {
    const uint count = scanCount();
    const uint tileSize = gl_WorkGroupSize.x * kScanItemsPerThread;
    uint tile = gl_WorkGroupID.y * gl_NumWorkGroups.x + gl_WorkGroupID.x;
    if (count == 0u || tile > (count - 1u) / tileSize) return; // the grid's fold into Y overshoots
    uint base = tile * tileSize;
    uint sum = 0u;
    for (uint i = 0u; i < kScanItemsPerThread; ++i) {
        uint g = base + i * gl_WorkGroupSize.x + gl_LocalInvocationID.x;
        if (g < count) sum += args.src.v[g];
    }
    uint total = workgroupAdd(sum);
    if (gl_LocalInvocationID.x == 0u) args.tileSums.v[tile] = total;
}
