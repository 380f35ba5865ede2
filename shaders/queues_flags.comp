#version 460
// queues_flags: after the sort (the report's III.D, step 4), flag where a work queue starts: the
// first ray of each treelet's run and every queueSize-th ray after it, so that no queue holds
// more rays than a workgroup has invocations. Finished rays sort last; the first of them marks
// how many rays are still live (the next round sorts only those).
#extension GL_GOOGLE_include_directive : require
#include "shared/compute.glsl"
#include "shared/lbvh_args.h"
#include "shared/treelet_args.h"

layout(push_constant, scalar) uniform Push { QueuesFlagsArgs args; };

uint treeletAt(uint i) { return uint(args.keys.v[i] >> args.hashBits); }

// First position in [0, i] whose treelet equals t (the keys are sorted).
uint runStart(uint i, uint t) {
    uint lo = 0u, hi = i;
    while (lo < hi) {
        uint mid = (lo + hi) / 2u;
        if (treeletAt(mid) < t) lo = mid + 1u; else hi = mid;
    }
    return lo;
}

void main() {
    uint i = threadIndex();
    uint count = args.control.c.count;
    if (i >= count) return;
    uint t = treeletAt(i);
    uint flag = 0u;
    if (t >= args.doneTreelet) {
        if (i == 0u || treeletAt(i - 1u) < args.doneTreelet) args.control.c.live = i;
    } else {
        flag = (i - runStart(i, t)) % args.queueSize == 0u ? 1u : 0u;
    }
    args.flags.v[i] = flag;
}
