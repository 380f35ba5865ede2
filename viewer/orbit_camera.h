// The viewer's mouse camera, as pure functions of a pose (free of any window system so that tests
// drive them directly): orbit about a pivot, pan in the view plane, dolly toward the point under
// the cursor, and the ray through a pixel by DESIGN.md's camera model. Angles in radians, cursor
// motion in pixels of the render area.
#pragma once
#include <optional>
#include <glm/glm.hpp>
#include "engine/frame/camera.h"

namespace canopy::viewer {

inline constexpr float kOrbitRadiansPerPixel = 0.005f;
inline constexpr float kDollyPerStep = 0.8f;       ///< one wheel step toward the point: its distance times this
inline constexpr float kMinViewAngleDegrees = 1.0f; ///< orbiting stops this short of looking along up

/// Turns the whole camera (eye and target) about `pivot`: by `yaw` about the pose's up, then by
/// `pitch` about the camera's right axis (lowering the view's elevation), clamped to keep the view
/// kMinViewAngleDegrees away from straight up or down. A positive yaw (cursor moving right) turns the scene to the right
/// under a fixed camera, i.e. the camera to the left about the pivot.
CameraPose orbit(const CameraPose& pose, glm::vec3 pivot, float yaw, float pitch);
/// orbit for a drag of `pixels` (x right, y down).
CameraPose orbitDrag(const CameraPose& pose, glm::vec3 pivot, glm::vec2 pixels);

/// Moves eye and target in the view plane so that points at `depth` along the view direction
/// follow the cursor: a drag of `pixels` (x right, y down) in a render area `height` pixels high.
/// Returns the translation in `moved` when given (the pivot goes along).
CameraPose pan(const CameraPose& pose, glm::vec2 pixels, uint32_t height, float depth, glm::vec3* moved = nullptr);

/// Moves eye and target by the same translation, along the line from the eye to `point`: `steps`
/// wheel steps bring the eye to kDollyPerStep^steps of its distance from it (negative: away). The
/// point stays under the same pixel.
CameraPose dollyToward(const CameraPose& pose, glm::vec3 point, float steps);

/// The direction (unit) of the primary ray through the centre of pixel (x, y) of a width x height
/// image: DESIGN.md's camera model.
glm::vec3 pixelRay(const CameraPose& pose, float x, float y, uint32_t width, uint32_t height);

/// Depth of `point` along the pose's view direction (for pan).
float depthAlongView(const CameraPose& pose, glm::vec3 point);

} // namespace canopy::viewer
