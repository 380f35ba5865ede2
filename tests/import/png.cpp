// PNG bytes for the importer's fixtures (the engine's encodePng) and data URIs.
#include <cstring>
#include "engine/image/image.h"
#include "gltf_fixture.h"

namespace canopy::test::import {

std::vector<unsigned char> pngBytes(int width, int height, const std::vector<uint8_t>& rgba) {
    EXPECT_EQ(rgba.size(), size_t(width) * size_t(height) * 4);
    return encodePng(Image8{uint32_t(width), uint32_t(height), rgba});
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
