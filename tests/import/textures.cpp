// Textures through the importer: PNG decoding (data URI, external file, bufferView), the mip
// chains worked out by hand (linear and sRGB), one stored chain per (image, colour space),
// samplers, KHR_texture_transform, and the one-line errors of broken images.
#include <array>
#include <cmath>
#include "gltf_fixture.h"

namespace canopy::test::import {
namespace {

// IEC 61966-2-1, written out here so the expected values do not come from the importer.
double decode(uint32_t byte) {
    double c = byte / 255.0;
    return c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4);
}
uint32_t encode(double l) {
    double c = l <= 0.0031308 ? l * 12.92 : 1.055 * std::pow(l, 1.0 / 2.4) - 0.055;
    return uint32_t(std::lround(c * 255.0));
}

using Rgba = std::array<uint32_t, 4>;
uint32_t packed(const Rgba& c) { return c[0] | c[1] << 8 | c[2] << 16 | c[3] << 24; }

// The mean of some texels: rgb through linear space when srgb, alpha always as is.
Rgba mean(const std::vector<Rgba>& texels, bool srgb) {
    Rgba out{};
    for (int c = 0; c < 4; ++c) {
        double sum = 0;
        for (const Rgba& t : texels) sum += srgb && c < 3 ? decode(t[size_t(c)]) : t[size_t(c)] / 255.0;
        double m = sum / double(texels.size());
        out[size_t(c)] = srgb && c < 3 ? encode(m) : uint32_t(std::lround(m * 255.0));
    }
    return out;
}

// 4 x 2, row 0 on top.
const std::vector<Rgba> kImage = {{255, 0, 0, 255}, {0, 255, 0, 255},     {0, 0, 255, 128},  {255, 255, 255, 0},
                                  {0, 0, 0, 255},   {255, 255, 255, 255}, {10, 20, 30, 40}, {200, 100, 50, 250}};

std::vector<uint8_t> bytesOf(const std::vector<Rgba>& image) {
    std::vector<uint8_t> out;
    for (const Rgba& t : image)
        for (uint32_t c : t) out.push_back(uint8_t(c));
    return out;
}

std::string imageUri() { return dataUri("image/png", pngBytes(4, 2, bytesOf(kImage))); }

// One material reading the image as base colour and as metallicRoughness.
GltfBuilder bothWays() {
    GltfBuilder g;
    int tex = g.texture(g.image({{"uri", imageUri()}}));
    g.material({{"pbrMetallicRoughness", {{"baseColorTexture", {{"index", tex}}}, {"metallicRoughnessTexture", {{"index", tex}}}}}});
    quadScene(g, {0});
    return g;
}

void expectChain(const Scene& s, const gpu::Texture& t, bool srgb) {
    SCOPED_TRACE(srgb ? "sRGB" : "linear");
    EXPECT_EQ(t.width, 4u);
    EXPECT_EQ(t.height, 2u);
    ASSERT_EQ(t.levels, 3u); // 4x2, 2x1, 1x1
    EXPECT_EQ(t.srgb, srgb ? 1u : 0u);
    ASSERT_LE(size_t(t.texelOffset) + 11, s.texels.size());
    const uint32_t* level0 = &s.texels[t.texelOffset];
    for (size_t i = 0; i < 8; ++i) EXPECT_EQ(level0[i], packed(kImage[i])) << "level 0 texel " << i;
    // Level 1: the 2x2 blocks of level 0; level 2: level 1's two texels (it is one texel high).
    Rgba a = mean({kImage[0], kImage[1], kImage[4], kImage[5]}, srgb);
    Rgba b = mean({kImage[2], kImage[3], kImage[6], kImage[7]}, srgb);
    EXPECT_EQ(level0[8], packed(a));
    EXPECT_EQ(level0[9], packed(b));
    EXPECT_EQ(level0[10], packed(mean({a, b}, srgb)));
    // By hand for the first block: r and g are 1, 0, 0, 1, b is 0, 0, 0, 1. Linear: means 0.5
    // and 0.25 -> 128, 64. sRGB: linear 0.5 and 0.25 encode to 0.7354 and 0.5371 -> 188, 137.
    EXPECT_EQ(a, srgb ? Rgba({188, 188, 137, 255}) : Rgba({128, 128, 64, 255}));
}

} // namespace

