// Re-centring a scene about another origin (the rule and its threshold: scene_pose.h, beside
// kOriginKeptWithin). Import keeps what it needs (SceneRecentring: each corner's rounding
// residual, so that origin + stored + residual is the world position in double); the frame
// session asks recentreFor which origin the camera wants, and re-expresses the triangles and
// lights about it (reexpressTriangles, reexpressLights) before it uploads them and builds the
// tree again.
#pragma once
#include <vector>
#include <glm/glm.hpp>
#include "scene.h"

namespace canopy {

/// The detail scale s from every triangle's extent (its corners' largest axis span): the smallest
/// power of two at least the median extent; 0 where no extent is positive and finite. Reorders
/// `extents`.
double detailScale(std::vector<float>& extents);

/// T = kOriginKeptWithin x s: how far (per axis) from the origin geometry stays precise.
double recentreThreshold(double scale);
/// q = T x kRecentreGridFraction: the grid a new origin is rounded to.
double recentreGrid(double scale);

/// Whether world bounds [lo, hi] reach farther than T from `origin` in some axis (the scene then
/// keeps its re-centring data). False for scale 0 or empty bounds.
bool reachesBeyondThreshold(const glm::dvec3& lo, const glm::dvec3& hi, const glm::dvec3& origin, double scale);

/// A corner's rounding residual: `relative` (the world position less the origin, in double) less
/// its float.
glm::vec3 residualOf(const glm::dvec3& relative);

/// The scene re-centres at all (import kept its data).
bool canRecentre(const Scene& scene);

/// The origin the scene wants for a camera whose eye is at `eye` (world units) while its
/// coordinates are relative to `centre`: `centre` itself while the point of the scene's world
/// bounds nearest the eye lies within T of it in every axis (and for a scene that cannot
/// re-centre), else that point rounded to a multiple of q in each axis.
glm::dvec3 recentreFor(const Scene& scene, const glm::dvec3& centre, const glm::dvec3& eye);

/// The scene's triangles relative to `centre` (each corner: scene.origin - centre + stored +
/// residual in double, rounded to float once); equal to scene.triangles where centre is the
/// scene's origin. Needs canRecentre, or centre == scene.origin.
void reexpressTriangles(const Scene& scene, const glm::dvec3& centre, std::vector<gpu::Triangle>& out);
/// The scene's lights at rest relative to `centre` (positions as the triangles; directions stay).
void reexpressLights(const Scene& scene, const glm::dvec3& centre, std::vector<gpu::Light>& out);

/// A copy of the scene with its origin moved to `centre`: triangles, lights and bounds
/// re-expressed (the CPU reference of a re-centred frame, tests). The residuals are those about
/// the new origin, so the copy can re-centre again.
Scene recentredScene(const Scene& scene, const glm::dvec3& centre);

} // namespace canopy
