// PNG / JPEG decoding through stb_image (a static copy, as engine/image/image.cpp keeps its own:
// nothing clashes with the stb symbols libtinygltf brings) and box-filtered mip chains, averaged
// in linear space for sRGB colour (IEC 61966-2-1 transfer functions).
#include "textures.h"
#include <algorithm>
#include <array>
#include <climits>
#include <cmath>
#include <memory>

#define STB_IMAGE_STATIC
#define STB_IMAGE_IMPLEMENTATION
#define STBI_ONLY_PNG
#define STBI_ONLY_JPEG
#define STBI_NO_STDIO
#if defined(__GNUC__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wunused-function"
#pragma GCC diagnostic ignored "-Wmissing-field-initializers"
#pragma GCC diagnostic ignored "-Wshadow"
#pragma GCC diagnostic ignored "-Wconversion"
#pragma GCC diagnostic ignored "-Wsign-conversion"
#pragma GCC diagnostic ignored "-Wdouble-promotion"
#pragma GCC diagnostic ignored "-Wimplicit-fallthrough"
#endif
#include <stb_image.h>
#if defined(__GNUC__)
#pragma GCC diagnostic pop
#endif

namespace canopy {

namespace {

// sRGB-encoded byte -> linear value, exact in double.
const std::array<double, 256>& decodeTable() {
    static const std::array<double, 256> table = [] {
        std::array<double, 256> t{};
        for (int i = 0; i < 256; ++i) t[size_t(i)] = srgbToLinear(i / 255.0);
        return t;
    }();
    return table;
}

uint32_t toByte(double v) { return uint32_t(std::lround(std::clamp(v, 0.0, 1.0) * 255.0)); }

// Level `next` (nw x nh) from level `prev` (pw x ph), both inside `texels`.
void downsample(std::vector<uint32_t>& texels, size_t prev, uint32_t pw, uint32_t ph, size_t next, uint32_t nw,
                uint32_t nh, bool srgb) {
    const auto& lut = decodeTable();
    for (uint32_t y = 0; y < nh; ++y)
        for (uint32_t x = 0; x < nw; ++x) {
            // The 2x2 footprint, one texel wide / high where level l-1 is (never past its edge:
            // nw = pw >> 1 keeps 2x + 1 < pw whenever pw > 1).
            const uint32_t xs[2] = {2 * x, std::min(2 * x + 1, pw - 1)};
            const uint32_t ys[2] = {2 * y, std::min(2 * y + 1, ph - 1)};
            const int nx = xs[1] != xs[0] ? 2 : 1, ny = ys[1] != ys[0] ? 2 : 1;
            double sum[4] = {0, 0, 0, 0};
            for (int j = 0; j < ny; ++j)
                for (int i = 0; i < nx; ++i) {
                    uint32_t t = texels[prev + size_t(ys[j]) * pw + xs[i]];
                    for (int c = 0; c < 4; ++c) {
                        uint32_t byte = texelChannel(t, c);
                        sum[c] += srgb && c < 3 ? lut[byte] : byte / 255.0;
                    }
                }
            const double n = nx * ny;
            uint32_t out[4];
            for (int c = 0; c < 4; ++c) {
                double mean = sum[c] / n;
                out[c] = toByte(srgb && c < 3 ? linearToSrgb(mean) : mean);
            }
            texels[next + size_t(y) * nw + x] = packRgba8(out[0], out[1], out[2], out[3]);
        }
}

} // namespace

double srgbToLinear(double c) { return c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4); }

double linearToSrgb(double l) { return l <= 0.0031308 ? l * 12.92 : 1.055 * std::pow(l, 1.0 / 2.4) - 0.055; }

bool decodeImage(const unsigned char* bytes, size_t size, DecodedImage& out, std::string& error) {
    if (size == 0) {
        error = "has no data";
        return false;
    }
    if (size > size_t(INT_MAX)) {
        error = "is larger than 2 GiB encoded";
        return false;
    }
    int w = 0, h = 0, n = 0;
    // The header first: no pixel memory for an image that is refused for its size.
    if (!stbi_info_from_memory(bytes, int(size), &w, &h, &n)) {
        error = std::string("cannot decode the image (") + stbi_failure_reason() + "; PNG and JPEG are supported)";
        return false;
    }
    if (w <= 0 || h <= 0 || uint32_t(w) > kMaxTextureSide || uint32_t(h) > kMaxTextureSide) {
        error = "is " + std::to_string(w) + " x " + std::to_string(h) + " texels, larger than " +
                std::to_string(kMaxTextureSide) + " on a side";
        return false;
    }
    std::unique_ptr<stbi_uc, void (*)(void*)> pixels(stbi_load_from_memory(bytes, int(size), &w, &h, &n, 4),
                                                     stbi_image_free);
    if (!pixels) {
        error = std::string("cannot decode the image (") + stbi_failure_reason() + ")";
        return false;
    }
    out.width = uint32_t(w);
    out.height = uint32_t(h);
    out.texels.resize(size_t(w) * size_t(h));
    const stbi_uc* p = pixels.get();
    for (size_t i = 0; i < out.texels.size(); ++i, p += 4) out.texels[i] = packRgba8(p[0], p[1], p[2], p[3]);
    return true;
}

uint32_t mipLevelCount(uint32_t width, uint32_t height) {
    uint32_t levels = 1;
    for (uint32_t side = std::max(width, height); side > 1; side >>= 1) ++levels;
    return levels;
}

uint64_t mipChainTexels(uint32_t width, uint32_t height) {
    uint64_t total = 0;
    for (uint32_t l = 0; l < mipLevelCount(width, height); ++l)
        total += uint64_t(std::max(1u, width >> l)) * std::max(1u, height >> l);
    return total;
}

void appendMipChain(const DecodedImage& image, bool srgb, std::vector<uint32_t>& texels) {
    size_t at = texels.size();
    texels.resize(at + size_t(mipChainTexels(image.width, image.height)));
    std::copy(image.texels.begin(), image.texels.end(), texels.begin() + std::ptrdiff_t(at));
    uint32_t w = image.width, h = image.height;
    const uint32_t levels = mipLevelCount(w, h);
    for (uint32_t l = 1; l < levels; ++l) {
        uint32_t nw = std::max(1u, w >> 1), nh = std::max(1u, h >> 1);
        size_t next = at + size_t(w) * h;
        downsample(texels, at, w, h, next, nw, nh, srgb);
        at = next, w = nw, h = nh;
    }
}

} // namespace canopy
