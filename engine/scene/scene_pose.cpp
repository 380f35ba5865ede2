#include "scene_pose.h"
#include <algorithm>
#include <cmath>

namespace canopy {

glm::dvec3 chooseOrigin(const glm::dvec3& lo, const glm::dvec3& hi) {
    if (!(lo.x <= hi.x && lo.y <= hi.y && lo.z <= hi.z)) return glm::dvec3(0.0);
    const glm::dvec3 size = hi - lo, centre = (lo + hi) * 0.5;
    const double extent = std::max(size.x, std::max(size.y, size.z));
    const double g = extent > 0.0 ? std::exp2(std::ceil(std::log2(extent))) : 1.0;
    const double near = kOriginKeptWithin * g;
    if (std::abs(centre.x) <= near && std::abs(centre.y) <= near && std::abs(centre.z) <= near)
        return glm::dvec3(0.0);
    return glm::round(centre / g) * g;
}

// World direction of the node's local axis, normalised; false when the transform kills it.
static bool axis(const glm::dmat4& world, glm::dvec3 localAxis, glm::vec3& out) {
    glm::dvec3 d = glm::dvec3(world * glm::dvec4(localAxis, 0.0));
    double len = glm::length(d);
    if (!(len > 1e-300) || !std::isfinite(len)) return false;
    out = glm::vec3(d / len);
    return true;
}

bool placeCamera(SceneCamera& camera, const glm::dmat4& world) {
    camera.eye = glm::dvec3(world[3]);
    return axis(world, {0, 0, -1}, camera.forward) && axis(world, {0, 1, 0}, camera.up);
}

bool placeLight(gpu::Light& light, const glm::dmat4& world, const glm::dvec3& origin) {
    light.position = glm::vec3(glm::dvec3(world[3]) - origin);
    return axis(world, {0, 0, -1}, light.direction);
}

SceneCamera posedCamera(const Scene& scene, size_t index, const AnimationPose& pose) {
    SceneCamera c = scene.cameras.at(index);
    if (c.animated && c.node >= 0 && size_t(c.node) < pose.world.size()) {
        SceneCamera posed = c;
        if (placeCamera(posed, pose.world[size_t(c.node)])) return posed; // a degenerate pose keeps the rest camera
    }
    return c;
}

void posedLights(const Scene& scene, const AnimationPose& pose, std::vector<gpu::Light>& out) {
    posedLights(scene, pose, scene.lights, scene.origin, out);
}

void posedLights(const Scene& scene, const AnimationPose& pose, const std::vector<gpu::Light>& rest, const glm::dvec3& origin,
                 std::vector<gpu::Light>& out) {
    out = rest;
    if (!scene.animatedLights) return;
    for (size_t i = 0; i < out.size() && i < scene.lightNodes.size(); ++i) {
        const int node = scene.lightNodes[i];
        if (node < 0 || size_t(node) >= pose.world.size()) continue;
        gpu::Light l = out[i];
        if (placeLight(l, pose.world[size_t(node)], origin) || l.type == gpu::kLightPoint) out[i] = l;
    }
}

bool sceneMoves(const Scene& scene) {
    if (scene.animated || scene.animatedLights) return true;
    return std::any_of(scene.cameras.begin(), scene.cameras.end(), [](const SceneCamera& c) { return c.animated; });
}

} // namespace canopy
