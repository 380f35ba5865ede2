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
//
// TAIL = 1 is the same walk for the last few rays of a batch: one invocation per ray of the list,
// nodes read from global memory, and the ray goes on into the next treelet instead of waiting for
// another round (a round costs about 17 dispatches whatever its ray count).
//
// PERSISTENT = 1 (--treelet-persistent on; the report's future work on scheduling): a fixed grid
// of workgroups, each taking the round's queues one after another from an atomic cursor
// (control.cursor) until none is left, instead of one workgroup launched per queue. At most
// QUEUES_PER_GROUP queues per workgroup (under a driver's shader loop limit: the host sizes the
// grid so that the queues still all get taken).
//
// LEAF_SHUFFLE = 1 (--treelet-leaf-shuffle on; the report's future work on leaf intersections):
// the subgroup pools the (ray, triangle) pairs of the leaves its lanes reached and intersects them
// with every lane (shared/leaf_pool.glsl), the hits the same bit for bit. For that, every lane of a
// subgroup takes part to the end of the walk: lanes without a ray, or whose ray is done, stay in
// the loop (whose condition is then the subgroup's) as helpers. A subgroup that is not full
// (a workgroup size that is no multiple of the subgroup size) takes the one-lane loop. With
// LEAF_SHUFFLE = 0 this is the shader without the pool.
#extension GL_GOOGLE_include_directive : require
#extension GL_KHR_shader_subgroup_basic : require
#extension GL_KHR_shader_subgroup_arithmetic : require
#extension GL_KHR_shader_subgroup_ballot : require
#extension GL_KHR_shader_subgroup_shuffle : require
#extension GL_KHR_shader_subgroup_vote : require
#include "shared/compute.glsl"
#include "shared/intersect.glsl"
#include "shared/lbvh_args.h"
#include "shared/treelet_args.h"
#include "shared/texture_sample.glsl"
#include "shared/surface.glsl"

layout(constant_id = 1) const uint ANY_HIT = 0;
layout(constant_id = 2) const uint STATS = 0;
layout(constant_id = 3) const uint MAX_NODES = 1;   // largest treelet of the layout
layout(constant_id = 4) const uint MAX_LEAVES = 1;
layout(constant_id = 5) const uint TAIL = 0;
layout(constant_id = 6) const uint TRIANGLE_FLAGS = 0; // the scene has alpha-masked or single-sided triangles
layout(constant_id = 7) const uint PERSISTENT = 0;
layout(constant_id = 8) const uint QUEUES_PER_GROUP = 0xFFFFFFFFu;
layout(constant_id = 9) const uint LEAF_SHUFFLE = 0;
#include "shared/leaf_pool.glsl" // after ANY_HIT and TRIANGLE_FLAGS

layout(push_constant, scalar) uniform Push { TraverseTreeletArgs args; };

// A node as 4 vec4: (lmin, left), (lmax, right), (rmin, parent), (rmax, global index).
shared vec4 sNode[MAX_NODES * 4u];
shared uvec2 sLeaf[MAX_LEAVES];
shared uint sQueue; // PERSISTENT: the queue the workgroup took

const uint kDescend = 0u, kBacktrack = 1u, kLeaf = 2u, kDone = 3u, kLeave = 4u, kSuspend = 5u;
// TAIL: after args.tailSteps node steps a ray stops at its next back-track and waits for another
// dispatch (the host keeps that below a driver's shader loop limit: lavapipe ends a shader's loops
// after 65535 iterations in all, LP_MAX_TGSI_LOOP_ITERATIONS; a queue round stays below it by
// the treelet's size, checked when the tracer is made).

Treelet tl;
uint treeletId;

// Node n of the current treelet as 4 vec4: from shared memory, or in TAIL from global memory.
void loadNode(uint n, out vec4 a, out vec4 b, out vec4 c, out vec4 d) {
    if (TAIL != 0u) {
        TreeletNode g = args.nodes.v[tl.nodeBase + n];
        a = vec4(g.lmin, uintBitsToFloat(g.left));
        b = vec4(g.lmax, uintBitsToFloat(g.right));
        c = vec4(g.rmin, uintBitsToFloat(g.parent));
        d = vec4(g.rmax, uintBitsToFloat(g.globalNode));
    } else {
        a = sNode[4u * n]; b = sNode[4u * n + 1u]; c = sNode[4u * n + 2u]; d = sNode[4u * n + 3u];
    }
}

