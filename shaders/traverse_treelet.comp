#version 460
// traverse_treelet: one workgroup per work queue (the report's IV.C): the queue's treelet is
// loaded into shared memory, with its leaf table (the report keeps the leaves and child-treelet
// roots a treelet needs beside it, so that only triangles are read from global memory), and each
// invocation carries one ray through it with a stackless bit trail (Afra & Szirmay-Kalos,
// "Stackless Multi-BVH Traversal for CPU, MIC and GPU Ray Tracing", CGF 2013) in while-while form
// (Aila & Laine, "Understanding the Efficiency of Ray Traversal on GPUs", HPG 2009): an inner
// loop walks interior nodes until the ray has a leaf to intersect, so that the lanes intersect
// their leaves together. A ray that reaches a child treelet's root, or climbs above this
// treelet's root, leaves its state for the next round; the closest hit travels in hits[].
//
// The trail holds one bit per level from the LBVH root to the parent p of the current child
// word w; bit 0 is p's level: 1 = p's other child is still to visit.
#extension GL_GOOGLE_include_directive : require
#extension GL_KHR_shader_subgroup_basic : require
#extension GL_KHR_shader_subgroup_arithmetic : require
#extension GL_KHR_shader_subgroup_ballot : require
#include "shared/compute.glsl"
#include "shared/intersect.glsl"
#include "shared/lbvh_args.h"
#include "shared/treelet_args.h"

layout(constant_id = 1) const uint ANY_HIT = 0;
layout(constant_id = 2) const uint STATS = 0;
layout(constant_id = 3) const uint MAX_NODES = 1;   // largest treelet of the layout
layout(constant_id = 4) const uint MAX_LEAVES = 1;

layout(push_constant, scalar) uniform Push { TraverseTreeletArgs args; };

// A node as 4 vec4: (lmin, left), (lmax, right), (rmin, parent), (rmax, global index).
shared vec4 sNode[MAX_NODES * 4u];
shared uvec2 sLeaf[MAX_LEAVES];

const uint kDescend = 0u, kBacktrack = 1u, kLeaf = 2u, kDone = 3u, kLeave = 4u;

uint wordAt(uint slot) { return floatBitsToUint(sNode[slot].w); }

