#version 460
// live_dispatch: the workgroup grids of the ray stack's next iteration, from the count of live
// slots that shade wrote (live[iteration]): one grid over the slots (their trace and shade), one
// over their shadow rays (one per light). One thread; the frame never waits for the host to read
// the count, and an iteration with no live slot dispatches empty grids.
#extension GL_GOOGLE_include_directive : require
#include "shared/compute.glsl"

layout(push_constant, scalar) uniform Push { LiveDispatchArgs args; };

// As dispatch() in engine/core/compute_program.h: beyond 65535 groups the grid folds into Y.
void writeGrid(uint at, uint threads) {
    uint groups = (threads + args.localSize - 1u) / args.localSize;
    uint y = max((groups + 65534u) / 65535u, 1u);
    args.grids.v[at] = (groups + y - 1u) / y;
    args.grids.v[at + 1u] = y;
    args.grids.v[at + 2u] = 1u;
}

void main() {
    if (threadIndex() != 0u) return;
    uint live = args.live.v[args.iteration];
    uint at = (args.iteration + 1u) * 6u; // the grids of iteration + 1
    writeGrid(at, live);
    writeGrid(at + 3u, live * args.lightCount);
}
