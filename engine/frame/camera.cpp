#include "camera.h"
#include "camera_fit.h"
#include <cmath>
#include "core/error.h"

namespace canopy {

gpu::CameraGpu cameraToGpu(const CameraPose& pose, uint32_t width, uint32_t height) {
    glm::vec3 view = pose.target - pose.eye;
    if (!(glm::length(view) > 0.0f)) throw Error("camera: eye and target are the same point");
    glm::vec3 forward = glm::normalize(view);
    glm::vec3 side = glm::cross(forward, pose.up);
    if (!(glm::length(side) > 1e-6f * glm::length(pose.up))) throw Error("camera: up is parallel to the view direction");
    if (!(pose.fovDegrees > 0.0f && pose.fovDegrees < 180.0f))
        throw Error("camera: field of view " + std::to_string(pose.fovDegrees) + " is not in (0, 180) degrees");
    gpu::CameraGpu c{};
    c.eye = pose.eye;
    c.forward = forward;
    c.right = glm::normalize(side);
    c.up = glm::normalize(glm::cross(c.right, forward));
    c.tanHalfFov = std::tan(glm::radians(pose.fovDegrees) * 0.5f);
    c.aspect = float(width) / float(height);
    c.width = width;
    c.height = height;
    return c;
}

CameraPose defaultFraming(const Scene& scene) { return framingOfBounds({scene.boundsMin, scene.boundsMax}); }

CameraPose poseFromSceneCamera(const SceneCamera& camera) {
    CameraPose pose;
    pose.eye = camera.eye;
    pose.target = camera.eye + camera.forward;
    pose.up = camera.up;
    pose.fovDegrees = glm::degrees(camera.yfov);
    return pose;
}

} // namespace canopy
