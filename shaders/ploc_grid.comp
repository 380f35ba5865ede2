#version 460
// ploc_grid: one thread decides whether grid iteration `iteration` of the PLOC build runs, from
// the live cluster count the previous iteration left on the GPU: while more than
// kPlocTailClusters clusters live, its grid covers them (folded into Y beyond 65535 groups, as
// dispatch() in engine/core/compute_program.h); else its grid is empty and its count 0, and the
// one-workgroup tail finishes the tree. The build records a fixed number of iterations and never
// reads the count back (engine/passes/ploc_build.cpp says why).
#extension GL_GOOGLE_include_directive : require
#include "shared/compute.glsl"
#include "shared/ploc_args.h"

layout(push_constant, scalar) uniform Push { PlocGridArgs args; };

void main() {
    if (threadIndex() != 0u) return;
    uint n = args.state.v[kPlocCount];
    bool runs = n > kPlocTailClusters;
    args.state.v[kPlocIterationBase + args.iteration] = runs ? n : 0u;
    uint groups = runs ? (n + args.localSize - 1u) / args.localSize : 0u;
    uint y = max((groups + 65534u) / 65535u, 1u);
    uint at = 3u * args.iteration;
    args.grids.v[at] = (groups + y - 1u) / y;
    args.grids.v[at + 1u] = y;
    args.grids.v[at + 2u] = 1u;
    if (runs) args.state.v[kPlocLive] = (args.iteration + 1u) & 1u; // the buffer this iteration writes
}
