#version 460
// wide_costs: the cost table of the SAH-optimal wide collapse (Ylitie, Karras & Laine 2017,
// section 3.1; shared/wide_sah.glsl), bottom up over the binary tree (the GPU's LBVH, an uploaded
// SAH tree, or any builder's tree of the same layout). Mode 0: one invocation per binary internal
// node writes its internal children's parent. Mode 1: each node whose two children are leaves
// computes its table and climbs; at a parent, the last of its internal children to arrive (one
// atomic counter per node, as the LBVH's bounds pass) computes the parent's. wide_collapse reads
// the tables top down.
#extension GL_GOOGLE_include_directive : require
#include "shared/compute.glsl"
#include "shared/lbvh_args.h"
#include "shared/wide_bvh.h"
#include "shared/wide_sah.glsl"

layout(push_constant, scalar) uniform Push { WideCostArgs args; };

void computeTable(uint n) {
    BvhNode node = args.binaryNodes.v[n];
    WideTable l = wideChildTable(args.binaryLeaves, args.prims, args.triangles, args.costs, node.left, node.lmin, node.lmax);
    WideTable r = wideChildTable(args.binaryLeaves, args.prims, args.triangles, args.costs, node.right, node.rmin, node.rmax);
    float a = wideHalfArea(min(node.lmin, node.rmin), max(node.lmax, node.rmax));
    uint k;
    precise float nodeCost = a * kWideNodeCost;
    precise float internal = nodeCost + wideDistribute(l, r, 8u, k);
    uint cl = (l.range >> 28) & 3u, cr = (r.range >> 28) & 3u;
    uint fl = l.range & 0x0FFFFFFFu, fr = r.range & 0x0FFFFFFFu;
    bool small = cl != 0u && cr != 0u && fl + cl == fr && cl + cr <= kWideLeafMax;
    WideCost w;
    w.range = small ? fl | (cl + cr) << 28 : 0u;
    float one = internal;
    if (small) {
        precise float leaf = (a * float(cl + cr)) * kWidePrimCost;
        if (leaf <= internal) {
            one = leaf;
            w.range |= kWideLeafWins;
        }
    }
    w.cost[0] = one;
    for (uint j = 2u; j <= 7u; ++j) {
        float d = wideDistribute(l, r, j, k);
        w.cost[j - 1u] = d <= one ? d : one;
    }
    args.costs.v[n] = w;
}

shared uint climbers[3];

void main() {
    uint i = threadIndex();
    uint lid = gl_LocalInvocationID.x;
    uint nodes = min(args.binaryHeader.h.nodeCount, args.capacity);
    uint root = args.binaryHeader.h.root;
    bool tree = root != kInvalid && (root & kLeafBit) == 0u;
    if (args.mode == 0u) {
        if (i >= nodes || !tree) return;
        BvhNode node = args.binaryNodes.v[i];
        if (i == root) args.parents.v[i] = kInvalid;
        if ((node.left & kLeafBit) == 0u && node.left < nodes) args.parents.v[node.left] = i;
        if ((node.right & kLeafBit) == 0u && node.right < nodes) args.parents.v[node.right] = i;
        return;
    }
    // The climb, in rounds that the whole workgroup takes together (as bounds.comp: the memory
    // barriers stay in uniform control flow), while any of its invocations climbs.
    bool climbing = false;
    if (i < nodes && tree) {
        BvhNode node = args.binaryNodes.v[i];
        climbing = (node.left & kLeafBit) != 0u && (node.right & kLeafBit) != 0u; // both children leaves
    }
    uint n = i;
    if (lid == 0u) climbers[0] = climbers[1] = climbers[2] = 0u;
    barrier();
    // At most one round per node (a malformed tree's cycle ends there, its tables incomplete).
    for (uint turn = 0u; turn <= nodes; ++turn) {
        if (climbing) atomicOr(climbers[turn % 3u], 1u);
        barrier();
        if (climbers[turn % 3u] == 0u) break; // uniform: every invocation reads the same vote
        if (lid == 0u) climbers[(turn + 2u) % 3u] = 0u;
        if (climbing) computeTable(n);
        memoryBarrierBuffer(); // release: the table before the arrival
        uint p = kInvalid;
        bool last = false;
        if (climbing) {
            p = args.parents.v[n];
            if (p < nodes) {
                BvhNode pn = args.binaryNodes.v[p];
                uint need = ((pn.left & kLeafBit) == 0u ? 1u : 0u) + ((pn.right & kLeafBit) == 0u ? 1u : 0u);
                last = atomicAdd(args.arrivals.v[p], 1u) + 1u >= need;
            }
        }
        memoryBarrierBuffer(); // acquire: the sibling's table after its arrival
        if (climbing) {
            climbing = last;
            n = p;
        }
    }
}
