// PNG bytes for the importer's fixtures (stb_image_write, a static copy) and data URIs.
#include <cstring>
#include "gltf_fixture.h"

#define STB_IMAGE_WRITE_STATIC
#define STB_IMAGE_WRITE_IMPLEMENTATION
#if defined(__GNUC__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wunused-function"
#pragma GCC diagnostic ignored "-Wmissing-field-initializers"
#pragma GCC diagnostic ignored "-Wshadow"
#endif
#include <stb_image_write.h>
#if defined(__GNUC__)
#pragma GCC diagnostic pop
#endif

namespace canopy::test::import {

namespace {
void append(void* context, void* data, int size) {
    auto* out = static_cast<std::vector<unsigned char>*>(context);
    auto* p = static_cast<unsigned char*>(data);
    out->insert(out->end(), p, p + size);
}
} // namespace

std::vector<unsigned char> pngBytes(int width, int height, const std::vector<uint8_t>& rgba) {
    std::vector<unsigned char> out;
    EXPECT_EQ(rgba.size(), size_t(width) * size_t(height) * 4);
    EXPECT_NE(stbi_write_png_to_func(&append, &out, width, height, 4, rgba.data(), width * 4), 0);
    return out;
}

std::string dataUri(const std::string& media, const std::vector<unsigned char>& in) {
    static const char* kAlphabet = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    std::string out = "data:" + media + ";base64,";
    for (size_t i = 0; i < in.size(); i += 3) {
        uint32_t v = uint32_t(in[i]) << 16;
        if (i + 1 < in.size()) v |= uint32_t(in[i + 1]) << 8;
        if (i + 2 < in.size()) v |= uint32_t(in[i + 2]);
        out += kAlphabet[(v >> 18) & 63];
        out += kAlphabet[(v >> 12) & 63];
        out += i + 1 < in.size() ? kAlphabet[(v >> 6) & 63] : '=';
        out += i + 2 < in.size() ? kAlphabet[v & 63] : '=';
    }
    return out;
}

} // namespace canopy::test::import