TEST_F(Import, DataUriPngDecodesToTheTexelsAndMipChains) {
    Scene s = loadScene(bothWays().write(dir, "png"));
    ASSERT_EQ(s.textures.size(), 2u) << "one texture per colour space the image is read in";
    const gpu::Material& m = s.materials[0];
    ASSERT_GE(m.baseColorTexture.texture, 0);
    ASSERT_GE(m.metallicRoughnessTexture.texture, 0);
    const gpu::Texture& colour = s.textures[size_t(m.baseColorTexture.texture)];
    const gpu::Texture& data = s.textures[size_t(m.metallicRoughnessTexture.texture)];
    expectChain(s, colour, true);
    expectChain(s, data, false);
    EXPECT_NE(colour.texelOffset, data.texelOffset);
    EXPECT_EQ(s.texels.size(), 22u) << "two chains of 8 + 2 + 1 texels";
    EXPECT_EQ(m.emissiveTexture.texture, -1);
    EXPECT_EQ(s.textureCount, 1u);
    EXPECT_TRUE(s.features.textures);
    EXPECT_TRUE(s.features.reflection) << "a metallicRoughness texture can lower the roughness";
}

TEST_F(Import, ExternalAndBufferViewImagesDecodeAlike) {
    std::vector<unsigned char> png = pngBytes(4, 2, bytesOf(kImage));
    fs::create_directories(dir / "maps");
    writeBytes(dir / "maps" / "a b.png", png);
    GltfBuilder g;
    int external = g.texture(g.image({{"uri", "maps/a%20b.png"}}));
    int view = g.view(png.data(), png.size());
    int embedded = g.texture(g.image({{"bufferView", view}, {"mimeType", "image/png"}}));
    g.material({{"pbrMetallicRoughness", {{"baseColorTexture", {{"index", external}}}}}});
    g.material({{"emissiveTexture", {{"index", embedded}}}, {"emissiveFactor", {1, 1, 1}}});
    quadScene(g, {0, 1});
    Scene s = loadScene(g.write(dir, "files"));
    ASSERT_EQ(s.textures.size(), 2u);
    for (const gpu::Texture& t : s.textures) expectChain(s, t, true); // baseColor and emissive are colour
    EXPECT_TRUE(s.features.emissive);
}

TEST_F(Import, OneChainPerImageAndColourSpaceSharedBySamplers) {
    GltfBuilder g;
    int img = g.image({{"uri", imageUri()}});
    int clampMirrorNearest = g.sampler({{"wrapS", 33071}, {"wrapT", 33648}, {"magFilter", 9728}});
    int repeatClampLinear = g.sampler({{"wrapS", 10497}, {"wrapT", 33071}, {"magFilter", 9729}, {"minFilter", 9728}});
    int empty = g.sampler(json::object()); // the same state as no sampler
    int a = g.texture(img, clampMirrorNearest), b = g.texture(img, repeatClampLinear), c = g.texture(img),
        d = g.texture(img, empty);
    for (int t : {a, b, c, d, a}) g.material({{"pbrMetallicRoughness", {{"baseColorTexture", {{"index", t}}}}}});
    quadScene(g, {0, 1, 2, 3, 4});
    Scene s = loadScene(g.write(dir, "samplers"));
    ASSERT_EQ(s.textures.size(), 3u) << "one per (image, colour space, sampler state)";
    auto textureOf = [&](size_t m) { return s.materials[m].baseColorTexture.texture; };
    EXPECT_EQ(textureOf(3), textureOf(2));
    EXPECT_EQ(textureOf(4), textureOf(0));
    const gpu::Texture& ta = s.textures[size_t(textureOf(0))];
    const gpu::Texture& tb = s.textures[size_t(textureOf(1))];
    const gpu::Texture& tc = s.textures[size_t(textureOf(2))];
    EXPECT_EQ(ta.wrapS, gpu::kWrapClamp);
    EXPECT_EQ(ta.wrapT, gpu::kWrapMirror);
    EXPECT_EQ(ta.nearest, 1u);
    EXPECT_EQ(tb.wrapS, gpu::kWrapRepeat);
    EXPECT_EQ(tb.wrapT, gpu::kWrapClamp);
    EXPECT_EQ(tb.nearest, 0u);
    EXPECT_EQ(tc.wrapS, gpu::kWrapRepeat); // no sampler: repeat, linear
    EXPECT_EQ(tc.wrapT, gpu::kWrapRepeat);
    EXPECT_EQ(tc.nearest, 0u);
    EXPECT_EQ(ta.texelOffset, tb.texelOffset);
    EXPECT_EQ(ta.texelOffset, tc.texelOffset);
    EXPECT_EQ(s.texels.size(), 11u) << "one chain for every sampler";
}

