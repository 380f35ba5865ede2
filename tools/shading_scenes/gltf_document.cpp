#include "gltf_document.h"
#include <glm/gtc/quaternion.hpp>
#include "tools/fixtures/base64.h"

namespace shading_scenes {

std::string base64(const std::vector<uint8_t>& bytes) { return canopy::fixtures::base64(bytes); }

json dvec(glm::dvec3 v) { return json::array({v.x, v.y, v.z}); }

// The rotation whose -Z looks from `eye` at `target` with +Y as close to `up` as it goes, as a
// glTF quaternion [x, y, z, w]. Used for cameras, spot and directional lights.
json lookRotation(glm::dvec3 eye, glm::dvec3 target, glm::dvec3 up) {
    glm::dvec3 f = glm::normalize(target - eye);
    glm::dvec3 r = glm::normalize(glm::cross(f, up));
    glm::dvec3 u = glm::cross(r, f);
    glm::dmat3 m(r, u, -f); // columns: local X, Y, Z in world space
    glm::dquat q = glm::normalize(glm::quat_cast(m));
    if (q.w < 0) q = -q;
    return json::array({q.x, q.y, q.z, q.w});
}

json axisRotation(glm::dvec3 axis, double angle) {
    glm::dquat q = glm::angleAxis(angle, glm::normalize(axis));
    return json::array({q.x, q.y, q.z, q.w});
}

} // namespace shading_scenes
