// CPU reference of docs/shading.md "Texture sampling": the KHR_texture_transform, wrap modes,
// nearest and trilinear filtering of a Texture's mip chain with sRGB decoded per texel, and the
// ray-cone level of detail (Akenine-Moller et al. 2019, "Texture Level of Detail Strategies for
// Real-Time Ray Tracing", Ray Tracing Gems ch. 20). Single precision, as the GPU samples.
#pragma once
#include <cstdint>
#include <glm/glm.hpp>
#include "scene/scene.h"

namespace canopy::reference {

/// IEC 61966-2-1 decode of one sRGB-encoded channel in [0, 1].
float srgbToLinear(float c);
/// IEC 61966-2-1 encode of one linear channel, clamped to [0, 1] first (NaN -> 0).
float linearToSrgb(float c);

/// A texel index wrapped into [0, n): gpu::kWrapRepeat, kWrapClamp or kWrapMirror.
int wrapTexelIndex(int i, int n, uint32_t wrap);

/// uv' = offset + R(rotation) * (scale * uv), KHR_texture_transform; a non-finite uv is (0, 0) first.
glm::vec2 transformUv(const gpu::TextureRef& ref, glm::vec2 uv);

/// One texel of `level` (x, y already wrapped), rgba8 / 255 with rgb decoded when srgb.
glm::vec4 fetchTexel(const Scene& scene, const gpu::Texture& texture, uint32_t level, int x, int y);

/// Bilinear sample of one level at (already transformed) uv.
glm::vec4 sampleBilinear(const Scene& scene, const gpu::Texture& texture, uint32_t level, glm::vec2 uv);

/// The texture of `ref` at mesh uv (transform applied here) and level of detail `lod` (clamped
/// to [0, levels-1]): nearest texel of level 0 for NEAREST at lod 0, else trilinear.
/// ref.texture < 0 (no texture) gives (1, 1, 1, 1).
glm::vec4 sampleTexture(const Scene& scene, const gpu::TextureRef& ref, glm::vec2 uv, float lod);

/// Ray-cone spread angle of the eye rays: atan(2 * tanHalfFov / height).
float coneSpread(float tanHalfFov, uint32_t height);

/// The ray-cone lod: log2(coneWidth / max(|cosine|, 1e-4)) + 0.5 * log2(uvArea * W * H / worldArea);
/// 0 where an area is not > 0 or the result is NaN; not clamped (sampleTexture clamps, so a cone
/// of width 0 gives -inf and level 0).
float rayConeLod(float coneWidth, float cosine, float uvArea, float worldArea, uint32_t width, uint32_t height);

/// rayConeLod for `ref` on triangle `prim`: the uv area of the set it reads (times
/// |scale.x * scale.y|), the triangle's world area, level 0's size. 0 without a texture or uvs.
/// cosine = dot(ng, d) at the hit.
float textureLod(const Scene& scene, const gpu::TextureRef& ref, uint32_t prim, float coneWidth, float cosine);

} // namespace canopy::reference
