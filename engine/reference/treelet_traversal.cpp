// CPU emulation of the GPU treelet traversal. This work is based on:
//   A. T. Afra, L. Szirmay-Kalos, "Stackless Multi-BVH Traversal for CPU, MIC and GPU Ray
//   Tracing", Computer Graphics Forum 33(1), 2014 (the bit trail with parent links);
//   T. Aila, T. Karras, "Architecture Considerations for Tracing Incoherent Rays", HPG 2010
//   (treelets as units of work).
//
// THE STATE MACHINE (shaders/traverse_treelet.comp runs the same one).
// Between rounds a ray's TraversalState holds: treelet t (kTreeletDone: finished), node
// (kInvalid: enter at t's root, else the local node p to back-track from), from (the child word of
// p the ray comes back up from) and a 64-bit trail. Within a visit the ray has a child word w and
// its parent p (a local node, or "above" = kInvalid: the parent is outside this treelet).
// INVARIANT: the trail holds one bit per level from the LBVH root down to p's level, bit 0 being
// p's level (bit k the level k above it; bits above the root's level are 0); a bit is 1 while the
// other child of that level's node is still to visit. When p is "above", bit 0 is the level of
// the node, in the parent treelet, whose child is this treelet's root. An LBVH of at most 64 levels
// of internal nodes therefore fits 64 bits.
// - Start: t = 0, node = kInvalid, trail = 0, best = {tmax, kInvalid}. A ray with !(tmax >= tmin),
//   or any ray of an empty layout, misses at once and visits nothing.
// - Enter (node == kInvalid): w = kChildInner|0, p = above. A treelet of 0 nodes (the one-leaf
//   tree): intersect leaf 0 of its table, then the ray is finished.
// - Resume (node != kInvalid): back-track with p = node, w = from.
// - Descend at an inner word w = node n: test both child boxes of n against [tmin, best.t].
//     both hit: trail = (trail << 1) | 1, p = n, w = the child with the smaller entry distance
//               (left on ties);
//     one hit:  trail <<= 1, p = n, w = that child;
//     none:     back-track with w = kChildInner|n (and p = n's parent, unchanged).
//   At a leaf word: intersect its triangles (closest: nearest t in (tmin, best.t); any hit: the
//   first hit finishes the ray), then back-track. At a treelet word kChildTreelet|c: leave with
//   state {c, kInvalid, -, trail}.
// - Back-track (p, w: w is a finished child of p):
//     p above:  if trail == 0 or t is the root treelet: finished. Else leave with state
//               {parentTreelet, parentNode, kChildTreelet|t, trail}.
//     trail & 1: trail &= ~1; w = p's other child; if its box (inline in p) meets
//               [tmin, best.t]: descend at w (p stays); else back-track again (p, w).
//     trail == 0: finished (nothing is pending anywhere above).
//     otherwise: trail >>= 1; w = kChildInner|p; p = p's parent (above at the treelet's root).
// ("p above" finishes on trail == 0 too: no level above has a pending child, so the parent
// treelet would only climb out again; this saves a round when a treelet is left from its root.)
// Box tests: the float slab test of shaders/shared/intersect.glsl. Triangles: the double test of
// brute_force.h (t strictly below best.t), so hits can be checked against the oracle tightly.
// Rays are independent, so the emulation runs each ray's rounds to its end: rounds = the most
// visits any ray makes, and raysPerRound[k] = the rays making more than k visits.
#include "treelet_traversal.h"

#include <algorithm>
#include <string>

#include "brute_force.h"
#include "core/error.h"

