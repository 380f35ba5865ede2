// Double-precision ray queries, the oracle of every GPU traversal. The triangle test is
// Moller & Trumbore, "Fast, Minimum Storage Ray/Triangle Intersection" (JGT 1997), in double, with
// an absolute barycentric margin. The BVH versions walk a reference BVH (Karras 2012 layout) with
// padded slab tests (Kay & Kajiya 1986) so that they give exactly the brute-force answers.
#include "brute_force.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "cpu_lbvh.h"

namespace canopy::reference {
namespace {

struct V3 {
    double x, y, z;
};
V3 toV3(glm::vec3 v) { return {v.x, v.y, v.z}; }
V3 sub(V3 a, V3 b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
double dot(V3 a, V3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
V3 cross(V3 a, V3 b) { return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x}; }

struct Ray64 {
    V3 o, d;
    double tmin, tmax;
};
Ray64 toRay64(const gpu::Ray& r) { return {toV3(r.origin), toV3(r.dir), r.tmin, r.tmax}; }

// Out of line on purpose: brute force and BVH traversal must run the very same arithmetic (no
// call-site-dependent contraction into FMA), or their t values could differ in the last bit.
[[gnu::noinline]] bool intersect64(const gpu::Triangle& tri, const Ray64& ray, double margin, RefHit& hit) {
    const V3 v0 = toV3(tri.v0);
    const V3 e1 = sub(toV3(tri.v1), v0), e2 = sub(toV3(tri.v2), v0);
    const V3 n = cross(e1, e2);
    if (n.x == 0.0 && n.y == 0.0 && n.z == 0.0) return false; // degenerate: never hit
    const V3 p = cross(ray.d, e2);
    const double det = dot(e1, p);
    if (det == 0.0) return false; // ray parallel to the plane (or a zero direction)
    const double inv = 1.0 / det;
    const V3 s = sub(ray.o, v0);
    const double u = dot(s, p) * inv;
    if (!(u >= -margin)) return false;
    const V3 q = cross(s, e1);
    const double v = dot(ray.d, q) * inv;
    if (!(v >= -margin) || !(u + v <= 1.0 + margin)) return false;
    const double t = dot(e2, q) * inv;
    if (!(t > ray.tmin) || !(t <= ray.tmax)) return false;
    hit.t = t;
    hit.u = u;
    hit.v = v;
    return true;
}

// Slab test of a box grown so that no hit intersect64 can report inside it is lost: a triangle
// grown by margin m reaches 2m of its extent beyond its box; 1e-6 of the box's largest extent and
// 1e-9 of its coordinates' magnitude cover double rounding with a wide berth (only a ray within
// ~1e-9 rad of a triangle's plane could carry a larger t error than that).
bool boxInterval(glm::vec3 lo, glm::vec3 hi, const Ray64& ray, double margin, double tcap, double& tnear) {
    const V3 l = toV3(lo), h = toV3(hi);
    const double extent = std::max({h.x - l.x, h.y - l.y, h.z - l.z});
    const double magnitude = std::max({std::abs(l.x), std::abs(l.y), std::abs(l.z), std::abs(h.x), std::abs(h.y), std::abs(h.z)});
    const double pad = (1e-6 + 2.0 * std::max(margin, 0.0)) * extent + 1e-9 * magnitude + 1e-30;
    double t0 = ray.tmin, t1 = tcap;
    const double o[3] = {ray.o.x, ray.o.y, ray.o.z}, d[3] = {ray.d.x, ray.d.y, ray.d.z};
    const double bl[3] = {l.x - pad, l.y - pad, l.z - pad}, bh[3] = {h.x + pad, h.y + pad, h.z + pad};
    for (int a = 0; a < 3; ++a) {
        if (d[a] == 0.0) {
            if (o[a] < bl[a] || o[a] > bh[a]) return false;
            continue;
        }
        // Division, not a reciprocal: never 0 * inf.
        double ta = (bl[a] - o[a]) / d[a], tb = (bh[a] - o[a]) / d[a];
        if (ta > tb) std::swap(ta, tb);
        t0 = std::max(t0, ta);
        t1 = std::min(t1, tb);
    }
    tnear = t0;
    return t0 <= t1;
}

template <class LeafFn>
void traverse(const Bvh& bvh, const Ray64& ray, double margin, const double& tcap, LeafFn&& visitLeaf) {
    if (bvh.root == gpu::kInvalid) return;
    struct Entry {
        uint32_t ref;
        double tnear;
    };
    std::vector<Entry> stack{{bvh.root, -std::numeric_limits<double>::infinity()}};
    while (!stack.empty()) {
        const Entry e = stack.back();
        stack.pop_back();
        if (e.tnear > tcap) continue; // a closer hit was found since this entry was pushed
        if (e.ref & gpu::kLeafBit) {
            if (!visitLeaf(bvh.leaves[e.ref & ~gpu::kLeafBit])) return;
            continue;
        }
        const gpu::BvhNode& n = bvh.nodes[e.ref];
        double tl = 0.0, tr = 0.0;
        const bool hl = boxInterval(n.lmin, n.lmax, ray, margin, tcap, tl);
        const bool hr = boxInterval(n.rmin, n.rmax, ray, margin, tcap, tr);
        // Nearer child on top of the stack.
        if (hl && hr && tl < tr) { stack.push_back({n.right, tr}); stack.push_back({n.left, tl}); }
        else {
            if (hl) stack.push_back({n.left, tl});
            if (hr) stack.push_back({n.right, tr});
        }
    }
}

} // namespace

bool intersectTriangle(const gpu::Triangle& tri, const gpu::Ray& ray, double margin, RefHit& hit) {
    return intersect64(tri, toRay64(ray), margin, hit);
}

namespace {

struct AcceptAll {
    bool operator()(uint32_t, const RefHit&) const { return true; }
};

template <class Accept>
RefHit closestScan(const std::vector<gpu::Triangle>& tris, const gpu::Ray& ray, const Accept& accept, double margin) {
    const Ray64 r = toRay64(ray);
    RefHit best;
    best.t = std::numeric_limits<double>::infinity();
    for (size_t i = 0; i < tris.size(); ++i) {
        RefHit h;
        if (intersect64(tris[i], r, margin, h) && h.t < best.t && accept(uint32_t(i), h)) { best = h; best.prim = uint32_t(i); }
    }
    return best.prim == gpu::kInvalid ? RefHit{} : best;
}

template <class Accept>
bool anyScan(const std::vector<gpu::Triangle>& tris, const gpu::Ray& ray, const Accept& accept, double margin) {
    const Ray64 r = toRay64(ray);
    RefHit h;
    for (size_t i = 0; i < tris.size(); ++i)
        if (intersect64(tris[i], r, margin, h) && accept(uint32_t(i), h)) return true;
    return false;
}

template <class Accept>
RefHit closestTraverse(const Bvh& bvh, const std::vector<gpu::Triangle>& tris, const gpu::Ray& ray, const Accept& accept,
                       double margin) {
    const Ray64 r = toRay64(ray);
    RefHit best;
    double tcap = r.tmax;
    traverse(bvh, r, margin, tcap, [&](const gpu::BvhLeaf& leaf) {
        for (uint32_t i = leaf.first; i < leaf.first + leaf.count; ++i) {
            const uint32_t prim = bvh.primIndices[i];
            RefHit h;
            if (!intersect64(tris[prim], r, margin, h)) continue;
            // Ties go to the lowest triangle index, as in the brute-force scan.
            if (best.prim == gpu::kInvalid || h.t < best.t || (h.t == best.t && prim < best.prim)) {
                if (!accept(prim, h)) continue;
                best = h;
                best.prim = prim;
                tcap = h.t;
            }
        }
        return true;
    });
    return best;
}

template <class Accept>
bool anyTraverse(const Bvh& bvh, const std::vector<gpu::Triangle>& tris, const gpu::Ray& ray, const Accept& accept,
                 double margin) {
    const Ray64 r = toRay64(ray);
    bool found = false;
    const double tcap = r.tmax;
    traverse(bvh, r, margin, tcap, [&](const gpu::BvhLeaf& leaf) {
        RefHit h;
        for (uint32_t i = leaf.first; i < leaf.first + leaf.count; ++i) {
            const uint32_t prim = bvh.primIndices[i];
            if (intersect64(tris[prim], r, margin, h) && accept(prim, h)) { found = true; return false; }
        }
        return true;
    });
    return found;
}

} // namespace

RefHit closestHit(const std::vector<gpu::Triangle>& tris, const gpu::Ray& ray, double margin) {
    return closestScan(tris, ray, AcceptAll{}, margin);
}

bool anyHit(const std::vector<gpu::Triangle>& tris, const gpu::Ray& ray, double margin) {
    return anyScan(tris, ray, AcceptAll{}, margin);
}

RefHit closestHitBvh(const Bvh& bvh, const std::vector<gpu::Triangle>& tris, const gpu::Ray& ray, double margin) {
    return closestTraverse(bvh, tris, ray, AcceptAll{}, margin);
}

bool anyHitBvh(const Bvh& bvh, const std::vector<gpu::Triangle>& tris, const gpu::Ray& ray, double margin) {
    return anyTraverse(bvh, tris, ray, AcceptAll{}, margin);
}

RefHit closestHit(const std::vector<gpu::Triangle>& tris, const gpu::Ray& ray, const HitFilter& accept, double margin) {
    return closestScan(tris, ray, accept, margin);
}

bool anyHit(const std::vector<gpu::Triangle>& tris, const gpu::Ray& ray, const HitFilter& accept, double margin) {
    return anyScan(tris, ray, accept, margin);
}

RefHit closestHitBvh(const Bvh& bvh, const std::vector<gpu::Triangle>& tris, const gpu::Ray& ray, const HitFilter& accept,
                     double margin) {
    return closestTraverse(bvh, tris, ray, accept, margin);
}

bool anyHitBvh(const Bvh& bvh, const std::vector<gpu::Triangle>& tris, const gpu::Ray& ray, const HitFilter& accept,
               double margin) {
    return anyTraverse(bvh, tris, ray, accept, margin);
}

} // namespace canopy::reference
