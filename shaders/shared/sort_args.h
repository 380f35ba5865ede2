// Push constants and buffer types of the radix sort (engine/passes/radix_sort.cpp,
// shaders/sort_*.comp), shared by C++ and GLSL. Keys are uint64, or uint32 where the sort was
// created with narrowKeys and sorts at most 32 bits (SORT_KEY64 0); values are uint32.
//
// Specialization constants of the sort programs (id 0 is the workgroup size):
//   1 SORT_ITEMS       keys per invocation; a tile is workgroup size x SORT_ITEMS keys
//   2 SORT_DIGIT_BITS  bits per pass (1..10); the radix is 2^SORT_DIGIT_BITS
//   3 SORT_SUBGROUPS   most subgroups a workgroup can have (workgroup size / minSubgroupSize);
//                      sizes the per-subgroup digit counters of the ranking
//   4 SORT_REORDER     1: the scatter reorders its tile in shared memory by digit first, so that
//                      global writes are runs of consecutive addresses (0: writes go straight out)
//   5 SORT_POOL_WORDS  uint words of the shared pool: the counters (SORT_SUBGROUPS x radix),
//                      aliased with the reordered tile (3 words a key, 2 for uint32 keys or
//                      with SORT_KEY_WORDS)
//   6 SORT_KEY64       1: keys are uint64; 0: uint32
//   7 SORT_FALLBACK_POLLS  sort_scatter: polls of an unpublished tile's status before the waiting
//                      invocation counts that tile's digit itself (the look-back's fallback)
//   8 SORT_RANK_ATOMIC 1 (a variant): the ranking's peer-group leader bumps the subgroup's digit
//                      counter by a shared atomic add and shuffles the old value to its peers, no
//                      subgroup barriers; 0: read, subgroup barrier, leader's write, barrier
//   9 SORT_KEY_WORDS   1 (a variant): keys held as 32-bit words in registers (uint32 keys: one
//                      register, no 64-bit shifts), and uint64 keys reordered in two rounds (keys,
//                      then values) so that the pool holds 2 words a key; 0: uint64 registers
//  10 SORT_POLL_LOAD   sort_scatter, 1 (a variant): the look-back polls by relaxed atomic loads;
//                      0: by atomicOr(word, 0)
//
// Rows: the status arrays hold radix (2^SORT_DIGIT_BITS) words per tile, the histogram radix
// words per pass.
//
// Decoupled look-back (sort_scatter.comp): one status word per (tile, digit), the flag in the
// top two bits and a count below them, so that a single 32-bit atomic carries both.
#ifndef CANOPY_SORT_ARGS_H
#define CANOPY_SORT_ARGS_H
#include "pass_args.h"

#ifdef __cplusplus
namespace canopy::gpu {
#endif

CANOPY_CONST uint kSortMaxDigitBits = 10u;        // 10: 3 passes for 30-bit codes (the counters fill 32 KB)
CANOPY_CONST uint kSortMaxPasses = 64u;             // 64 key bits in 1-bit digits
CANOPY_CONST uint kSortStatusNone = 0u;             // the tile has not published this digit yet
CANOPY_CONST uint kSortStatusAggregate = 1u << 30;  // low bits: the tile's own count of the digit
CANOPY_CONST uint kSortStatusInclusive = 2u << 30;  // low bits: output position past the tile's keys of the digit
CANOPY_CONST uint kSortStatusValueMask = (1u << 30) - 1u;

// sort_histogram: every pass's digit counts of the keys at once (Onesweep's upfront histogram),
// added into histogram[pass * radix + digit]; also readies the look-back state.
struct SortHistogramArgs {
    CANOPY_REF(Uint64Buffer) keys;      // uint32 keys where SORT_KEY64 is 0
    CANOPY_REF(UintBuffer) histogram;   // [pass][radix], zeroed by a fill before
    CANOPY_REF(UintBuffer) status;      // pass 0's status array: cleared for every tile
    CANOPY_REF(UintBuffer) tileCounters;// one per pass: set to 0
    CANOPY_REF(UintBuffer) countRef;    // 0: count keys; else the count is countRef[0], on the GPU
    uint count;
    uint keyBits;                 // 1..64: passes = ceil(keyBits / SORT_DIGIT_BITS)
    uint tilesPerGroup;           // each workgroup counts this many consecutive tiles
    uint pad;
};

// sort_scatter: one LSD pass, each tile ranked locally and placed by decoupled look-back.
struct SortScatterArgs {
    CANOPY_REF(Uint64Buffer) keysIn;
    CANOPY_REF(UintBuffer) valuesIn;
    CANOPY_REF(Uint64Buffer) keysOut;
    CANOPY_REF(UintBuffer) valuesOut;
    CANOPY_REF(UintBuffer) histogram;   // this pass's row of digit counts: tile 0 (and the fallback) scans it
    CANOPY_REF(UintBuffer) status;      // this pass's status array, [tile * radix + digit]
    CANOPY_REF(UintBuffer) nextStatus;  // the next pass's: each tile clears its own row
    CANOPY_REF(UintBuffer) tileCounter; // tiles take their index from it, in the order they start
    CANOPY_REF(UintBuffer) countRef;    // 0: count keys; else countRef[0]
    uint count;
    uint shift;                   // the digit is (key >> shift) & ((1 << bits) - 1)
    uint bits;                    // 1..SORT_DIGIT_BITS: the last pass may take fewer
    uint pad;
};

// sort_local: the whole sort of at most one tile of keys by one workgroup, every pass in shared
// memory (small scenes: one dispatch instead of one per pass).
struct SortLocalArgs {
    CANOPY_REF(Uint64Buffer) keysIn;
    CANOPY_REF(UintBuffer) valuesIn;
    CANOPY_REF(Uint64Buffer) keysOut;
    CANOPY_REF(UintBuffer) valuesOut;
    uint count;                   // at most the program's tile
    uint keyBits;
};

#ifdef __cplusplus
static_assert(sizeof(SortHistogramArgs) == 56, "SortHistogramArgs layout");
static_assert(sizeof(SortScatterArgs) == 88, "SortScatterArgs layout");
static_assert(sizeof(SortLocalArgs) == 40, "SortLocalArgs layout");
} // namespace canopy::gpu
#endif
#endif