uvec2 leafAt(uint k) {
    if (TAIL != 0u) {
        TreeletLeaf g = args.leaves.v[tl.leafBase + k];
        return uvec2(g.first, g.count);
    }
    return sLeaf[k];
}

// Indices read from the GPU's own buffers are checked before they are used to write (shared
// memory and ray state): a bad one flags an error that the host reports, never a stray write.
void outOfBounds() { atomicOr(args.control.c.outOfBounds, 1u); }

// Queue `queue`'s treelet and leaf table into shared memory (the whole workgroup); false, with
// the error flagged, where the queue or its treelet is out of range (the same for every lane).
bool loadQueue(uint queue, out WorkQueue wq) {
    wq = args.queues.v[queue];
    if (wq.treelet >= args.treeletCount || wq.count > gl_WorkGroupSize.x || wq.start + wq.count > args.listCapacity) {
        if (gl_LocalInvocationID.x == 0u) outOfBounds();
        return false;
    }
    treeletId = wq.treelet;
    tl = args.treelets.v[treeletId];
    if (tl.nodeCount > MAX_NODES || tl.leafCount > MAX_LEAVES) {
        if (gl_LocalInvocationID.x == 0u) outOfBounds();
        return false;
    }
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
    return true;
}

void walk(uint rayId, bool live);
void mainPooled();

void main() {
    if (LEAF_SHUFFLE != 0u) { mainPooled(); return; }
    if (TAIL != 0u) {
        uint index = threadIndex();
        if (index >= args.control.c.count) return; // queues_round: the tail's list (its live rays go on)
        uint rayId = args.rayIds.v[index];
        if (rayId >= args.rayCount) { outOfBounds(); return; }
        uint treelet = args.states.v[rayId].treelet;
        if (treelet == kTreeletDone) return;
        if (treelet >= args.treeletCount) { outOfBounds(); return; }
        walk(rayId, true);
        return;
    }
    uint lid = gl_LocalInvocationID.x;
    if (PERSISTENT != 0u) {
        // Every branch below depends on sQueue or the queue it names alone: uniform over the
        // workgroup, so the barriers are reached by every invocation or by none.
        for (uint taken = 0u; taken < QUEUES_PER_GROUP; ++taken) {
            if (lid == 0u) sQueue = atomicAdd(args.control.c.cursor, 1u);
            barrier();
            uint queue = sQueue;
            if (queue >= args.control.c.queueCount) break;
            WorkQueue wq;
            if (!loadQueue(queue, wq)) break;
            barrier();
            if (lid < wq.count) {
                uint rayId = args.rayIds.v[wq.start + lid];
                if (rayId >= args.rayCount) outOfBounds();
                else walk(rayId, true);
            }
            barrier(); // the shared treelet and sQueue are rewritten for the next queue
        }
        return;
    }
    uint queue = gl_WorkGroupID.y * gl_NumWorkGroups.x + gl_WorkGroupID.x;
    if (queue >= args.control.c.queueCount) return; // the fold into Y overshoots (whole workgroups)
    WorkQueue wq;
    // The same for the whole workgroup, so returning here keeps barrier() uniform.
    if (!loadQueue(queue, wq)) return;
    barrier();
    if (lid >= wq.count) return;
    uint rayId = args.rayIds.v[wq.start + lid];
    if (rayId >= args.rayCount) { outOfBounds(); return; }
    walk(rayId, true);
}

// main with LEAF_SHUFFLE: the same checks, but a lane without a ray walks with live = false (a
// helper in its subgroup's leaf pool) instead of returning.
void mainPooled() {
    if (TAIL != 0u) {
        uint index = threadIndex();
        bool live = index < args.control.c.count;
        uint rayId = live ? args.rayIds.v[index] : 0u;
        if (live && rayId >= args.rayCount) { outOfBounds(); live = false; }
        uint treelet = live ? args.states.v[rayId].treelet : kTreeletDone;
        if (treelet != kTreeletDone && treelet >= args.treeletCount) { outOfBounds(); live = false; }
        walk(rayId, live && treelet != kTreeletDone);
        return;
    }
    uint lid = gl_LocalInvocationID.x;
    if (PERSISTENT != 0u) {
        for (uint taken = 0u; taken < QUEUES_PER_GROUP; ++taken) { // uniform, as in main
            if (lid == 0u) sQueue = atomicAdd(args.control.c.cursor, 1u);
            barrier();
            uint queue = sQueue;
            if (queue >= args.control.c.queueCount) break;
            WorkQueue wq;
            if (!loadQueue(queue, wq)) break;
            barrier();
            bool live = lid < wq.count;
            uint rayId = live ? args.rayIds.v[wq.start + lid] : 0u;
            if (live && rayId >= args.rayCount) { outOfBounds(); live = false; }
            walk(rayId, live);
            barrier();
        }
        return;
    }
    uint queue = gl_WorkGroupID.y * gl_NumWorkGroups.x + gl_WorkGroupID.x;
    if (queue >= args.control.c.queueCount) return;
    WorkQueue wq;
    if (!loadQueue(queue, wq)) return;
    barrier();
    bool live = lid < wq.count;
    uint rayId = live ? args.rayIds.v[wq.start + lid] : 0u;
    if (live && rayId >= args.rayCount) { outOfBounds(); live = false; }
    walk(rayId, live);
}

