#include "pictures.h"
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include "engine/core/error.h"
#include "engine/image/image.h"

namespace shading_scenes {

uint8_t unorm(double x) { return uint8_t(std::lround(std::clamp(x, 0.0, 1.0) * 255.0)); }

std::vector<uint8_t> encodePng(const Picture& pic) {
    static_assert(sizeof(Rgba) == 4, "a picture's texels are packed RGBA8");
    canopy::Image8 image;
    image.width = uint32_t(pic.width);
    image.height = uint32_t(pic.height);
    image.rgba.resize(pic.texels.size() * 4);
    std::memcpy(image.rgba.data(), pic.texels.data(), image.rgba.size());
    try {
        return canopy::encodePng(image);
    } catch (const canopy::Error& e) {
        std::fprintf(stderr, "make_shading_scenes: %s\n", e.what());
        std::exit(1);
    }
}

// 32 x 32: a checker of 8-pixel cells, orange cells opaque (a darker 1-pixel rim), the others
// holes (alpha 0). Sampled NEAREST, so the hole edges stay sharp. Transparent texels keep the rim
// colour, so that filtering (mipmaps) never darkens the edges toward black.
Picture checkerHoles() {
    Picture p{32, 32, {}};
    for (int y = 0; y < 32; ++y)
        for (int x = 0; x < 32; ++x) {
            int cx = x / 8, cy = y / 8;
            bool solid = (cx + cy) % 2 == 0;
            bool rim = x % 8 == 0 || x % 8 == 7 || y % 8 == 0 || y % 8 == 7;
            Rgba t = rim ? Rgba{150, 60, 20, 255} : Rgba{240, 140, 40, 255};
            if (!solid) t = Rgba{150, 60, 20, 0};
            p.texels.push_back(t);
        }
    return p;
}

// 64 x 64: a leaf, alpha 1 inside a pointed ellipse along the diagonal (a darker midrib and side
// veins), alpha 0 outside and in three round holes (bites); transparent texels are leaf green.
Picture leaf() {
    Picture p{64, 64, {}};
    const double c = 31.5;
    for (int y = 0; y < 64; ++y)
        for (int x = 0; x < 64; ++x) {
            // Leaf frame: s along the diagonal from bottom-left (stem) to top-right (tip), t across.
            double dx = x - c, dy = c - y; // y up
            double s = (dx + dy) / std::sqrt(2.0), t = (dx - dy) / std::sqrt(2.0);
            double halfLength = 29.0, along = s / halfLength; // -1 stem .. +1 tip
            double width = along > -1.0 && along < 1.0 ? 14.0 * std::pow(1.0 - along * along, 0.8) : 0.0;
            bool inside = std::abs(t) < width;
            bool stem = s < -halfLength + 2.0 && s > -halfLength - 6.0 && std::abs(t) < 1.2;
            const double holes[3][3] = {{8.0, 5.0, 3.2}, {-6.0, -6.5, 2.6}, {16.0, -3.0, 2.2}}; // s, t, r
            for (const auto& h : holes)
                if ((s - h[0]) * (s - h[0]) + (t - h[1]) * (t - h[1]) < h[2] * h[2]) inside = false;
            bool midrib = std::abs(t) < 0.9;
            bool vein = false;
            for (int k = -3; k <= 3; ++k) {
                double s0 = 7.0 * k; // veins leave the midrib at s0 and run toward the tip at 45 degrees
                if (std::abs((s - s0) - std::abs(t)) < 0.7 && std::abs(t) < width - 1.5) vein = true;
            }
            Rgba col{unorm(0.22), unorm(0.55), unorm(0.16), 0};
            if (inside || stem) {
                double shade = 0.75 + 0.25 * (along * 0.5 + 0.5);
                col = Rgba{unorm(0.25 * shade), unorm(0.62 * shade), unorm(0.18 * shade), 255};
                if (midrib || vein || stem) col = Rgba{unorm(0.50), unorm(0.66), unorm(0.22), 255};
            }
            p.texels.push_back(col);
        }
    return p;
}

// 32 x 32, opaque, deliberately asymmetric so that mirroring and rotation show: a horizontal
// gradient (dark blue at u = 0 to light cyan at u = 1) with a yellow letter F near the top left
// and a red dot in the bottom-right corner.
Picture letterF() {
    Picture p{32, 32, {}};
    for (int y = 0; y < 32; ++y)
        for (int x = 0; x < 32; ++x) {
            double f = (x + 0.5) / 32.0;
            Rgba col{unorm(0.08 + 0.5 * f), unorm(0.15 + 0.7 * f), unorm(0.55 + 0.4 * f), 255};
            bool stemBar = x >= 5 && x < 10 && y >= 4 && y < 28;
            bool topBar = x >= 5 && x < 24 && y >= 4 && y < 9;
            bool midBar = x >= 5 && x < 19 && y >= 14 && y < 19;
            if (stemBar || topBar || midBar) col = Rgba{250, 205, 30, 255};
            if ((x - 26) * (x - 26) + (y - 26) * (y - 26) <= 9) col = Rgba{220, 30, 30, 255};
            p.texels.push_back(col);
        }
    return p;
}

} // namespace shading_scenes