TEST_F(Import, TextureTransformAndTexCoord) {
    GltfBuilder g;
    int tex = g.texture(g.image({{"uri", imageUri()}}));
    json transform = {{"offset", {0.5, -0.25}}, {"rotation", 1.5}, {"scale", {2, 3}}, {"texCoord", 1}};
    g.material({{"pbrMetallicRoughness",
                 {{"baseColorTexture", {{"index", tex}, {"extensions", {{"KHR_texture_transform", transform}}}}},
                  {"metallicRoughnessTexture", {{"index", tex}, {"texCoord", 1}}}}},
                {"emissiveTexture", {{"index", tex}, {"extensions", {{"KHR_texture_transform", {{"rotation", 0.25}}}}}}}});
    g.doc["extensionsUsed"] = {"KHR_texture_transform"};
    quadScene(g, {0});
    Scene s = loadScene(g.write(dir, "transform"));
    const gpu::TextureRef& base = s.materials[0].baseColorTexture;
    EXPECT_EQ(base.texCoord, 1u) << "the extension's texCoord overrides the textureInfo's";
    EXPECT_EQ(base.offset, glm::vec2(0.5f, -0.25f));
    EXPECT_EQ(base.rotation, 1.5f);
    EXPECT_EQ(base.scale, glm::vec2(2.0f, 3.0f));
    const gpu::TextureRef& mr = s.materials[0].metallicRoughnessTexture;
    EXPECT_EQ(mr.texCoord, 1u);
    EXPECT_EQ(mr.offset, glm::vec2(0.0f));
    EXPECT_EQ(mr.rotation, 0.0f);
    EXPECT_EQ(mr.scale, glm::vec2(1.0f));
    const gpu::TextureRef& em = s.materials[0].emissiveTexture;
    EXPECT_EQ(em.texCoord, 0u);
    EXPECT_EQ(em.rotation, 0.25f);
    EXPECT_EQ(em.scale, glm::vec2(1.0f)) << "absent: identity";
    EXPECT_EQ(s.uv0.size(), 2u);
    EXPECT_EQ(s.uv1.size(), 2u);
}

TEST_F(Import, OnlyImagesOfUsedMaterialsAreDecoded) {
    GltfBuilder g;
    int missing = g.texture(g.image({{"uri", "not-there.png"}}));
    int corrupt = g.texture(g.image({{"uri", "data:image/png;base64,AAAAAAAA"}}));
    g.material({{"pbrMetallicRoughness", {{"baseColorTexture", {{"index", missing}}}}}});
    g.material({{"emissiveTexture", {{"index", corrupt}}}});
    quadScene(g, {-1}); // the default material only
    Scene s = loadScene(g.write(dir, "unused"));
    EXPECT_TRUE(s.textures.empty());
    EXPECT_TRUE(s.texels.empty());
    EXPECT_TRUE(s.uv0.empty());
    EXPECT_EQ(s.materials[0].baseColorTexture.texture, -1) << "an unused material keeps no texture";
    EXPECT_FALSE(s.features.textures);
    EXPECT_TRUE(s.warnings.empty());
}

