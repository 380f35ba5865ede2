#version 460
// hploc: the whole H-PLOC clustering in one dispatch (engine/reference/cpu_hploc.cpp, rules 1-6),
// after C. Benthin, D. Meister, J. Barczak, R. Mehalwal, J. Tsakok, A. Kensler, "H-PLOC:
// Hierarchical Parallel Locally-Ordered Clustering for Bounding Volume Hierarchy Construction",
// HPG 2024, with C. Apetrei's bottom-up climb ("Fast and Simple Agglomerative LBVH
// Construction", CGVC 2014). One thread per leaf climbs; the second arrival at a boundary owns the
// union of the two ranges; when a range of more than kHplocThreshold leaves forms, the whole
// workgroup (kHplocCapacity invocations, one per cluster) clusters its list with PLOC's rules in
// shared memory, one such range after another, and writes the survivors back at the range's start.
//
// Differences from the paper, and why: the list lives in shared memory and the cooperating unit
// is the workgroup rather than the subgroup (lavapipe has 8 lanes, NVIDIA 32), so every device
// runs the same rules and the tree equals the CPU oracle's; the loop is workgroup-uniform, each
// round a vote as in bounds.comp (lavapipe runs every memory barrier as a workgroup control
// barrier and drops invocations that reach one in divergent flow).
//
// Memory ordering (as bounds.comp): a range's clusters, count and nodes are written through
// coherent references; a release fence and a barrier come before its arrival (atomicExch on its
// slot); the second arrival's acquire fence and the barrier after it come before any invocation
// of its workgroup reads them.
#extension GL_GOOGLE_include_directive : require
#include "shared/compute.glsl"
#include "shared/lbvh_args.h"
#include "shared/ploc_args.h"
#include "shared/hploc_args.h"
#include "shared/ploc.glsl"

layout(push_constant, scalar) uniform Push { HplocArgs args; };

shared uint climbers[3];            // the round's vote, three slots in rotation (bounds.comp)
shared uint wantsMerge[gl_WorkGroupSize.x];
shared uint rangeLo[gl_WorkGroupSize.x], rangeSplit[gl_WorkGroupSize.x], rangeHi[gl_WorkGroupSize.x];
shared PlocCluster list[2][kHplocCapacity];
shared uint listNearest[kHplocCapacity];
shared uint listKeep[kHplocCapacity];

uint leafCount;

// Rule 2: is boundary a less dissimilar than boundary b?
bool lessDissimilar(uint a, uint b) {
    uint64_t ka = args.leafKeys.v[a] ^ args.leafKeys.v[a + 1u];
    uint64_t kb = args.leafKeys.v[b] ^ args.leafKeys.v[b + 1u];
    if (ka != kb) return ka < kb;
    uint ia = a ^ (a + 1u), ib = b ^ (b + 1u);
    if (ia != ib) return ia < ib;
    return a < b;
}

void setParent(uint child, uint parent) {
    if ((child & kLeafBit) != 0u) args.leafParent.v[child & ~kLeafBit] = parent;
    else args.nodes.v[child].parent = parent;
}

uint renamed(uint c, uint r) {
    if ((c & kLeafBit) != 0u || c == kInvalid) return c;
    return c == 0u ? r : c == r ? 0u : c;
}

// Rule 6 (cpu_ploc.cpp's plocSwapRootToZero, step for step; as ploc_tail.comp).
void swapRootToZero(uint r) {
    if (r == 0u) return;
    BvhNode a = args.nodes.v[r], b = args.nodes.v[0];
    a.left = renamed(a.left, r);
    a.right = renamed(a.right, r);
    a.parent = kInvalid;
    b.left = renamed(b.left, r);
    b.right = renamed(b.right, r);
    b.parent = renamed(b.parent, r);
    args.nodes.v[0] = a;
    args.nodes.v[r] = b;
    setParent(a.left, 0u);
    setParent(a.right, 0u);
    setParent(b.left, r);
    setParent(b.right, r);
    if (b.parent != 0u) {
        if (args.nodes.v[b.parent].left == 0u) args.nodes.v[b.parent].left = r;
        else args.nodes.v[b.parent].right = r;
    }
}

uint countOf(uint lo, uint hi) { return hi - lo + 1u <= kHplocThreshold ? hi - lo + 1u : args.counts.v[lo]; }

