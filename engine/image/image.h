// Images on the CPU: 8-bit sRGB PNG in and out (stb), PFM and Radiance HDR out and in, error metrics.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

namespace canopy {

/// 8-bit RGBA image, row 0 at the top.
struct Image8 {
    uint32_t width = 0, height = 0;
    std::vector<uint8_t> rgba; // width*height*4
};

/// Throws canopy::Error naming the file on failure.
void writePng(const std::string& path, const Image8& image);
/// The PNG file's bytes in memory (images embedded in glTF files); throws on an inconsistent image.
std::vector<uint8_t> encodePng(const Image8& image);
Image8 readPng(const std::string& path);

/// PFM as its format defines it (rows bottom to top, little-endian: scale -1). channels 1 or 3;
/// data is row 0 at the top, as everywhere else in Canopy; the writer flips.
void writePfm(const std::string& path, uint32_t width, uint32_t height, uint32_t channels, const std::vector<float>& data);
struct ImageF { uint32_t width = 0, height = 0, channels = 0; std::vector<float> data; }; // row 0 at the top
ImageF readPfm(const std::string& path);

/// Radiance RGBE (.hdr) through stb: 3 channels, row 0 at the top, linear (RGBE keeps 8 mantissa
/// bits per channel over a shared exponent: about 1/128 of the pixel's largest channel).
void writeHdr(const std::string& path, const ImageF& image);
ImageF readHdr(const std::string& path);

struct ImageMetrics {
    double rmse = 0.0;          ///< over RGB in [0,1]
    double psnr = 0.0;          ///< dB; +infinity when the images are identical (JSON: null)
    double maxDiff = 0.0;       ///< largest channel difference in [0,1]
    double fractionOver = 0.0;  ///< pixels whose largest channel difference exceeds threshold
};
/// Compares RGB of two images of equal size (throws canopy::Error naming both on a size mismatch).
ImageMetrics compareImages(const Image8& a, const Image8& b, double threshold);
/// Per-pixel difference image: |a-b| per channel, scaled by `gain` and clamped, opaque.
Image8 differenceImage(const Image8& a, const Image8& b, double gain);

} // namespace canopy
