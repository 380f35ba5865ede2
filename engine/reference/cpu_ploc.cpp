// CPU oracle of the GPU PLOC build. This work is based on:
//   D. Meister and J. Bittner, "Parallel Locally-Ordered Clustering for Bounding Volume Hierarchy
//   Construction", IEEE Transactions on Visualization and Computer Graphics 24(12), 2018.
//
// THE BUILD RULES (the GPU passes shaders/ploc_*.comp follow them step by step):
// 1. Input: the LBVH's Morton-sorted primitives and its leaves (cpu_lbvh.cpp, rules 0-5), so the
//    leaf layout and --max-leaf-size are the LBVH's. L leaves. L == 0: empty tree; L == 1: root =
//    kLeafBit | 0, leafParent[0] = kInvalid.
// 2. The clusters start as the leaves in order: cluster i = {leaf i's box, id kLeafBit | i, rep i}.
// 3. One iteration over n >= 2 clusters c[0..n):
//    a. nearest(i) = the j != i in [max(0, i - r), min(n - 1, i + r)] with the smallest
//       d(i, j) = plocArea(min(c_i, c_j), max(c_i, c_j)) (shaders/shared/ploc_args.h; box union
//       by b < a ? b : a), j ascending with a strict `<`: ties go to the smallest j. That is the
//       order of the pairs by (d, min(i, j), max(i, j)), a total order, so the globally smallest
//       pair is always mutual and every iteration merges at least once.
//    b. i and j = nearest(i) are a mutual pair when nearest(j) == i. The cluster survives unless it
//       is a pair's right member (j < i); offset(i) = the survivors before it (an exclusive scan).
//    c. A pair's left member i makes node k = rep(c_j) - 1 with left = c_i (its box in lmin/lmax),
//       right = c_j, parent kInvalid; the children's parent links point to k. The survivor at
//       offset(i) is {union(c_i, c_j), id k, rep(c_i)}; any other survivor is c_i unchanged.
//    The cluster at position 0 is never a right member, so it keeps rep 0; the others' reps are
//    distinct leaves, each a right member once: the L - 1 nodes are exactly 0..L-2.
// 4. Iterate until one cluster remains: its id is the root R and its box the scene's.
// 5. The root moves to node 0 (validateBvh and the layout's rule: node 0 is the root): nodes R
//    and 0 swap places, every reference to either (children, parents) renamed (swapRootToZero).
#include "cpu_ploc.h"
#include <algorithm>
#include "../../shaders/shared/ploc_args.h"

