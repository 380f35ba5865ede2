#version 460
// queues_round: the treelet rounds' bookkeeping on the GPU, so that the host records rounds ahead
// and never reads a count inside a frame (one thread). Before each round it decides, from the
// last round's outcome, whether the batch goes on in rounds, in the tail, or is done, and writes
// the round's list length and the grids of its passes (empty grids once the round has nothing to
// do); before each tail dispatch, the tail's grid; after the batch, the error flags and the
// rounds into the log that the host reads when the frame's fence signals.
#extension GL_GOOGLE_include_directive : require
#include "shared/compute.glsl"
#include "shared/lbvh_args.h"
#include "shared/treelet_args.h"

layout(push_constant, scalar) uniform Push { QueuesRoundArgs args; };

// As dispatch() in engine/core/compute_program.h: beyond 65535 groups the grid folds into Y.
uvec3 grid(uint groups) {
    uint y = max((groups + 65534u) / 65535u, 1u);
    return groups == 0u ? uvec3(0u, 1u, 1u) : uvec3((groups + y - 1u) / y, y, 1u);
}

// The grids of this round's passes; the traversal's own grid stays empty unless queues_write
// writes it (a round without work must not traverse the queues of an earlier one).
void setGrids(uint count, uint tailCount) {
    args.control.c.groupsX = 0u;
    args.control.c.groupsY = 1u;
    args.control.c.groupsZ = 1u;
    args.control.c.queueCount = 0u;
    args.control.c.cursor = 0u;
    args.control.c.doneGroups = 0u;
    uvec3 rays = grid((count + kWorkgroupSize - 1u) / kWorkgroupSize);
    uvec3 tiles = grid((count + args.tileSize - 1u) / args.tileSize);
    uvec3 tail = grid((tailCount + kWorkgroupSize - 1u) / kWorkgroupSize);
    for (uint k = 0u; k < 3u; ++k) {
        args.control.c.rayGroups[k] = rays[k];
        args.control.c.tileGroups[k] = tiles[k];
        args.control.c.tailGroups[k] = tail[k];
    }
}

void main() {
    if (threadIndex() != 0u) return;
    if (args.step == kRoundStart) {
        uint total = uint64_t(args.liveCount) != 0ul ? args.liveCount.v[0] * args.raysPerId : args.rayCount;
        uint n = total > args.batchOffset ? min(total - args.batchOffset, args.batch) : 0u;
        args.control.c.initial = n;
        args.control.c.count = n;
        args.control.c.live = n;
        args.control.c.finished = 0u;
        args.control.c.rounds = 0u;
        args.control.c.tails = 0u;
        args.control.c.outOfBounds = 0u;
        args.control.c.cutShort = 0u;
        args.control.c.state = n > 0u ? kRoundsActive : kRoundsDone;
        setGrids(n, 0u);
        return;
    }
    QueueControl c = args.control.c;
    // The counts come from the GPU's own passes: out of range is a bug to report, not a size.
    if (c.live > c.count || c.finished > c.initial || c.queueCount > c.count) {
        args.control.c.outOfBounds = 1u;
        c.state = kRoundsDone;
    }
    if (args.step == kRoundEnd) {
        uint flags = 0u;
        if (c.outOfBounds != 0u) flags |= kErrorTreeletBounds;
        else if (c.state != kRoundsDone && c.finished < c.live) flags |= kErrorTreeletUnfinished;
        if (flags != 0u) atomicOr(args.counters.c.errorFlags, flags);
        args.roundLog.v[args.logIndex] = c.rounds | (c.cutShort != 0u ? kRoundsCutShort : 0u);
        args.roundLog.v[0] += c.rounds + c.tails;
        return;
    }
    // The last round (or tail) finished every ray it listed: done.
    if (c.state != kRoundsDone && c.finished >= c.live) c.state = kRoundsDone;
    if (c.state == kRoundsActive) {
        c.count = c.live; // the rays still live sorted first: the next list
        bool few = args.tailDivisor != 0u && c.live <= c.initial / args.tailDivisor;
        if (args.step == kRoundTail && !few) args.control.c.cutShort = 1u;
        if (args.step == kRoundTail || few) c.state = kRoundsTail;
    }
    args.control.c.state = c.state;
    args.control.c.count = c.count;
    if (c.state == kRoundsActive && args.step == kRoundNext) {
        args.control.c.live = c.count;
        args.control.c.finished = 0u;
        setGrids(c.count, 0u);
    } else if (c.state == kRoundsTail && args.step == kRoundTail) {
        args.control.c.tails = c.tails + 1u;
        setGrids(0u, c.count);
    } else {
        setGrids(0u, 0u);
    }
}
