// The CPU reference of docs/shading.md (engine/reference/cpu_render.h and its parts): texture
// sampling (wrap modes, bilinear, sRGB, trilinear, the transform), the flag-aware scene queries,
// and whole renders of scenes built here whose answers are known without the code under test: a
// mirror shows what a camera mirrored in its plane sees, glass of IOR 1 is invisible, total
// internal reflection past the critical angle, ray counts of a glass slab before a mirror worked
// out by hand. No GPU.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstring>
#include <cstdio>
#include <random>

#include "engine/core/error.h"
#include "engine/frame/camera.h"
#include "engine/reference/cpu_render.h"
#include "engine/reference/hit_shading.h"
#include "engine/reference/scene_query.h"
#include "engine/reference/texture_sampling.h"
#include "engine/scene/generated_scene.h"
#include "engine/scene/scene.h"
#include "support/shading_scenes.h"
#include "support/test_support.h"

using namespace canopy;
namespace ref = canopy::reference;
using namespace canopy::test;
using glm::vec2;
using glm::vec3;
using glm::vec4;

namespace {

constexpr float kPiF = 3.14159265358979f;
constexpr double kPi = 3.14159265358979323846;

// ---- scenes built in code: tests/support/shading_scenes.h ------------------------------

uint32_t packRgba(int r, int g, int b, int a) { return uint32_t(r) | uint32_t(g) << 8 | uint32_t(b) << 16 | uint32_t(a) << 24; }

// A scene holding one texture with the given levels (level 0 first, each max(1, w >> l) x ...).
Scene textureScene(uint32_t w, uint32_t h, const std::vector<std::vector<uint32_t>>& levels, uint32_t wrap,
                   bool srgb = false, bool nearest = false) {
    Scene s;
    gpu::Texture t{};
    t.texelOffset = 3; // not at 0, so that offsets are honoured
    t.width = w;
    t.height = h;
    t.levels = uint32_t(levels.size());
    t.wrapS = t.wrapT = wrap;
    t.srgb = srgb ? 1 : 0;
    t.nearest = nearest ? 1 : 0;
    s.textures.push_back(t);
    s.texels.assign(3, packRgba(1, 2, 3, 4));
    for (const auto& l : levels) s.texels.insert(s.texels.end(), l.begin(), l.end());
    return s;
}
gpu::TextureRef textureRef() { return gpu::TextureRef{0, 0, 0.0f, 0.0f, vec2(0.0f), vec2(1.0f)}; }

// ---- texture sampling --------------------------------------------------------------------

TEST(CpuRenderTexture, WrapModes) {
    // Repeat: i mod n; clamp: the edge texel; mirror: ... 1 0 | 0 1 2 3 | 3 2 1 0 | 0 1 ...
    const int repeat[] = {-5, 3, -1, 3, 0, 0, 3, 3, 4, 0, 9, 1};
    for (int k = 0; k < 12; k += 2) EXPECT_EQ(ref::wrapTexelIndex(repeat[k], 4, gpu::kWrapRepeat), repeat[k + 1]) << repeat[k];
    const int clampCases[] = {-7, 0, -1, 0, 2, 2, 4, 3, 100, 3};
    for (int k = 0; k < 10; k += 2) EXPECT_EQ(ref::wrapTexelIndex(clampCases[k], 4, gpu::kWrapClamp), clampCases[k + 1]);
    const int mirror[] = {-2, 1, -1, 0, 0, 0, 3, 3, 4, 3, 5, 2, 7, 0, 8, 0, 9, 1, -8, 0, -9, 0, -5, 3};
    for (int k = 0; k < 24; k += 2) EXPECT_EQ(ref::wrapTexelIndex(mirror[k], 4, gpu::kWrapMirror), mirror[k + 1]) << mirror[k];
    EXPECT_EQ(ref::wrapTexelIndex(-3, 1, gpu::kWrapMirror), 0);
}

TEST(CpuRenderTexture, BilinearMidpointsAndWrapAtTheEdge) {
    // 2x1: black, white. Texel centres at u = 0.25 and 0.75; halfway between them u = 0.5.
    const std::vector<uint32_t> texels = {packRgba(0, 0, 0, 255), packRgba(255, 255, 255, 255)};
    const Scene clampScene = textureScene(2, 1, {texels}, gpu::kWrapClamp);
    const Scene repeatScene = textureScene(2, 1, {texels}, gpu::kWrapRepeat);
    const gpu::TextureRef r = textureRef();
    EXPECT_FLOAT_EQ(ref::sampleTexture(clampScene, r, vec2(0.25f, 0.5f), 0.0f).r, 0.0f);
    EXPECT_FLOAT_EQ(ref::sampleTexture(clampScene, r, vec2(0.75f, 0.5f), 0.0f).r, 1.0f);
    EXPECT_FLOAT_EQ(ref::sampleTexture(clampScene, r, vec2(0.5f, 0.5f), 0.0f).r, 0.5f);
    EXPECT_FLOAT_EQ(ref::sampleTexture(clampScene, r, vec2(0.375f, 0.5f), 0.0f).g, 0.25f);
    EXPECT_FLOAT_EQ(ref::sampleTexture(clampScene, r, vec2(0.5f, 0.5f), 0.0f).a, 1.0f);
    // At u = 0 the footprint straddles the left edge: clamp sees black twice, repeat black and white.
    EXPECT_FLOAT_EQ(ref::sampleTexture(clampScene, r, vec2(0.0f, 0.5f), 0.0f).r, 0.0f);
    EXPECT_FLOAT_EQ(ref::sampleTexture(repeatScene, r, vec2(0.0f, 0.5f), 0.0f).r, 0.5f);
    EXPECT_FLOAT_EQ(ref::sampleTexture(repeatScene, r, vec2(1.0f, 0.5f), 0.0f).r, 0.5f);
    EXPECT_FLOAT_EQ(ref::sampleTexture(repeatScene, r, vec2(2.25f, -3.5f), 0.0f).r, 0.0f);
    // Rows: 1x2, red on top (row 0 is v = 0), blue below.
    const Scene column = textureScene(1, 2, {{packRgba(255, 0, 0, 255), packRgba(0, 0, 255, 255)}}, gpu::kWrapClamp);
    const vec4 top = ref::sampleTexture(column, r, vec2(0.5f, 0.25f), 0.0f);
    EXPECT_FLOAT_EQ(top.r, 1.0f);
    EXPECT_FLOAT_EQ(top.b, 0.0f);
    const vec4 mid = ref::sampleTexture(column, r, vec2(0.5f, 0.5f), 0.0f);
    EXPECT_FLOAT_EQ(mid.r, 0.5f);
    EXPECT_FLOAT_EQ(mid.b, 0.5f);
    // Huge and non-finite uv never overflow or poison the index.
    EXPECT_TRUE(std::isfinite(ref::sampleTexture(repeatScene, r, vec2(3e30f, -1e25f), 0.0f).r));
    EXPECT_FLOAT_EQ(ref::sampleTexture(clampScene, r, vec2(NAN, 0.5f), 0.0f).r, 0.0f); // uv (0, 0)
}

TEST(CpuRenderTexture, NearestPicksTheTexelUnderUv) {
    const std::vector<uint32_t> texels = {packRgba(0, 0, 0, 255), packRgba(255, 255, 255, 255)};
    const Scene s = textureScene(2, 1, {texels, {packRgba(51, 51, 51, 255)}}, gpu::kWrapRepeat, false, true);
    const gpu::TextureRef r = textureRef();
    EXPECT_FLOAT_EQ(ref::sampleTexture(s, r, vec2(0.49f, 0.5f), 0.0f).r, 0.0f);
    EXPECT_FLOAT_EQ(ref::sampleTexture(s, r, vec2(0.51f, 0.5f), 0.0f).r, 1.0f);
    EXPECT_FLOAT_EQ(ref::sampleTexture(s, r, vec2(-0.25f, 0.5f), -3.0f).r, 1.0f); // lod clamps to 0; repeat
    // Above level 0 NEAREST is magnification only: trilinear, here all of level 1.
    EXPECT_FLOAT_EQ(ref::sampleTexture(s, r, vec2(0.49f, 0.5f), 1.0f).r, 0.2f);
}

TEST(CpuRenderTexture, SrgbDecodedPerTexelBeforeFiltering) {
    // IEC 61966-2-1 by hand: 10/255 is on the linear segment, 128/255 on the power one.
    EXPECT_NEAR(ref::srgbToLinear(10.0f / 255.0f), 10.0 / 255.0 / 12.92, 1e-7);
    EXPECT_NEAR(ref::srgbToLinear(128.0f / 255.0f), std::pow((128.0 / 255.0 + 0.055) / 1.055, 2.4), 1e-6);
    EXPECT_NEAR(ref::srgbToLinear(128.0f / 255.0f), 0.2158605, 1e-6);
    EXPECT_FLOAT_EQ(ref::srgbToLinear(1.0f), 1.0f);
    EXPECT_NEAR(ref::linearToSrgb(0.2158605f), 128.0 / 255.0, 2e-6);
    EXPECT_EQ(ref::linearToSrgb(NAN), 0.0f);
    EXPECT_NEAR(ref::linearToSrgb(7.0f), 1.0f, 1e-6f); // clamped to 1 first
    const std::vector<uint32_t> texels = {packRgba(128, 10, 0, 128), packRgba(255, 255, 255, 0)};
    const Scene s = textureScene(2, 1, {texels}, gpu::kWrapClamp, true);
    const vec4 left = ref::sampleTexture(s, textureRef(), vec2(0.25f, 0.5f), 0.0f);
    EXPECT_NEAR(left.r, 0.2158605, 1e-6);
    EXPECT_NEAR(left.g, 10.0 / 255.0 / 12.92, 1e-7);
    EXPECT_NEAR(left.a, 128.0 / 255.0, 1e-7); // alpha stays linear
    const vec4 mid = ref::sampleTexture(s, textureRef(), vec2(0.5f, 0.5f), 0.0f);
    EXPECT_NEAR(mid.r, (0.2158605 + 1.0) / 2.0, 1e-6); // the mean of decoded values, not decode(mean)
    EXPECT_NEAR(mid.a, 64.0 / 255.0, 1e-6);
}

TEST(CpuRenderTexture, LodBetweenLevelsMixesThem) {
    // 4x2: level 0 white, level 1 (2x1) grey 0.4, level 2 (1x1) black.
    const std::vector<uint32_t> l0(8, packRgba(255, 255, 255, 255));
    const std::vector<uint32_t> l1(2, packRgba(102, 102, 102, 255));
    const std::vector<uint32_t> l2(1, packRgba(0, 0, 0, 255));
    const Scene s = textureScene(4, 2, {l0, l1, l2}, gpu::kWrapRepeat);
    const gpu::TextureRef r = textureRef();
    const vec2 uv(0.3f, 0.6f);
    EXPECT_FLOAT_EQ(ref::sampleTexture(s, r, uv, 0.0f).r, 1.0f);
    EXPECT_NEAR(ref::sampleTexture(s, r, uv, 0.25f).r, 0.75 * 1.0 + 0.25 * 0.4, 1e-6);
    EXPECT_NEAR(ref::sampleTexture(s, r, uv, 1.0f).r, 0.4, 1e-6);
    EXPECT_NEAR(ref::sampleTexture(s, r, uv, 1.5f).r, 0.2, 1e-6);
    EXPECT_FLOAT_EQ(ref::sampleTexture(s, r, uv, 2.0f).r, 0.0f);
    EXPECT_FLOAT_EQ(ref::sampleTexture(s, r, uv, 9.0f).r, 0.0f);  // clamped to the last level
    EXPECT_FLOAT_EQ(ref::sampleTexture(s, r, uv, -4.0f).r, 1.0f); // and to level 0
    EXPECT_FLOAT_EQ(ref::sampleTexture(s, r, uv, NAN).r, 1.0f);
}

TEST(CpuRenderTexture, TransformRotatesUvByNinetyDegrees) {
    // KHR_texture_transform: x' = cos*x + sin*y, y' = -sin*x + cos*y; by 90 degrees (x, y) -> (y, -x).
    gpu::TextureRef r = textureRef();
    r.rotation = kPiF / 2.0f;
    const vec2 t = ref::transformUv(r, vec2(0.3f, 0.1f));
    EXPECT_NEAR(t.x, 0.1f, 1e-6f);
    EXPECT_NEAR(t.y, -0.3f, 1e-6f);
    // Scale first, then rotation, then offset.
    r.scale = vec2(2.0f, 4.0f);
    r.offset = vec2(0.5f, 0.25f);
    const vec2 u = ref::transformUv(r, vec2(0.3f, 0.1f)); // scaled (0.6, 0.4) -> rotated (0.4, -0.6)
    EXPECT_NEAR(u.x, 0.9f, 1e-6f);
    EXPECT_NEAR(u.y, -0.35f, 1e-6f);
    // 2x2 quadrants: red, green / blue, white. uv (0.25, 0.75) is blue; rotated it reads
    // (0.75, -0.25) = (0.75, 0.75) under repeat: white.
    const Scene s = textureScene(2, 2,
                                 {{packRgba(255, 0, 0, 255), packRgba(0, 255, 0, 255), packRgba(0, 0, 255, 255),
                                   packRgba(255, 255, 255, 255)}},
                                 gpu::kWrapRepeat, false, true);
    gpu::TextureRef plain = textureRef(), turned = textureRef();
    turned.rotation = kPiF / 2.0f;
    EXPECT_EQ(ref::sampleTexture(s, plain, vec2(0.25f, 0.75f), 0.0f), vec4(0, 0, 1, 1));
    EXPECT_EQ(ref::sampleTexture(s, turned, vec2(0.25f, 0.75f), 0.0f), vec4(1, 1, 1, 1));
    EXPECT_EQ(ref::sampleTexture(s, turned, vec2(0.75f, 0.75f), 0.0f), vec4(0, 1, 0, 1)); // (0.75, -0.75): top right
}

TEST(CpuRenderTexture, RayConeLod) {
    // log2(w / |cos|) + 0.5 * log2(uvArea * W * H / worldArea), by hand.
    EXPECT_NEAR(ref::rayConeLod(0.01f, 1.0f, 0.5f, 0.5f, 256, 256), std::log2(0.01) + 8.0, 1e-5);
    EXPECT_NEAR(ref::rayConeLod(0.01f, -0.5f, 0.5f, 0.5f, 256, 256), std::log2(0.01) + 9.0, 1e-5);
    EXPECT_NEAR(ref::rayConeLod(0.02f, 1.0f, 0.125f, 2.0f, 64, 16), std::log2(0.02) + 0.5 * std::log2(64.0), 1e-5);
    EXPECT_NEAR(ref::rayConeLod(0.01f, 0.0f, 1.0f, 1.0f, 1, 1), std::log2(0.01 / 1e-4), 1e-4); // grazing: cos floored at 1e-4
    EXPECT_EQ(ref::rayConeLod(0.01f, 1.0f, 0.0f, 1.0f, 256, 256), 0.0f); // a zero area: lod 0
    EXPECT_EQ(ref::rayConeLod(0.01f, 1.0f, 1.0f, 0.0f, 256, 256), 0.0f);
    EXPECT_NEAR(ref::coneSpread(std::tan(kPiF / 8.0f), 512), std::atan(2.0 * std::tan(kPi / 8.0) / 512.0), 1e-9);
    // textureLod reads the triangle: world area 0.5 (unit right triangle), uv area 0.5 * scale 2*2.
    Scene s = textureScene(16, 16, {std::vector<uint32_t>(256, 0)}, gpu::kWrapRepeat);
    addTriangle(s, vec3(0, 0, 0), vec3(1, 0, 0), vec3(0, 1, 0), 0);
    s.uv0.push_back(gpu::TriangleUvs{vec2(0, 0), vec2(1, 0), vec2(0, 1)});
    gpu::TextureRef r = textureRef();
    r.scale = vec2(2.0f, -2.0f);
    EXPECT_NEAR(ref::textureLod(s, r, 0, 0.25f, -1.0f), std::log2(0.25) + 0.5 * std::log2(0.5 * 4.0 * 256.0 / 0.5), 1e-5);
    r.texCoord = 1; // no such set: lod 0
    EXPECT_EQ(ref::textureLod(s, r, 0, 0.25f, -1.0f), 0.0f);
}

// ---- the scene queries: alpha mask and single-sided triangles -----------------------------

TEST(CpuRenderQuery, CullBackAndAlphaMaskAreNoHits) {
    Scene s;
    gpu::Material oneSided = diffuse(vec3(0.5f));
    gpu::Material masked = diffuse(vec3(0.5f));
    masked.doubleSided = 1;
    masked.alphaMode = gpu::kAlphaMask;
    masked.alphaCutoff = 0.5f;
    const uint32_t mOne = addMaterial(s, oneSided), mMask = addMaterial(s, masked);
    // z = 0 faces +z, one-sided; z = -1 masked, alpha from vertex colours: 0 at x = -1, 1 at x = 1.
    addQuad(s, vec3(-1, -1, 0), vec3(1, -1, 0), vec3(1, 1, 0), vec3(-1, 1, 0), mOne);
    addQuad(s, vec3(-1, -1, -1), vec3(1, -1, -1), vec3(1, 1, -1), vec3(-1, 1, -1), mMask);
    addQuad(s, vec3(-1, -1, -2), vec3(1, -1, -2), vec3(1, 1, -2), vec3(-1, 1, -2), mOne);
    const gpu::TriangleColors none{vec4(1), vec4(1), vec4(1)};
    s.colors = {none, none,
                gpu::TriangleColors{vec4(1, 1, 1, 0), vec4(1, 1, 1, 1), vec4(1, 1, 1, 1)},
                gpu::TriangleColors{vec4(1, 1, 1, 0), vec4(1, 1, 1, 1), vec4(1, 1, 1, 0)},
                none, none};
    finish(s);
    ASSERT_EQ(s.triangles[0].flags, gpu::kTriangleCullBack);
    ASSERT_EQ(s.triangles[2].flags, gpu::kTriangleAlphaMask);
    const ref::CpuScene cs = ref::prepareCpuScene(s);
    auto down = [](float x, float y) { return gpu::Ray{vec3(x, y, 5.0f), 0.0f, vec3(0, 0, -1), 1e30f}; };
    auto up = [](float x, float y) { return gpu::Ray{vec3(x, y, -5.0f), 0.0f, vec3(0, 0, 1), 1e30f}; };
    EXPECT_EQ(ref::closestHitScene(cs, down(0.3f, 0.2f)).prim, 0u); // the front of the one-sided quad
    // From below: the one-sided z = -2 and z = 0 quads are seen from their backs; x = 0.6 is opaque
    // on the mask (alpha 0.8), x = -0.6 transparent (0.2): nothing there.
    EXPECT_EQ(s.triangles[ref::closestHitScene(cs, up(0.6f, 0.3f)).prim].material, mMask);
    EXPECT_EQ(ref::closestHitScene(cs, up(-0.6f, -0.3f)).prim, gpu::kInvalid);
    EXPECT_FALSE(ref::anyHitScene(cs, up(-0.6f, -0.3f)));
    EXPECT_TRUE(ref::anyHitScene(cs, up(0.6f, 0.3f)));
    // From above through the one-sided top at x = -0.6: the mask lets it through to z = -2.
    const gpu::Hit through = ref::closestHitScene(cs, gpu::Ray{vec3(-0.6f, -0.3f, -0.5f), 0.0f, vec3(0, 0, -1), 1e30f});
    EXPECT_EQ(through.prim / 2, 2u);
    EXPECT_NEAR(through.t, 1.5f, 1e-6f);
    EXPECT_NEAR(ref::maskAlpha(s, 2, 0.4f, 0.5f), 0.9f, 1e-6f); // corner weights: 0.1 * 0 + 0.4 * 1 + 0.5 * 1
    // Brute force with the same filter agrees on random rays.
    std::mt19937 rng(7);
    std::uniform_real_distribution<float> pos(-1.5f, 1.5f);
    for (int i = 0; i < 500; ++i) {
        const vec3 o(pos(rng), pos(rng), 3.0f * pos(rng));
        const vec3 d = glm::normalize(vec3(pos(rng), pos(rng), pos(rng)));
        const gpu::Ray r{o, 0.0f, d, 1e30f};
        auto accept = [&](uint32_t prim, const ref::RefHit& h) { return ref::acceptsHit(s, prim, d, float(h.u), float(h.v)); };
        EXPECT_EQ(ref::closestHitScene(cs, r).prim, ref::closestHit(s.triangles, r, accept).prim) << i;
        EXPECT_EQ(ref::anyHitScene(cs, r), ref::anyHit(s.triangles, r, accept)) << i;
    }
}

// ---- one hit: lights, origins, normals, textures ------------------------------------------

TEST(CpuRenderHit, LightFalloffRangeWindowAndSpotCone) {
    gpu::Light point{};
    point.type = gpu::kLightPoint;
    point.position = vec3(0, 2, 0);
    point.color = vec3(1.0f, 0.5f, 0.25f);
    point.intensity = 8.0f;
    ref::LightSample a = ref::sampleLight(point, vec3(0));
    EXPECT_NEAR(a.dist, 2.0f, 1e-6f);
    EXPECT_NEAR(a.toLight.y, 1.0f, 1e-6f);
    EXPECT_NEAR(a.irradiance.r, 2.0f, 1e-6f); // 8 / 2^2
    EXPECT_NEAR(a.irradiance.b, 0.5f, 1e-6f);
    point.range = 4.0f; // window 1 - (2/4)^4 = 0.9375
    EXPECT_NEAR(ref::sampleLight(point, vec3(0)).irradiance.r, 2.0f * 0.9375f, 1e-6f);
    EXPECT_EQ(ref::sampleLight(point, vec3(0, -3, 0)).irradiance.r, 0.0f); // beyond the range
    gpu::Light spot = point;
    spot.type = gpu::kLightSpot;
    spot.range = 0.0f;
    spot.direction = vec3(0, -1, 0);
    spot.innerCos = std::cos(10.0f * kPiF / 180.0f);
    spot.outerCos = std::cos(30.0f * kPiF / 180.0f);
    const float tan20 = std::tan(20.0f * kPiF / 180.0f);
    const vec3 at20(2.0f * tan20, 0, 0); // 20 degrees off the spot's axis
    const double k = (std::cos(20.0 * kPi / 180.0) - std::cos(30.0 * kPi / 180.0)) /
                     (std::cos(10.0 * kPi / 180.0) - std::cos(30.0 * kPi / 180.0));
    const double d2 = 4.0 + 4.0 * tan20 * tan20;
    EXPECT_NEAR(ref::sampleLight(spot, at20).irradiance.r, 8.0 / d2 * k * k, 1e-5);
    EXPECT_NEAR(ref::sampleLight(spot, vec3(0)).irradiance.r, 2.0f, 1e-6f); // inside the inner cone
    EXPECT_EQ(ref::sampleLight(spot, vec3(4, 0, 0)).irradiance.r, 0.0f);   // outside the outer one
    gpu::Light sun = directional(vec3(0, -2, 0), 3.0f);
    const ref::LightSample s = ref::sampleLight(sun, vec3(5, 6, 7));
    EXPECT_EQ(s.toLight, vec3(0, 1, 0));
    EXPECT_EQ(s.dist, ref::kBigDistance);
    EXPECT_EQ(s.irradiance, vec3(3.0f));
}

TEST(CpuRenderHit, OriginsLeaveTheSurfaceOnTheAskedSide) {
    // Far from the origin the float hit point carries an error of ulps of 1e4; the offset origin
    // must still lie strictly on the asked side of the plane (in double) and a ray leaving from
    // there must not hit its own triangle.
    Scene s;
    addMaterial(s, diffuse(vec3(0.5f)));
    const vec3 c(1.0e4f, -2.0e4f, 3.0e4f);
    addTriangle(s, c + vec3(-3, -1, 0.5f), c + vec3(4, -2, -0.5f), c + vec3(0.5f, 3, 1), 0);
    finish(s);
    const gpu::Triangle& tri = s.triangles[0];
    const glm::dvec3 v0(tri.v0), n = glm::normalize(glm::cross(glm::dvec3(tri.v1) - v0, glm::dvec3(tri.v2) - v0));
    std::mt19937 rng(3);
    std::uniform_real_distribution<float> bary(0.0f, 1.0f);
    const ref::CpuScene cs = ref::prepareCpuScene(s);
    for (int i = 0; i < 2000; ++i) {
        float u = bary(rng), v = bary(rng);
        if (u + v > 1.0f) { u = 1.0f - u; v = 1.0f - v; }
        const vec3 p = tri.v0 * (1.0f - u - v) + tri.v1 * u + tri.v2 * v;
        const vec3 ng = glm::normalize(glm::cross(tri.v1 - tri.v0, tri.v2 - tri.v0));
        for (float side : {1.0f, -1.0f}) {
            const vec3 o = ref::offsetOrigin(tri, u, v, p, ng, side);
            ASSERT_GT(side * glm::dot(glm::dvec3(o) - v0, n), 0.0) << i;
            const gpu::Ray away{o, 0.0f, glm::normalize(side * ng + vec3(0.3f, -0.2f, 0.1f)), 1e30f};
            ASSERT_FALSE(ref::anyHit(s.triangles, away)) << i;
        }
    }
    // Where ng has a zero component the origin does not move in it; an exact 0 moves to +-1e-38.
    const gpu::Triangle flat{vec3(0, 0, 0), 0, vec3(1, 0, 0), 0, vec3(0, 1, 0), 0};
    const vec3 o = ref::offsetOrigin(flat, 0.25f, 0.25f, vec3(0.25f, 0.25f, 0.0f), vec3(0, 0, 1), 1.0f);
    EXPECT_EQ(o.x, 0.25f);
    EXPECT_EQ(o.y, 0.25f);
    EXPECT_GT(o.z, 0.0f);
}

TEST(CpuRenderHit, NormalsTexturesAndVertexColours) {
    // A quad facing +z, seen head-on: a 2x2 sRGB texture of one colour times vertex colours.
    Scene s = textureScene(2, 2, {std::vector<uint32_t>(4, packRgba(200, 100, 50, 255)), {packRgba(200, 100, 50, 255)}},
                           gpu::kWrapRepeat, true);
    gpu::Material m = diffuse(vec3(1.0f));
    m.baseColorTexture = textureRef();
    addMaterial(s, m);
    addQuad(s, vec3(-1, -1, 0), vec3(1, -1, 0), vec3(1, 1, 0), vec3(-1, 1, 0), 0);
    const gpu::TriangleUvs uvs{vec2(0, 1), vec2(1, 1), vec2(1, 0)};
    s.uv0 = {uvs, gpu::TriangleUvs{vec2(0, 1), vec2(1, 0), vec2(0, 0)}};
    const vec4 half(0.5f, 0.5f, 0.5f, 1.0f);
    s.colors = {gpu::TriangleColors{half, half, half}, gpu::TriangleColors{half, half, half}};
    // Vertex normals tilted towards +x on the first triangle; the second one's point away from the
    // viewer (interpolated: (0, 0, -1)), so ns falls back to ng there.
    const vec3 tilt = glm::normalize(vec3(1, 0, 1));
    s.normals = {gpu::TriangleNormals{tilt, tilt, tilt}, gpu::TriangleNormals{vec3(0, 0, -1), vec3(0, 0, -1), vec3(0, 0, -1)}};
    finish(s);
    ASSERT_TRUE(s.features.textures && s.features.normals && s.features.vertexColors);
    const ref::CpuScene cs = ref::prepareCpuScene(s);
    const gpu::Ray first{vec3(0.5f, -0.5f, 3), 0.0f, vec3(0, 0, -1), 1e30f}, second{vec3(-0.5f, 0.5f, 3), 0.0f, vec3(0, 0, -1), 1e30f};
    const gpu::Hit h1 = ref::closestHitScene(cs, first), h2 = ref::closestHitScene(cs, second);
    ASSERT_EQ(h1.prim, 0u);
    ASSERT_EQ(h2.prim, 1u);
    ref::RayContext context;
    context.coneSpread = 0.001f;
    const ref::HitShading a = ref::shadeHit(s, first, h1, context), b = ref::shadeHit(s, second, h2, context);
    const vec3 texel(ref::srgbToLinear(200.0f / 255.0f), ref::srgbToLinear(100.0f / 255.0f), ref::srgbToLinear(50.0f / 255.0f));
    for (int k = 0; k < 3; ++k) {
        EXPECT_NEAR(a.base[k], 0.5f * texel[k], 1e-6f);
        EXPECT_NEAR(b.base[k], 0.5f * texel[k], 1e-6f);
        EXPECT_NEAR(a.kd[k], 0.5f * texel[k], 1e-6f); // roughness 1, metallic 0: kd = base
    }
    EXPECT_NEAR(a.ns.x, tilt.x, 1e-6f);
    EXPECT_NEAR(a.ns.z, tilt.z, 1e-6f);
    EXPECT_NEAR(a.cosi, tilt.z, 1e-6f);
    EXPECT_EQ(b.ns, vec3(0, 0, 1));
    EXPECT_NEAR(a.coneWidth, 0.003f, 1e-7f); // spread * t from an eye-ray cone of width 0
    EXPECT_FLOAT_EQ(a.ambient.r, 0.05f * a.kd.r);
}

TEST(CpuRenderHit, NormalTextureFrameAndOcclusion) {
    // glTF 3.9.3: c = texel * 2 - 1 in the frame (t, cross(ns, t) * w, ns), x and y times the scale.
    const vec3 z(0, 0, 1);
    const vec4 tangent(1, 0, 0, 1);
    EXPECT_EQ(ref::normalFromTexture(z, tangent, vec3(0.5f, 0.5f, 1.0f), 1.0f), z) << "a flat texel keeps ns";
    EXPECT_EQ(ref::normalFromTexture(z, tangent, vec3(1.0f, 0.5f, 0.5f), 1.0f), vec3(1, 0, 0)) << "+x along the tangent";
    EXPECT_EQ(ref::normalFromTexture(z, tangent, vec3(0.5f, 1.0f, 0.5f), 1.0f), vec3(0, 1, 0)) << "+y along cross(ns, t)";
    EXPECT_EQ(ref::normalFromTexture(z, vec4(1, 0, 0, -1), vec3(0.5f, 1.0f, 0.5f), 1.0f), vec3(0, -1, 0)) << "w = -1 mirrors y";
    EXPECT_EQ(ref::normalFromTexture(z, tangent, vec3(1.0f, 1.0f, 1.0f), 0.0f), z) << "scale 0 flattens";
    const vec3 tilted = ref::normalFromTexture(z, tangent, vec3(1.0f, 0.5f, 1.0f), 0.5f);
    EXPECT_NEAR(tilted.x, 0.5f / std::sqrt(1.25f), 1e-6f) << "scale on x and y only";
    EXPECT_NEAR(tilted.z, 1.0f / std::sqrt(1.25f), 1e-6f);
    // A tangent not quite perpendicular is made so; one along ns leaves ns as it is.
    const vec3 skew = ref::normalFromTexture(z, vec4(1, 0, 0.5f, 1), vec3(1.0f, 0.5f, 0.5f), 1.0f);
    EXPECT_NEAR(glm::distance(skew, vec3(1, 0, 0)), 0.0f, 1e-6f);
    EXPECT_EQ(ref::normalFromTexture(z, vec4(0, 0, 2, 1), vec3(1.0f, 0.5f, 0.5f), 1.0f), z);

    // At a hit: a quad facing +z with a normal texture of one texel (255, 128, 128): bent towards
    // +x; an occlusion texel of red 51 at strength 0.5: occ = 1 + 0.5 * (0.2 - 1) = 0.6, ambient only.
    Scene s = textureScene(1, 1, {{packRgba(255, 128, 128, 255)}}, gpu::kWrapRepeat);
    s.textures.push_back(s.textures[0]);
    s.textures[1].texelOffset = uint32_t(s.texels.size());
    s.texels.push_back(packRgba(51, 255, 255, 255));
    gpu::Material m = diffuse(vec3(1.0f));
    m.normalTexture = textureRef();
    m.occlusionTexture = textureRef();
    m.occlusionTexture.texture = 1;
    m.occlusionStrength = 0.5f;
    addMaterial(s, m);
    addQuad(s, vec3(-1, -1, 0), vec3(1, -1, 0), vec3(1, 1, 0), vec3(-1, 1, 0), 0);
    s.uv0 = {gpu::TriangleUvs{vec2(0, 1), vec2(1, 1), vec2(1, 0)}, gpu::TriangleUvs{vec2(0, 1), vec2(1, 0), vec2(0, 0)}};
    const gpu::TriangleTangents t{tangent, tangent, tangent};
    s.tangents = {t, t};
    finish(s);
    ASSERT_TRUE(s.features.normalTextures && s.features.occlusion);
    const ref::CpuScene cs = ref::prepareCpuScene(s);
    const gpu::Ray ray{vec3(0.5f, -0.5f, 3), 0.0f, vec3(0, 0, -1), 1e30f};
    const gpu::Hit hit = ref::closestHitScene(cs, ray);
    ASSERT_EQ(hit.prim, 0u);
    const ref::HitShading h = ref::shadeHit(s, ray, hit, ref::RayContext{});
    const float cy = 128.0f / 255.0f * 2.0f - 1.0f;
    const vec3 want = glm::normalize(vec3(1.0f, cy, cy));
    EXPECT_NEAR(glm::distance(h.ns, want), 0.0f, 1e-6f);
    EXPECT_NEAR(h.occlusion, 0.6f, 1e-6f);
    EXPECT_NEAR(h.ambient.r, 0.05f * h.kd.r * 0.6f, 1e-7f);
    EXPECT_EQ(h.kd, vec3(1.0f)) << "occlusion leaves the albedo (the lights' term) alone";
}

TEST(CpuRenderHit, ShadowRaysBlockedByGeometry) {
    // A floor lit from straight above; a roof between the light and half the floor. Per pixel:
    // ambient (kd * 0.05) everywhere, plus kd * E / pi * 1 where the roof does not shadow.
    Scene s;
    const uint32_t floorMat = addMaterial(s, diffuse(vec3(0.6f)));
    gpu::Material roofMat = diffuse(vec3(0.1f));
    roofMat.doubleSided = 1;
    const uint32_t roof = addMaterial(s, roofMat);
    addQuad(s, vec3(-7, 0, 6), vec3(9, 0, 6), vec3(9, 0, -8), vec3(-7, 0, -8), floorMat); // faces +y
    addQuad(s, vec3(-7, 3, 6), vec3(0, 3, 6), vec3(0, 3, -8), vec3(-7, 3, -8), roof);     // x < 0 only
    s.lights.push_back(directional(vec3(0, -1, 0), kPiF));
    finish(s);
    s = withoutEnvironment(s); // the light's shadow ray alone
    const ref::CpuScene cs = ref::prepareCpuScene(s);
    ref::CpuRenderSettings settings;
    for (float x : {-2.0f, 2.0f}) {
        const gpu::Ray ray{vec3(x, 1, 1), 0.0f, glm::normalize(vec3(0, -1, -0.5f)), 1e30f};
        const ref::CpuPath path = ref::tracePath(cs, ray, 0.0f, settings);
        EXPECT_EQ(path.rays.shadow, 1u);
        const float lit = x > 0.0f ? 0.6f : 0.0f;
        EXPECT_NEAR(path.radiance.g, 0.6f * 0.05f + lit, 1e-6f) << x;
    }
}

// ---- whole renders -----------------------------------------------------------------------

ref::CpuRenderSettings defaults() { return ref::CpuRenderSettings{}; }

TEST(CpuRender, MirrorShowsWhatItMirrors) {
    // A mirror at 45 degrees about y sends the camera's rays to +x, onto a diffuse wall at x = 5.
    // Mirroring the camera in the mirror's plane gives a camera that sees the same wall points
    // directly (pixel for pixel), in a scene without the mirror. Lambert shading does not depend
    // on the view, so each mirror pixel must equal that direct render's pixel.
    const MirrorScenes scenes = mirrorScenes();
    // No sampled sky: its random numbers differ between the mirrored ray and the direct one.
    const Scene withMirror = withoutEnvironment(scenes.withMirror), direct = withoutEnvironment(scenes.direct);
    const uint32_t mm = scenes.mirrorMaterial;
    const vec3 wallColour = scenes.wallColour;
    ASSERT_TRUE(withMirror.features.reflection);

    const gpu::CameraGpu camA = scenes.camera(16, 16);
    const gpu::CameraGpu camB = scenes.mirroredCamera(16, 16);
    const ref::CpuRender a = ref::renderReference(withMirror, camA, defaults());
    const ref::CpuRender b = ref::renderReference(direct, camB, defaults());
    EXPECT_FALSE(a.nanFound);
    EXPECT_FALSE(b.nanFound);
    // Independently: kd * (E / pi * cos + ambient), E = pi, cos = dot(-x, L).
    const float cosl = 0.3f / std::sqrt(1.09f);
    const vec3 expected = wallColour * (cosl + 0.05f);
    const ref::CpuScene csA = ref::prepareCpuScene(withMirror), csB = ref::prepareCpuScene(direct);
    int mirrorPixels = 0;
    for (uint32_t y = 0; y < 16; ++y)
        for (uint32_t x = 0; x < 16; ++x) {
            const gpu::Hit hitA = ref::closestHitScene(csA, ref::eyeRay(camA, x, y));
            if (hitA.prim == gpu::kInvalid || withMirror.triangles[hitA.prim].material != mm) continue;
            ++mirrorPixels;
            const size_t i = size_t(y) * 16 + x;
            ASSERT_NE(ref::closestHitScene(csB, ref::eyeRay(camB, x, y)).prim, gpu::kInvalid) << x << "," << y;
            for (int k = 0; k < 3; ++k) {
                EXPECT_NEAR(a.linear[i][k], b.linear[i][k], 1e-6f) << x << "," << y;
                EXPECT_NEAR(a.linear[i][k], expected[k], 1e-5f) << x << "," << y;
                EXPECT_EQ(a.image.rgba[i * 4 + size_t(k)], b.image.rgba[i * 4 + size_t(k)]) << x << "," << y;
            }
        }
    EXPECT_GE(mirrorPixels, 60);
    // One reflection ray per mirror pixel; the mirror itself is black (kd = 0): no shadow ray from it.
    EXPECT_EQ(a.rays.reflection, uint64_t(mirrorPixels));
}

TEST(CpuRender, GlassOfIorOneIsInvisible) {
    // Transmission 1, IOR 1: Fresnel 0, no bending; a tilted slab in front of the sky leaves every
    // pixel as the sky alone.
    const GlassSlabScenes scenes = glassSlabScenes();
    const Scene &slab = scenes.slab, &sky = scenes.sky;
    ASSERT_TRUE(slab.features.transmission);
    ASSERT_EQ(slab.triangles[0].flags, gpu::kTriangleShadowTransmit); // transmissive: never culled, crossed by shadow rays
    const gpu::CameraGpu cam = scenes.camera(24, 24);
    const ref::CpuRender withSlab = ref::renderReference(slab, cam, defaults());
    const ref::CpuRender without = ref::renderReference(sky, cam, defaults());
    EXPECT_FALSE(withSlab.nanFound);
    EXPECT_EQ(withSlab.image.rgba, without.image.rgba);
    for (size_t i = 0; i < withSlab.linear.size(); ++i)
        for (int k = 0; k < 3; ++k) ASSERT_NEAR(withSlab.linear[i][k], without.linear[i][k], 1e-5f) << i;
    // The slab covers part of the image, and each covered pixel is two refractions (in, out).
    const ref::CpuScene cs = ref::prepareCpuScene(slab);
    uint64_t covered = 0;
    for (uint32_t y = 0; y < 24; ++y)
        for (uint32_t x = 0; x < 24; ++x) covered += ref::closestHitScene(cs, ref::eyeRay(cam, x, y)).prim != gpu::kInvalid;
    EXPECT_GT(covered, 100u);
    EXPECT_LT(covered, 576u);
    EXPECT_EQ(withSlab.rays.refraction, 2 * covered);
    EXPECT_EQ(withSlab.rays.reflection, 0u); // Fd = 0: no reflection worth tracing
    EXPECT_EQ(withSlab.rays.shadow, 0u);     // kd = 0
}

// Exact unpolarised Fresnel reflectance from n1 into n2 at incidence angle theta (radians).
double fresnelByHand(double n1, double n2, double theta) {
    const double ci = std::cos(theta), st = n1 / n2 * std::sin(theta), ct = std::sqrt(1.0 - st * st);
    const double rs = (n1 * ci - n2 * ct) / (n1 * ci + n2 * ct), rp = (n2 * ci - n1 * ct) / (n2 * ci + n1 * ct);
    return (rs * rs + rp * rp) / 2.0;
}

TEST(CpuRender, TotalInternalReflectionPastTheCriticalAngle) {
    // A ray inside glass of IOR 1.5 (below the surface y = 0, whose normal points up, out of the
    // glass) meets it at theta from the normal. Critical angle asin(1/1.5) = 41.81 degrees.
    const Scene s = tirScene();
    ASSERT_TRUE(s.features.transmission);
    ASSERT_FALSE(s.features.reflection); // roughness 1: R comes from the transmission variant alone
    const ref::CpuScene cs = ref::prepareCpuScene(s);
    ref::CpuRenderSettings one;
    one.depth = 1;
    for (double degrees : {45.0, 41.9, 41.7, 40.0, 20.0}) {
        SCOPED_TRACE(degrees);
        const double theta = degrees * kPi / 180.0;
        const bool tir = 1.5 * std::sin(theta) >= 1.0;
        const vec3 d(float(std::sin(theta)), float(std::cos(theta)), 0.0f);
        const gpu::Ray ray{vec3(0, -1, 0), 0.0f, d, 1e30f};
        const ref::CpuPath path = ref::tracePath(cs, ray, 0.0f, one);
        EXPECT_EQ(path.rays.reflection, 1u);
        EXPECT_EQ(path.rays.refraction, tir ? 0u : 1u);
        EXPECT_EQ(path.maxDepth, 1u);

        const gpu::Hit hit = ref::closestHitScene(cs, ray);
        ASSERT_NE(hit.prim, gpu::kInvalid);
        const ref::HitShading h = ref::shadeHit(s, ray, hit, ref::RayContext{});
        EXPECT_FALSE(h.front);
        EXPECT_EQ(h.tir, tir);
        EXPECT_NEAR(h.ng.y, -1.0f, 1e-6f); // turned to the ray's side
        // R mirrors d in the surface; T leaves with sin = 1.5 sin(theta) (Snell).
        EXPECT_NEAR(h.reflectDir.x, d.x, 1e-6f);
        EXPECT_NEAR(h.reflectDir.y, -d.y, 1e-6f);
        if (tir) {
            EXPECT_FLOAT_EQ(h.wr.r, 1.0f);
            EXPECT_EQ(h.wt, vec3(0.0f));
        } else {
            const double st = 1.5 * std::sin(theta);
            EXPECT_NEAR(h.refractDir.x, st, 1e-5);
            EXPECT_NEAR(h.refractDir.y, std::sqrt(1.0 - st * st), 1e-4);
            const double fd = fresnelByHand(1.5, 1.0, theta);
            EXPECT_NEAR(h.wr.g, fd, 1e-4);
            EXPECT_NEAR(h.wt.g, 1.0 - fd, 1e-4);
            EXPECT_GT(h.originBelow.y, 0.0f); // T starts above the surface, R below it
            EXPECT_LT(h.originAbove.y, 0.0f);
        }
    }
}

TEST(CpuRender, RayCountsOfGlassBeforeAMirror) {
    // 4x4 pixels, all alike: glass faces at z = -2 (front, +z) and z = -2.5 (back, -z), IOR 1.5,
    // roughness 1 (Fresnel reflection rho ~ 0.04, transmission tau ~ 0.96, kd 0); a metal at
    // z = -5 with g = (1 - roughness)^2 = 1/2 (wr = weight / 2, kd = 1/4), lit head-on. Per pixel:
    //   depth 0  eye -> glass front: R1 (rho) to the sky, T1 (tau) into the glass
    //   depth 1  T1 -> back face from inside: R2 (tau rho) back up, T2 (tau^2) out to the metal
    //   depth 2  R2 -> front face from inside: R3 (tau rho^2 = 1.5e-3 >= 1e-4) down, T3 out to the sky;
    //            T2 -> metal: one shadow ray, R3' (tau^2 / 2) back to the glass
    //   depth 3  glass hits only: nothing (kd 0)
    // D = 1: R1, T1.  D = 2: + R2, T2, shadow.  D = 3: + R3, R3', T3.
    const Scene s = withoutEnvironment(glassBeforeMetalScene()); // the metal's light's shadow ray alone
    const gpu::CameraGpu cam = glassBeforeMetalCamera(4, 4);
    struct Expected {
        uint32_t depth;
        uint64_t shadow, reflection, refraction;
    };
    for (const Expected& e : {Expected{1, 0, 1, 1}, Expected{2, 1, 2, 2}, Expected{3, 1, 4, 3}}) {
        SCOPED_TRACE(e.depth);
        ref::CpuRenderSettings settings;
        settings.depth = e.depth;
        const ref::CpuRender r = ref::renderReference(s, cam, settings);
        EXPECT_FALSE(r.nanFound);
        EXPECT_EQ(r.rays.primary, 16u);
        EXPECT_EQ(r.rays.shadow, 16 * e.shadow);
        EXPECT_EQ(r.rays.reflection, 16 * e.reflection);
        EXPECT_EQ(r.rays.refraction, 16 * e.refraction);
    }
    // Depth 0: the eye ray alone.
    ref::CpuRenderSettings none;
    none.depth = 0;
    const ref::CpuRender r0 = ref::renderReference(s, cam, none);
    EXPECT_EQ(r0.rays.total(), 16u);
}

TEST(CpuRender, DepthBeyondThePendingWordIsAnError) {
    Scene s;
    finish(s);
    ref::CpuRenderSettings settings;
    settings.depth = 33;
    EXPECT_THROW(ref::renderReference(s, camera(vec3(0), vec3(0, 0, -1), vec3(0, 1, 0), vec3(1, 0, 0), 45.0f, 2, 2), settings),
                 Error);
}

void expectNoNaNAndRefraction(const std::string& path) {
    const Scene scene = loadScene(path);
    const CameraPose pose = !scene.cameras.empty() && !scene.cameras[0].orthographic ? poseFromSceneCamera(scene.cameras[0])
                                                                                      : defaultFraming(scene);
    const ref::CpuRender r = ref::renderReference(scene, cameraToGpu(pose, 32, 32), defaults());
    EXPECT_FALSE(r.nanFound);
    EXPECT_EQ(r.rays.primary, 32u * 32u);
    EXPECT_TRUE(scene.features.transmission);
    EXPECT_GT(r.rays.refraction, 0u);
}

TEST(CpuRender, GlassSceneHasNoNaN) { expectNoNaNAndRefraction(test::scenePathOf("asset:glass_prism")); }

TEST(CpuRender, RealSceneHasNoNaN) {
    CANOPY_SCENE(path, "TransmissionTest");
    expectNoNaNAndRefraction(path);
}

TEST(CpuRender, HundredThousandTrianglesAt64x64) {
    // The oracle's speed: a 10^5-triangle soup, glossy so that every hit reflects (depth 4).
    Scene scene = *generatedScene("soup:100000");
    for (gpu::Material& m : scene.materials) {
        m.metallic = 0.0f;
        m.roughness = 0.3f;
    }
    computeFeatures(scene);
    const gpu::CameraGpu cam = cameraToGpu(defaultFraming(scene), 64, 64);
    const auto start = std::chrono::steady_clock::now();
    const ref::CpuRender r = ref::renderReference(scene, cam, defaults());
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::printf("CPU reference, 10^5 triangles, 64x64: %.3f s, %llu rays\n", seconds, (unsigned long long)r.rays.total());
    RecordProperty("seconds", std::to_string(seconds));
    EXPECT_FALSE(r.nanFound);
    EXPECT_GT(r.rays.reflection, 1000u);
    EXPECT_GT(r.rays.shadow, 1000u);
}

} // namespace
