// CPU reference of docs/shading.md "Sampled lights" (shaders/shared/environment.glsl and
// emissive_lights.glsl, operation for operation): what a ray that leaves the scene sees, and the
// environment's and the emissive triangles' sampled shadow rays at a hit.
#pragma once
#include <cstdint>
#include <glm/glm.hpp>
#include "reference/hit_shading.h"
#include "reference/scene_query.h"

namespace canopy::reference {

/// The radiance a ray of direction dir (unit) meets outside the scene: the sky gradient, the
/// map's texel, or nothing (--environment none).
glm::vec3 environmentRadiance(const Scene& scene, glm::vec3 dir);

/// Whose random numbers a sampled ray draws: the pixel (row-major), the sample, the slot's ray
/// (0 the eye ray, one more per ray of the stack).
struct SampleKey {
    uint32_t pixel = 0, sample = 0, ray = 0;
};

/// A sampled light's shadow ray at a hit: traced when `facing` and max(contribution) >= minWeight;
/// unblocked, it adds `contribution`.
struct SampledShadow {
    bool facing = false;
    glm::vec3 contribution{0.0f};
    gpu::Ray ray{};
};

/// The environment's ray (the sky: cosine about ns; a map: its CDFs): weight * kd * occlusion * f.
SampledShadow environmentShadow(const Scene& scene, const HitShading& hit, glm::vec3 weight, SampleKey key);
/// The emissive triangles' ray (scene.emissive not empty): weight * kd * f.
SampledShadow emissiveShadow(const CpuScene& scene, const HitShading& hit, glm::vec3 weight, SampleKey key);

} // namespace canopy::reference
