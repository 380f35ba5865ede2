// Double-precision ray queries: the oracle every GPU traversal is checked against.
#pragma once
#include <cstdint>
#include <functional>
#include <vector>
#include "../../shaders/shared/gpu_layout.h"

namespace canopy::reference {

struct RefHit {
    uint32_t prim = gpu::kInvalid; ///< kInvalid on a miss
    double t = 0.0, u = 0.0, v = 0.0;
};

/// Closest hit over all triangles, in double precision, t in (tmin, tmax].
/// margin > 0 grows every triangle by that much in barycentric terms, margin < 0 shrinks it:
/// a ray whose answer differs between margin +e and -e passes within e of an edge (a tie).
RefHit closestHit(const std::vector<gpu::Triangle>& tris, const gpu::Ray& ray, double margin = 0.0);

/// Any hit in (tmin, tmax]; true when the segment is blocked.
bool anyHit(const std::vector<gpu::Triangle>& tris, const gpu::Ray& ray, double margin = 0.0);

/// Double-precision test of one triangle; fills t,u,v and returns true on a hit in (tmin, tmax].
bool intersectTriangle(const gpu::Triangle& tri, const gpu::Ray& ray, double margin, RefHit& hit);

struct Bvh;
/// The same answers as closestHit/anyHit, accelerated by a reference BVH whose boxes are tested
/// conservatively (so the answer equals brute force); for large scenes in tests.
RefHit closestHitBvh(const Bvh& bvh, const std::vector<gpu::Triangle>& tris, const gpu::Ray& ray, double margin = 0.0);
bool anyHitBvh(const Bvh& bvh, const std::vector<gpu::Triangle>& tris, const gpu::Ray& ray, double margin = 0.0);

/// Decides whether a candidate hit counts (alpha mask, back-face culling): a rejected candidate
/// is skipped as if its triangle were not there, so the query goes on to the next one.
using HitFilter = std::function<bool(uint32_t prim, const RefHit& hit)>;
/// The queries above with a filter: the closest accepted hit, whether any accepted hit exists.
RefHit closestHit(const std::vector<gpu::Triangle>& tris, const gpu::Ray& ray, const HitFilter& accept, double margin = 0.0);
bool anyHit(const std::vector<gpu::Triangle>& tris, const gpu::Ray& ray, const HitFilter& accept, double margin = 0.0);
RefHit closestHitBvh(const Bvh& bvh, const std::vector<gpu::Triangle>& tris, const gpu::Ray& ray, const HitFilter& accept,
                     double margin = 0.0);
bool anyHitBvh(const Bvh& bvh, const std::vector<gpu::Triangle>& tris, const gpu::Ray& ray, const HitFilter& accept,
               double margin = 0.0);

} // namespace canopy::reference
