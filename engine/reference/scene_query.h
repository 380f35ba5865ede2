// Closest-hit and any-hit queries over a whole scene for the CPU reference of docs/shading.md:
// the double-precision oracle (brute_force.h) over a reference BVH, with every candidate passed
// through the triangle's flags (alpha mask, single-sided culling) as each GPU traversal does; plus
// the per-triangle attributes at a hit (uv, vertex colour) that the alpha test and the shading read.
#pragma once
#include <cstdint>
#include <glm/glm.hpp>
#include "reference/brute_force.h"
#include "reference/cpu_lbvh.h"
#include "scene/scene.h"

namespace canopy::reference {

/// A scene and its reference BVH (the LBVH of cpu_lbvh.h, default options), for many queries.
/// Holds a pointer: the scene must outlive it.
struct CpuScene {
    const Scene* scene = nullptr;
    Bvh bvh;
    std::vector<gpu::EmissiveTriangle> emissive; ///< emissiveLightTable(scene): the sampled emissive triangles
};
CpuScene prepareCpuScene(const Scene& scene);

/// Texture coordinates of set `texCoord` (0 or 1) at barycentrics u, v of triangle `prim`;
/// (0, 0) where the scene has no such set.
glm::vec2 hitUv(const Scene& scene, uint32_t texCoord, uint32_t prim, float u, float v);
/// Interpolated COLOR_0 (linear RGBA); (1, 1, 1, 1) where the scene has none.
glm::vec4 hitColor(const Scene& scene, uint32_t prim, float u, float v);
/// baseColor.a * tex(baseColorTexture, level 0).a * vc.a: what kTriangleAlphaMask compares with alphaCutoff.
float maskAlpha(const Scene& scene, uint32_t prim, float u, float v);

/// Whether a ray of direction `dir` may hit triangle `prim` at u, v: false for a kTriangleCullBack
/// triangle seen from its back (dot(cross(v1 - v0, v2 - v0), dir) >= 0) and for a kTriangleAlphaMask
/// triangle whose alpha is below the material's alphaCutoff.
bool acceptsHit(const Scene& scene, uint32_t prim, glm::vec3 dir, float u, float v);

/// The closest accepted hit in (tmin, tmax], t, u, v cast to float; prim = kInvalid on a miss.
gpu::Hit closestHitScene(const CpuScene& scene, const gpu::Ray& ray);

/// A kTriangleShadowTransmit surface's transmittance for a shadow ray of direction `dir` at u, v
/// (docs/shading.md "Shadow rays"; surface.glsl's surfaceTransmittance, operation for operation).
glm::vec3 surfaceTransmittance(const Scene& scene, uint32_t prim, glm::vec3 dir, float u, float v);

/// A shadow ray: blocked by an accepted hit that is not a kTriangleShadowTransmit surface letting
/// something through; else the product of the transmittances of those it crossed, kept as the GPU
/// keeps it (1 - T per channel in 21-bit fixed point, rounded after each product).
struct ShadowTrace {
    bool blocked = false;
    bool crossed = false;           ///< it crossed a kTriangleShadowTransmit surface
    glm::vec3 transmittance{1.0f};
};
ShadowTrace traceShadow(const CpuScene& scene, const gpu::Ray& ray);
/// traceShadow(...).blocked: whether a shadow ray is blocked.
bool anyHitScene(const CpuScene& scene, const gpu::Ray& ray);

} // namespace canopy::reference
