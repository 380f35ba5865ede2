#version 460
// bounds: the LBVH's boxes bottom-up, the report's atomic-flag climb (section III.B.3 and Fig. 3,
// seed/realtime-gpu-raytracing.md; T. Karras, "Maximizing Parallelism in the Construction of
// BVHs, Octrees, and k-d Trees", HPG 2012). One thread per leaf writes its box into its parent's
// slot for it (lmin/lmax for the left child, rmin/rmax for the right one), then counts its
// arrival on the parent's flag: the first to arrive stops, the second unites the node's two slots
// and climbs on. Float min/max is exact and each slot is written once, so which thread climbs
// never changes the result (cpu_lbvh.cpp, rule 7).
//
// Memory ordering between the two threads (fence-atomic synchronisation): the slot is written
// through a coherent reference, a release fence (memoryBarrierBuffer) follows, then the atomic
// increment; the second thread's increment reads the first's, an acquire fence follows, and it
// reads the sibling's slot through the coherent reference (no stale L1 copy on NVIDIA).
//
// Why the climb loop is workgroup-uniform (every invocation runs every round, climbing or not,
// until a vote says none climbs): fences in divergent control flow are valid SPIR-V, but Mesa
// 22.3's lavapipe runs every memory barrier as a workgroup control barrier (a coroutine suspend)
// and silently drops the invocations that reach one in divergent flow (seen in this pass's tests:
// nodes never united, the root box never written). On an H200 the plain divergent loop was only
// about 5% faster (1.08 vs 1.13 ms for 2^20 leaves), so one loop serves every device.
#extension GL_GOOGLE_include_directive : require
#include "shared/compute.glsl"
#include "shared/lbvh_args.h"

layout(push_constant, scalar) uniform Push { BoundsArgs args; };

// b < a ? b : a, as the CPU reference writes it (no dependence on a min() NaN/zero policy).
vec3 minOf(vec3 a, vec3 b) { return vec3(b.x < a.x ? b.x : a.x, b.y < a.y ? b.y : a.y, b.z < a.z ? b.z : a.z); }
vec3 maxOf(vec3 a, vec3 b) { return vec3(b.x > a.x ? b.x : a.x, b.y > a.y ? b.y : a.y, b.z > a.z ? b.z : a.z); }

// The vote, "anyone still climbing?", three slots in rotation: round k votes in slot
// k % 3 and clears slot (k + 2) % 3, which was last read in round k - 1 and is next written in
// round k + 2, each a barrier away.
shared uint climbers[3];

void main() {
    uint lid = gl_LocalInvocationID.x;
    uint leaf = threadIndex();
    uint leafCount = args.header.h.leafCount;
    bool climbing = leaf < leafCount && leaf < args.count;
    bool finishedRoot = false;
    vec3 bmin = vec3(0.0), bmax = vec3(0.0);
    uint child = kLeafBit | leaf;
    uint node = kInvalid;
    if (climbing) {
        bmin = args.leaves.v[leaf].bmin;
        bmax = args.leaves.v[leaf].bmax;
        node = args.leafParent.v[leaf];
        if (node == kInvalid) {        // the only leaf is the root
            finishedRoot = true;
            climbing = false;
        }
    }
    if (lid == 0u) climbers[0] = climbers[1] = climbers[2] = 0u;
    barrier();
    for (uint turn = 0u;; ++turn) {
        if (climbing) atomicOr(climbers[turn % 3u], 1u);
        barrier();
        if (climbers[turn % 3u] == 0u) break;   // uniform: every invocation reads the same vote
        if (lid == 0u) climbers[(turn + 2u) % 3u] = 0u;

        if (climbing) {
            if (args.nodes.v[node].left == child) {
                args.nodes.v[node].lmin = bmin;
                args.nodes.v[node].lmax = bmax;
            } else {
                args.nodes.v[node].rmin = bmin;
                args.nodes.v[node].rmax = bmax;
            }
        }
        memoryBarrierBuffer();                   // release: the slot before the arrival
        uint arrived = 0u;
        if (climbing) arrived = atomicAdd(args.arrivals.v[node], 1u);
        memoryBarrierBuffer();                   // acquire: the sibling's slot after its arrival
        if (climbing) {
            if (arrived == 0u) {
                climbing = false;                // the sibling's thread will unite this node
            } else {
                bmin = minOf(args.nodes.v[node].lmin, args.nodes.v[node].rmin);
                bmax = maxOf(args.nodes.v[node].lmax, args.nodes.v[node].rmax);
                child = node;
                node = args.nodes.v[node].parent;
                if (node == kInvalid) {          // node 0 united: the scene's box
                    finishedRoot = true;
                    climbing = false;
                }
            }
        }
    }
    if (finishedRoot) {
        args.header.h.boundsMin = bmin;
        args.header.h.boundsMax = bmax;
    }
}
