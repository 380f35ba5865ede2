// Where a scene's float coordinates start (Scene::origin), and its cameras and lights at an
// animation pose: the glTF node's world matrix, composed in double (animation.h), gives a
// camera's eye and axes and a light's position and direction; positions are then stored
// relative to the scene's origin in float (lights) or kept in world units (cameras).
#pragma once
#include <vector>
#include <glm/glm.hpp>
#include "scene.h"

namespace canopy {

/// A scene whose centre lies within this many times its size g of the world origin keeps origin
/// 0: its float coordinates lose at most 10 bits against the scene at the origin (errors below
/// 2^-14 of its size, under a pixel of a 16384-pixel image), and its files render bit for bit as
/// they always did.
inline constexpr double kOriginKeptWithin = 1024.0;

/// Re-centring (engine/scene/scene_recentre.h; the frame session applies it). The same 10 bits,
/// measured against the scene's detail scale s instead of its size: s is the smallest power of two
/// at least the median triangle's extent (its corners' largest axis span, in double world units).
/// A float coordinate x stored relative to the origin errs by up to |x| 2^-24, so geometry within
/// T = kOriginKeptWithin x s of the origin (per axis) errs by at most 2^-14 s: 1/16384 of a
/// typical triangle, below what a render shows (silhouettes, depth and shadow terminators move by
/// far less than a pixel, as at the world origin). Geometry near the camera matters most, so the
/// session keeps the camera's nearest scene point within T of the origin:
/// - a scene keeps re-centring data (SceneRecentring, 36 bytes a triangle) only when some vertex
///   lies farther than T from its import origin; any other scene is already precise everywhere;
/// - when the point of the scene's world bounds nearest the eye lies farther than T from the
///   current origin in some axis, the origin moves to that point rounded to a multiple of
///   q = T / 16 (kRecentreGridFraction) in each axis: afterwards the eye's point is within q / 2 =
///   T / 32 of it, so the camera must travel about T again before the next re-centring, and a
///   model moved by a multiple of q stores the same floats about its new origin as at the world one.
/// Bounds, not the eye itself: a camera in the empty space beyond the scene never re-centres again
/// and again, since the point it would re-centre on stays put.
inline constexpr double kRecentreGridFraction = 1.0 / 16.0;

/// The origin for a scene whose vertices span [lo, hi] in world units (double): 0 when the bounds'
/// centre c lies within kOriginKeptWithin * g of the world origin in every axis (g: the smallest
/// power of two at least the bounds' largest extent, 1 for a point), else c rounded to a multiple
/// of g in each axis. So stored coordinates stay within about 1024 times the scene's size, and a
/// scene moved by a multiple of g stores the same floats. Empty bounds (lo > hi): 0.
glm::dvec3 chooseOrigin(const glm::dvec3& lo, const glm::dvec3& hi);

/// A camera's eye, forward (-Z) and up (+Y) from its node's world matrix; false where the matrix
/// kills an axis (zero scale).
bool placeCamera(SceneCamera& camera, const glm::dmat4& world);

/// A light's position (relative to `origin`) and direction (-Z) from its node's world matrix;
/// false where the direction does not survive the matrix (the direction is then left as it was).
bool placeLight(gpu::Light& light, const glm::dmat4& world, const glm::dvec3& origin);

/// Scene camera `index` at `pose` (evaluatePose): the rest camera where its node does not move.
SceneCamera posedCamera(const Scene& scene, size_t index, const AnimationPose& pose);

/// The scene's lights at `pose` into `out` (resized): those on moving nodes placed by their
/// node's world matrix, the others as imported.
void posedLights(const Scene& scene, const AnimationPose& pose, std::vector<gpu::Light>& out);
/// The same about another origin: `rest` the scene's lights at rest relative to `origin`
/// (reexpressLights, scene_recentre.h), those on moving nodes placed relative to `origin`.
void posedLights(const Scene& scene, const AnimationPose& pose, const std::vector<gpu::Light>& rest, const glm::dvec3& origin,
                 std::vector<gpu::Light>& out);

/// Whether anything of the scene moves with its animations: triangles (Scene::animated), a
/// light or a camera.
bool sceneMoves(const Scene& scene);

} // namespace canopy
