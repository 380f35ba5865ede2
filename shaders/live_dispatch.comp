#version 460
// live_dispatch: the workgroup grids of the ray stack's next iteration, from the count of live
// slots that shade wrote (live[iteration]): one grid over the slots (their trace and shade), one
// over their shadow rays (one per light). One thread; the frame never waits for the host to read
// the count, and an iteration with no live slot dispatches empty grids. The same two counts go out
// as ray launch sizes (vkCmdTraceRaysIndirectKHR's width, height, depth) for the driver's traversal.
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

// Rows of at most launchWidth ids (driver_trace.rgen reads ray = y * gl_LaunchSizeEXT.x + x).
void writeLaunch(uint at, uint threads) {
    uint rows = max((threads + args.launchWidth - 1u) / args.launchWidth, 1u);
    args.grids.v[at] = (threads + rows - 1u) / rows;
    args.grids.v[at + 1u] = threads == 0u ? 0u : rows;
    args.grids.v[at + 2u] = 1u;
}

void main() {
    if (threadIndex() != 0u) return;
    uint live = args.live.v[args.iteration];
    uint at = (args.iteration + 1u) * kLiveGridWords; // the grids of iteration + 1
    writeGrid(at, live);
    writeGrid(at + 3u, live * args.lightCount);
    writeLaunch(at + 6u, live);
    writeLaunch(at + 9u, live * args.lightCount);
}
