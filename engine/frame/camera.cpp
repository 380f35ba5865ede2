#include "camera.h"
#include "camera_fit.h"
#include <algorithm>
#include <cmath>
#include "core/error.h"
#include "scene/scene_recentre.h"

namespace canopy {

gpu::CameraGpu cameraToGpu(const CameraPose& pose, uint32_t width, uint32_t height, const glm::dvec3& origin) {
    // Relative to the origin first (in double), then in float as the scene's coordinates are; the
    // eye's rounding residual kept beside it (eyeLow) and the view direction taken in double, so
    // that a camera far from `origin` keeps its place and aim for the session to re-centre on.
    const glm::dvec3 eyeRelative = pose.eye - origin;
    const glm::vec3 eye = glm::vec3(eyeRelative), target = glm::vec3(pose.target - origin);
    // The float difference (as ever, so that images keep their bits) where its rounding, up to
    // reach x 2^-24, is at most 2^-12 of the view's length (a quarter pixel of a 1080p view at 50
    // degrees). Else (a camera far from the origin, that the session re-centres about) the
    // difference in double.
    glm::vec3 view = target - eye;
    const double reach = std::max(glm::length(eyeRelative), glm::length(pose.target - origin));
    if (reach > 4096.0 * glm::length(pose.target - pose.eye)) view = glm::vec3(pose.target - pose.eye);
    if (!(glm::length(view) > 0.0f)) throw Error("camera: eye and target are the same point");
    glm::vec3 forward = glm::normalize(view);
    glm::vec3 side = glm::cross(forward, pose.up);
    if (!(glm::length(side) > 1e-6f * glm::length(pose.up))) throw Error("camera: up is parallel to the view direction");
    gpu::CameraGpu c{};
    if (pose.orthographic) {
        if (!(std::isfinite(pose.xmag) && std::isfinite(pose.ymag) && pose.xmag != 0.0f && pose.ymag != 0.0f))
            throw Error("camera: orthographic xmag and ymag must be finite and not zero");
        if (!(std::isfinite(pose.znear) && pose.znear >= 0.0f)) throw Error("camera: orthographic znear must be >= 0");
        c.orthographic = 1;
        c.xmag = pose.xmag;
        c.ymag = pose.ymag;
        c.znear = pose.znear;
    } else {
        if (!(pose.fovDegrees > 0.0f && pose.fovDegrees < 180.0f))
            throw Error("camera: field of view " + std::to_string(pose.fovDegrees) + " is not in (0, 180) degrees");
        c.tanHalfFov = std::tan(glm::radians(pose.fovDegrees) * 0.5f);
    }
    c.eye = eye;
    c.eyeLow = residualOf(eyeRelative);
    c.forward = forward;
    c.right = glm::normalize(side);
    c.up = glm::normalize(glm::cross(c.right, forward));
    c.aspect = float(width) / float(height);
    c.width = width;
    c.height = height;
    return c;
}

glm::dvec3 cameraEye(const gpu::CameraGpu& camera, const glm::dvec3& origin) {
    return origin + (glm::dvec3(camera.eye) + glm::dvec3(camera.eyeLow));
}

gpu::CameraGpu cameraAbout(const gpu::CameraGpu& camera, const glm::dvec3& from, const glm::dvec3& to) {
    if (from == to) return camera;
    gpu::CameraGpu c = camera;
    const glm::dvec3 eye = (from - to) + (glm::dvec3(camera.eye) + glm::dvec3(camera.eyeLow));
    c.eye = glm::vec3(eye);
    c.eyeLow = residualOf(eye);
    return c;
}

CameraPose defaultFraming(const Scene& scene) {
    // The framing in the scene's own coordinates, then placed in the world in double.
    CameraPose pose = framingOfBounds({scene.boundsMin, scene.boundsMax});
    pose.target += scene.origin;
    pose.eye += scene.origin;
    return pose;
}

CameraPose poseFromSceneCamera(const SceneCamera& camera) {
    CameraPose pose;
    pose.eye = camera.eye;
    pose.target = camera.eye + glm::dvec3(camera.forward);
    pose.up = camera.up;
    pose.fovDegrees = camera.orthographic ? 45.0f : glm::degrees(camera.yfov);
    pose.orthographic = camera.orthographic;
    pose.xmag = camera.xmag;
    pose.ymag = camera.ymag;
    pose.znear = camera.znear;
    return pose;
}

} // namespace canopy
