// CPU oracle of the GPU H-PLOC build. This work is based on:
//   C. Benthin, D. Meister, J. Barczak, R. Mehalwal, J. Tsakok, A. Kensler, "H-PLOC: Hierarchical
//   Parallel Locally-Ordered Clustering for Bounding Volume Hierarchy Construction", HPG 2024;
//   its climb is C. Apetrei's, "Fast and Simple Agglomerative LBVH Construction", CGVC 2014.
//
// THE BUILD RULES (shaders/hploc.comp follows them step by step):
// 1. Input: the LBVH's Morton-sorted primitives and leaves (cpu_lbvh.cpp, rules 0-5) and each
//    leaf's truncated key k_i. L leaves; L == 0: empty tree; L == 1: root = kLeafBit | 0.
// 2. Boundary b (0 <= b < L - 1) lies between leaves b and b + 1. Its dissimilarity is the triple
//    (k_b ^ k_{b+1}, b ^ (b + 1), b), compared lexicographically: a strict total order (equal keys
//    compare by the index bits, as the LBVH's augmented keys do, cpu_lbvh.cpp rule 6).
// 3. The tree of ranges is the one whose every range [lo, hi] splits at its most dissimilar
//    boundary; it is built bottom-up: every leaf i starts as the range [i, i] and climbs. A range
//    [lo, hi] (not all leaves) joins its neighbour across the less dissimilar of its two
//    boundaries (lo == 0: boundary hi; hi == L - 1: boundary lo - 1). Crossing boundary b, it
//    leaves its far end in slot b; the first to arrive at a slot stops, the second takes the
//    other's far end and climbs on with the union, split where the right part starts.
// 4. Every range [lo, hi] keeps its clusters (ploc_args.h's PlocCluster) at positions lo.. of one
//    array: a range of at most kHplocThreshold leaves has its leaves as clusters (a leaf i is
//    {its box, kLeafBit | i, rep i}); a bigger one has count(lo) clusters, written when it formed.
// 5. When a range of more than kHplocThreshold leaves forms (or the range of all leaves), its list
//    is the left part's clusters then the right part's (at most kHplocCapacity); PLOC iterations
//    (cpu_ploc.cpp's rules 3a-3c with the radius, positions within the list) run on it until at
//    most kHplocThreshold clusters remain (1 for all leaves); they go back to positions lo.. and
//    count(lo) is their number. Every list is in leaf order, so its first cluster is never a
//    right member and the node numbering of cpu_ploc.cpp (rep of the right member - 1) names the
//    L - 1 nodes 0..L-2 again.
// 6. The last cluster's id is the root; it moves to node 0 (cpu_ploc.cpp's rule 5).
// Which thread arrives second never changes a list, so the tree is the same however the GPU's
// threads are scheduled, and the order leaves are climbed in here does not matter.
#include "cpu_hploc.h"
#include <algorithm>
#include "cpu_ploc.h"
#include "../../shaders/shared/hploc_args.h"

namespace canopy::reference {
namespace {

using gpu::kInvalid;
using gpu::kLeafBit;

struct Dissimilarity {
    uint64_t keys;
    uint32_t index, boundary;
    bool operator<(const Dissimilarity& o) const {
        if (keys != o.keys) return keys < o.keys;
        if (index != o.index) return index < o.index;
        return boundary < o.boundary;
    }
};

Dissimilarity dissimilarity(const std::vector<uint64_t>& keys, uint32_t b) {
    return {keys[b] ^ keys[b + 1], b ^ (b + 1u), b};
}

} // namespace

Bvh hplocOverLeaves(Bvh bvh, const LbvhOptions& options, uint32_t radius, HplocBuildInfo* info) {
    const uint32_t L = uint32_t(bvh.leaves.size());
    bvh.nodes.clear();
    bvh.leafParent.assign(L, kInvalid);
    if (info) *info = HplocBuildInfo{};
    if (L == 0) { bvh.root = kInvalid; return bvh; }
    if (L == 1) {
        bvh.root = kLeafBit | 0u;
        bvh.boundsMin = bvh.leaves[0].bmin;
        bvh.boundsMax = bvh.leaves[0].bmax;
        return bvh;
    }
    // Rule 1's keys: the truncated code of each leaf's first primitive, as the leaves pass writes
    // them (the options normalised as cpu_lbvh.cpp's rule 0 does).
    const uint32_t mortonBits = 3u * (std::clamp(options.mortonBits, 3u, 63u) / 3u);
    const uint32_t shift = mortonBits - std::clamp(options.leafBits, 1u, mortonBits);
    std::vector<uint64_t> keys(L);
    for (uint32_t i = 0; i < L; ++i) keys[i] = bvh.mortonCodes[bvh.leaves[i].first] >> shift;
    bvh.nodes.assign(L - 1, gpu::BvhNode{});
    std::vector<gpu::PlocCluster> clusters(L), list, scratch;
    for (uint32_t i = 0; i < L; ++i) clusters[i] = {bvh.leaves[i].bmin, kLeafBit | i, bvh.leaves[i].bmax, i};
    std::vector<uint32_t> counts(L, 0), slots(L, kInvalid), nearest;
    const uint32_t T = gpu::kHplocThreshold;
    auto countOf = [&](uint32_t lo, uint32_t hi) { return hi - lo + 1 <= T ? hi - lo + 1 : counts[lo]; };
    uint32_t root = kInvalid;
    for (uint32_t i = 0; i < L; ++i) {
        uint32_t lo = i, hi = i, turns = 0;
        for (;;) { // rule 3
            ++turns;
            uint32_t split;
            if (lo == 0 || (hi != L - 1 && dissimilarity(keys, hi) < dissimilarity(keys, lo - 1))) {
                const uint32_t other = slots[hi];
                slots[hi] = lo;
                if (other == kInvalid) break;
                split = hi + 1;
                hi = other;
            } else {
                const uint32_t other = slots[lo - 1];
                slots[lo - 1] = hi;
                if (other == kInvalid) break;
                split = lo;
                lo = other;
            }
            const bool all = lo == 0 && hi == L - 1;
            if (hi - lo + 1 > T || all) { // rule 5
                const uint32_t nl = countOf(lo, split - 1), nr = countOf(split, hi);
                list.assign(clusters.begin() + lo, clusters.begin() + lo + nl);
                list.insert(list.end(), clusters.begin() + split, clusters.begin() + split + nr);
                if (info) {
                    ++info->merges;
                    info->maxList = std::max<uint32_t>(info->maxList, uint32_t(list.size()));
                }
                const size_t target = all ? 1 : T;
                while (list.size() > target) {
                    plocIteration(bvh, list, radius, nearest, scratch);
                    if (info) ++info->iterations;
                }
                std::copy(list.begin(), list.end(), clusters.begin() + lo);
                counts[lo] = uint32_t(list.size());
            }
            if (all) {
                root = list[0].id;
                bvh.boundsMin = list[0].bmin;
                bvh.boundsMax = list[0].bmax;
                break;
            }
        }
        if (info) info->turns = std::max(info->turns, turns);
    }
    bvh.root = 0;
    plocSwapRootToZero(bvh, root); // rule 6
    return bvh;
}

Bvh buildHploc(const std::vector<gpu::Triangle>& triangles, const LbvhOptions& options, uint32_t radius,
               HplocBuildInfo* info) {
    return hplocOverLeaves(buildLbvh(triangles, options), options, radius, info);
}

} // namespace canopy::reference
