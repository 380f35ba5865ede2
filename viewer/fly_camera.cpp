#include "fly_camera.h"
#include <algorithm>
#include <cmath>
#include <glm/gtc/constants.hpp>

namespace canopy::viewer {

static glm::vec3 anyPerpendicular(glm::vec3 n) {
    glm::vec3 a = std::fabs(n.x) < 0.9f ? glm::vec3(1, 0, 0) : glm::vec3(0, 1, 0);
    return glm::normalize(glm::cross(n, a));
}

FlyCamera flyFromPose(const CameraPose& pose, float speed) {
    FlyCamera c;
    c.eye = pose.eye;
    c.fovDegrees = pose.fovDegrees;
    c.speed = speed;
    glm::vec3 view = glm::vec3(pose.target - pose.eye); // the difference in double: a pose far from the world origin
    c.focus = glm::length(view) > 0.0f ? glm::length(view) : 1.0f;
    glm::vec3 f = glm::length(view) > 0.0f ? view / glm::length(view) : glm::vec3(0, 0, -1);
    c.up = glm::length(pose.up) > 0.0f ? glm::normalize(pose.up) : glm::vec3(0, 1, 0);
    glm::vec3 flat = f - glm::dot(f, c.up) * c.up;
    c.ahead = glm::length(flat) > 1e-6f ? glm::normalize(flat) : anyPerpendicular(c.up);
    c.side = glm::normalize(glm::cross(c.ahead, c.up));
    float limit = glm::radians(kMaxPitchDegrees);
    c.pitch = std::clamp(std::asin(std::clamp(glm::dot(f, c.up), -1.0f, 1.0f)), -limit, limit);
    return c;
}

glm::vec3 forwardOf(const FlyCamera& c) {
    glm::vec3 horizontal = std::cos(c.yaw) * c.ahead + std::sin(c.yaw) * c.side;
    return glm::normalize(std::cos(c.pitch) * horizontal + std::sin(c.pitch) * c.up);
}

CameraPose poseOf(const FlyCamera& c) {
    CameraPose p;
    p.eye = c.eye;
    p.target = c.eye + glm::dvec3(forwardOf(c) * c.focus);
    p.up = c.up;
    p.fovDegrees = c.fovDegrees;
    return p;
}

void moveFly(FlyCamera& c, glm::vec3 local, float yaw, float pitch) {
    c.yaw = std::remainder(c.yaw + yaw, 2.0f * glm::pi<float>());
    float limit = glm::radians(kMaxPitchDegrees);
    c.pitch = std::clamp(c.pitch + pitch, -limit, limit);
    glm::vec3 f = forwardOf(c);
    glm::vec3 r = glm::normalize(glm::cross(f, c.up));
    c.eye += glm::dvec3(local.x * r + local.y * c.up + local.z * f);
}

bool updateFly(FlyCamera& c, const FlyInput& in, float dt) {
    if (in.wheel != 0.0f) c.speed = std::clamp(c.speed * std::pow(kWheelFactor, in.wheel), 1e-6f, 1e9f);
    glm::vec3 dir(float(in.right) - float(in.left), float(in.up) - float(in.down), float(in.forward) - float(in.back));
    float step = c.speed * dt * (in.run ? kRunFactor : 1.0f);
    bool turns = in.look.x != 0.0f || in.look.y != 0.0f;
    bool moves = dir != glm::vec3(0.0f) && step > 0.0f;
    if (!turns && !moves) return false;
    moveFly(c, moves ? glm::normalize(dir) * step : glm::vec3(0.0f), in.look.x * kLookRadiansPerPixel, -in.look.y * kLookRadiansPerPixel);
    return true;
}

float defaultFlySpeed(const Scene& scene) {
    float r = glm::length(scene.boundsMax - scene.boundsMin) * 0.5f;
    return r > 0.0f ? 0.5f * r : 1.0f;
}

} // namespace canopy::viewer
