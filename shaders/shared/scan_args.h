// Push constants of the prefix scan (engine/passes/prefix_scan.cpp, shaders/scan_*.comp), shared
// by C++ and GLSL. The tile of one workgroup is workgroup size x kScanItemsPerThread elements.
#ifndef CANOPY_SCAN_ARGS_H
#define CANOPY_SCAN_ARGS_H
#include "pass_args.h"

#ifdef __cplusplus
namespace canopy::gpu {
#endif

// Elements per thread: 8 amortises the workgroup scan's two barriers over 8 loads; the tile
// (256 x 8 = 2048) makes three levels enough for 2^33 elements.
CANOPY_CONST uint kScanItemsPerThread = 8u;
CANOPY_CONST uint kScanWorkgroupSize = 256u; // capped by the device's maxComputeWorkGroupInvocations

struct ScanArgs {
    CANOPY_REF(UintBuffer) src;
    CANOPY_REF(UintBuffer) dst;       // scan_downsweep only; may equal src
    CANOPY_REF(UintBuffer) tileSums;  // scan_reduce writes one sum per tile; scan_downsweep reads
                                      // the tiles' exclusive prefixes (unused when hasTileSums == 0)
    CANOPY_REF(UintBuffer) countRef;  // 0: count elements; else a count the GPU wrote (scan_count.glsl)
    uint count;                       // the elements, or with countRef the most there can be
    uint inclusive;                   // 0: exclusive, 1: inclusive
    uint hasTileSums;                 // 0: one tile, its prefix is 0
    uint countTile;                   // with countRef: nonzero, the count is countMul x its tiles of this size
    uint countMul;
    uint level;                       // with countRef: tile sums this many levels below the scan
};

#ifdef __cplusplus
static_assert(sizeof(ScanArgs) == 56, "ScanArgs layout");
} // namespace canopy::gpu
#endif
#endif
