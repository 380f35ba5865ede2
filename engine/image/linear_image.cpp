#include "linear_image.h"
#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include "engine/core/error.h"

namespace canopy {
namespace {

std::string extensionOf(const std::string& path) {
    std::string ext = std::filesystem::path(path).extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
    return ext;
}

ImageF greyToRgb(const ImageF& grey) {
    ImageF rgb{grey.width, grey.height, 3, std::vector<float>(grey.data.size() * 3)};
    for (size_t i = 0; i < grey.data.size(); ++i) rgb.data[i * 3] = rgb.data[i * 3 + 1] = rgb.data[i * 3 + 2] = grey.data[i];
    return rgb;
}

void requireSameSize(const ImageF& a, const ImageF& b) {
    if (a.width != b.width || a.height != b.height || a.channels != 3 || b.channels != 3)
        throw Error("linear images differ in size: " + std::to_string(a.width) + "x" + std::to_string(a.height) + " vs " +
                    std::to_string(b.width) + "x" + std::to_string(b.height));
}

/// The pixel's relative difference per channel and its denominator; NaN anywhere is 1. Infinities
/// (a depth AOV's misses are +inf) are equal to themselves, and 1 from anything else; the
/// denominator is the pixel's largest finite magnitude (normals are signed).
struct PixelError {
    float channel[3];
    float worst;
};

PixelError pixelError(const float* a, const float* b) {
    PixelError e{};
    float peak = 0.0f;
    bool nan = false;
    for (int c = 0; c < 3; ++c) {
        nan = nan || std::isnan(a[c]) || std::isnan(b[c]);
        for (float v : {a[c], b[c]})
            if (std::isfinite(v)) peak = std::max(peak, std::abs(v));
    }
    for (int c = 0; c < 3; ++c) {
        if (nan) e.channel[c] = 1.0f;
        else if (a[c] == b[c]) e.channel[c] = 0.0f;
        else if (!std::isfinite(a[c]) || !std::isfinite(b[c])) e.channel[c] = 1.0f;
        else e.channel[c] = float(std::abs(double(a[c]) - double(b[c])) / (double(peak) + kRelativeFloor));
        e.worst = std::max(e.worst, e.channel[c]);
    }
    return e;
}

} // namespace

bool isLinearImagePath(const std::string& path) {
    const std::string ext = extensionOf(path);
    return ext == ".hdr" || ext == ".pfm";
}

ImageF readLinearImage(const std::string& path) {
    const std::string ext = extensionOf(path);
    if (ext == ".hdr") return readHdr(path);
    if (ext == ".pfm") {
        ImageF image = readPfm(path);
        return image.channels == 1 ? greyToRgb(image) : image;
    }
    throw Error(path + ": not a linear image (.hdr or .pfm)");
}

void writeLinearImage(const std::string& path, const ImageF& image) {
    const std::string ext = extensionOf(path);
    if (ext == ".hdr") return writeHdr(path, image);
    if (ext == ".pfm") return writePfm(path, image.width, image.height, image.channels, image.data);
    throw Error(path + ": not a linear image (.hdr or .pfm)");
}

LinearMetrics compareLinear(const ImageF& a, const ImageF& b, double threshold) {
    requireSameSize(a, b);
    LinearMetrics m;
    const size_t pixels = size_t(a.width) * a.height;
    double sumSq = 0.0;
    size_t over = 0;
    for (size_t p = 0; p < pixels; ++p) {
        const double e = pixelError(&a.data[p * 3], &b.data[p * 3]).worst;
        sumSq += e * e;
        m.maxRelative = std::max(m.maxRelative, e);
        over += e > threshold;
    }
    m.relativeRmse = pixels ? std::sqrt(sumSq / double(pixels)) : 0.0;
    m.fractionOver = pixels ? double(over) / double(pixels) : 0.0;
    return m;
}

Image8 linearDifferenceImage(const ImageF& a, const ImageF& b, double gain) {
    requireSameSize(a, b);
    Image8 d{a.width, a.height, std::vector<uint8_t>(size_t(a.width) * a.height * 4)};
    for (size_t p = 0; p < size_t(a.width) * a.height; ++p) {
        const PixelError e = pixelError(&a.data[p * 3], &b.data[p * 3]);
        for (int c = 0; c < 3; ++c) d.rgba[p * 4 + c] = uint8_t(std::clamp(std::lround(e.channel[c] * gain * 255.0), 0L, 255L));
        d.rgba[p * 4 + 3] = 255;
    }
    return d;
}

} // namespace canopy