// One PNG in a GLB bufferView, read as base colour.
void expectOneGlbTexture(const std::string& path) {
    {
        SCOPED_TRACE(path);
        Scene s = loadScene(path);
        EXPECT_TRUE(s.features.textures);
        ASSERT_EQ(s.textures.size(), 1u);
        const gpu::Texture& t = s.textures[0];
        EXPECT_EQ(t.srgb, 1u);
        EXPECT_EQ(t.levels, uint32_t(std::floor(std::log2(std::max(t.width, t.height)))) + 1);
        EXPECT_EQ(s.uv0.size(), s.triangles.size());
        EXPECT_TRUE(s.uv1.empty());
        EXPECT_EQ(s.normals.size(), s.triangles.size());
    }
}

TEST_F(Import, GlbWithATexture) { expectOneGlbTexture(test::fixturePath("box")); }

TEST_F(Import, RealScenesWithTextures) {
    CANOPY_SCENE(boxTextured, "BoxTextured");
    CANOPY_SCENE(duck, "Duck");
    expectOneGlbTexture(boxTextured);
    expectOneGlbTexture(duck);
}

// ---- broken images and textures: one line naming the file and the object ------------------

// A missing image file is a warning (test_import.cpp: MissingTextureImageIsAWarningAndTheFactorAlone);
// an image that is there but broken, or a texture that names what does not exist, is an error.
TEST_F(Import, BrokenImagesAndTextures) {
    std::vector<unsigned char> notPng = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n', 1, 2, 3, 4, 5, 6, 7, 8};
    struct Case {
        std::string name, expected;
        json image, sampler; // sampler null: none
        int source = 0;
    };
    const std::vector<Case> cases = {
        {"corrupt", "image 0: cannot decode the image", {{"uri", dataUri("image/png", notPng)}}, nullptr},
        {"mediatype", "image 0: unsupported data URI media type", {{"uri", "data:image/webp;base64,AAAA"}}, nullptr},
        {"huge", "image 0: is 16385 x 1 texels, larger than 16384 on a side",
         {{"uri", dataUri("image/png", pngBytes(16385, 1, std::vector<uint8_t>(16385 * 4, 7)))}}, nullptr},
        {"nosource", "texture 0: source image 3 does not exist", {{"uri", imageUri()}}, nullptr, 3},
        {"nosampler", "texture 0: sampler 0 does not exist", {{"uri", imageUri()}}, nullptr},
        {"wrap", "sampler 0: wrapT 1234 is not 10497 (REPEAT)", {{"uri", imageUri()}}, {{"wrapT", 1234}}},
        {"mag", "sampler 0: magFilter 9986 is not 9728 (NEAREST) or 9729 (LINEAR)", {{"uri", imageUri()}},
         {{"magFilter", 9986}}},
    };
    for (const auto& c : cases) {
        SCOPED_TRACE(c.name);
        GltfBuilder g;
        g.image(c.image);
        g.doc["textures"] = json::array({{{"source", c.source}}});
        if (!c.sampler.is_null()) g.sampler(c.sampler);
        if (!c.sampler.is_null() || c.name == "nosampler") g.doc["textures"][0]["sampler"] = 0;
        g.material({{"name", "M"}, {"pbrMetallicRoughness", {{"baseColorTexture", {{"index", 0}}}}}});
        quadScene(g, {0});
        expectError(g.write(dir, c.name), c.expected);
    }
    // An empty image file: tinygltf would refuse the whole file without saying why.
    GltfBuilder g;
    writeBytes(dir / "empty.png", {});
    g.texture(g.image({{"uri", "empty.png"}}));
    quadScene(g, {-1});
    expectError(g.write(dir, "emptyimage"), "image 0 'empty.png': file is empty");
}

} // namespace canopy::test::import
