// LDR-FLIP, the perceptual image difference of
//   P. Andersson, J. Nilsson, T. Akenine-Möller, M. Oskarsson, K. Åström, M. D. Fairchild,
//   "FLIP: A Difference Evaluator for Alternating Images", Proc. ACM Comput. Graph. Interact.
//   Tech. (HPG 2020) 3(2), article 15.
// Written here from the paper's description: a colour pipeline (YyCxCz, the contrast sensitivity
// filters, Hunt-adjusted L*a*b*, HyAB distance, the pc/pt re-mapping) and a feature pipeline (edge
// and point detectors on the achromatic channel), combined per pixel as dE_c^(1 - dE_f).
// The error of each pixel is in [0, 1]: 0 is no visible difference.
#pragma once
#include <cstdint>
#include <vector>
#include "image.h"

namespace canopy {

/// Pixels per degree of visual angle of the paper's default viewer: a 0.7 m wide monitor of 3840
/// pixels seen from 0.7 m, 0.7 * (3840 / 0.7) * pi / 180 = 67.02.
inline constexpr double kFlipPixelsPerDegree = 0.7 * (3840.0 / 0.7) * 3.14159265358979323846 / 180.0;

/// FLIP's constants as the paper gives them.
struct FlipConstants {
    static constexpr double qc = 0.7;        ///< exponent on the HyAB colour distance
    static constexpr double pc = 0.4;        ///< fraction of the largest colour error mapped to [0, pt]
    static constexpr double pt = 0.95;       ///< the error that pc * cmax maps to
    static constexpr double qf = 0.5;        ///< exponent on the feature difference
    static constexpr double edgeWidth = 0.082; ///< degrees: peak to trough of the edge detector (2 sigma)
};

/// The per-pixel maps (row 0 at the top) and their mean.
struct FlipMaps {
    uint32_t width = 0, height = 0;
    std::vector<float> error;   ///< dE = dE_c^(1 - dE_f), in [0, 1]
    std::vector<float> colour;  ///< dE_c: the re-mapped colour difference of the filtered images
    std::vector<float> feature; ///< dE_f: the edge and point difference of the achromatic channel
    double mean = 0.0;          ///< mean of `error`: the number FLIP reports
};

/// LDR-FLIP of `test` against `reference` (8-bit sRGB, alpha ignored). Throws canopy::Error on a
/// size mismatch or an empty image.
FlipMaps flipMaps(const Image8& reference, const Image8& test, double pixelsPerDegree = kFlipPixelsPerDegree);
/// The mean of flipMaps(...).error.
double flip(const Image8& reference, const Image8& test, double pixelsPerDegree = kFlipPixelsPerDegree);

/// The largest colour error before re-mapping, cmax = HyAB(green, blue)^qc of the Hunt-adjusted
/// L*a*b* of linear RGB (0,1,0) and (0,0,1) (the paper: the two most different colours).
double flipMaxColourError();

/// A view of dE for people: the error in [0, 1] through a black-red-yellow-white ramp, opaque.
Image8 flipErrorImage(const FlipMaps& maps);

} // namespace canopy
