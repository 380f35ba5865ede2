// The SBVH: M. Stich, H. Friedrich and A. Dietrich, "Spatial Splits in Bounding Volume
// Hierarchies", HPG 2009. The binned SAH builder of cpu_sah.cpp over references (a triangle's part
// and its box) instead of triangles: at each node the binned object split (over the references'
// centroids), and, where its two children overlap by more than splitAlpha of the root's area, a
// binned spatial split (each reference's box cut into the bins it spans; a plane's cost counts the
// references entering left of it and leaving right of it). A spatial split clips every reference
// it crosses into two, except where moving it whole to one side costs less ("reference
// unsplitting", section 4.4 of the paper). The references may grow to maxReferenceRatio times the
// triangles: each node's share of that budget goes to its children in proportion to their
// references. Leaves come out depth first, left first, in order over primIndices, which now may
// name a triangle in several leaves (each leaf's box bounds only its triangles' parts).
//
// Shadow-transmit triangles (gpu_layout.h kTriangleShadowTransmit) are never split: a shadow ray
// multiplies the transmittance of every transmissive hit of its segment in one traversal
// (surface.glsl acceptShadowHit) and accepts none of them, so a triangle in two leaves whose boxes
// the ray enters would be counted twice. Such a reference is binned by its centroid in the spatial
// split and goes whole to one side: it is in exactly one leaf. Every other triangle may be split,
// alpha-masked and single-sided ones included, because meeting one twice changes nothing: the test
// is the same on the same ray (the same t, u, v; acceptFlaggedHit depends on nothing else), so a
// hit accepted the first time is no nearer the second (intersectTriangle wants t < best.t) and
// ends an any-hit ray the first time, and a hit refused the first time is refused again, leaving
// no trace. (Most real scenes are single-sided: glTF's doubleSided is false by default.)
#include <algorithm>
#include <atomic>
#include <cfloat>
#include <cmath>
#include <limits>
#include <thread>
#include "cpu_sah.h"
#include "sah_box.h"

namespace canopy::reference {
namespace {

using sah::Box;

Box intersect(const Box& a, const Box& b) {
    Box r;
    r.lo = glm::max(a.lo, b.lo);
    r.hi = glm::min(a.hi, b.hi);
    return r;
}

struct Ref {
    Box box;
    uint32_t prim;
};

struct Task {
    std::vector<Ref> refs;
    uint32_t parent; ///< internal node whose child this task becomes (kInvalid: the root)
    bool left;
    uint32_t depth;
    uint64_t budget; ///< references this subtree may add by spatial splits
};

/// Spatial splits stop this deep: the traversals' stacks hold 64 entries (pass_args.h kStackSize).
constexpr uint32_t kMaxSplitDepth = 48;
/// Nodes of at most this many references try no spatial split: their references span most bins,
/// so the clipping is most of the build's time there, for little (docs/benchmarks.md "Spatial splits").
constexpr uint32_t kMinSplitRefs = 8;

/// The parts of reference `r` of triangle `t` on either side of the plane `axis` = pos (the
/// paper's section 4.3: the vertices on each side and the edges' crossings, within r's box).
/// The crossings' other coordinates are widened by their rounding error, so the parts' boxes
/// never lose a point of the triangle. Returns false when one part is empty (nothing to split).
bool splitReference(const Ref& r, const gpu::Triangle& t, int axis, float pos, Box& left, Box& right) {
    left = right = Box{};
    const glm::vec3 v[3] = {t.v0, t.v1, t.v2};
    for (int i = 0; i < 3; ++i) {
        const glm::vec3 a = v[i], b = v[(i + 1) % 3];
        const float pa = a[axis], pb = b[axis];
        if (pa <= pos) left.grow(a);
        if (pa >= pos) right.grow(a);
        if ((pa < pos && pos < pb) || (pb < pos && pos < pa)) {
            const float s = std::clamp((pos - pa) / (pb - pa), 0.0f, 1.0f);
            Box x;
            for (int k = 0; k < 3; ++k) {
                if (k == axis) {
                    x.lo[k] = x.hi[k] = pos;
                    continue;
                }
                const float c = a[k] + (b[k] - a[k]) * s;
                const float err = 4.0f * FLT_EPSILON * (std::fabs(a[k]) + std::fabs(b[k]));
                x.lo[k] = c - err;
                x.hi[k] = c + err;
            }
            left.grow(x);
            right.grow(x);
        }
    }
    left = intersect(left, r.box);
    right = intersect(right, r.box);
    left.hi[axis] = std::min(left.hi[axis], pos);
    right.lo[axis] = std::max(right.lo[axis], pos);
    return !left.empty() && !right.empty();
}

class Builder {
public:
    Builder(const std::vector<gpu::Triangle>& tris, const SahOptions& o, float alphaArea)
        : tris_(tris), bins_(std::clamp(o.bins, 2u, 64u)), maxLeaf_(std::max(o.maxLeafSize, 1u)),
          traversalCost_(o.traversalCost), alphaArea_(alphaArea) {
        binBoxes_.resize(bins_);
        binCounts_.resize(bins_);
        exits_.resize(bins_);
        rightArea_.resize(bins_);
        rightCount_.resize(bins_);
    }

