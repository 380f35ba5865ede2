// Seeded ray sets for traversal tests: coherent eye rays, incoherent random rays, rays that
// start inside the scene, axis-parallel rays.
#pragma once
#include <cstdint>
#include <string>
#include <vector>
#include "engine/scene/scene.h"

namespace canopy::test {

enum class RayKind { Eye, Random, Inside, AxisParallel };

/// One triangle (-1,-1,5), (1,-1,5), (0,1,5) facing the origin, for the traversals' smallest cases.
Scene oneTriangleScene();

/// count rays of one kind for the scene, reproducible from the seed.
std::vector<gpu::Ray> makeRays(const Scene& scene, RayKind kind, uint32_t count, uint32_t seed);

/// Result of checking GPU hits against the double-precision oracle.
struct HitComparison {
    uint32_t rays = 0, hits = 0, mismatches = 0, ties = 0;
    uint32_t originTies = 0; ///< of the ties: GPU hits at t within float rounding of 0 (a ray that starts on a surface)
    std::string firstMismatch;
};

/// closest == true: same triangle and t within relTol relative, plus 16 ulps of the largest
/// coordinate of the ray origin and triangle (ties excepted: rays whose answer
/// changes when triangles grow or shrink by a barycentric margin, or two triangles at the same t).
/// closest == false: occluded or not must agree (ties excepted as above).
HitComparison compareWithOracle(const Scene& scene, const std::vector<gpu::Ray>& rays,
                                const std::vector<gpu::Hit>& gpuHits, bool closest, double relTol = 1e-5,
                                double tieMargin = 1e-6);

/// Rays whose hit differs from the stack traversal's: another triangle or another t, except where
/// two triangles are hit at exactly the same t and the traversal order picks one. `first`
/// describes the first such ray.
uint32_t differencesFromStack(const std::vector<gpu::Hit>& stack, const std::vector<gpu::Hit>& other, std::string& first);

} // namespace canopy::test
