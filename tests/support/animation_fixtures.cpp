#include "animation_fixtures.h"
#include <gtest/gtest.h>

namespace canopy::test {

void expectVec(const glm::dvec3& got, const glm::dvec3& want, double tol, const std::string& what) {
    EXPECT_NEAR(got.x, want.x, tol) << what;
    EXPECT_NEAR(got.y, want.y, tol) << what;
    EXPECT_NEAR(got.z, want.z, tol) << what;
}

} // namespace canopy::test
