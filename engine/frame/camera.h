// DESIGN.md's camera model: eye, target, up, vertical field of view; converted to the GPU
// form with forward, right and re-orthogonalised up.
#pragma once
#include <glm/glm.hpp>
#include "scene/scene.h"
#include "shaders/shared/gpu_layout.h"

namespace canopy {

struct CameraPose {
    glm::vec3 eye{0.0f, 0.0f, 1.0f};
    glm::vec3 target{0.0f};
    glm::vec3 up{0.0f, 1.0f, 0.0f};
    float fovDegrees = 45.0f; ///< vertical
};

/// Throws canopy::Error when eye == target or up is parallel to the view direction.
gpu::CameraGpu cameraToGpu(const CameraPose& pose, uint32_t width, uint32_t height);

/// The framing that shows the whole scene: eye = c + normalize(0.6, 0.45, 1.0) * r * 2.6 looking
/// at c with a 45 degree field of view (c, r: centre and half diagonal of the scene bounds).
CameraPose defaultFraming(const Scene& scene);

/// A glTF perspective camera as a pose (target one unit ahead).
CameraPose poseFromSceneCamera(const SceneCamera& camera);

} // namespace canopy
