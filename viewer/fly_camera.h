// The viewer's fly-through camera, free of any window system so that tests drive it directly:
// an eye, yaw and pitch about the pose's up vector, a speed in scene units per second.
#pragma once
#include <glm/glm.hpp>
#include "engine/frame/camera.h"

namespace canopy::viewer {

/// What the keys and the mouse asked for since the last frame.
struct FlyInput {
    bool forward = false, back = false, left = false, right = false; ///< W S A D
    bool down = false, up = false;                                   ///< Q E (along the pose's up)
    bool run = false;                                                ///< Shift
    glm::vec2 look{0.0f};  ///< cursor motion in pixels while the right button is held
    float wheel = 0.0f;    ///< scroll steps (speed up / down)
};

struct FlyCamera {
    glm::dvec3 eye{0.0};                ///< world units, in double (a scene far from the world origin)
    glm::vec3 up{0.0f, 1.0f, 0.0f};     ///< the pose's up (the axis of yaw), unit length
    glm::vec3 ahead{0.0f, 0.0f, -1.0f}; ///< yaw 0: the pose's view direction without its pitch
    glm::vec3 side{1.0f, 0.0f, 0.0f};   ///< yaw +90 degrees
    float yaw = 0.0f, pitch = 0.0f;     ///< radians
    float fovDegrees = 45.0f;
    float focus = 1.0f;                 ///< distance from eye to target
    float speed = 1.0f;                 ///< scene units per second (walking)
};

inline constexpr float kLookRadiansPerPixel = 0.003f;
inline constexpr float kRunFactor = 5.0f;        ///< Shift
inline constexpr float kWheelFactor = 1.25f;     ///< speed per scroll step
inline constexpr float kMaxPitchDegrees = 89.0f; ///< never straight along up (the pose would degenerate)

/// The camera that sees what `pose` sees (yaw 0; pitch from the view direction and up).
FlyCamera flyFromPose(const CameraPose& pose, float speed);
/// The pose: eye, target = eye + focus * forward, up, fov.
CameraPose poseOf(const FlyCamera& camera);
glm::vec3 forwardOf(const FlyCamera& camera);

/// Moves by `local` (right, up, forward in scene units) and turns by yaw/pitch (radians).
void moveFly(FlyCamera& camera, glm::vec3 local, float yaw, float pitch);
/// One frame of input over dt seconds; returns whether the pose changed.
bool updateFly(FlyCamera& camera, const FlyInput& input, float dt);

/// A walking speed for a scene: half its bounding radius per second.
float defaultFlySpeed(const Scene& scene);

} // namespace canopy::viewer
