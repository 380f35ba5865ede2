// The frame's camera: DESIGN.md's model (eye, target, up, vertical field of view) or a glTF
// orthographic camera (xmag, ymag, znear), in world units and double precision; converted to the
// GPU form (forward, right, re-orthogonalised up) relative to the scene's origin
// (Scene::origin), in float. The rays of both: shaders/shared/camera_ray.h.
#pragma once
#include <glm/glm.hpp>
#include "scene/scene.h"
#include "shaders/shared/gpu_layout.h"

namespace canopy {

struct CameraPose {
    glm::dvec3 eye{0.0, 0.0, 1.0};   ///< world units
    glm::dvec3 target{0.0};          ///< world units
    glm::vec3 up{0.0f, 1.0f, 0.0f};
    float fovDegrees = 45.0f;        ///< vertical (perspective)
    bool orthographic = false;       ///< parallel rays along the view direction
    float xmag = 1.0f, ymag = 1.0f;  ///< orthographic: the view's half-width and half-height
    float znear = 0.0f;              ///< orthographic: the rays start this far ahead of the eye
};

/// Throws canopy::Error when eye == target, up is parallel to the view direction, the field of
/// view is outside (0, 180) degrees or an orthographic xmag/ymag is zero or not finite. `origin`:
/// the scene's (the GPU form's positions are relative to it).
gpu::CameraGpu cameraToGpu(const CameraPose& pose, uint32_t width, uint32_t height, const glm::dvec3& origin = glm::dvec3(0.0));

/// The camera's eye in world units: `origin` (the one it was made for) + eye + eyeLow, in double.
glm::dvec3 cameraEye(const gpu::CameraGpu& camera, const glm::dvec3& origin);

/// The camera made for origin `from` re-expressed about origin `to` (its eye and eyeLow; the axes
/// are directions and stay). The camera itself where the two are the same.
gpu::CameraGpu cameraAbout(const gpu::CameraGpu& camera, const glm::dvec3& from, const glm::dvec3& to);

/// The framing that shows the whole scene: eye = c + normalize(0.6, 0.45, 1.0) * r * 2.6 looking
/// at c with a 45 degree field of view (c, r: centre and half diagonal of the scene bounds).
CameraPose defaultFraming(const Scene& scene);

/// A glTF camera as a pose (target one unit ahead), perspective or orthographic.
CameraPose poseFromSceneCamera(const SceneCamera& camera);

} // namespace canopy
