// PNG and Radiance HDR through stb (static copies, so nothing clashes with the stb symbols that
// libtinygltf pulls in from libstb), PFM by hand, and the image metrics behind `canopy compare`.
#include "image.h"
#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <limits>
#include <memory>
#include <sstream>
#include "engine/core/error.h"

#define STB_IMAGE_STATIC
#define STB_IMAGE_IMPLEMENTATION
#define STBI_ONLY_PNG
#define STBI_ONLY_HDR
#define STB_IMAGE_WRITE_STATIC
#define STB_IMAGE_WRITE_IMPLEMENTATION
#if defined(__GNUC__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wunused-function"
#pragma GCC diagnostic ignored "-Wmissing-field-initializers"
#pragma GCC diagnostic ignored "-Wshadow"
#endif
#include <stb_image.h>
#include <stb_image_write.h>
#if defined(__GNUC__)
#pragma GCC diagnostic pop
#endif

namespace canopy {

std::vector<uint8_t> encodePng(const Image8& image) {
    if (image.width == 0 || image.height == 0 || image.rgba.size() != size_t(image.width) * image.height * 4)
        throw Error("PNG: cannot encode an empty or inconsistent " + std::to_string(image.width) + "x" +
                    std::to_string(image.height) + " image");
    std::vector<uint8_t> out;
    auto append = [](void* context, void* data, int size) {
        auto* bytes = static_cast<std::vector<uint8_t>*>(context);
        bytes->insert(bytes->end(), static_cast<uint8_t*>(data), static_cast<uint8_t*>(data) + size);
    };
    if (!stbi_write_png_to_func(append, &out, int(image.width), int(image.height), 4, image.rgba.data(), int(image.width * 4)))
        throw Error("PNG: cannot encode a " + std::to_string(image.width) + "x" + std::to_string(image.height) + " image");
    return out;
}

void writePng(const std::string& path, const Image8& image) {
    if (image.width == 0 || image.height == 0 || image.rgba.size() != size_t(image.width) * image.height * 4)
        throw Error(path + ": cannot write an empty or inconsistent " + std::to_string(image.width) + "x" +
                    std::to_string(image.height) + " image");
    if (!stbi_write_png(path.c_str(), int(image.width), int(image.height), 4, image.rgba.data(),
                        int(image.width * 4)))
        throw Error(path + ": cannot write PNG (" + std::strerror(errno) + ")");
}

Image8 readPng(const std::string& path) {
    // stb would convert an HDR file to 8 bits with a gamma of its own: not a PNG here.
    if (stbi_is_hdr(path.c_str())) throw Error(path + ": a Radiance HDR image, not a PNG");
    int w = 0, h = 0, n = 0;
    std::unique_ptr<stbi_uc, void (*)(void*)> pixels(stbi_load(path.c_str(), &w, &h, &n, 4), stbi_image_free);
    if (!pixels) throw Error(path + ": cannot read PNG (" + stbi_failure_reason() + ")");
    Image8 image;
    image.width = uint32_t(w);
    image.height = uint32_t(h);
    image.rgba.assign(pixels.get(), pixels.get() + size_t(w) * h * 4);
    return image;
}

void writePfm(const std::string& path, uint32_t width, uint32_t height, uint32_t channels,
              const std::vector<float>& data) {
    if (channels != 1 && channels != 3) throw Error(path + ": PFM holds 1 or 3 channels, not " + std::to_string(channels));
    size_t rowFloats = size_t(width) * channels;
    if (width == 0 || height == 0 || data.size() != rowFloats * height)
        throw Error(path + ": PFM data does not match " + std::to_string(width) + "x" + std::to_string(height) + "x" +
                    std::to_string(channels));
    std::ofstream out(path, std::ios::binary);
    if (!out) throw Error(path + ": cannot open for writing (" + std::strerror(errno) + ")");
    // Scale -1 says little-endian, which is what x86 and every GPU host we target store.
    out << (channels == 3 ? "PF" : "Pf") << "\n" << width << " " << height << "\n-1.0\n";
    for (uint32_t y = height; y-- > 0;) // PFM stores the bottom row first
        out.write(reinterpret_cast<const char*>(data.data() + y * rowFloats), std::streamsize(rowFloats * 4));
    if (!out) throw Error(path + ": write failed");
}

ImageF readPfm(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw Error(path + ": cannot open (" + std::strerror(errno) + ")");
    std::string magic;
    long long w = 0, h = 0;
    double scale = 0.0;
    in >> magic >> w >> h >> scale;
    if (!in || (magic != "PF" && magic != "Pf") || w <= 0 || h <= 0 || w > (1 << 16) || h > (1 << 16) || scale == 0.0)
        throw Error(path + ": not a PFM file (bad header)");
    in.get(); // the single whitespace byte that ends the header
    ImageF image;
    image.width = uint32_t(w);
    image.height = uint32_t(h);
    image.channels = magic == "PF" ? 3 : 1;
    size_t rowFloats = size_t(w) * image.channels;
    image.data.resize(rowFloats * size_t(h));
    for (uint32_t y = image.height; y-- > 0;)
        in.read(reinterpret_cast<char*>(image.data.data() + y * rowFloats), std::streamsize(rowFloats * 4));
    if (!in) throw Error(path + ": PFM data is truncated");
    if (scale > 0.0) // big-endian file: swap bytes (the host is little-endian)
        for (float& f : image.data) {
            uint32_t u;
            std::memcpy(&u, &f, 4);
            u = __builtin_bswap32(u);
            std::memcpy(&f, &u, 4);
        }
    return image;
}

void writeHdr(const std::string& path, const ImageF& image) {
    if (image.channels != 3 || image.width == 0 || image.height == 0 ||
        image.data.size() != size_t(image.width) * image.height * 3)
        throw Error(path + ": cannot write an empty or inconsistent " + std::to_string(image.width) + "x" +
                    std::to_string(image.height) + "x" + std::to_string(image.channels) + " HDR image");
    if (!stbi_write_hdr(path.c_str(), int(image.width), int(image.height), 3, image.data.data()))
        throw Error(path + ": cannot write HDR (" + std::strerror(errno) + ")");
}

ImageF readHdr(const std::string& path) {
    if (!stbi_is_hdr(path.c_str())) {
        std::FILE* f = std::fopen(path.c_str(), "rb");
        if (!f) throw Error(path + ": cannot open (" + std::strerror(errno) + ")");
        std::fclose(f);
        throw Error(path + ": not a Radiance HDR file");
    }
    int w = 0, h = 0, n = 0;
    std::unique_ptr<float, void (*)(void*)> pixels(stbi_loadf(path.c_str(), &w, &h, &n, 3), stbi_image_free);
    if (!pixels) throw Error(path + ": cannot read HDR (" + stbi_failure_reason() + ")");
    ImageF image;
    image.width = uint32_t(w);
    image.height = uint32_t(h);
    image.channels = 3;
    image.data.assign(pixels.get(), pixels.get() + size_t(w) * h * 3);
    return image;
}

static void requireSameSize(const Image8& a, const Image8& b) {
    if (a.width != b.width || a.height != b.height)
        throw Error("image sizes differ: " + std::to_string(a.width) + "x" + std::to_string(a.height) + " vs " +
                    std::to_string(b.width) + "x" + std::to_string(b.height));
}

ImageMetrics compareImages(const Image8& a, const Image8& b, double threshold) {
    requireSameSize(a, b);
    ImageMetrics m;
    size_t pixels = size_t(a.width) * a.height;
    double sumSq = 0.0;
    size_t over = 0;
    for (size_t p = 0; p < pixels; ++p) {
        double pixelMax = 0.0;
        for (int c = 0; c < 3; ++c) { // alpha is ignored: renders are opaque
            double d = std::abs(double(a.rgba[p * 4 + c]) - double(b.rgba[p * 4 + c])) / 255.0;
            sumSq += d * d;
            pixelMax = std::max(pixelMax, d);
        }
        m.maxDiff = std::max(m.maxDiff, pixelMax);
        if (pixelMax > threshold) ++over;
    }
    m.rmse = pixels ? std::sqrt(sumSq / double(pixels * 3)) : 0.0;
    m.psnr = m.rmse == 0.0 ? std::numeric_limits<double>::infinity() : 20.0 * std::log10(1.0 / m.rmse);
    m.fractionOver = pixels ? double(over) / double(pixels) : 0.0;
    return m;
}

Image8 differenceImage(const Image8& a, const Image8& b, double gain) {
    requireSameSize(a, b);
    Image8 d;
    d.width = a.width;
    d.height = a.height;
    d.rgba.resize(a.rgba.size());
    for (size_t i = 0; i < a.rgba.size(); i += 4) {
        for (int c = 0; c < 3; ++c) {
            double v = std::abs(double(a.rgba[i + c]) - double(b.rgba[i + c])) * gain;
            d.rgba[i + c] = uint8_t(std::clamp(std::lround(v), 0L, 255L));
        }
        d.rgba[i + 3] = 255;
    }
    return d;
}

} // namespace canopy
