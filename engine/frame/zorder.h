// Z-order (Morton) pixel order for eye rays: ray i goes through pixel zorderPixels(W, H)[i], so
// the rays of one subgroup cover a compact square-ish patch of the image and take similar paths
// through the BVH (the report: "Eye rays are generated in Z-pattern order in order to make sure
// each thread is performing a similar treelet traversal").
// This work is based on: G. M. Morton, "A computer oriented geodetic data base and a new technique
// in file sequencing", IBM Ltd., Ottawa, 1966.
#pragma once
#include <cstdint>
#include <vector>

namespace canopy {

/// The row-major pixel index (y * width + x) of every ray, in Morton order of (x, y) over the
/// S x S square (S = the next power of two of max(width, height)), keeping only the pixels inside
/// the width x height image. x takes the even bits of the code, y the odd ones, so in a 2x2 block
/// the order is (0,0), (1,0), (0,1), (1,1). A permutation of 0 .. width*height-1; O(pixels +
/// width + height + log S) time (quadrants outside the image are skipped whole).
std::vector<uint32_t> zorderPixels(uint32_t width, uint32_t height);

/// The Morton code's x and y (de-interleaved even and odd bits of a 32-bit code).
uint32_t mortonX(uint32_t code);
uint32_t mortonY(uint32_t code);

} // namespace canopy
