// CPU reference LBVH. This work is based on:
//   T. Karras, "Maximizing Parallelism in the Construction of BVHs, Octrees, and k-d Trees",
//   High Performance Graphics 2012.
//
// THE BUILD RULES. The GPU build (GLSL) must reproduce the Morton codes, the leaves, the topology
// and the bounds of this file bit for bit, so every step is fixed here. N triangles in.
//
// 0. Input. Triangles holding NaN or Inf coordinates are rejected before the build (the scene
//    import does it); denormal coordinates are assumed absent (GPUs may flush them). Degenerate
//    (zero-area) triangles are fine. Options are normalised first:
//      mortonBits  := 3 * (clamp(mortonBits, 3, 63) / 3)   (30 -> 30, 63 -> 63)
//      leafBits    := clamp(leafBits, 1, mortonBits)
//      maxLeafSize := max(maxLeafSize, 1)
// 1. Centroid, in float, in this order: c = ((v0 + v1) + v2) * k with k = 1.0f/3.0f, the float
//    whose bits are 0x3EAAAAAB. (No FMA can arise: an add followed by a multiply.)
// 2. Centroid bounds: cmin/cmax = per-axis float min/max of all centroids; extent = cmax - cmin.
// 3. Morton code, b = mortonBits/3 bits per axis (10 or 21). Per axis:
//      q = 0                                          if extent < 2^-100 (includes extent <= 0)
//      q = min(uint(floor((c - cmin) * scale)), 2^b - 1)  with scale = float(2^b) / extent,
//    scale a correctly rounded float quotient computed once per axis, the difference and the
//    product in float. (The 2^-100 guard keeps scale finite: 2^21 / 2^-100 < FLT_MAX.)
//    GPU note: Vulkan's OpFDiv is only 2.5 ulp (and fp64 is only promised fp32 precision), so a
//    plain `/` may differ in the last bit: derive the IEEE quotient exactly, e.g. from extent's
//    24-bit mantissa with an integer division (2^b is a power of two, only 1/mantissa is needed).
//    Mark the centroid and quantisation math `precise` so nothing is reassociated.
//    Interleave: bit k of qx goes to code bit 3k+2, of qy to 3k+1, of qz to 3k.
// 4. Sort the pairs (code, triangle index) ascending by code, ties by triangle index (a stable
//    sort by code). primIndices[i] / mortonCodes[i] are the pair at sorted position i.
// 5. Leaves. key(i) = code(i) >> (mortonBits - leafBits). A new leaf starts at sorted position i
//    when i == 0, or key(i) != key(i-1), or the current leaf already holds maxLeafSize primitives
//    (so a run of equal keys is cut into chunks of maxLeafSize from the run's start). Leaves are
//    numbered in sorted order; leaf.first = start position, leaf.count = size; leaf bounds =
//    float min/max over the vertices of its triangles. L = number of leaves.
// 6. Hierarchy, Karras 2012 over the L leaves. The key of leaf i, K(i), is the key of its first
//    primitive. Keys are leafBits wide and augmented by the leaf index:
//      delta(i, j) = -1                                         if j < 0 or j > L-1
//                  = clz64(K(i) ^ K(j)) - (64 - leafBits)        if K(i) != K(j)
//                  = leafBits + clz32(uint32(i) ^ uint32(j))    if K(i) == K(j)
//    For each internal node i in [0, L-2]:
//      d      = delta(i, i+1) > delta(i, i-1) ? +1 : -1   (never equal: augmented keys differ)
//      dmin   = delta(i, i-d)
//      lmax   = 2; while delta(i, i + lmax*d) > dmin: lmax *= 2
//      l      = 0; for t = lmax/2, lmax/4, ..., 1: if delta(i, i + (l+t)*d) > dmin: l += t
//      j      = i + l*d;  dnode = delta(i, j)
//      s      = 0; t = l; repeat { t = (t+1)/2 (integer); if delta(i, i + (s+t)*d) > dnode: s += t }
//               until t == 1                  (i.e. t = ceil(l/2), ceil(l/4), ..., 1)
//      gamma  = i + s*d + min(d, 0)
//      left   = gamma   as a leaf (kLeafBit | gamma)     if min(i, j) == gamma,     else node gamma
//      right  = gamma+1 as a leaf (kLeafBit | gamma+1)   if max(i, j) == gamma + 1, else node gamma+1
//    and the children's parent links (nodes[c].parent, leafParent[c]) point to i. Node 0 is the
//    root (parent kInvalid). L == 1: no internal node, root = kLeafBit | 0, leafParent[0] =
//    kInvalid. L == 0: root = kInvalid and every array empty.
//    The topology is a function of the keys alone: any correct search finds the same l and s.
// 7. Bounds bottom-up: each internal node's box is the union of its two child boxes; the left
//    child's box is stored in lmin/lmax, the right one's in rmin/rmax. Float min/max is exact, so
//    the order of the unions (here: an emulation of the GPU's atomic-flag climb) does not matter.
//    The sign of a zero bound is unspecified (GPU min/max may pick either): compare with ==.
// 8. boundsMin/boundsMax = the root's box (= the bounds of every triangle vertex).
// All-equal centroids (extent 0 on every axis) give all codes 0: the leaves are chunks of
// maxLeafSize in index order and the index bits of delta build a balanced tree over them.
#include "cpu_lbvh.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <utility>

