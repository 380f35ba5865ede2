// make_shading_scenes' images: RGBA8 pictures made by code, and their PNG encoding.
#pragma once
#include <cstdint>
#include <vector>

namespace shading_scenes {

struct Rgba {
    uint8_t r, g, b, a;
};

struct Picture {
    int width, height;
    std::vector<Rgba> texels; // row 0 is the top row (uv v = 0)
};

/// [0, 1] as an 8-bit channel, rounded.
uint8_t unorm(double x);

std::vector<uint8_t> encodePng(const Picture& pic);

// 32 x 32: a checker of 8-pixel cells, orange cells opaque (a darker 1-pixel rim), the others
// holes (alpha 0). Sampled NEAREST, so the hole edges stay sharp. Transparent texels keep the rim
// colour, so that filtering (mipmaps) never darkens the edges toward black.
Picture checkerHoles();

// 64 x 64: a leaf, alpha 1 inside a pointed ellipse along the diagonal (a darker midrib and side
// veins), alpha 0 outside and in three round holes (bites); transparent texels are leaf green.
Picture leaf();

// 32 x 32, opaque, deliberately asymmetric so that mirroring and rotation show: a horizontal
// gradient (dark blue at u = 0 to light cyan at u = 1) with a yellow letter F near the top left
// and a red dot in the bottom-right corner.
Picture letterF();

} // namespace shading_scenes
