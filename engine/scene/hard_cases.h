// Hard-case scenes for watertightness and robustness tests (and for a tools/ program that writes
// them out). Each generator returns a canopy::Scene with its triangles in world space, bounds set,
// one default material, no lights (tracing needs none).
//
// Constructions followed (re-implemented here, no code copied):
// - Vulkan CTS vktRayTracingWatertightnessTests: a unit square of two triangles at z = -1, split
//   again and again at a random interior point whose depth is random in (-0.99, -0.01), until the
//   triangle count is reached; rays from above must all hit.
// - Embree tutorials/verify WatertightTest: a closed sphere far from the origin, e.g. at
//   (148376, 1234, -223423), rays from inside.
// - pbrt-v4 shapes_test TEST(Triangle, Watertight): rays aimed exactly at mesh vertices.
// - Woop, Benthin & Wald 2013, "Watertight Ray/Triangle Intersection" (JCGT 2(1)): the test these
//   scenes exercise; watertightness needs vertices shared bit for bit, so every mesh here is built
//   indexed and each vertex is rounded to float once.
#pragma once
#include <cstdint>
#include <vector>
#include <glm/glm.hpp>
#include "scene.h"

namespace canopy::hard {

/// An indexed triangle mesh in float (the form in which shared vertices are exact).
struct IndexedMesh {
    std::vector<glm::vec3> vertices;
    std::vector<glm::uvec3> faces;
};

/// Flattens a mesh into a scene (material 0, mesh 0) and sets the bounds.
Scene sceneFromMesh(const IndexedMesh& mesh);
/// Recomputes scene.boundsMin/Max from the triangles (zero when empty); adds a default material
/// (grey, double-sided) when there is none; computeFeatures (flags and features).
void finishScene(Scene& scene);

/// The CTS construction: a unit square [0,1]^2 of 2 triangles at z = -1, repeatedly splitting a
/// random triangle (seeded) at a random interior point with depth z in (-0.99, -0.01) into three,
/// until `triangleCount` triangles (even, 2..; 4..65536 in the CTS). The projection onto xy stays a
/// partition of the unit square, so every ray (x, y, 0) -> -z with 0 < x, y < 1 must hit.
IndexedMesh subdividedSquareMesh(uint32_t triangleCount, uint32_t seed);
Scene subdividedSquare(uint32_t triangleCount, uint32_t seed);

/// A closed icosphere (20 * 4^subdivisions triangles, shared vertices) around `center`, vertices
/// computed in double then rounded to float once. Choose radius so that the float mesh is not
/// degenerate at that distance from the origin.
IndexedMesh closedSphereMesh(glm::dvec3 center, double radius, uint32_t subdivisions);
Scene closedSphere(glm::dvec3 center, double radius, uint32_t subdivisions);

/// An axis-aligned box [lo, hi] as 12 triangles over 8 shared vertices.
IndexedMesh boxMesh(glm::vec3 lo, glm::vec3 hi);
Scene box(glm::vec3 lo, glm::vec3 hi);

/// A unit-cube soup of needle triangles (one edge ~1e-6 of the others), zero-area triangles
/// (collinear and coincident vertices) and ordinary triangles, `count` in all, seeded.
Scene needlesAndDegenerates(uint32_t count, uint32_t seed);

/// `count` triangles all with the same centroid (random orientations and sizes around it): every
/// Morton code equal.
Scene sharedCentroid(uint32_t count, glm::vec3 centroid, uint32_t seed);

/// A ground plane of half-size `groundHalf` (2 triangles at y = 0) and a tiny closed sphere of
/// radius `objectRadius` resting on it at the origin.
Scene groundPlaneWithTinyObject(float groundHalf, float objectRadius);

/// Small spheres of radius 1e-4 .. 1e6 (one per decade) strung along +x, each 3 radii past the last.
Scene wideExtents();

} // namespace canopy::hard
