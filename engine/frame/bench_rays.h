// Ray sets that `canopy bench --rays` traces without shading, defined as ../shared/gpu/README.md
// defines the driver baseline's: eye rays of DESIGN.md's camera model at pixel centres, and
// incoherent rays (origins uniform in the scene bounds, directions uniform on the sphere); and
// diffuse rays, one cosine-distributed bounce from each eye hit (secondary rays: origins on the
// surfaces, directions spread over a hemisphere).
#pragma once
#include <cstdint>
#include <vector>
#include "../../shaders/shared/gpu_layout.h"

namespace canopy {

/// One ray per pixel, row-major, normalised directions, t in [0, inf).
std::vector<gpu::Ray> eyeRays(const gpu::CameraGpu& camera);

/// `count` rays with origins uniform in [lo, hi] and directions uniform on the unit sphere, seeded.
std::vector<gpu::Ray> incoherentRays(glm::vec3 lo, glm::vec3 hi, uint32_t count, uint32_t seed);

/// Secondary rays (`canopy bench --rays diffuse`): one diffuse bounce per ray of `from` that hit
/// (`hits[i]`, a triangle of `triangles`), in the order of `from`: the origin at the hit point,
/// moved off the surface by a relative 1e-5 of its magnitude (and marked as leaving a surface,
/// tmin = -0.0), the direction cosine-distributed about the face normal on the side the ray came
/// from, seeded; t up to infinity. Rays that missed make none.
std::vector<gpu::Ray> diffuseRays(const std::vector<gpu::Ray>& from, const std::vector<gpu::Hit>& hits,
                                  const std::vector<gpu::Triangle>& triangles, uint32_t seed);

} // namespace canopy