    /// Every triangle's reference, with the whole budget; alphaArea: splitAlpha of the root's area.
    static Task rootTask(const std::vector<gpu::Triangle>& tris, const SahOptions& o, float& alphaArea) {
        const uint32_t n = uint32_t(tris.size());
        std::vector<Ref> refs(n);
        Box scene;
        for (uint32_t i = 0; i < n; ++i) {
            refs[i].prim = i;
            refs[i].box.grow(tris[i].v0);
            refs[i].box.grow(tris[i].v1);
            refs[i].box.grow(tris[i].v2);
            scene.grow(refs[i].box);
        }
        alphaArea = o.splitAlpha * scene.area();
        const double extra = std::max(0.0, double(o.maxReferenceRatio) - 1.0) * double(n);
        return Task{std::move(refs), gpu::kInvalid, true, 0, uint64_t(extra)};
    }

    /// Builds the subtree of `root` into this builder's tree. With `deferred`, tasks at cutDepth
    /// and tasks that would be leaves are set aside there instead (in leaf order), their parents made.
    void run(Task root, std::vector<Task>* deferred = nullptr, uint32_t cutDepth = 0) {
        std::vector<Task> stack;
        stack.push_back(std::move(root));
        while (!stack.empty()) {
            Task task = std::move(stack.back());
            stack.pop_back();
            node(std::move(task), stack, deferred, cutDepth);
        }
    }

    Bvh take() {
        if (bvh_.nodes.empty() && !bvh_.leaves.empty()) bvh_.root = gpu::kLeafBit | 0u;
        Bvh out = std::move(bvh_);
        bvh_ = Bvh{};
        return out;
    }

private:
    struct ObjectSplit {
        int axis = -1;
        uint32_t border = 0;
        float cost = std::numeric_limits<float>::max();
        Box left, right;
    };
    struct SpatialSplit {
        int axis = -1;
        uint32_t border = 0, bins = 0;
        float cost = std::numeric_limits<float>::max();
    };

    bool splittable(uint32_t prim) const { return (tris_[prim].flags & gpu::kTriangleShadowTransmit) == 0u; }

    uint32_t centroidBin(const Ref& r, int axis, float lo, float scale) const {
        const float c = r.box.centre()[axis];
        return std::min(uint32_t(std::max(0.0f, (c - lo) * scale)), n_ - 1);
    }

