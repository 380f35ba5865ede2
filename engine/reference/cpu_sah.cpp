// Binned SAH (see cpu_sah.h). Each range of triangles is split at the bin border (per axis, over
// the centroids' extent) of least cost A_L N_L + A_R N_R, or becomes a leaf when that costs no
// less than its triangles (and it fits a leaf). Ranges whose centroids coincide, or whose best
// split leaves one side empty, are halved by index. Ranges are taken depth first, left first, so
// the leaves come out in order over primIndices as the validator and the traversals expect.
#include "cpu_sah.h"
#include "sah_box.h"
#include <algorithm>
#include <array>
#include <limits>

namespace canopy::reference {
namespace {

using sah::Box;

struct Range {
    uint32_t begin, end;
    uint32_t parent; ///< internal node whose child this range becomes (kInvalid: the root)
    bool left;
};

} // namespace

Bvh buildBinnedSah(const std::vector<gpu::Triangle>& triangles, const SahOptions& options) {
    if (options.spatialSplits) return buildSbvh(triangles, options);
    Bvh bvh;
    const uint32_t n = uint32_t(triangles.size());
    if (n == 0) return bvh;
    const uint32_t bins = std::clamp(options.bins, 2u, 64u);
    const uint32_t maxLeaf = std::max(options.maxLeafSize, 1u);
    std::vector<Box> boxes(n);
    std::vector<glm::vec3> centroids(n);
    for (uint32_t i = 0; i < n; ++i) {
        const gpu::Triangle& t = triangles[i];
        boxes[i].grow(t.v0);
        boxes[i].grow(t.v1);
        boxes[i].grow(t.v2);
        // The centroid as the LBVH computes it (cpu_lbvh.cpp), in float.
        centroids[i] = (t.v0 + t.v1 + t.v2) * (1.0f / 3.0f);
    }
    bvh.primIndices.resize(n);
    for (uint32_t i = 0; i < n; ++i) bvh.primIndices[i] = i;
    std::vector<uint32_t>& order = bvh.primIndices;

    // Links a finished child (an internal node or a leaf reference) to its parent with its box.
    auto link = [&](const Range& r, uint32_t ref, const Box& box) { sah::linkChild(bvh, r.parent, r.left, ref, box); };

    std::vector<Range> stack{{0, n, gpu::kInvalid, true}};
    std::vector<Box> binBoxes(bins);
    std::vector<uint32_t> binCounts(bins);
    std::vector<float> rightArea(bins);
    std::vector<uint32_t> rightCount(bins);
    while (!stack.empty()) {
        const Range r = stack.back();
        stack.pop_back();
        const uint32_t count = r.end - r.begin;
        Box box, cbox;
        for (uint32_t i = r.begin; i < r.end; ++i) {
            box.grow(boxes[order[i]]);
            cbox.grow(centroids[order[i]]);
        }
        // The best bin border over the three axes.
        float bestCost = std::numeric_limits<float>::max();
        int bestAxis = -1;
        uint32_t bestBorder = 0;
        for (int axis = 0; axis < 3 && count > 1; ++axis) {
            const float lo = cbox.lo[axis], extent = cbox.hi[axis] - lo;
            if (!(extent > 0.0f)) continue;
            const float scale = float(bins) / extent;
            std::fill(binBoxes.begin(), binBoxes.end(), Box{});
            std::fill(binCounts.begin(), binCounts.end(), 0u);
            for (uint32_t i = r.begin; i < r.end; ++i) {
                const uint32_t b = std::min(uint32_t((centroids[order[i]][axis] - lo) * scale), bins - 1);
                binBoxes[b].grow(boxes[order[i]]);
                ++binCounts[b];
            }
            Box acc;
            uint32_t accCount = 0;
            for (uint32_t b = bins - 1; b > 0; --b) { // right side of border b: bins [b, bins)
                acc.grow(binBoxes[b]);
                accCount += binCounts[b];
                rightArea[b] = acc.area();
                rightCount[b] = accCount;
            }
            acc = Box{};
            accCount = 0;
            for (uint32_t b = 1; b < bins; ++b) { // left of border b: bins [0, b)
                acc.grow(binBoxes[b - 1]);
                accCount += binCounts[b - 1];
                if (accCount == 0 || rightCount[b] == 0) continue;
                const float cost = acc.area() * float(accCount) + rightArea[b] * float(rightCount[b]);
                if (cost < bestCost) {
                    bestCost = cost;
                    bestAxis = axis;
                    bestBorder = b;
                }
            }
        }
        const float area = box.area();
        const float splitCost = options.traversalCost + (area > 0.0f ? bestCost / area : 0.0f);
        const bool leaf = count == 1 || (count <= maxLeaf && (bestAxis < 0 || splitCost >= float(count)));
        if (leaf) {
            const uint32_t k = uint32_t(bvh.leaves.size());
            bvh.leaves.push_back(gpu::BvhLeaf{box.lo, r.begin, box.hi, count});
            bvh.leafParent.push_back(r.parent);
            link(r, gpu::kLeafBit | k, box);
            continue;
        }
        uint32_t mid = r.begin + count / 2; // halved by index where no border separates the centroids
        if (bestAxis >= 0) {
            const float lo = cbox.lo[bestAxis], scale = float(bins) / (cbox.hi[bestAxis] - lo);
            auto left = [&](uint32_t p) {
                return std::min(uint32_t((centroids[p][bestAxis] - lo) * scale), bins - 1) < bestBorder;
            };
            mid = uint32_t(std::partition(order.begin() + r.begin, order.begin() + r.end, left) - order.begin());
            if (mid == r.begin || mid == r.end) mid = r.begin + count / 2;
        }
        const uint32_t node = uint32_t(bvh.nodes.size());
        gpu::BvhNode made{};
        made.parent = r.parent;
        bvh.nodes.push_back(made);
        link(r, node, box);
        // Right pushed first: the left range is taken next, so leaves come out in order.
        stack.push_back({mid, r.end, node, false});
        stack.push_back({r.begin, mid, node, true});
    }
    if (bvh.nodes.empty()) bvh.root = gpu::kLeafBit | 0u;
    return bvh;
}

} // namespace canopy::reference
