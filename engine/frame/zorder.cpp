// Z-order pixel tables (see zorder.h; Morton 1966).
#include "zorder.h"
#include <string>
#include "core/error.h"

namespace canopy {

namespace {

uint32_t compactEvenBits(uint32_t v) {
    v &= 0x55555555u;
    v = (v | (v >> 1)) & 0x33333333u;
    v = (v | (v >> 2)) & 0x0F0F0F0Fu;
    v = (v | (v >> 4)) & 0x00FF00FFu;
    v = (v | (v >> 8)) & 0x0000FFFFu;
    return v;
}

struct Walk {
    uint32_t width, height;
    std::vector<uint32_t>* out;

    /// The size x size quadrant at (x0, y0), in Morton order. Quadrants wholly inside the image are
    /// emitted by decoding their codes; quadrants crossing its edge split into their four children.
    /// 64-bit corners and sizes: the square's side can reach 2^32 for a 2^31+1 x 1 image.
    void visit(uint64_t x0, uint64_t y0, uint64_t size) const {
        if (x0 >= width || y0 >= height) return;
        if (x0 + size <= width && y0 + size <= height) {
            // Inside: size^2 <= width*height < 2^32, so every code fits 32 bits.
            uint32_t codes = uint32_t(size * size);
            for (uint32_t c = 0; c < codes; ++c)
                out->push_back(uint32_t((y0 + mortonY(c)) * width + x0 + mortonX(c)));
            return;
        }
        uint64_t half = size / 2; // size > 1 here: a 1x1 quadrant is either inside or outside
        visit(x0, y0, half);
        visit(x0 + half, y0, half);
        visit(x0, y0 + half, half);
        visit(x0 + half, y0 + half, half);
    }
};

} // namespace

uint32_t mortonX(uint32_t code) { return compactEvenBits(code); }
uint32_t mortonY(uint32_t code) { return compactEvenBits(code >> 1); }

std::vector<uint32_t> zorderPixels(uint32_t width, uint32_t height) {
    uint64_t pixels = uint64_t(width) * height;
    if (pixels > 0xFFFFFFFFull) throw Error("zorderPixels: " + std::to_string(width) + "x" + std::to_string(height) +
                                            " has more pixels than a uint32 index");
    std::vector<uint32_t> out;
    out.reserve(size_t(pixels));
    if (pixels == 0) return out;
    uint64_t side = 1;
    while (side < width || side < height) side *= 2;
    Walk{width, height, &out}.visit(0, 0, side);
    return out;
}

} // namespace canopy
