// Linear (scene-referred) images: `canopy render -o X.hdr|X.pfm` writes the frame's radiance
// before exposure and tone mapping, and `canopy compare` reads them and measures a relative error
// (8-bit metrics and FLIP assume a display-referred [0, 1] image; radiance has no upper bound).
#pragma once
#include <string>
#include "image.h"

namespace canopy {

/// The path names a linear image by its extension: .hdr (Radiance RGBE) or .pfm.
bool isLinearImagePath(const std::string& path);
/// .hdr or .pfm by the extension (3 channels: a 1-channel PFM is read as grey). Throws
/// canopy::Error naming the file.
ImageF readLinearImage(const std::string& path);
void writeLinearImage(const std::string& path, const ImageF& image);

/// Relative error of two linear RGB images of one size, per pixel: the largest channel difference
/// over the pixel's largest channel magnitude in either image, plus kRelativeFloor (so that black against
/// near-black is no large error): e = max_c |a_c - b_c| / (max_c max(a_c, b_c) + kRelativeFloor).
/// That denominator is RGBE's own precision (one step is 1/128 of the pixel's largest channel).
inline constexpr double kRelativeFloor = 0.01;
struct LinearMetrics {
    double relativeRmse = 0.0;  ///< sqrt of the mean of e^2 over pixels
    double maxRelative = 0.0;   ///< the largest e
    double fractionOver = 0.0;  ///< pixels whose e exceeds the threshold
};
/// Throws canopy::Error on sizes that differ; NaN in either image counts as an error of 1, an
/// infinity (a depth AOV's miss) is 0 against the same infinity and 1 against anything else.
LinearMetrics compareLinear(const ImageF& a, const ImageF& b, double threshold);
/// Per channel |a - b| / (the pixel's largest channel + kRelativeFloor), times `gain`, as 8 bits.
Image8 linearDifferenceImage(const ImageF& a, const ImageF& b, double gain);

} // namespace canopy
