// The SAH-optimal collapse's cost tables (Ylitie, Karras & Laine 2017, "Efficient Incoherent Ray
// Traversal on GPUs Through Compressed Wide BVHs", section 3.1; layout shared/wide_bvh.h's
// WideCost), shared by wide_costs.comp (bottom up) and wide_collapse.comp (top down). The same
// float operations in the same order as engine/reference/wide_collapse.cpp (precise: no fused
// multiply-add), so both choose the same children.
//
// cost(n, i), i = 1..7: the least cost of n's subtree as at most i children of a wide node.
//   cost(n, 1) = min(leaf(n), internal(n)); cost(n, i) = min(cost(n, 1), distribute(n, i));
//   distribute(n, j) = min over k = 1..j-1 of cost(left, k) + cost(right, j - k);
//   internal(n) = area(n) * kWideNodeCost + distribute(n, 8);
//   leaf(n) = area(n) * triangles * kWidePrimCost, for at most 3 triangles in consecutive positions.
// A binary leaf of 4..6 triangles counts as a node of two leaves (its halves, which a wide node
// with two free slots takes as two children); one of more than 6 as a wide node of its own (the
// collapse cuts it greedily in halves), area * (kWideNodeCost + triangles * kWidePrimCost).

float wideHalfArea(vec3 lo, vec3 hi) {
    precise vec3 d = hi - lo;
    precise float xy = d.x * d.y, yz = d.y * d.z, zx = d.z * d.x;
    precise float a = (xy + yz) + zx;
    return a;
}

// The box of sorted positions [first, first + count).
void wideRangeBox(UintBuffer prims, TriangleBuffer triangles, uint first, uint count, out vec3 lo, out vec3 hi) {
    Triangle t0 = triangles.v[prims.v[first]];
    lo = t0.v0;
    hi = t0.v0;
    for (uint i = first; i < first + count; ++i) {
        Triangle t = triangles.v[prims.v[i]];
        lo = min(lo, min(t.v0, min(t.v1, t.v2)));
        hi = max(hi, max(t.v0, max(t.v1, t.v2)));
    }
}

struct WideTable {
    float c[7];
    uint range;
};

// The table of a child reference whose box (in its parent) is lo..hi: a binary leaf's, computed
// here, or an internal node's, read from `costs`.
WideTable wideChildTable(LeafBuffer leaves, UintBuffer prims, TriangleBuffer triangles, WideCostBuffer costs, uint ref,
                         vec3 lo, vec3 hi) {
    WideTable t;
    if ((ref & kLeafBit) == 0u) {
        WideCost w = costs.v[ref];
        t.c = w.cost;
        t.range = w.range;
        return t;
    }
    BvhLeaf leaf = leaves.v[ref & ~kLeafBit];
    uint n = leaf.count;
    float a = wideHalfArea(lo, hi);
    t.range = 0u;
    if (n <= kWideLeafMax) {
        precise float x = (a * float(n)) * kWidePrimCost;
        for (int i = 0; i < 7; ++i) t.c[i] = x;
        t.range = leaf.first | n << 28 | kWideLeafWins;
    } else if (n <= 2u * kWideLeafMax) {
        uint h = n / 2u;
        vec3 lo0, hi0, lo1, hi1;
        wideRangeBox(prims, triangles, leaf.first, h, lo0, hi0);
        wideRangeBox(prims, triangles, leaf.first + h, n - h, lo1, hi1);
        float a0 = wideHalfArea(lo0, hi0), a1 = wideHalfArea(lo1, hi1);
        precise float x0 = (a0 * float(h)) * kWidePrimCost, x1 = (a1 * float(n - h)) * kWidePrimCost;
        precise float d = x0 + x1;
        precise float node = a * kWideNodeCost;
        precise float one = node + d;
        t.c[0] = one;
        for (int i = 1; i < 7; ++i) t.c[i] = d;
    } else {
        precise float node = a * kWideNodeCost;
        precise float tests = (a * float(n)) * kWidePrimCost;
        precise float x = node + tests;
        for (int i = 0; i < 7; ++i) t.c[i] = x;
    }
    return t;
}

// distribute(j) of two children's tables, and its k (the left child's share).
float wideDistribute(WideTable l, WideTable r, uint j, out uint bestK) {
    float best = 0.0;
    bestK = 0u;
    for (uint k = 1u; k < j; ++k) {
        precise float s = l.c[k - 1u] + r.c[j - k - 1u];
        if (bestK == 0u || s < best) {
            best = s;
            bestK = k;
        }
    }
    return best;
}