    /// The binned object split over the references' centroids (cpu_sah.cpp's, with the children's boxes).
    ObjectSplit objectSplit(const std::vector<Ref>& refs, const Box& cbox) {
        ObjectSplit best;
        n_ = bins_;
        for (int axis = 0; axis < 3; ++axis) {
            const float lo = cbox.lo[axis], extent = cbox.hi[axis] - lo;
            if (!(extent > 0.0f)) continue;
            const float scale = float(n_) / extent;
            std::fill(binBoxes_.begin(), binBoxes_.begin() + n_, Box{});
            std::fill(binCounts_.begin(), binCounts_.begin() + n_, 0u);
            for (const Ref& r : refs) {
                const uint32_t b = centroidBin(r, axis, lo, scale);
                binBoxes_[b].grow(r.box);
                ++binCounts_[b];
            }
            sweep(axis, binCounts_, binCounts_, [&](uint32_t border, float cost, const Box& l, const Box& r) {
                if (cost < best.cost) best = ObjectSplit{axis, border, cost, l, r};
            });
        }
        return best;
    }

    /// Left of border b: bins [0, b) counting `entries`; right: bins [b, bins) counting `exits`.
    template <class Take>
    void sweep(int, const std::vector<uint32_t>& entries, const std::vector<uint32_t>& exits, const Take& take) {
        Box acc;
        uint32_t accCount = 0;
        for (uint32_t b = n_ - 1; b > 0; --b) {
            acc.grow(binBoxes_[b]);
            accCount += exits[b];
            rightBox_[b] = acc;
            rightArea_[b] = acc.area();
            rightCount_[b] = accCount;
        }
        acc = Box{};
        accCount = 0;
        for (uint32_t b = 1; b < n_; ++b) {
            acc.grow(binBoxes_[b - 1]);
            accCount += entries[b - 1];
            if (accCount == 0 || rightCount_[b] == 0) continue;
            take(b, acc.area() * float(accCount) + rightArea_[b] * float(rightCount_[b]), acc, rightBox_[b]);
        }
    }

    static float plane(const Box& box, int axis, uint32_t border, uint32_t bins) {
        return box.lo[axis] + (box.hi[axis] - box.lo[axis]) * (float(border) / float(bins));
    }

    /// The binned spatial split over the node's box: each splittable reference chopped into the
    /// bins it spans (entering at its first, leaving at its last); shadow-transmit ones whole in
    /// their centroid's bin. The bins take the reference's box cut at their planes, not its
    /// triangle clipped as in the paper: an estimate of the parts (the split made clips the
    /// triangles, partitionSpatial) that costs within 0.3% SAH cost of the clipped one on the
    /// scenes of docs/benchmarks.md and builds 2.5-3x faster.
    SpatialSplit spatialSplit(const std::vector<Ref>& refs, const Box& box) {
        SpatialSplit best;
        // A node of few references has few useful planes, and its references span most bins: as
        // many bins as twice its references (each reference clipped once per bin it spans).
        n_ = std::min(bins_, std::max(4u, 2 * uint32_t(refs.size())));
        for (int axis = 0; axis < 3; ++axis) {
            const float lo = box.lo[axis], extent = box.hi[axis] - lo;
            if (!(extent > 0.0f)) continue;
            const float scale = float(n_) / extent;
            std::fill(binBoxes_.begin(), binBoxes_.begin() + n_, Box{});
            std::fill(binCounts_.begin(), binCounts_.begin() + n_, 0u);
            std::fill(exits_.begin(), exits_.begin() + n_, 0u);
            for (const Ref& r : refs) {
                if (!splittable(r.prim)) {
                    const uint32_t b = centroidBin(r, axis, lo, scale);
                    binBoxes_[b].grow(r.box);
                    ++binCounts_[b];
                    ++exits_[b];
                    continue;
                }
                const uint32_t first = std::min(uint32_t(std::max(0.0f, (r.box.lo[axis] - lo) * scale)), n_ - 1);
                const uint32_t last =
                    std::max(first, std::min(uint32_t(std::max(0.0f, (r.box.hi[axis] - lo) * scale)), n_ - 1));
                Ref rest = r;
                for (uint32_t b = first; b < last; ++b) {
                    Box l, rt;
                    const float pos = plane(box, axis, b + 1, n_);
                    if (!(rest.box.lo[axis] < pos)) continue;     // rounding: nothing of it left of this plane
                    if (!(rest.box.hi[axis] > pos)) break;        // nothing right of it
                    l = rt = rest.box;
                    l.hi[axis] = pos;
                    rt.lo[axis] = pos;
                    binBoxes_[b].grow(l);
                    rest.box = rt;
                }
                binBoxes_[last].grow(rest.box);
                ++binCounts_[first];
                ++exits_[last];
            }
            sweep(axis, binCounts_, exits_, [&](uint32_t border, float cost, const Box&, const Box&) {
                if (cost < best.cost) best = SpatialSplit{axis, border, n_, cost};
            });
        }
        return best;
    }