namespace canopy::reference {
namespace {

using gpu::kInvalid;

constexpr float kBig = 3.0e38f; // shaders/shared/intersect.glsl
const float kFarScale = float(1.0 + 2.0 * (3.0 * 5.9604645e-8) / (1.0 - 3.0 * 5.9604645e-8));

// GLSL's min/max (y < x ? y : x), so that the slab test is the shader's.
float minf(float x, float y) { return y < x ? y : x; }
float maxf(float x, float y) { return x < y ? y : x; }

struct BoxRay {
    glm::vec3 origin, invDir;
};

BoxRay boxRay(const gpu::Ray& ray) {
    const float tiny = 1e-20f;
    BoxRay r{ray.origin, {}};
    for (int a = 0; a < 3; ++a) {
        const float d = ray.dir[a];
        r.invDir[a] = 1.0f / (std::abs(d) < tiny ? (d < 0.0f ? -tiny : tiny) : d);
    }
    return r;
}

bool intersectBox(const BoxRay& r, glm::vec3 bmin, glm::vec3 bmax, float tmin, float tmax, float& tEnter) {
    float enter = tmin, leave = 0.0f;
    for (int a = 0; a < 3; ++a) {
        const float t0 = (bmin[a] - r.origin[a]) * r.invDir[a];
        const float t1 = (bmax[a] - r.origin[a]) * r.invDir[a];
        const float tn = minf(t0, t1), tf = maxf(t0, t1);
        enter = maxf(enter, tn);
        leave = a == 0 ? tf : minf(leave, tf);
    }
    leave *= kFarScale;
    tEnter = enter;
    return enter <= minf(leave, tmax);
}

uint64_t pack64(gpu::uvec2 v) { return uint64_t(v.x) | (uint64_t(v.y) << 32); }
gpu::uvec2 unpack32(uint64_t v) { return {uint32_t(v), uint32_t(v >> 32)}; }

struct Counters {
    uint64_t nodes = 0, leaves = 0;
};

struct TraceInputs {
    const TreeletLayout& layout;
    const std::vector<uint32_t>& prims;
    const std::vector<gpu::Triangle>& triangles;
    bool anyHit;
};

/// Intersects one leaf; true when the ray is finished (any hit found).
bool intersectLeaf(const TraceInputs& s, const gpu::TreeletLeaf& leaf, const gpu::Ray& ray, gpu::Hit& best) {
    for (uint32_t k = 0; k < leaf.count; ++k) {
        const uint32_t prim = s.prims[leaf.first + k];
        gpu::Ray segment = ray;
        segment.tmax = best.t;
        RefHit h;
        if (!intersectTriangle(s.triangles[prim], segment, 0.0, h) || !(h.t < double(best.t))) continue;
        best = gpu::Hit{float(h.t), prim, float(h.u), float(h.v)};
        if (s.anyHit) return true;
    }
    return false;
}

/// One ray's visit of the treelet its state names (what one GPU invocation does in one round).
/// Returns true when the ray left for another treelet (state updated), false when it finished.
bool visitTreelet(const TraceInputs& s, const gpu::Ray& ray, const BoxRay& br, gpu::Hit& best, gpu::TraversalState& st,
                  Counters& counters) {
    const uint32_t id = st.treelet;
    const gpu::Treelet& tl = s.layout.treelets[id];
    const gpu::TreeletNode* nodes = s.layout.nodes.data() + tl.nodeBase;
    const gpu::TreeletLeaf* leaves = s.layout.leaves.data() + tl.leafBase;
    uint64_t trail = pack64(st.trail);
    auto leave = [&](uint32_t treelet, uint32_t node, uint32_t from) {
        st = gpu::TraversalState{treelet, node, from, 0, unpack32(trail)};
        return true;
    };

    enum class Mode { Descend, Backtrack };
    uint32_t w = gpu::kChildInner | 0u, p = kInvalid;
    Mode mode = Mode::Descend;
    if (tl.nodeCount == 0) { // the one-leaf tree
        counters.leaves++;
        intersectLeaf(s, leaves[0], ray, best);
        return false;
    }
    if (st.node != kInvalid) {
        w = st.from;
        p = st.node;
        mode = Mode::Backtrack;
    }
    // Each node is entered and left at most once per visit; more steps mean a malformed layout.
    const uint64_t stepCap = 4ull * (tl.nodeCount + tl.leafCount) + 16;
    for (uint64_t steps = 0;; ++steps) {
        if (steps > stepCap) throw Error("treelet traversal: treelet " + std::to_string(id) + " is malformed (a cycle)");
        if (mode == Mode::Backtrack) {
            if (p == kInvalid) {
                if (trail == 0 || tl.parentTreelet == kInvalid) return false;
                return leave(tl.parentTreelet, tl.parentNode, gpu::kChildTreelet | id);
            }
            const gpu::TreeletNode& pn = nodes[p];
            if (trail & 1u) {
                trail &= ~uint64_t(1);
                const bool fromLeft = pn.left == w;
                w = fromLeft ? pn.right : pn.left;
                float tEnter = 0.0f;
                const bool hit = fromLeft ? intersectBox(br, pn.rmin, pn.rmax, ray.tmin, best.t, tEnter)
                                          : intersectBox(br, pn.lmin, pn.lmax, ray.tmin, best.t, tEnter);
                if (hit) mode = Mode::Descend;
                continue;
            }
            if (trail == 0) return false;
            trail >>= 1;
            w = gpu::kChildInner | p;
            p = pn.parent;
            continue;
        }
        const uint32_t kind = w & gpu::kChildKindMask, index = w & gpu::kChildIndexMask;
        if (kind == gpu::kChildLeaf) {
            counters.leaves++;
            if (intersectLeaf(s, leaves[index], ray, best)) return false;
            mode = Mode::Backtrack;
            continue;
        }
        if (kind == gpu::kChildTreelet) return leave(index, kInvalid, kInvalid);
        const gpu::TreeletNode& n = nodes[index];
        counters.nodes++;
        float tl0 = 0.0f, tr0 = 0.0f;
        const bool hitL = intersectBox(br, n.lmin, n.lmax, ray.tmin, best.t, tl0);
        const bool hitR = intersectBox(br, n.rmin, n.rmax, ray.tmin, best.t, tr0);
        if (hitL && hitR) {
            trail = (trail << 1) | 1u;
            p = index;
            w = tl0 <= tr0 ? n.left : n.right;
        } else if (hitL || hitR) {
            trail <<= 1;
            p = index;
            w = hitL ? n.left : n.right;
        } else {
            p = n.parent;
            mode = Mode::Backtrack; // w (= kChildInner|index) is finished
        }
    }
}

} // namespace

TreeletTraceResult traceTreeletsCpu(const TreeletLayout& layout, const std::vector<uint32_t>& primIndices,
                                    const std::vector<gpu::Triangle>& triangles, const std::vector<gpu::Ray>& rays,
                                    bool anyHit, uint32_t roundCap) {
    TreeletTraceResult result;
    result.hits.assign(rays.size(), gpu::Hit{kBig, kInvalid, 0.0f, 0.0f});
    const TraceInputs scene{layout, primIndices, triangles, anyHit};
    Counters counters;
    std::vector<uint32_t> visitsOf(rays.size(), 0);
    for (size_t r = 0; r < rays.size(); ++r) {
        const gpu::Ray& ray = rays[r];
        if (layout.treelets.empty() || !(ray.tmax >= ray.tmin)) continue;
        const BoxRay br = boxRay(ray);
        gpu::Hit best{ray.tmax, kInvalid, 0.0f, 0.0f};
        gpu::TraversalState st{0, kInvalid, kInvalid, 0, {0u, 0u}};
        uint32_t visits = 0;
        bool going = true;
        while (going) {
            if (visits == roundCap)
                throw Error("treelet traversal: ray " + std::to_string(r) + " is unfinished after the round cap of " +
                            std::to_string(roundCap) + " rounds");
            ++visits;
            going = visitTreelet(scene, ray, br, best, st, counters);
        }
        if (best.prim == kInvalid) best.t = kBig;
        result.hits[r] = best;
        visitsOf[r] = visits;
        result.treeletVisits += visits;
        result.rounds = std::max(result.rounds, visits);
    }
    result.nodeVisits = counters.nodes;
    result.leafVisits = counters.leaves;
    result.raysPerRound.assign(result.rounds, 0);
    for (uint32_t v : visitsOf)
        for (uint32_t k = 0; k < v; ++k) result.raysPerRound[k]++;
    return result;
}

} // namespace canopy::reference
