// The tolerances the tests compare 8-bit images with (engine/image/image.h compareImages), and
// the line that reports a comparison.
#pragma once
#include <string>
#include "engine/image/image.h"

namespace canopy::test {

/// One 8-bit level: images equal up to the rounding of the encode (maxDiff <= kOneLevel + 1e-9).
inline constexpr double kOneLevel = 1.0 / 255.0;

/// The GPU frame against the CPU reference on real scenes (docs/shading.md): pixels whose largest
/// channel is off by more than kPixelThreshold are under kMaxFractionOver of the image, and the
/// RMSE is under kMaxRmse.
inline constexpr double kPixelThreshold = 8.0 / 255.0;
inline constexpr double kMaxFractionOver = 0.01;
inline constexpr double kMaxRmse = 2.0 / 255.0;

/// The regression tolerance (tests/test_regression.cpp), of an image against a stored one or of
/// two ways to the same image: RMSE under kRegressionRmse, pixels over kPixelThreshold under
/// kRegressionFractionOver.
inline constexpr double kRegressionRmse = 1.0 / 255.0;
inline constexpr double kRegressionFractionOver = 0.001;

/// `a` is `b` within the regression tolerance (and of its size).
void expectSameImage(const Image8& a, const Image8& b, const std::string& what);

/// "rmse R/255, fraction over F, max diff M/255" (F: of compareImages' threshold).
std::string metricsText(const ImageMetrics& m);

} // namespace canopy::test