    /// Splits `refs` at the spatial split's plane into left and right, unsplitting references
    /// where that costs less. False (refs untouched) when a side would be empty or both would hold
    /// every reference, or the added references exceed `budget`.
    bool partitionSpatial(std::vector<Ref>& refs, const Box& box, const SpatialSplit& s, uint64_t budget,
                          std::vector<Ref>& left, std::vector<Ref>& right) {
        const int axis = s.axis;
        n_ = s.bins;
        const float pos = plane(box, axis, s.border, n_);
        const float scale = float(n_) / (box.hi[axis] - box.lo[axis]);
        Box lbox, rbox;
        struct Straddler { uint32_t index; Box l, r; };
        std::vector<Straddler> straddlers;
        std::vector<uint8_t> side(refs.size()); // 0 left, 1 right, 2 straddling
        for (uint32_t i = 0; i < refs.size(); ++i) {
            const Ref& r = refs[i];
            bool toLeft;
            if (!splittable(r.prim)) {
                toLeft = centroidBin(r, axis, box.lo[axis], scale) < s.border;
            } else if (r.box.hi[axis] <= pos) {
                toLeft = true;
            } else if (r.box.lo[axis] >= pos) {
                toLeft = false;
            } else {
                Box l, rt;
                if (splitReference(r, tris_[r.prim], axis, pos, l, rt)) {
                    side[i] = 2;
                    straddlers.push_back({i, l, rt});
                    lbox.grow(l);
                    rbox.grow(rt);
                    continue;
                }
                toLeft = r.box.centre()[axis] < pos;
            }
            side[i] = toLeft ? 0 : 1;
            (toLeft ? lbox : rbox).grow(r.box);
        }
        uint64_t nl = 0, nr = 0;
        for (uint8_t sd : side) {
            nl += sd != 1;
            nr += sd != 0;
        }
        // Reference unsplitting: the whole reference on one side where that is cheaper than both parts.
        for (Straddler& st : straddlers) {
            const Ref& r = refs[st.index];
            Box lwith = lbox, rwith = rbox;
            lwith.grow(r.box);
            rwith.grow(r.box);
            const float split = lbox.area() * float(nl) + rbox.area() * float(nr);
            const float allLeft = lwith.area() * float(nl) + rbox.area() * float(nr - 1);
            const float allRight = lbox.area() * float(nl - 1) + rwith.area() * float(nr);
            if (allLeft < split && allLeft <= allRight) {
                side[st.index] = 0;
                lbox = lwith;
                --nr;
            } else if (allRight < split) {
                side[st.index] = 1;
                rbox = rwith;
                --nl;
            }
        }
        const uint64_t n = refs.size();
        if (nl == 0 || nr == 0 || (nl == n && nr == n) || nl + nr - n > budget) return false;
        left.reserve(nl);
        right.reserve(nr);
        size_t k = 0;
        for (uint32_t i = 0; i < refs.size(); ++i) {
            if (side[i] == 0) left.push_back(refs[i]);
            else if (side[i] == 1) right.push_back(refs[i]);
            else {
                while (straddlers[k].index != i) ++k;
                left.push_back({straddlers[k].l, refs[i].prim});
                right.push_back({straddlers[k].r, refs[i].prim});
            }
        }
        return true;
    }

