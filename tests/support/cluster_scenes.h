// Generated scenes for the clustering builders' tests (tests/test_ploc.cpp, tests/test_hploc.cpp):
// a triangle soup, and CAD-like slivers where Morton order of centroids is poor.
#pragma once
#include <cstdint>
#include "engine/scene/scene.h"

namespace canopy::test {

/// n small random triangles in a 20-unit cube.
Scene soupScene(uint32_t n, uint32_t seed);

/// Long thin slivers (length 1 to 4, width 10^-3) along the three axes, their centroids scattered in
/// a 4-unit cube, so that centroids close in Morton order belong to boxes that overlap little.
Scene sliverScene(uint32_t n, uint32_t seed);

} // namespace canopy::test
