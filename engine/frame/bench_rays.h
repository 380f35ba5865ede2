// Ray sets that `canopy bench --rays` traces without shading, defined as ../shared/gpu/README.md
// defines the driver baseline's: eye rays of DESIGN.md's camera model at pixel centres, and
// incoherent rays (origins uniform in the scene bounds, directions uniform on the sphere).
#pragma once
#include <cstdint>
#include <vector>
#include "../../shaders/shared/gpu_layout.h"

namespace canopy {

/// One ray per pixel, row-major, normalised directions, t in [0, inf).
std::vector<gpu::Ray> eyeRays(const gpu::CameraGpu& camera);

/// `count` rays with origins uniform in [lo, hi] and directions uniform on the unit sphere, seeded.
std::vector<gpu::Ray> incoherentRays(glm::vec3 lo, glm::vec3 hi, uint32_t count, uint32_t seed);

} // namespace canopy
