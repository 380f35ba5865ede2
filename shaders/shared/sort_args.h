// Push constants and buffer types of the radix sort (engine/passes/radix_sort.cpp,
// shaders/sort_*.comp), shared by C++ and GLSL. Keys are uint64 (Uint64Buffer), values uint32.
//
// Specialization constants of both sort programs (id 0 is the workgroup size):
//   1 SORT_ITEMS       keys per invocation; a tile is workgroup size x SORT_ITEMS keys
//   2 SORT_DIGIT_BITS  bits per pass (1..8); the radix is 2^SORT_DIGIT_BITS
//   3 SORT_SUBGROUPS   most subgroups a workgroup can have (workgroup size / minSubgroupSize);
//                      sizes the scatter's per-subgroup digit counters
//   4 SORT_REORDER     1: the scatter reorders its tile in shared memory by digit first, so that
//                      global writes are runs of consecutive addresses (0: writes go straight out)
//   5 SORT_POOL_WORDS  uint words of the scatter's shared pool: the counters (SORT_SUBGROUPS x
//                      radix), aliased with the reordered tile (3 words a key) when reordering
#ifndef CANOPY_SORT_ARGS_H
#define CANOPY_SORT_ARGS_H
#include "pass_args.h"

#ifdef __cplusplus
namespace canopy::gpu {
#endif

CANOPY_CONST uint kSortMaxDigitBits = 8u;

struct SortPassArgs {             // sort_histogram and sort_scatter: one digit of an LSD pass
    CANOPY_REF(Uint64Buffer) keysIn;
    CANOPY_REF(UintBuffer) valuesIn;
    CANOPY_REF(Uint64Buffer) keysOut;   // scatter only
    CANOPY_REF(UintBuffer) valuesOut;   // scatter only
    CANOPY_REF(UintBuffer) histogram;   // digit-major: [digit * tiles + tile]; scanned before scatter
    CANOPY_REF(UintBuffer) countRef;    // 0: count keys; else the count is countRef[0], on the GPU
    uint count;
    uint shift;                   // the digit is (key >> shift) & ((1 << bits) - 1)
    uint bits;                    // 1..SORT_DIGIT_BITS: the last pass may take fewer
    uint pad;
};

#ifdef __cplusplus
static_assert(sizeof(SortPassArgs) == 64, "SortPassArgs layout");
} // namespace canopy::gpu
#endif
#endif