namespace canopy::reference {
namespace {

float fmin2(float a, float b) { return b < a ? b : a; }
float fmax2(float a, float b) { return b > a ? b : a; }
glm::vec3 vmin(glm::vec3 a, glm::vec3 b) { return {fmin2(a.x, b.x), fmin2(a.y, b.y), fmin2(a.z, b.z)}; }
glm::vec3 vmax(glm::vec3 a, glm::vec3 b) { return {fmax2(a.x, b.x), fmax2(a.y, b.y), fmax2(a.z, b.z)}; }

using gpu::kInvalid;
using gpu::kLeafBit;

void setParent(Bvh& bvh, uint32_t child, uint32_t parent) {
    if (child & kLeafBit) bvh.leafParent[child & ~kLeafBit] = parent;
    else bvh.nodes[child].parent = parent;
}

} // namespace

// Rule 5, as ploc_tail.comp's last invocation does it.
void plocSwapRootToZero(Bvh& bvh, uint32_t r) {
    if (r == 0) return;
    auto rename = [r](uint32_t c) { return (c & kLeafBit) || c == kInvalid ? c : c == 0 ? r : c == r ? 0 : c; };
    gpu::BvhNode a = bvh.nodes[r], b = bvh.nodes[0];
    a.left = rename(a.left);
    a.right = rename(a.right);
    a.parent = kInvalid;
    b.left = rename(b.left);
    b.right = rename(b.right);
    b.parent = rename(b.parent);
    bvh.nodes[0] = a;
    bvh.nodes[r] = b;
    setParent(bvh, a.left, 0);
    setParent(bvh, a.right, 0);
    setParent(bvh, b.left, r);
    setParent(bvh, b.right, r);
    if (b.parent != 0) { // the old node 0's parent (not the root, whose children are renamed above)
        gpu::BvhNode& p = bvh.nodes[b.parent];
        if (p.left == 0) p.left = r;
        else p.right = r;
    }
}

void plocIteration(Bvh& bvh, std::vector<gpu::PlocCluster>& c, uint32_t radius, std::vector<uint32_t>& nearest,
                   std::vector<gpu::PlocCluster>& next) {
    const int64_t n = int64_t(c.size());
    const int64_t r = std::max<int64_t>(radius, 1);
    nearest.assign(size_t(n), kInvalid);
    for (int64_t i = 0; i < n; ++i) { // rule 3a
        float best = 0.0f;
        for (int64_t j = std::max<int64_t>(0, i - r); j <= std::min(n - 1, i + r); ++j) {
            if (j == i) continue;
            const float d = gpu::plocArea(vmin(c[i].bmin, c[j].bmin), vmax(c[i].bmax, c[j].bmax));
            if (nearest[i] == kInvalid || d < best) { best = d; nearest[i] = uint32_t(j); }
        }
    }
    next.clear();
    for (int64_t i = 0; i < n; ++i) { // rules 3b, 3c
        const uint32_t j = nearest[i];
        const bool mutual = nearest[j] == uint32_t(i);
        if (mutual && j < uint32_t(i)) continue;
        if (!mutual) { next.push_back(c[i]); continue; }
        const gpu::PlocCluster& a = c[i];
        const gpu::PlocCluster& b = c[j];
        const uint32_t k = b.rep - 1u;
        gpu::BvhNode& node = bvh.nodes[k];
        node.lmin = a.bmin; node.lmax = a.bmax; node.left = a.id;
        node.rmin = b.bmin; node.rmax = b.bmax; node.right = b.id;
        node.parent = kInvalid;
        node.pad = 0;
        setParent(bvh, a.id, k);
        setParent(bvh, b.id, k);
        next.push_back({vmin(a.bmin, b.bmin), k, vmax(a.bmax, b.bmax), a.rep});
    }
    c.swap(next);
}

Bvh plocOverLeaves(Bvh bvh, uint32_t radius, PlocBuildInfo* info) {
    const size_t L = bvh.leaves.size();
    bvh.nodes.clear();
    bvh.leafParent.assign(L, kInvalid);
    if (info) info->clustersPerIteration.clear();
    if (L == 0) { bvh.root = kInvalid; return bvh; }
    if (L == 1) {
        bvh.root = kLeafBit | 0u;
        bvh.boundsMin = bvh.leaves[0].bmin;
        bvh.boundsMax = bvh.leaves[0].bmax;
        return bvh;
    }
    const uint32_t r = std::max<uint32_t>(radius, 1);
    bvh.nodes.assign(L - 1, gpu::BvhNode{});
    std::vector<gpu::PlocCluster> c(L);
    for (size_t i = 0; i < L; ++i) c[i] = {bvh.leaves[i].bmin, kLeafBit | uint32_t(i), bvh.leaves[i].bmax, uint32_t(i)};
    std::vector<gpu::PlocCluster> scratch;
    std::vector<uint32_t> nearest;
    while (c.size() > 1) {
        if (info) info->clustersPerIteration.push_back(uint32_t(c.size()));
        plocIteration(bvh, c, uint32_t(r), nearest, scratch);
    }
    bvh.root = 0;
    bvh.boundsMin = c[0].bmin;
    bvh.boundsMax = c[0].bmax;
    plocSwapRootToZero(bvh, c[0].id);
    return bvh;
}

Bvh buildPloc(const std::vector<gpu::Triangle>& triangles, const LbvhOptions& options, uint32_t radius,
              PlocBuildInfo* info) {
    return plocOverLeaves(buildLbvh(triangles, options), radius, info);
}

} // namespace canopy::reference
