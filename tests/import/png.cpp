// PNG bytes for the importer's fixtures (the engine's encodePng) and data URIs.
#include <cstring>
#include "engine/image/image.h"
#include "gltf_fixture.h"
#include "tools/fixtures/base64.h"

namespace canopy::test::import {

std::vector<unsigned char> pngBytes(int width, int height, const std::vector<uint8_t>& rgba) {
    EXPECT_EQ(rgba.size(), size_t(width) * size_t(height) * 4);
    return encodePng(Image8{uint32_t(width), uint32_t(height), rgba});
}

std::string dataUri(const std::string& media, const std::vector<unsigned char>& in) {
    return "data:" + media + ";base64," + fixtures::base64(in);
}

} // namespace canopy::test::import
