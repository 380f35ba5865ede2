#version 460
// hierarchy: the LBVH topology, one thread per internal node, after T. Karras, "Maximizing
// Parallelism in the Construction of BVHs, Octrees, and k-d Trees" (HPG 2012), over the leaves'
// truncated keys augmented by the leaf index, exactly as cpu_lbvh.cpp's rule 6 (the report's
// section III.B.3, seed/realtime-gpu-raytracing.md). Writes each node's children, the children's
// parent links, clears the node's arrival count for the bounds pass; thread 0 writes the root.
#extension GL_GOOGLE_include_directive : require
#include "shared/compute.glsl"
#include "shared/lbvh_args.h"

layout(push_constant, scalar) uniform Push { HierarchyArgs args; };

int leafCount;
int leafBits;

int clz32(uint x) { return 31 - findMSB(x); }   // x != 0
int clz64(uint64_t x) {                          // x != 0
    uint hi = uint(x >> 32);
    return hi != 0u ? clz32(hi) : 32 + clz32(uint(x));
}

// delta(i, j) of rule 6: common prefix length of the augmented keys, -1 outside [0, L-1].
int delta(int i, uint64_t keyI, int j) {
    if (j < 0 || j >= leafCount) return -1;
    uint64_t keyJ = args.leafKeys.v[j];
    if (keyI != keyJ) return clz64(keyI ^ keyJ) - (64 - leafBits);
    return leafBits + clz32(uint(i ^ j));
}

void main() {
    uint index = threadIndex();
    if (index >= args.count) return;
    leafCount = int(args.header.h.leafCount);
    leafBits = int(args.leafBits);
    if (index == 0u) {
        args.header.h.root = leafCount >= 2 ? 0u : (leafCount == 1 ? kLeafBit : kInvalid);
        if (leafCount == 1) args.leafParent.v[0] = kInvalid;
        if (leafCount >= 2) args.nodes.v[0].parent = kInvalid;
    }
    int i = int(index);
    if (i >= leafCount - 1) return;
    args.arrivals.v[i] = 0u;

    uint64_t key = args.leafKeys.v[i];
    int d = delta(i, key, i + 1) > delta(i, key, i - 1) ? 1 : -1;
    int dmin = delta(i, key, i - d);
    int lmax = 2;
    while (delta(i, key, i + lmax * d) > dmin) lmax *= 2;
    int l = 0;
    for (int t = lmax / 2; t >= 1; t /= 2)
        if (delta(i, key, i + (l + t) * d) > dmin) l += t;
    int j = i + l * d;
    int dnode = delta(i, key, j);
    int s = 0;
    int t = l;
    do {
        t = (t + 1) / 2;
        if (delta(i, key, i + (s + t) * d) > dnode) s += t;
    } while (t > 1);
    int gamma = i + s * d + min(d, 0);

    uint g = uint(gamma);
    uint left, right;
    if (min(i, j) == gamma) { left = kLeafBit | g; args.leafParent.v[g] = uint(i); }
    else { left = g; args.nodes.v[g].parent = uint(i); }
    if (max(i, j) == gamma + 1) { right = kLeafBit | (g + 1u); args.leafParent.v[g + 1u] = uint(i); }
    else { right = g + 1u; args.nodes.v[g + 1u].parent = uint(i); }
    args.nodes.v[i].left = left;
    args.nodes.v[i].right = right;
    args.nodes.v[i].pad = 0u;
}