    void link(const Task& t, uint32_t ref, const Box& box) { sah::linkChild(bvh_, t.parent, t.left, ref, box); }

    void node(Task task, std::vector<Task>& stack, std::vector<Task>* deferred, uint32_t cutDepth) {
        if (deferred && task.depth >= cutDepth) {
            deferred->push_back(std::move(task));
            return;
        }
        std::vector<Ref>& refs = task.refs;
        const uint32_t count = uint32_t(refs.size());
        Box box, cbox;
        for (const Ref& r : refs) {
            box.grow(r.box);
            cbox.grow(r.box.centre());
        }
        const float area = box.area();
        ObjectSplit object;
        if (count > 1) object = objectSplit(refs, cbox);
        SpatialSplit spatial;
        if (count > kMinSplitRefs && task.budget > 0 && task.depth < kMaxSplitDepth) {
            const float overlap = object.axis < 0 ? std::numeric_limits<float>::max() : intersect(object.left, object.right).area();
            if (overlap > alphaArea_) spatial = spatialSplit(refs, box);
        }
        const float bestCost = std::min(object.cost, spatial.cost);
        const bool anySplit = object.axis >= 0 || spatial.axis >= 0;
        const float splitCost = traversalCost_ + (area > 0.0f ? bestCost / area : 0.0f);
        if (count == 1 || (count <= maxLeaf_ && (!anySplit || splitCost >= float(count)))) {
            if (deferred) {
                deferred->push_back(std::move(task));
                return;
            }
            const uint32_t k = uint32_t(bvh_.leaves.size());
            bvh_.leaves.push_back(gpu::BvhLeaf{box.lo, uint32_t(bvh_.primIndices.size()), box.hi, count});
            for (const Ref& r : refs) bvh_.primIndices.push_back(r.prim);
            bvh_.leafParent.push_back(task.parent);
            link(task, gpu::kLeafBit | k, box);
            return;
        }
        std::vector<Ref> left, right;
        const bool spatialTaken = spatial.axis >= 0 && spatial.cost < object.cost &&
                                  partitionSpatial(refs, box, spatial, task.budget, left, right);
        if (!spatialTaken) {
            uint32_t mid = count / 2; // halved by index where no border separates the centroids
            if (object.axis >= 0) {
                n_ = bins_;
                const float lo = cbox.lo[object.axis], scale = float(n_) / (cbox.hi[object.axis] - lo);
                auto isLeft = [&](const Ref& r) { return centroidBin(r, object.axis, lo, scale) < object.border; };
                mid = uint32_t(std::partition(refs.begin(), refs.end(), isLeft) - refs.begin());
                if (mid == 0 || mid == count) mid = count / 2;
            }
            left.assign(refs.begin(), refs.begin() + mid);
            right.assign(refs.begin() + mid, refs.end());
        }
        const uint64_t added = left.size() + right.size() - count;
        const uint64_t rest = task.budget - added;
        const uint64_t leftBudget = rest * left.size() / (left.size() + right.size());
        refs = {}; // the children hold the references now
        const uint32_t made = uint32_t(bvh_.nodes.size());
        gpu::BvhNode n{};
        n.parent = task.parent;
        bvh_.nodes.push_back(n);
        link(task, made, box);
        // Right pushed first: the left task is taken next, so leaves come out in order.
        stack.push_back(Task{std::move(right), made, false, task.depth + 1, rest - leftBudget});
        stack.push_back(Task{std::move(left), made, true, task.depth + 1, leftBudget});
    }

