// A seeded soup of small random triangles, the BVH builders' tests' generic input.
#pragma once
#include <cstdint>
#include "engine/scene/scene.h"

namespace canopy::test {

/// n triangles of edge up to ~0.4 around centres uniform in [-10, 10]^3, reproducible from the
/// seed, finished as the hard cases are (bounds, one grey double-sided material, features).
Scene soupScene(uint32_t n, uint32_t seed);

} // namespace canopy::test
