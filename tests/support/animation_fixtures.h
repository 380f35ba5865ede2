// What the CPU animation tests share (test_animation_pose.cpp, test_animation_import.cpp): a
// component-wise check of a double-precision position against the value worked out by hand.
#pragma once
#include <string>
#include <glm/glm.hpp>

namespace canopy::test {

/// EXPECT_NEAR on x, y and z, each failure naming `what`.
void expectVec(const glm::dvec3& got, const glm::dvec3& want, double tol, const std::string& what);

} // namespace canopy::test
