// Texture sampling in software from RGBA8 mip chains in a buffer (docs/shading.md): the
// KHR_texture_transform, the sampler's wrap modes, nearest magnification, trilinear filtering,
// sRGB decoded per texel before filtering. The level of detail comes from ray cones:
// Akenine-Moller, Nilsson, Andersson, Barre-Brisebois, Toth & Karras 2019, "Texture Level of
// Detail Strategies for Real-Time Ray Tracing" (Ray Tracing Gems, ch. 20).
// Needs SceneRefs (pass_args.h) in scope as `refs`-style arguments.

float srgbToLinear(float c) {
    return c <= 0.04045 ? c / 12.92 : pow((c + 0.055) / 1.055, 2.4);
}

vec2 transformUv(TextureRef ref, vec2 uv) {
    if (any(isnan(uv)) || any(isinf(uv))) uv = vec2(0.0);
    vec2 s = ref.scale * uv;
    float c = cos(ref.rotation), r = sin(ref.rotation);
    return ref.offset + vec2(c * s.x + r * s.y, -r * s.x + c * s.y);
}

int wrapTexel(int i, int n, uint mode) {
    if (mode == kWrapClamp) return clamp(i, 0, n - 1);
    if (mode == kWrapMirror) {
        int k = ((i % (2 * n)) + 2 * n) % (2 * n);
        return k < n ? k : 2 * n - 1 - k;
    }
    return ((i % n) + n) % n;
}

vec4 fetchTexel(UintBuffer texels, Texture tex, uint levelOffset, int w, int x, int y) {
    uint p = texels.v[levelOffset + uint(y * w + x)];
    vec4 c = vec4(float(p & 255u), float((p >> 8) & 255u), float((p >> 16) & 255u), float(p >> 24)) / 255.0;
    if (tex.srgb != 0u) c.rgb = vec3(srgbToLinear(c.r), srgbToLinear(c.g), srgbToLinear(c.b));
    return c;
}

uint levelOffset(Texture tex, uint level) {
    uint offset = tex.texelOffset;
    for (uint l = 0u; l < level; ++l) offset += max(1u, tex.width >> l) * max(1u, tex.height >> l);
    return offset;
}

vec4 bilinear(UintBuffer texels, Texture tex, uint level, vec2 uv) {
    int w = int(max(1u, tex.width >> level)), h = int(max(1u, tex.height >> level));
    uint base = levelOffset(tex, level);
    float x = uv.x * float(w) - 0.5, y = uv.y * float(h) - 0.5;
    // Far-out uv (huge repeat counts) must not overflow the integer texel index.
    x = clamp(x, -1.0e7, 1.0e7);
    y = clamp(y, -1.0e7, 1.0e7);
    float fx0 = floor(x), fy0 = floor(y);
    float fx = x - fx0, fy = y - fy0;
    int x0 = wrapTexel(int(fx0), w, tex.wrapS), x1 = wrapTexel(int(fx0) + 1, w, tex.wrapS);
    int y0 = wrapTexel(int(fy0), h, tex.wrapT), y1 = wrapTexel(int(fy0) + 1, h, tex.wrapT);
    vec4 a = mix(fetchTexel(texels, tex, base, w, x0, y0), fetchTexel(texels, tex, base, w, x1, y0), fx);
    vec4 b = mix(fetchTexel(texels, tex, base, w, x0, y1), fetchTexel(texels, tex, base, w, x1, y1), fx);
    return mix(a, b, fy);
}

vec4 nearestTexel(UintBuffer texels, Texture tex, vec2 uv) {
    int w = int(tex.width), h = int(tex.height);
    float x = clamp(floor(uv.x * float(w)), -1.0e7, 1.0e7), y = clamp(floor(uv.y * float(h)), -1.0e7, 1.0e7);
    return fetchTexel(texels, tex, tex.texelOffset, w, wrapTexel(int(x), w, tex.wrapS), wrapTexel(int(y), h, tex.wrapT));
}

// uv already transformed; lod in texel units of level 0 (log2).
vec4 sampleTextureLod(TextureBuffer textures, UintBuffer texels, int index, vec2 uv, float lod) {
    Texture tex = textures.v[index];
    lod = clamp(isnan(lod) ? 0.0 : lod, 0.0, float(tex.levels - 1u));
    if (tex.nearest != 0u && lod == 0.0) return nearestTexel(texels, tex, uv);
    uint l0 = uint(floor(lod));
    uint l1 = min(l0 + 1u, tex.levels - 1u);
    float f = lod - float(l0);
    vec4 a = bilinear(texels, tex, l0, uv);
    return f > 0.0 ? mix(a, bilinear(texels, tex, l1, uv), f) : a;
}

// Ray-cone level of detail, less the texture's own 0.5*log2(W*H): coneWidth / |cos| over the
// square root of the triangle's world-to-uv area ratio.
float coneLodBase(float coneWidth, float cosine, float uvArea, float worldArea) {
    if (!(uvArea > 0.0) || !(worldArea > 0.0) || !(coneWidth > 0.0)) return -1.0e30;
    return log2(coneWidth / max(abs(cosine), 1e-4)) + 0.5 * log2(uvArea / worldArea);
}