// Rule 5 for the range [lo, hi] split at `split`, by every invocation (workgroup-uniform).
void mergeRange(uint lo, uint split, uint hi, uint s) {
    bool all = lo == 0u && hi == leafCount - 1u;
    uint nl = countOf(lo, split - 1u), nr = countOf(split, hi);
    uint n = nl + nr;
    if (s < n) list[0][s] = args.clusters.v[s < nl ? lo + s : split + s - nl];
    barrier();
    uint target = all ? 1u : kHplocThreshold;
    uint src = 0u;
    while (n > target) {
        if (s < n) { // rule 3a of cpu_ploc.cpp, within the list
            vec3 amin = list[src][s].bmin, amax = list[src][s].bmax;
            uint first = s >= args.radius ? s - args.radius : 0u;
            uint last = min(n - 1u, s + args.radius);
            uint best = kInvalid;
            float bestArea = 0.0;
            for (uint j = first; j <= last; ++j) {
                if (j == s) continue;
                float d = mergedArea(amin, amax, list[src][j].bmin, list[src][j].bmax);
                if (best == kInvalid || d < bestArea) { best = j; bestArea = d; }
            }
            listNearest[s] = best;
        }
        barrier();
        uint j = 0u, keep = 0u;
        if (s < n) { // rule 3b
            j = listNearest[s];
            keep = survives(s, j, listNearest[j]);
            listKeep[s] = keep;
        }
        barrier();
        uint offset = 0u, total = 0u;
        for (uint k = 0u; k < n; ++k) {
            uint f = listKeep[k];
            if (k < s) offset += f;
            total += f;
        }
        if (s < n && keep != 0u) { // rule 3c, into the other list
            PlocCluster a = list[src][s];
            PlocCluster next = a;
            if (listNearest[j] == s) {
                PlocCluster b = list[src][j];
                PLOC_MERGE(a, b, next, args.nodes, args.leafParent)
            }
            list[src ^ 1u][offset] = next;
        }
        barrier();
        n = total;
        src ^= 1u;
    }
    if (s < n) args.clusters.v[lo + s] = list[src][s];
    if (s == 0u) args.counts.v[lo] = n;
    memoryBarrierBuffer(); // every node of this merge written before the root moves
    barrier();
    if (all && s == 0u) {
        PlocCluster root = list[src][0];
        swapRootToZero(root.id);
        args.header.h.root = 0u;
        args.header.h.boundsMin = root.bmin;
        args.header.h.boundsMax = root.bmax;
    }
    barrier(); // the lists are free for the next merge
}

void main() {
    uint s = gl_LocalInvocationID.x;
    uint leaf = threadIndex();
    leafCount = args.header.h.leafCount;
    bool climbing = leaf < leafCount && leaf < args.count;
    if (climbing) {
        BvhLeaf l = args.leaves.v[leaf];
        args.clusters.v[leaf] = PlocCluster(l.bmin, kLeafBit | leaf, l.bmax, leaf); // rule 4
        if (leafCount == 1u) { // rule 1: the only leaf is the root
            args.leafParent.v[0] = kInvalid;
            args.header.h.root = kLeafBit;
            args.header.h.boundsMin = l.bmin;
            args.header.h.boundsMax = l.bmax;
        }
    }
    if (leafCount < 2u) return; // uniform
    uint lo = leaf, hi = leaf;
    if (s == 0u) climbers[0] = climbers[1] = climbers[2] = 0u;
    barrier();
    for (uint turn = 0u;; ++turn) {
        if (climbing) atomicOr(climbers[turn % 3u], 1u);
        barrier();
        if (climbers[turn % 3u] == 0u) break; // uniform: every invocation reads the same vote
        if (s == 0u) climbers[(turn + 2u) % 3u] = 0u;

        memoryBarrierBuffer(); // release: this workgroup's clusters, counts and nodes before the arrivals
        uint split = 0u;
        if (climbing) { // rule 3
            if (lo == 0u || (hi != leafCount - 1u && lessDissimilar(hi, lo - 1u))) {
                uint other = atomicExchange(args.slots.v[hi], lo);
                if (other == kInvalid) climbing = false;
                else { split = hi + 1u; hi = other; }
            } else {
                uint other = atomicExchange(args.slots.v[lo - 1u], hi);
                if (other == kInvalid) climbing = false;
                else { split = lo; lo = other; }
            }
        }
        memoryBarrierBuffer(); // acquire: the other range's clusters and count after its arrival
        bool all = lo == 0u && hi == leafCount - 1u;
        bool merge = climbing && (hi - lo + 1u > kHplocThreshold || all);
        wantsMerge[s] = merge ? 1u : 0u;
        rangeLo[s] = lo;
        rangeSplit[s] = split;
        rangeHi[s] = hi;
        if (climbing && all) climbing = false; // the root's range
        barrier();
        for (uint k = 0u; k < gl_WorkGroupSize.x; ++k)
            if (wantsMerge[k] != 0u) mergeRange(rangeLo[k], rangeSplit[k], rangeHi[k], s); // uniform
    }
}
