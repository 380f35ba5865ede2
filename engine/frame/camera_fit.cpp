#include "camera_fit.h"
#include <algorithm>
#include <set>

namespace canopy {

static void grow(Bounds& b, bool& any, glm::vec3 p) {
    b.min = any ? glm::min(b.min, p) : p;
    b.max = any ? glm::max(b.max, p) : p;
    any = true;
}

Bounds animatedBounds(const Scene& scene, int animation) {
    const SceneAnimation& anim = scene.animation;
    Bounds b{scene.boundsMin, scene.boundsMax};
    if (!scene.animated || animation < 0 || size_t(animation) >= anim.animations.size()) return b;
    // The static triangles: every triangle outside a dynamic instance.
    std::vector<char> dynamic(scene.triangles.size(), 0);
    for (const DynamicInstance& in : anim.geometry.instances)
        for (uint32_t t = in.firstTriangle; t < in.firstTriangle + in.triangleCount && t < dynamic.size(); ++t) dynamic[t] = 1;
    bool any = false;
    b = Bounds{};
    for (size_t t = 0; t < scene.triangles.size(); ++t) {
        if (dynamic[t]) continue;
        const gpu::Triangle& tri = scene.triangles[t];
        grow(b, any, tri.v0), grow(b, any, tri.v1), grow(b, any, tri.v2);
    }
    // The clip's times: its keys (thinned evenly where there are very many) and uniform samples.
    const Animation& clip = anim.animations[size_t(animation)];
    std::set<double> keys;
    for (const AnimationSampler& s : clip.samplers) keys.insert(s.times.begin(), s.times.end());
    std::vector<double> times;
    size_t stride = std::max<size_t>(1, (keys.size() + kFitMaxKeyTimes - 1) / kFitMaxKeyTimes);
    size_t k = 0;
    for (double t : keys)
        if (k++ % stride == 0 && t >= 0.0) times.push_back(t);
    for (int i = 0; i <= kFitUniformSamples; ++i) times.push_back(clip.duration * double(i) / kFitUniformSamples);
    AnimationPose pose;
    for (double t : times) {
        evaluatePoseInto(anim, animation, t, pose);
        for (const glm::dvec3& p : animatedPositionsReference(anim, pose)) grow(b, any, glm::vec3(p));
    }
    return any ? b : Bounds{scene.boundsMin, scene.boundsMax};
}

CameraPose framingOfBounds(const Bounds& bounds) {
    glm::vec3 c = (bounds.min + bounds.max) * 0.5f;
    float r = glm::length(bounds.max - bounds.min) * 0.5f;
    if (!(r > 0.0f)) r = 1.0f; // empty or single-point scene
    CameraPose pose;
    pose.target = c;
    pose.eye = c + glm::normalize(glm::vec3(0.6f, 0.45f, 1.0f)) * r * 2.6f;
    pose.up = glm::vec3(0.0f, 1.0f, 0.0f);
    pose.fovDegrees = 45.0f;
    return pose;
}

CameraPose fitFraming(const Scene& scene, int animation) {
    // The bounds are in the scene's own coordinates (Scene::origin): the pose is placed in the world.
    CameraPose pose = framingOfBounds(animatedBounds(scene, animation));
    pose.target += scene.origin;
    pose.eye += scene.origin;
    return pose;
}

} // namespace canopy
