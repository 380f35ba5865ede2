// What the PLOC passes share (engine/reference/cpu_ploc.cpp's rules 3a-3c, after D. Meister and
// J. Bittner, "Parallel Locally-Ordered Clustering for Bounding Volume Hierarchy Construction",
// IEEE TVCG 2018): the box union as the CPU writes it, and the merge of one cluster.
#ifndef CANOPY_PLOC_GLSL
#define CANOPY_PLOC_GLSL

// b < a ? b : a, as the CPU reference writes it (no dependence on a min() NaN/zero policy).
vec3 minOf(vec3 a, vec3 b) { return vec3(b.x < a.x ? b.x : a.x, b.y < a.y ? b.y : a.y, b.z < a.z ? b.z : a.z); }
vec3 maxOf(vec3 a, vec3 b) { return vec3(b.x > a.x ? b.x : a.x, b.y > a.y ? b.y : a.y, b.z > a.z ? b.z : a.z); }

float mergedArea(vec3 amin, vec3 amax, vec3 bmin, vec3 bmax) {
    return plocArea(minOf(amin, bmin), maxOf(amax, bmax));
}

// Rule 3b: cluster i survives unless it is the right member of a mutual pair.
uint survives(uint i, uint j, uint nearestOfJ) { return nearestOfJ == i && j < i ? 0u : 1u; }

// Rule 3c for the left member a of a mutual pair (b the right one): their node (number: b's
// representative leaf - 1), its children's parent links, and their next cluster into `out`.
// NODES and PARENTS are the caller's node and leaf-parent buffers (plain or coherent).
#define PLOC_MERGE(a, b, out, NODES, PARENTS)                                             \
    {                                                                                     \
        uint k = b.rep - 1u;                                                              \
        BvhNode node;                                                                     \
        node.lmin = a.bmin; node.left = a.id; node.lmax = a.bmax; node.right = b.id;      \
        node.rmin = b.bmin; node.parent = kInvalid; node.rmax = b.bmax; node.pad = 0u;    \
        NODES.v[k] = node;                                                                \
        if ((a.id & kLeafBit) != 0u) PARENTS.v[a.id & ~kLeafBit] = k;                     \
        else NODES.v[a.id].parent = k;                                                    \
        if ((b.id & kLeafBit) != 0u) PARENTS.v[b.id & ~kLeafBit] = k;                     \
        else NODES.v[b.id].parent = k;                                                    \
        out = PlocCluster(minOf(a.bmin, b.bmin), k, maxOf(a.bmax, b.bmax), a.rep);        \
    }

// Grid iteration `iteration` over n clusters, written by the pass before it (ploc_init, or the
// previous iteration's ploc_merge): its count and its workgroup grid of `localSize` invocations
// (folded into Y beyond 65535 groups, as dispatch() in engine/core/compute_program.h). An
// iteration nobody writes keeps the zeros of the build's start: an empty grid and count 0.
void writeGridIteration(UintBuffer state, UintBuffer grids, uint iteration, uint n, uint localSize) {
    state.v[kPlocIterationBase + iteration] = n;
    uint groups = (n + localSize - 1u) / localSize;
    uint y = max((groups + 65534u) / 65535u, 1u);
    grids.v[3u * iteration] = (groups + y - 1u) / y;
    grids.v[3u * iteration + 1u] = y;
    grids.v[3u * iteration + 2u] = 1u;
}

#endif