// Whether a ray goes on walking (TAIL: on into the next treelet too).
bool walking(uint mode) { return mode < kDone || (TAIL != 0u && mode == kLeave); }

// One ray through the current treelet (TAIL: on through the treelets after it): its state and
// closest hit written back, the finished count and the counters added. live = false (only with
// LEAF_SHUFFLE): no ray; the lane helps its subgroup's leaf pool and writes nothing.
void walk(uint rayId, bool live) {
    bool hasRay = LEAF_SHUFFLE == 0u || live;
    Ray ray = Ray(vec3(0.0), 0.0, vec3(0.0, 0.0, 1.0), 0.0);
    Hit best = Hit(kBig, kInvalid, 0.0, 0.0);
    TraversalState st = TraversalState(kTreeletDone, kInvalid, kInvalid, 0u, uvec2(0u));
    if (hasRay) {
        ray = args.rays.v[rayId];
        best = args.hits.v[rayId];
        st = args.states.v[rayId];
        if (TAIL != 0u) {
            treeletId = st.treelet;
            tl = args.treelets.v[treeletId];
        }
    }
    RaySetup rs = setupRay(ray.origin, ray.dir, ray.tmin);
    uint64_t trail = pack64(st.trail);
    uint leafVisits = 0u, nodeVisits = 0u, treeletVisits = hasRay ? 1u : 0u, work = 0u;
    uint pooledPairs = 0u, pooledRounds = 0u;

    uint w, p, mode;
    if (tl.nodeCount == 0u) {          // the one-leaf tree: its leaf is the whole tree
        w = kChildLeaf; p = kInvalid; mode = kLeaf; trail = 0ul;
    } else if (st.node == kInvalid) {  // entering at the root, from above
        w = kChildInner; p = kInvalid; mode = kDescend;
    } else {                           // back from a child treelet
        w = st.from; p = st.node; mode = kBacktrack;
    }
    if (!hasRay) mode = kDone;
    // Each node is descended into and climbed out of at most once per visit; the cap only
    // guards against a malformed layout (lavapipe has no watchdog).
    uint stepCap = 4u * (tl.nodeCount + tl.leafCount) + 16u, steps = 0u;

    // With LEAF_SHUFFLE the subgroup walks until its last ray is done (the others help its pools).
    while (LEAF_SHUFFLE != 0u ? subgroupAny(walking(mode)) : walking(mode)) {
        if (TAIL != 0u && mode == kLeave) { // TAIL only: on into the next treelet at once
            if (st.treelet >= args.treeletCount) { outOfBounds(); mode = kDone; break; }
            treeletId = st.treelet;
            tl = args.treelets.v[treeletId];
            ++treeletVisits;
            if (st.node == kInvalid) { w = kChildInner; p = kInvalid; mode = kDescend; }
            else { w = st.from; p = st.node; mode = kBacktrack; }
            stepCap = 4u * (tl.nodeCount + tl.leafCount) + 16u;
            steps = 0u;
        }
        while (mode == kDescend || mode == kBacktrack) {
            if (++steps > stepCap) {
                atomicOr(args.counters.c.errorFlags, kErrorStepCap);
                mode = kDone;
                break;
            }
            ++work;
            if (mode == kBacktrack) {
                if (TAIL != 0u && work > args.tailSteps && p != kInvalid) {
                    st = TraversalState(treeletId, p, w, 0u, uvec2(0u)); // resumes by back-tracking
                    mode = kSuspend;
                    break;
                }
                if (p == kInvalid) {
                    // Above this treelet's root: on to the parent treelet, unless nothing is pending.
                    if (trail == 0ul || tl.parentTreelet == kInvalid) {
                        mode = kDone;
                    } else {
                        st = TraversalState(tl.parentTreelet, tl.parentNode, kChildTreelet | treeletId, 0u, uvec2(0u));
                        mode = kLeave;
                    }
                } else if ((trail & 1ul) != 0ul) {
                    // p's other child is pending: visit it, if its box still meets the segment.
                    trail &= ~1ul;
                    vec4 a, b, c, d;
                    loadNode(p, a, b, c, d);
                    uint left = floatBitsToUint(a.w), right = floatBitsToUint(b.w);
                    bool fromLeft = left == w;
                    w = fromLeft ? right : left;
                    float tEnter;
                    if (intersectBox(rs, fromLeft ? c.xyz : a.xyz, fromLeft ? d.xyz : b.xyz, ray.tmin, best.t, tEnter))
                        mode = kDescend;
                } else if (trail == 0ul) {
                    mode = kDone;
                } else {
                    trail >>= 1;
                    vec4 a, b, c, d;
                    loadNode(p, a, b, c, d);
                    w = kChildInner | p;
                    p = floatBitsToUint(c.w);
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
            vec4 a, b, c, d;
            loadNode(n, a, b, c, d);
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
        if (LEAF_SHUFFLE != 0u && subgroupIsFull()) {
            bool hasLeaf = mode == kLeaf, found = false;
            uvec2 leaf = uvec2(0u);
            if (hasLeaf) {
                leaf = leafAt(w & kChildIndexMask);
                ++leafVisits;
            }
            poolLeafTriangles(hasLeaf, leaf, rs, ray.dir, ray.tmin, best, found, args.prims, args.triangles, args.scene,
                              pooledPairs, pooledRounds);
            if (hasLeaf) {
                if (ANY_HIT != 0u && found) mode = kDone;
                else if (tl.nodeCount == 0u) mode = kDone;
                else mode = kBacktrack;
            }
        } else if (mode == kLeaf) {
            uvec2 leaf = leafAt(w & kChildIndexMask);
            ++leafVisits;
            bool found = false;
            for (uint k = 0u; k < leaf.y; ++k) {
                uint prim = args.prims.v[leaf.x + k];
                Triangle tri = args.triangles.v[prim];
                float t, u, v;
                if (intersectTriangle(rs, tri.v0, tri.v1, tri.v2, ray.tmin, best.t, t, u, v)) {
                    if (TRIANGLE_FLAGS != 0u && tri.flags != 0u &&
                        !(ANY_HIT != 0u ? acceptShadowHit(args.scene, tri, prim, ray.dir, u, v, best)
                                        : acceptFlaggedHit(args.scene, tri, prim, ray.dir, u, v)))
                        continue;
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

    if (hasRay) {
        if (mode == kLeave || mode == kSuspend) {
            st.trail = unpack32(trail);
        } else {
            st = TraversalState(kTreeletDone, kInvalid, kInvalid, 0u, uvec2(0u));
            if (best.prim == kInvalid) best.t = kBig;
        }
        args.states.v[rayId] = st;
        args.hits.v[rayId] = best;
    }
    uint finishing = subgroupBallotBitCount(subgroupBallot(hasRay && mode == kDone));
    if (subgroupElect() && finishing != 0u) atomicAdd(args.control.c.finished, finishing);

    if (STATS != 0u) {
        uint lanes = subgroupBallotBitCount(subgroupBallot(hasRay));
        uint sumLeaves = subgroupAdd(leafVisits), maxLeaves = subgroupMax(leafVisits);
        uint sumNodes = subgroupAdd(nodeVisits), sumTreelets = subgroupAdd(treeletVisits);
        if (subgroupElect()) {
            atomicAdd(args.stats.c.leafVisits, sumLeaves);
            atomicAdd(args.stats.c.leafSlots, maxLeaves * lanes);
            atomicAdd(args.stats.c.nodeVisits, sumNodes);
            atomicAdd(args.stats.c.treeletVisits, sumTreelets);
        }
        if (LEAF_SHUFFLE != 0u) {
            uint sumPairs = subgroupAdd(pooledPairs), sumSlots = subgroupAdd(pooledRounds);
            if (subgroupElect() && sumSlots != 0u) {
                atomicAdd(args.stats.c.pooledPairs, sumPairs);
                atomicAdd(args.stats.c.pooledSlots, sumSlots);
            }
        }
    }
}