    const std::vector<gpu::Triangle>& tris_;
    const uint32_t bins_, maxLeaf_;
    uint32_t n_ = 2; ///< the bins of the split being found or made (bins_ for object splits)
    const float traversalCost_;
    const float alphaArea_;
    Bvh bvh_;
    std::vector<Box> binBoxes_, rightBox_ = std::vector<Box>(64);
    std::vector<uint32_t> binCounts_, exits_, rightCount_;
    std::vector<float> rightArea_;
};

} // namespace

// Threads: the tree's top levels are built first, on this thread, down to a depth of about 4 tasks
// per thread; those tasks' subtrees are built on the threads, each into a tree of its own, and
// stitched in leaf order. Each task's work does not depend on the others', so the tree is the one
// thread's, node for node up to the nodes' numbering.
Bvh buildSbvh(const std::vector<gpu::Triangle>& triangles, const SahOptions& options) {
    if (triangles.empty()) return Bvh{};
    float alphaArea = 0.0f;
    Task root = Builder::rootTask(triangles, options, alphaArea);
    const uint32_t hardware = std::max(1u, std::thread::hardware_concurrency());
    const uint32_t threads = triangles.size() < 20000 ? 1u : std::min(options.threads ? options.threads : hardware, 16u);
    Builder top(triangles, options, alphaArea);
    if (threads == 1) {
        top.run(std::move(root));
        return top.take();
    }
    uint32_t cutDepth = 0;
    while ((1u << cutDepth) < 4 * threads) ++cutDepth;
    std::vector<Task> deferred;
    top.run(std::move(root), &deferred, cutDepth);
    std::vector<std::pair<uint32_t, bool>> slots; // each deferred task's parent and side
    for (Task& t : deferred) {
        slots.emplace_back(t.parent, t.left);
        t.parent = gpu::kInvalid; // the root of a tree of its own
    }
    std::vector<Bvh> parts(deferred.size());
    std::atomic<size_t> next{0};
    auto work = [&] {
        Builder b(triangles, options, alphaArea);
        for (size_t i; (i = next++) < deferred.size();) {
            b.run(std::move(deferred[i]));
            parts[i] = b.take();
        }
    };
    std::vector<std::thread> helpers;
    for (uint32_t i = 1; i < threads; ++i) helpers.emplace_back(work);
    work();
    for (std::thread& h : helpers) h.join();

    Bvh out = top.take();
    for (size_t i = 0; i < parts.size(); ++i) {
        const Bvh& f = parts[i];
        const uint32_t nodeBase = uint32_t(out.nodes.size()), leafBase = uint32_t(out.leaves.size()),
                       primBase = uint32_t(out.primIndices.size());
        const uint32_t parent = slots[i].first;
        auto remap = [&](uint32_t ref) { return ref & gpu::kLeafBit ? gpu::kLeafBit | ((ref & ~gpu::kLeafBit) + leafBase) : ref + nodeBase; };
        auto remapParent = [&](uint32_t p) { return p == gpu::kInvalid ? parent : p + nodeBase; };
        for (gpu::BvhNode n : f.nodes) {
            n.left = remap(n.left);
            n.right = remap(n.right);
            n.parent = remapParent(n.parent);
            out.nodes.push_back(n);
        }
        for (gpu::BvhLeaf l : f.leaves) {
            l.first += primBase;
            out.leaves.push_back(l);
        }
        for (uint32_t p : f.leafParent) out.leafParent.push_back(remapParent(p));
        out.primIndices.insert(out.primIndices.end(), f.primIndices.begin(), f.primIndices.end());
        const uint32_t ref = remap(f.root);
        if (parent == gpu::kInvalid) {
            out.root = ref;
            out.boundsMin = f.boundsMin;
            out.boundsMax = f.boundsMax;
        } else if (slots[i].second) {
            out.nodes[parent].left = ref;
            out.nodes[parent].lmin = f.boundsMin;
            out.nodes[parent].lmax = f.boundsMax;
        } else {
            out.nodes[parent].right = ref;
            out.nodes[parent].rmin = f.boundsMin;
            out.nodes[parent].rmax = f.boundsMax;
        }
    }
    return out;
}

SahOptions sbvhOptions() {
    SahOptions o;
    o.spatialSplits = true;
    return o;
}

} // namespace canopy::reference
