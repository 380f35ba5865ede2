// CPU reference of docs/shading.md "Texture sampling". Level of detail by ray cones:
// Akenine-Moller, Nilsson, Andersson, Barre-Brisebois, Toth & Karras 2019, "Texture Level of Detail
// Strategies for Real-Time Ray Tracing" (Ray Tracing Gems, ch. 20): the ray-cone method, the cone's
// width over |cos| against the triangle's texel-to-world area ratio. sRGB: IEC 61966-2-1.
#include "texture_sampling.h"

#include <algorithm>
#include <cmath>

namespace canopy::reference {
namespace {

// A texel coordinate clamped to +-1e7 (NaN -> 0) before it becomes an int, so that huge uv never
// overflow the index (docs/shading.md).
float clampCoordinate(float x) { return std::isnan(x) ? 0.0f : std::clamp(x, -1.0e7f, 1.0e7f); }

glm::vec4 mix4(glm::vec4 a, glm::vec4 b, float t) { return a * (1.0f - t) + b * t; }

uint32_t levelSize(uint32_t size, uint32_t level) { return std::max(1u, size >> level); }

// Offset of `level`'s first texel from the texture's texelOffset.
size_t levelOffset(const gpu::Texture& texture, uint32_t level) {
    size_t offset = 0;
    for (uint32_t l = 0; l < level; ++l)
        offset += size_t(levelSize(texture.width, l)) * levelSize(texture.height, l);
    return offset;
}

const gpu::TriangleUvs* uvsOf(const Scene& scene, uint32_t texCoord, uint32_t prim) {
    const std::vector<gpu::TriangleUvs>& set = texCoord == 1 ? scene.uv1 : scene.uv0;
    return prim < set.size() ? &set[prim] : nullptr;
}

} // namespace

float srgbToLinear(float c) { return c <= 0.04045f ? c / 12.92f : std::pow((c + 0.055f) / 1.055f, 2.4f); }

float linearToSrgb(float c) {
    c = c > 0.0f ? std::min(c, 1.0f) : 0.0f; // NaN -> 0
    return c <= 0.0031308f ? 12.92f * c : 1.055f * std::pow(c, 1.0f / 2.4f) - 0.055f;
}

int wrapTexelIndex(int i, int n, uint32_t wrap) {
    if (n <= 0) return 0;
    if (wrap == gpu::kWrapClamp) return std::clamp(i, 0, n - 1);
    if (wrap == gpu::kWrapMirror) {
        const int k = ((i % (2 * n)) + 2 * n) % (2 * n);
        return k < n ? k : 2 * n - 1 - k;
    }
    return ((i % n) + n) % n; // kWrapRepeat (and anything unknown)
}

glm::vec2 transformUv(const gpu::TextureRef& ref, glm::vec2 uv) {
    if (!std::isfinite(uv.x) || !std::isfinite(uv.y)) uv = glm::vec2(0.0f);
    const glm::vec2 s = ref.scale * uv;
    const float c = std::cos(ref.rotation), n = std::sin(ref.rotation);
    return ref.offset + glm::vec2(c * s.x + n * s.y, -n * s.x + c * s.y);
}

glm::vec4 fetchTexel(const Scene& scene, const gpu::Texture& texture, uint32_t level, int x, int y) {
    const uint32_t w = levelSize(texture.width, level);
    const size_t index = texture.texelOffset + levelOffset(texture, level) + size_t(y) * w + size_t(x);
    const uint32_t packed = scene.texels.at(index);
    glm::vec4 c(float(packed & 0xFFu), float((packed >> 8) & 0xFFu), float((packed >> 16) & 0xFFu),
                float(packed >> 24));
    c /= 255.0f;
    if (texture.srgb != 0) c = glm::vec4(srgbToLinear(c.r), srgbToLinear(c.g), srgbToLinear(c.b), c.a);
    return c;
}

glm::vec4 sampleBilinear(const Scene& scene, const gpu::Texture& texture, uint32_t level, glm::vec2 uv) {
    const int w = int(levelSize(texture.width, level)), h = int(levelSize(texture.height, level));
    const float x = clampCoordinate(uv.x * float(w) - 0.5f), y = clampCoordinate(uv.y * float(h) - 0.5f);
    const float fx0 = std::floor(x), fy0 = std::floor(y);
    const int x0 = int(fx0), y0 = int(fy0);
    const float fx = x - fx0, fy = y - fy0;
    const int xa = wrapTexelIndex(x0, w, texture.wrapS), xb = wrapTexelIndex(x0 + 1, w, texture.wrapS);
    const int ya = wrapTexelIndex(y0, h, texture.wrapT), yb = wrapTexelIndex(y0 + 1, h, texture.wrapT);
    const glm::vec4 top = mix4(fetchTexel(scene, texture, level, xa, ya), fetchTexel(scene, texture, level, xb, ya), fx);
    const glm::vec4 bottom = mix4(fetchTexel(scene, texture, level, xa, yb), fetchTexel(scene, texture, level, xb, yb), fx);
    return mix4(top, bottom, fy);
}

glm::vec4 sampleTexture(const Scene& scene, const gpu::TextureRef& ref, glm::vec2 uv, float lod) {
    if (ref.texture < 0 || size_t(ref.texture) >= scene.textures.size()) return glm::vec4(1.0f);
    const gpu::Texture& texture = scene.textures[size_t(ref.texture)];
    const glm::vec2 t = transformUv(ref, uv);
    const float maxLevel = float(std::max(texture.levels, 1u) - 1);
    lod = std::isnan(lod) ? 0.0f : std::clamp(lod, 0.0f, maxLevel);
    if (texture.nearest != 0 && lod == 0.0f) {
        const int w = int(texture.width), h = int(texture.height);
        const int x = int(clampCoordinate(std::floor(t.x * float(w)))), y = int(clampCoordinate(std::floor(t.y * float(h))));
        return fetchTexel(scene, texture, 0, wrapTexelIndex(x, w, texture.wrapS), wrapTexelIndex(y, h, texture.wrapT));
    }
    const float base = std::floor(lod);
    const uint32_t l0 = uint32_t(base), l1 = std::min(l0 + 1, uint32_t(maxLevel));
    return mix4(sampleBilinear(scene, texture, l0, t), sampleBilinear(scene, texture, l1, t), lod - base);
}

float coneSpread(float tanHalfFov, uint32_t height) { return std::atan(2.0f * tanHalfFov / float(height)); }

float rayConeLod(float coneWidth, float cosine, float uvArea, float worldArea, uint32_t width, uint32_t height) {
    if (!(uvArea > 0.0f) || !(worldArea > 0.0f)) return 0.0f;
    const float lod = std::log2(coneWidth / std::max(std::abs(cosine), 1e-4f)) +
                      0.5f * std::log2(uvArea * float(width) * float(height) / worldArea);
    return std::isnan(lod) ? 0.0f : lod;
}

float textureLod(const Scene& scene, const gpu::TextureRef& ref, uint32_t prim, float coneWidth, float cosine) {
    if (ref.texture < 0 || size_t(ref.texture) >= scene.textures.size()) return 0.0f;
    const gpu::TriangleUvs* uv = uvsOf(scene, ref.texCoord, prim);
    if (!uv) return 0.0f;
    const gpu::Texture& texture = scene.textures[size_t(ref.texture)];
    const gpu::Triangle& tri = scene.triangles[prim];
    const glm::vec2 ea = uv->b - uv->a, eb = uv->c - uv->a;
    const float uvArea = 0.5f * std::abs(ea.x * eb.y - ea.y * eb.x) * std::abs(ref.scale.x * ref.scale.y);
    const float worldArea = 0.5f * glm::length(glm::cross(tri.v1 - tri.v0, tri.v2 - tri.v0));
    return rayConeLod(coneWidth, cosine, uvArea, worldArea, texture.width, texture.height);
}

} // namespace canopy::reference