namespace canopy::reference {
namespace {

struct ResolvedOptions {
    uint32_t mortonBits, leafBits, maxLeafSize;
};

ResolvedOptions resolve(const LbvhOptions& o) {
    ResolvedOptions r;
    r.mortonBits = 3u * (std::clamp(o.mortonBits, 3u, 63u) / 3u);
    r.leafBits = std::clamp(o.leafBits, 1u, r.mortonBits);
    r.maxLeafSize = std::max(o.maxLeafSize, 1u);
    return r;
}

// a < b ? a : b, written out so that the rule does not depend on a library's NaN or zero policy.
float fmin2(float a, float b) { return b < a ? b : a; }
float fmax2(float a, float b) { return b > a ? b : a; }
glm::vec3 vmin(glm::vec3 a, glm::vec3 b) { return {fmin2(a.x, b.x), fmin2(a.y, b.y), fmin2(a.z, b.z)}; }
glm::vec3 vmax(glm::vec3 a, glm::vec3 b) { return {fmax2(a.x, b.x), fmax2(a.y, b.y), fmax2(a.z, b.z)}; }

glm::vec3 centroidOf(const gpu::Triangle& t) {
    constexpr float kThird = 1.0f / 3.0f;
    glm::vec3 sum = t.v0 + t.v1;
    sum = sum + t.v2;
    return sum * kThird;
}

// Spreads the low 21 bits of v so that bit k lands on bit 3k.
uint64_t spreadBits3(uint64_t v) {
    uint64_t out = 0;
    for (uint32_t k = 0; k < 21; ++k) out |= ((v >> k) & 1u) << (3u * k);
    return out;
}

uint32_t quantise(float c, float cmin, float extent, uint32_t bits) {
    constexpr float kMinExtent = 0x1p-100f; // keeps scale finite (rule 3)
    if (!(extent >= kMinExtent)) return 0;
    const float cells = float(1u << bits);
    const float scale = cells / extent;
    const float offset = c - cmin;
    const float f = offset * scale;
    const float fl = std::floor(f);
    if (!(fl > 0.0f)) return 0; // floor 0; also keeps a (never expected) negative f out of uint()
    const uint32_t maxQ = (1u << bits) - 1u;
    if (fl >= cells) return maxQ;
    return std::min(uint32_t(fl), maxQ);
}

// Karras' delta over leaf keys augmented by the leaf index (rule 6).
struct DeltaFn {
    const std::vector<uint64_t>& keys;
    int64_t count;
    int leafBits;
    int operator()(int64_t i, int64_t j) const {
        if (j < 0 || j >= count) return -1;
        const uint64_t a = keys[size_t(i)], b = keys[size_t(j)];
        if (a != b) return std::countl_zero(a ^ b) - (64 - leafBits);
        return leafBits + std::countl_zero(uint32_t(i) ^ uint32_t(j));
    }
};

void buildHierarchy(Bvh& bvh, const std::vector<uint64_t>& leafKeys, uint32_t leafBits) {
    const int64_t L = int64_t(bvh.leaves.size());
    const DeltaFn delta{leafKeys, L, int(leafBits)};
    bvh.nodes.assign(size_t(L - 1), gpu::BvhNode{});
    bvh.leafParent.assign(size_t(L), gpu::kInvalid);
    for (auto& n : bvh.nodes) { n.parent = gpu::kInvalid; n.pad = 0; }

    for (int64_t i = 0; i < L - 1; ++i) {
        const int64_t d = delta(i, i + 1) > delta(i, i - 1) ? 1 : -1;
        const int dmin = delta(i, i - d);
        int64_t lmax = 2;
        while (delta(i, i + lmax * d) > dmin) lmax *= 2;
        int64_t l = 0;
        for (int64_t t = lmax / 2; t >= 1; t /= 2)
            if (delta(i, i + (l + t) * d) > dmin) l += t;
        const int64_t j = i + l * d;
        const int dnode = delta(i, j);
        int64_t s = 0, t = l;
        do {
            t = (t + 1) / 2;
            if (delta(i, i + (s + t) * d) > dnode) s += t;
        } while (t > 1);
        const int64_t gamma = i + s * d + std::min<int64_t>(d, 0);

        gpu::BvhNode& node = bvh.nodes[size_t(i)];
        const uint32_t g = uint32_t(gamma);
        if (std::min(i, j) == gamma) { node.left = gpu::kLeafBit | g; bvh.leafParent[g] = uint32_t(i); }
        else { node.left = g; bvh.nodes[g].parent = uint32_t(i); }
        if (std::max(i, j) == gamma + 1) { node.right = gpu::kLeafBit | (g + 1); bvh.leafParent[g + 1] = uint32_t(i); }
        else { node.right = g + 1; bvh.nodes[g + 1].parent = uint32_t(i); }
    }
    bvh.root = 0;
}

// Writes a child's box into its parent's slot for that child.
void storeChildBox(gpu::BvhNode& parent, uint32_t childRef, glm::vec3 bmin, glm::vec3 bmax) {
    if (parent.left == childRef) { parent.lmin = bmin; parent.lmax = bmax; }
    else { parent.rmin = bmin; parent.rmax = bmax; }
}

// Sequential emulation of the GPU's bottom-up climb: the second child to arrive at a node
// computes its box and carries on upwards.
void computeBounds(Bvh& bvh) {
    std::vector<uint8_t> arrivals(bvh.nodes.size(), 0);
    for (uint32_t k = 0; k < bvh.leaves.size(); ++k) {
        uint32_t childRef = gpu::kLeafBit | k;
        uint32_t node = bvh.leafParent[k];
        glm::vec3 bmin = bvh.leaves[k].bmin, bmax = bvh.leaves[k].bmax;
        while (node != gpu::kInvalid) {
            gpu::BvhNode& n = bvh.nodes[node];
            storeChildBox(n, childRef, bmin, bmax);
            if (arrivals[node]++ == 0) break; // the sibling is not done yet
            bmin = vmin(n.lmin, n.rmin);
            bmax = vmax(n.lmax, n.rmax);
            childRef = node;
            node = n.parent;
        }
    }
}

} // namespace

uint64_t mortonCode(glm::vec3 centroid, glm::vec3 centroidMin, glm::vec3 centroidExtent, uint32_t mortonBits) {
    const uint32_t bits = std::clamp(mortonBits, 3u, 63u) / 3u;
    const uint64_t qx = quantise(centroid.x, centroidMin.x, centroidExtent.x, bits);
    const uint64_t qy = quantise(centroid.y, centroidMin.y, centroidExtent.y, bits);
    const uint64_t qz = quantise(centroid.z, centroidMin.z, centroidExtent.z, bits);
    return (spreadBits3(qx) << 2) | (spreadBits3(qy) << 1) | spreadBits3(qz);
}

Bvh buildLbvh(const std::vector<gpu::Triangle>& triangles, const LbvhOptions& options) {
    Bvh bvh;
    const size_t n = triangles.size();
    if (n == 0) return bvh;
    const ResolvedOptions opt = resolve(options);

    // Rules 1-3: centroids, their bounds, codes.
    std::vector<glm::vec3> centroids(n);
    for (size_t i = 0; i < n; ++i) centroids[i] = centroidOf(triangles[i]);
    glm::vec3 cmin = centroids[0], cmax = centroids[0];
    for (const glm::vec3& c : centroids) { cmin = vmin(cmin, c); cmax = vmax(cmax, c); }
    const glm::vec3 extent = cmax - cmin;

    // Rule 4: sort (code, index); the index in the pair makes the order total.
    std::vector<std::pair<uint64_t, uint32_t>> sorted(n);
    for (size_t i = 0; i < n; ++i) sorted[i] = {mortonCode(centroids[i], cmin, extent, opt.mortonBits), uint32_t(i)};
    std::sort(sorted.begin(), sorted.end());
    bvh.primIndices.resize(n);
    bvh.mortonCodes.resize(n);
    for (size_t i = 0; i < n; ++i) { bvh.mortonCodes[i] = sorted[i].first; bvh.primIndices[i] = sorted[i].second; }

    // Rule 5: leaves from runs of equal truncated keys, cut at maxLeafSize.
    const uint32_t shift = opt.mortonBits - opt.leafBits;
    std::vector<uint64_t> leafKeys;
    for (size_t i = 0; i < n; ++i) {
        const uint64_t key = bvh.mortonCodes[i] >> shift;
        const bool fresh = i == 0 || key != leafKeys.back() || bvh.leaves.back().count == opt.maxLeafSize;
        if (fresh) {
            gpu::BvhLeaf leaf{};
            leaf.first = uint32_t(i);
            leaf.count = 0;
            leaf.bmin = triangles[bvh.primIndices[i]].v0;
            leaf.bmax = leaf.bmin;
            bvh.leaves.push_back(leaf);
            leafKeys.push_back(key);
        }
        gpu::BvhLeaf& leaf = bvh.leaves.back();
        const gpu::Triangle& t = triangles[bvh.primIndices[i]];
        for (const glm::vec3& v : {t.v0, t.v1, t.v2}) { leaf.bmin = vmin(leaf.bmin, v); leaf.bmax = vmax(leaf.bmax, v); }
        ++leaf.count;
    }

    // Rules 6-8.
    if (bvh.leaves.size() == 1) {
        bvh.root = gpu::kLeafBit | 0u;
        bvh.leafParent.assign(1, gpu::kInvalid);
        bvh.boundsMin = bvh.leaves[0].bmin;
        bvh.boundsMax = bvh.leaves[0].bmax;
        return bvh;
    }
    buildHierarchy(bvh, leafKeys, opt.leafBits);
    computeBounds(bvh);
    bvh.boundsMin = vmin(bvh.nodes[0].lmin, bvh.nodes[0].rmin);
    bvh.boundsMax = vmax(bvh.nodes[0].lmax, bvh.nodes[0].rmax);
    return bvh;
}

} // namespace canopy::reference