void main() {
    uint queue = gl_WorkGroupID.y * gl_NumWorkGroups.x + gl_WorkGroupID.x;
    if (queue >= args.control.c.queueCount) return; // the fold into Y overshoots (whole workgroups)
    WorkQueue wq = args.queues.v[queue];
    Treelet tl = args.treelets.v[wq.treelet];
    uint lid = gl_LocalInvocationID.x;
    for (uint k = lid; k < tl.nodeCount; k += gl_WorkGroupSize.x) {
        TreeletNode n = args.nodes.v[tl.nodeBase + k];
        sNode[4u * k + 0u] = vec4(n.lmin, uintBitsToFloat(n.left));
        sNode[4u * k + 1u] = vec4(n.lmax, uintBitsToFloat(n.right));
        sNode[4u * k + 2u] = vec4(n.rmin, uintBitsToFloat(n.parent));
        sNode[4u * k + 3u] = vec4(n.rmax, uintBitsToFloat(n.globalNode));
    }
    for (uint k = lid; k < tl.leafCount; k += gl_WorkGroupSize.x) {
        TreeletLeaf leaf = args.leaves.v[tl.leafBase + k];
        sLeaf[k] = uvec2(leaf.first, leaf.count);
    }
    barrier();
    if (lid >= wq.count) return;

    uint rayId = args.rayIds.v[wq.start + lid];
    Ray ray = args.rays.v[rayId];
    Hit best = args.hits.v[rayId];
    TraversalState st = args.states.v[rayId];
    RaySetup rs = setupRay(ray.origin, ray.dir);
    uint64_t trail = pack64(st.trail);
    uint leafVisits = 0u, nodeVisits = 0u;

    uint w, p, mode;
    if (tl.nodeCount == 0u) {          // the one-leaf tree: its leaf is the whole tree
        w = kChildLeaf; p = kInvalid; mode = kLeaf; trail = 0ul;
    } else if (st.node == kInvalid) {  // entering at the root, from above
        w = kChildInner; p = kInvalid; mode = kDescend;
    } else {                           // back from a child treelet
        w = st.from; p = st.node; mode = kBacktrack;
    }
    // Each node is descended into and climbed out of at most once per visit; the cap only
    // guards against a malformed layout (lavapipe has no watchdog).
    uint stepCap = 4u * (tl.nodeCount + tl.leafCount) + 16u, steps = 0u;

    while (mode < kDone) {
        while (mode == kDescend || mode == kBacktrack) {
            if (++steps > stepCap) {
                atomicOr(args.counters.c.errorFlags, kErrorStepCap);
                mode = kDone;
                break;
            }
            if (mode == kBacktrack) {
                if (p == kInvalid) {
                    // Above this treelet's root: on to the parent treelet, unless nothing is pending.
                    if (trail == 0ul || tl.parentTreelet == kInvalid) {
                        mode = kDone;
                    } else {
                        st = TraversalState(tl.parentTreelet, tl.parentNode, kChildTreelet | wq.treelet, 0u, uvec2(0u));
                        mode = kLeave;
                    }
                } else if ((trail & 1ul) != 0ul) {
                    // p's other child is pending: visit it, if its box still meets the segment.
                    trail &= ~1ul;
                    uint left = wordAt(4u * p), right = wordAt(4u * p + 1u);
                    bool fromLeft = left == w;
                    uint boxSlot = fromLeft ? 4u * p + 2u : 4u * p;
                    w = fromLeft ? right : left;
                    float tEnter;
                    if (intersectBox(rs, sNode[boxSlot].xyz, sNode[boxSlot + 1u].xyz, ray.tmin, best.t, tEnter)) mode = kDescend;
                } else if (trail == 0ul) {
                    mode = kDone;
                } else {
                    trail >>= 1;
                    w = kChildInner | p;
                    p = wordAt(4u * p + 2u);
                }
                continue;
            }
            uint kind = w & kChildKindMask;
            if (kind == kChildLeaf) { mode = kLeaf; break; }
            if (kind == kChildTreelet) {
                st = TraversalState(w & kChildIndexMask, kInvalid, kInvalid, 0u, uvec2(0u));
                mode = kLeave;
                break;
            }
            uint n = w & kChildIndexMask;
            ++nodeVisits;
            vec4 a = sNode[4u * n], b = sNode[4u * n + 1u], c = sNode[4u * n + 2u], d = sNode[4u * n + 3u];
            float tl0, tr0;
            bool hitL = intersectBox(rs, a.xyz, b.xyz, ray.tmin, best.t, tl0);
            bool hitR = intersectBox(rs, c.xyz, d.xyz, ray.tmin, best.t, tr0);
            uint left = floatBitsToUint(a.w), right = floatBitsToUint(b.w);
            if (hitL && hitR) {
                trail = (trail << 1) | 1ul;
                p = n;
                w = tl0 <= tr0 ? left : right;
            } else if (hitL || hitR) {
                trail <<= 1;
                p = n;
                w = hitL ? left : right;
            } else {
                w = kChildInner | n;
                p = floatBitsToUint(c.w);
                mode = kBacktrack;
            }
        }
        if (mode == kLeaf) {
            uvec2 leaf = sLeaf[w & kChildIndexMask];
            ++leafVisits;
            bool found = false;
            for (uint k = 0u; k < leaf.y; ++k) {
                uint prim = args.prims.v[leaf.x + k];
                Triangle tri = args.triangles.v[prim];
                float t, u, v;
                if (intersectTriangle(rs, tri.v0, tri.v1, tri.v2, ray.tmin, best.t, t, u, v)) {
                    best = Hit(t, prim, u, v);
                    found = true;
                    if (ANY_HIT != 0u) break;
                }
            }
            if (ANY_HIT != 0u && found) mode = kDone;
            else if (tl.nodeCount == 0u) mode = kDone;
            else mode = kBacktrack;
        }
    }

    if (mode == kLeave) {
        st.trail = unpack32(trail);
    } else {
        st = TraversalState(kTreeletDone, kInvalid, kInvalid, 0u, uvec2(0u));
        if (best.prim == kInvalid) best.t = kBig;
    }
    args.states.v[rayId] = st;
    args.hits.v[rayId] = best;
    uint finishing = subgroupBallotBitCount(subgroupBallot(mode != kLeave));
    if (subgroupElect() && finishing != 0u) atomicAdd(args.control.c.finished, finishing);

    if (STATS != 0u) {
        uint lanes = subgroupBallotBitCount(subgroupBallot(true));
        uint sumLeaves = subgroupAdd(leafVisits), maxLeaves = subgroupMax(leafVisits);
        uint sumNodes = subgroupAdd(nodeVisits);
        if (subgroupElect()) {
            atomicAdd(args.stats.c.leafVisits, sumLeaves);
            atomicAdd(args.stats.c.leafSlots, maxLeaves * lanes);
            atomicAdd(args.stats.c.nodeVisits, sumNodes);
            atomicAdd(args.stats.c.treeletVisits, lanes);
        }
    }
}
