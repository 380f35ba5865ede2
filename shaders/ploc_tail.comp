#version 460
// ploc_tail: one workgroup finishes the PLOC tree (engine/reference/cpu_ploc.cpp, rules 3-5):
// from the clusters the grid iterations left (kPlocTailClusters or fewer, unless the recorded
// grid iterations ran out first: any count works, in chunks of the workgroup), it runs the same
// iterations, nearest neighbours, survivors and their exclusive scan, merges, until one cluster
// remains; then its last invocation moves the root to node 0 and writes the root and the scene
// box to the header. After D. Meister and J. Bittner, "Parallel Locally-Ordered Clustering for
// Bounding Volume Hierarchy Construction", IEEE TVCG 2018.
//
// Every loop is workgroup-uniform (bounds from the shared count) and every barrier is reached by
// every invocation: lavapipe drops invocations that reach a memory barrier in divergent flow
// (bounds.comp says more). Buffers handed between invocations are coherent; each phase ends with
// memoryBarrierBuffer() and barrier().
#extension GL_GOOGLE_include_directive : require
#extension GL_KHR_shader_subgroup_arithmetic : require
#extension GL_KHR_shader_subgroup_ballot : require
#include "shared/compute.glsl"
#include "shared/lbvh_args.h"
#include "shared/ploc_args.h"
#include "shared/ploc.glsl"
#include "shared/workgroup_scan.glsl"

layout(push_constant, scalar) uniform Push { PlocTailArgs args; };

shared uint liveCount;
shared uint liveBuffer;

CoherentPlocClusterBuffer clustersOf(uint which) { return which == 0u ? args.clusters0 : args.clusters1; }

void setParent(uint child, uint parent) {
    if ((child & kLeafBit) != 0u) args.leafParent.v[child & ~kLeafBit] = parent;
    else args.nodes.v[child].parent = parent;
}

uint renamed(uint c, uint r) {
    if ((c & kLeafBit) != 0u || c == kInvalid) return c;
    return c == 0u ? r : c == r ? 0u : c;
}

// Rule 5 (cpu_ploc.cpp's swapRootToZero, step for step).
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

// Chunked iterations over global memory, for more clusters than invocations (only when the
// recorded grid iterations ran out first).
void globalIteration(inout uint n, inout uint src, uint rank, uint size) {
    CoherentPlocClusterBuffer cin = clustersOf(src);
    CoherentPlocClusterBuffer cout = clustersOf(src ^ 1u);
    for (uint base = 0u; base < n; base += size) { // rule 3a
        uint i = base + rank;
        if (i < n) {
            PlocCluster a = cin.v[i];
            uint lo = i >= kPlocRadius ? i - kPlocRadius : 0u;
            uint hi = min(n - 1u, i + kPlocRadius);
            uint best = kInvalid;
            float bestArea = 0.0;
            for (uint j = lo; j <= hi; ++j) {
                if (j == i) continue;
                PlocCluster b = cin.v[j];
                float d = mergedArea(a.bmin, a.bmax, b.bmin, b.bmax);
                if (best == kInvalid || d < bestArea) { best = j; bestArea = d; }
            }
            args.nearest.v[i] = best;
        }
    }
    memoryBarrierBuffer();
    barrier();
    uint carry = 0u;
    for (uint base = 0u; base < n; base += size) { // rule 3b, chunk by chunk
        uint i = base + rank;
        uint keep = 0u;
        if (i < n) {
            uint j = args.nearest.v[i];
            keep = survives(i, j, args.nearest.v[j]);
        }
        uint total;
        uint before = workgroupExclusiveAdd(keep, total);
        if (i < n) args.offsets.v[i] = carry + before;
        carry += total;
    }
    memoryBarrierBuffer();
    barrier();
    for (uint base = 0u; base < n; base += size) { // rule 3c
        uint i = base + rank;
        if (i < n) {
            uint j = args.nearest.v[i];
            if (survives(i, j, args.nearest.v[j]) != 0u) {
                PlocCluster a = cin.v[i];
                PlocCluster next = a;
                if (args.nearest.v[j] == i) {
                    PlocCluster b = cin.v[j];
                    PLOC_MERGE(a, b, next, args.nodes, args.leafParent)
                }
                cout.v[args.offsets.v[i]] = next;
            }
        }
    }
    memoryBarrierBuffer();
    barrier();
    n = carry;
    src ^= 1u;
}

// At most one cluster per invocation: the clusters and their neighbours stay in shared memory;
// only the nodes and parent links go out.
shared PlocCluster local[gl_WorkGroupSize.x];
shared uint localNearest[gl_WorkGroupSize.x];

void main() {
    uint rank = workgroupRank(); // the element order of workgroupExclusiveAdd
    uint size = gl_WorkGroupSize.x;
    if (rank == 0u) {
        liveCount = args.state.v[kPlocCount];
        liveBuffer = args.state.v[kPlocLive];
    }
    barrier();
    uint n = liveCount;
    uint src = liveBuffer;
    if (n < 2u) return; // uniform: a one-leaf tree has its root from ploc_init
    while (n > size) globalIteration(n, src, rank, size);
    if (rank < n) local[rank] = clustersOf(src).v[rank];
    barrier();
    while (n > 1u) {
        PlocCluster a;
        if (rank < n) { // rule 3a
            a = local[rank];
            uint lo = rank >= kPlocRadius ? rank - kPlocRadius : 0u;
            uint hi = min(n - 1u, rank + kPlocRadius);
            uint best = kInvalid;
            float bestArea = 0.0;
            for (uint j = lo; j <= hi; ++j) {
                if (j == rank) continue;
                float d = mergedArea(a.bmin, a.bmax, local[j].bmin, local[j].bmax);
                if (best == kInvalid || d < bestArea) { best = j; bestArea = d; }
            }
            localNearest[rank] = best;
        }
        barrier();
        uint keep = 0u, j = 0u;
        bool mutual = false;
        PlocCluster b;
        if (rank < n) { // rule 3b
            j = localNearest[rank];
            mutual = localNearest[j] == rank;
            keep = survives(rank, j, localNearest[j]);
            b = local[j];
        }
        uint total;
        uint offset = workgroupExclusiveAdd(keep, total); // its barriers also end every read above
        if (keep != 0u) { // rule 3c, compacted in place: every read of local[] came before the barrier
            PlocCluster next = a;
            if (mutual) PLOC_MERGE(a, b, next, args.nodes, args.leafParent)
            local[offset] = next;
        }
        memoryBarrierBuffer(); // a node written whole here may have its parent link written next time by another invocation
        barrier();
        n = total;
    }
    memoryBarrierBuffer(); // every node and parent link written before the root moves
    barrier();
    if (rank == 0u) {
        PlocCluster root = local[0];
        swapRootToZero(root.id);
        args.header.h.root = 0u;
        args.header.h.boundsMin = root.bmin;
        args.header.h.boundsMax = root.bmax;
    }
}
