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

/// Whether anything of the scene moves with its animations: triangles (Scene::animated), a
/// light or a camera.
bool sceneMoves(const Scene& scene);

} // namespace canopy
