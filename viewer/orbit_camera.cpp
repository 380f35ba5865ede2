#include "orbit_camera.h"
#include <algorithm>
#include <cmath>
#include <glm/gtc/quaternion.hpp>

namespace canopy::viewer {

namespace {

struct Frame {
    glm::vec3 forward, right, up;
};

Frame frameOf(const CameraPose& p) {
    Frame f;
    f.forward = glm::normalize(glm::vec3(p.target - p.eye));
    f.right = glm::normalize(glm::cross(f.forward, p.up));
    f.up = glm::cross(f.right, f.forward);
    return f;
}

glm::vec3 rotateAbout(glm::vec3 v, glm::vec3 axis, float angle) { return glm::angleAxis(angle, glm::normalize(axis)) * v; }

} // namespace

CameraPose orbit(const CameraPose& pose, glm::vec3 pivot, float yaw, float pitch) {
    CameraPose p = pose;
    glm::vec3 worldUp = glm::normalize(pose.up);
    // Yaw about the up axis through the pivot.
    // Offsets from the pivot in float (small), positions in double (world units).
    const glm::dvec3 pv(pivot);
    p.eye = pv + glm::dvec3(rotateAbout(glm::vec3(pose.eye - pv), worldUp, -yaw));
    p.target = pv + glm::dvec3(rotateAbout(glm::vec3(pose.target - pv), worldUp, -yaw));
    // Pitch about the camera's right axis through the pivot: a positive pitch lowers the view's
    // elevation by that much, clamped to kMinViewAngleDegrees short of straight up or down.
    Frame f = frameOf(p);
    float limit = glm::radians(90.0f - kMinViewAngleDegrees);
    float elevation = std::asin(std::clamp(glm::dot(f.forward, worldUp), -1.0f, 1.0f));
    pitch = elevation - std::clamp(elevation - pitch, -limit, limit);
    CameraPose q = p;
    q.eye = pv + glm::dvec3(rotateAbout(glm::vec3(p.eye - pv), f.right, -pitch));
    q.target = pv + glm::dvec3(rotateAbout(glm::vec3(p.target - pv), f.right, -pitch));
    return q;
}

CameraPose orbitDrag(const CameraPose& pose, glm::vec3 pivot, glm::vec2 pixels) {
    return orbit(pose, pivot, pixels.x * kOrbitRadiansPerPixel, pixels.y * kOrbitRadiansPerPixel);
}

CameraPose pan(const CameraPose& pose, glm::vec2 pixels, uint32_t height, float depth, glm::vec3* moved) {
    Frame f = frameOf(pose);
    float unitsPerPixel = 2.0f * std::max(depth, 0.0f) * std::tan(glm::radians(pose.fovDegrees) * 0.5f) / float(std::max(height, 1u));
    // Dragging right moves the scene right: the camera goes left.
    glm::vec3 d = (-pixels.x * f.right + pixels.y * f.up) * unitsPerPixel;
    CameraPose p = pose;
    p.eye += glm::dvec3(d);
    p.target += glm::dvec3(d);
    if (moved) *moved = d;
    return p;
}

CameraPose dollyToward(const CameraPose& pose, glm::vec3 point, float steps) {
    float keep = std::pow(kDollyPerStep, steps); // of the eye's distance to the point
    const glm::dvec3 pt(point);
    glm::dvec3 eye = pt + (pose.eye - pt) * double(keep);
    CameraPose p = pose;
    p.target += eye - pose.eye;
    p.eye = eye;
    return p;
}

glm::vec3 pixelRay(const CameraPose& pose, float x, float y, uint32_t width, uint32_t height) {
    Frame f = frameOf(pose);
    float t = std::tan(glm::radians(pose.fovDegrees) * 0.5f);
    float aspect = float(width) / float(height);
    float sx = ((x + 0.5f) / float(width) * 2.0f - 1.0f) * t * aspect;
    float sy = (1.0f - (y + 0.5f) / float(height) * 2.0f) * t;
    return glm::normalize(f.forward + sx * f.right + sy * f.up);
}

float depthAlongView(const CameraPose& pose, glm::vec3 point) {
    return glm::dot(glm::vec3(glm::dvec3(point) - pose.eye), frameOf(pose).forward);
}

} // namespace canopy::viewer
