#version 460
// queues_build (--treelet-fused-queues on): queues_flags, the exclusive scan and queues_write of
// a round in one dispatch (the report's III.D, steps 4-6, and its future work: "the sorting and
// processing overhead can be prohibitive"). Each position that starts a work queue (the start of
// a treelet's run in the sorted keys, or every queueSize-th ray within it) takes its queue's slot
// with an atomic counter instead of a scan: the queues come out in no fixed order, which the
// traversal does not care about (every queue is one treelet and its rays, whichever workgroup
// takes it). The last workgroup to finish (a counter of finished workgroups) writes the
// traversal's indirect dispatch. The first finished position lowers control.live, as in
// queues_flags.
#extension GL_GOOGLE_include_directive : require
#include "shared/compute.glsl"
#include "shared/lbvh_args.h"
#include "shared/treelet_args.h"

layout(push_constant, scalar) uniform Push { QueuesWriteArgs args; }; // flags, queueIndex unused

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
    if (i < count) { // no return: every workgroup must count itself finished below
        uint t = treeletAt(i);
        if (t >= args.doneTreelet) {
            if (i == 0u || treeletAt(i - 1u) < args.doneTreelet) args.control.c.live = i;
        } else if ((i - runStart(i, t)) % args.queueSize == 0u) {
            uint end = min(runEnd(i, t, count), i + args.queueSize);
            uint q = atomicAdd(args.control.c.queueCount, 1u); // queues_round set it to 0
            args.queues.v[q] = WorkQueue(t, i, end - i, 0u);
        }
    }
    memoryBarrierBuffer(); // this workgroup's slots and queues before its count below
    barrier();
    if (gl_LocalInvocationID.x != 0u) return;
    uint groups = gl_NumWorkGroups.x * gl_NumWorkGroups.y * gl_NumWorkGroups.z;
    if (atomicAdd(args.control.c.doneGroups, 1u) + 1u != groups) return;
    memoryBarrierBuffer();
    // The last workgroup: every slot is taken (the atomics on queueCount come before each
    // workgroup's count on doneGroups), so queueCount is the round's total.
    uint total = atomicAdd(args.control.c.queueCount, 0u);
    uint groupsY = (total + 65534u) / 65535u;
    if (total > 0u) args.control.c.rounds += 1u;
    args.control.c.groupsX = groupsY == 0u ? 0u : (total + groupsY - 1u) / groupsY;
    args.control.c.groupsY = groupsY;
    args.control.c.groupsZ = 1u;
    args.control.c.cursor = 0u;
    args.control.c.doneGroups = 0u;
}
