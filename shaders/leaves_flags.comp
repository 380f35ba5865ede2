#version 460
// leaves_flags: one thread per sorted primitive decides whether it starts a leaf (cpu_lbvh.cpp's
// rule 5); the inclusive scan of these flags (engine/passes/prefix_scan.h) then numbers the
// leaves. The scheme is the report's section III.B.2 (seed/realtime-gpu-raytracing.md) on
// T. Karras, "Maximizing Parallelism in the Construction of BVHs, Octrees, and k-d Trees" (HPG 2012).
//
// A new leaf starts at sorted position i when i == 0, when key(i) != key(i-1), or when
// (i - runStart(i)) % maxLeafSize == 0, runStart(i) being the first position of i's run of equal
// keys (key = code >> (mortonBits - leafBits)). runStart is found per thread by a galloping
// search backwards from i (the keys are sorted, so the run is contiguous): O(log(i - runStart))
// reads, all near i, and none beyond key(i-1) for a key change or maxLeafSize == 1. A long run
// (10^5 equal codes) costs each of its threads about 2 log2(10^5) = 34 reads, not a walk.
#extension GL_GOOGLE_include_directive : require
#include "shared/compute.glsl"
#include "shared/lbvh_args.h"

layout(push_constant, scalar) uniform Push { LeavesFlagsArgs args; };

uint64_t keyAt(int i) {
    uint64_t code = args.narrowCodes != 0u ? uint64_t(UintBuffer(uint64_t(args.codes)).v[i]) : args.codes.v[i];
    return code >> args.shift;
}

// First position of the run of keys equal to key, given key(i-1) == key(i) == key.
int runStart(int i, uint64_t key) {
    int equal = i - 1;     // key(equal) == key
    int differ = -1;       // key(differ) != key, or -1 (before the array)
    for (int step = 1;; step *= 2) {
        int probe = equal - step;
        if (probe < 0) break;
        if (keyAt(probe) != key) { differ = probe; break; }
        equal = probe;
    }
    while (equal - differ > 1) {   // key(differ) != key == key(equal), the boundary between them
        int mid = differ + (equal - differ) / 2;
        if (keyAt(mid) == key) equal = mid;
        else differ = mid;
    }
    return equal;
}

void main() {
    uint index = threadIndex();
    if (index >= args.count) return;
    uint flag = 1u;
    if (index > 0u) {
        int i = int(index);
        uint64_t key = keyAt(i);
        if (keyAt(i - 1) == key && args.maxLeafSize > 1u)
            flag = uint(i - runStart(i, key)) % args.maxLeafSize == 0u ? 1u : 0u;
    }
    args.flags.v[index] = flag;
}
