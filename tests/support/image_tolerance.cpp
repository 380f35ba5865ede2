#include "support/image_tolerance.h"
#include <cstdio>
#include <gtest/gtest.h>

namespace canopy::test {

std::string metricsText(const ImageMetrics& m) {
    char buf[160];
    std::snprintf(buf, sizeof buf, "rmse %.3f/255, fraction over %.4f, max diff %.0f/255", m.rmse * 255.0, m.fractionOver,
                  m.maxDiff * 255.0);
    return buf;
}

void expectSameImage(const Image8& a, const Image8& b, const std::string& what) {
    ASSERT_EQ(a.width, b.width) << what;
    ASSERT_EQ(a.height, b.height) << what;
    const ImageMetrics m = compareImages(a, b, kPixelThreshold);
    EXPECT_LE(m.rmse, kRegressionRmse) << what << ": " << metricsText(m);
    EXPECT_LE(m.fractionOver, kRegressionFractionOver) << what << ": " << metricsText(m);
}

} // namespace canopy::test
