#version 460
// queues_write: the report's III.D, step 6: after the exclusive scan of the flags, each flagged
// position writes its work queue (treelet, start, length <= queueSize); the last position writes
// the queue count and the traversal's indirect dispatch (folded into Y beyond 65535 groups).
#extension GL_GOOGLE_include_directive : require
#include "shared/compute.glsl"
#include "shared/lbvh_args.h"
#include "shared/treelet_args.h"

layout(push_constant, scalar) uniform Push { QueuesWriteArgs args; };

uint treeletAt(uint i) { return uint(args.keys.v[i] >> args.hashBits); }

// One past the last position in [i, count) whose treelet equals t.
uint runEnd(uint i, uint t, uint count) {
    uint lo = i, hi = count;
    while (lo < hi) {
        uint mid = (lo + hi) / 2u;
        if (treeletAt(mid) <= t) lo = mid + 1u; else hi = mid;
    }
    return lo;
}

void main() {
    uint i = threadIndex();
    uint count = args.control.c.count;
    if (i >= count) return;
    uint flag = args.flags.v[i];
    uint q = args.queueIndex.v[i];
    if (flag != 0u) {
        uint t = treeletAt(i);
        uint end = min(runEnd(i, t, count), i + args.queueSize);
        args.queues.v[q] = WorkQueue(t, i, end - i, 0u);
    }
    if (i == count - 1u) {
        uint total = q + flag;
        uint groupsY = (total + 65534u) / 65535u;
        args.control.c.queueCount = total;
        args.control.c.cursor = 0u; // the persistent traversal's first queue
        if (total > 0u) args.control.c.rounds += 1u;
        args.control.c.groupsX = groupsY == 0u ? 0u : (total + groupsY - 1u) / groupsY;
        args.control.c.groupsY = groupsY;
        args.control.c.groupsZ = 1u;
    }
}
