// Images for textures: PNG / JPEG decoding to RGBA8 (stb_image) and the CPU mip chains that
// gpu::Texture describes (shaders/shared/gpu_layout.h). No glTF here: gltf_materials.cpp decides
// which images are decoded and how. Internal to engine/scene (and its tests).
#pragma once
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace canopy {

/// The largest texture side accepted (Vulkan guarantees 4096 for 2D images, every current
/// desktop GPU 16384; texels live in a plain buffer here, but a 16384^2 image is already 1 GiB).
constexpr uint32_t kMaxTextureSide = 16384;

/// One RGBA8 texel as Scene::texels stores it: r in the low byte, a in the high one.
constexpr uint32_t packRgba8(uint32_t r, uint32_t g, uint32_t b, uint32_t a) {
    return r | g << 8 | b << 16 | a << 24;
}
constexpr uint32_t texelChannel(uint32_t texel, int channel) { return (texel >> (8 * channel)) & 0xFFu; }

/// A decoded image: width x height packed texels, row 0 the image's first (top) row.
struct DecodedImage {
    uint32_t width = 0, height = 0;
    std::vector<uint32_t> texels;
};

/// Decodes PNG or JPEG bytes (any channel count or bit depth, expanded to 8-bit RGBA; grey
/// gives r = g = b, a missing alpha is 255). Returns false with `error` set (one line, e.g.
/// "cannot decode the image (Corrupt PNG)" or "is 20000 x 16 texels, larger than 16384 on a side").
bool decodeImage(const unsigned char* bytes, size_t size, DecodedImage& out, std::string& error);

/// Levels of a full chain down to 1 x 1: floor(log2(max(w, h))) + 1.
uint32_t mipLevelCount(uint32_t width, uint32_t height);

/// Texels of a full chain of a width x height level 0 (the sum of every level's w x h).
uint64_t mipChainTexels(uint32_t width, uint32_t height);

/// Appends the full mip chain of `image` to `texels`: level 0 is the image, level l is
/// max(1, w >> l) x max(1, h >> l), each texel the mean of the 2x2 texels (2x1, 1x2 or 1x1 where
/// level l-1 is one texel wide or high) at (2x, 2y) of level l-1, rounded to nearest. srgb: rgb
/// is decoded to linear (IEC 61966-2-1) for the mean and encoded again; alpha is always linear.
void appendMipChain(const DecodedImage& image, bool srgb, std::vector<uint32_t>& texels);

/// IEC 61966-2-1 transfer functions on [0, 1].
double srgbToLinear(double encoded);
double linearToSrgb(double linear);

} // namespace canopy
