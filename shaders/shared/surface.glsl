// What a hit needs from the scene (docs/shading.md): the hit point, normals, texture
// coordinates, vertex colour and the material's values at the hit; the alpha test and back-face
// culling that every traversal applies to triangles with flags; the origin offset.
// Needs compute.glsl and texture_sample.glsl first.

// Secondary-ray origins: the error bound of the barycentric hit point (Pharr, Jakob & Humphreys,
// "Physically Based Rendering", 3rd ed., 3.9.4-3.9.5): p lies within e of the true surface point;
// moving it by dot(|n|, e) along the normal, then one float step outward, leaves the surface's
// error slab. Never a fixed epsilon.
const float kGamma7 = (7.0 * 5.9604645e-8) / (1.0 - 7.0 * 5.9604645e-8);

vec3 nextFloatTowards(vec3 p, vec3 dir) {
    ivec3 bits = floatBitsToInt(p);
    for (int i = 0; i < 3; ++i) {
        if (dir[i] == 0.0) continue;
        bool up = dir[i] > 0.0;
        if (p[i] == 0.0) { p[i] = up ? 1.2e-38 : -1.2e-38; continue; }
        bits[i] += ((p[i] > 0.0) == up) ? 1 : -1;
        p[i] = intBitsToFloat(bits[i]);
    }
    return p;
}

// side: +1 leaves on n's side, -1 on the other.
vec3 offsetOrigin(Triangle tri, float u, float v, vec3 p, vec3 n, float side) {
    float w0 = 1.0 - u - v;
    vec3 e = kGamma7 * (abs(tri.v0) * w0 + abs(tri.v1) * u + abs(tri.v2) * v);
    float delta = dot(abs(n), e);
    vec3 offset = delta * side * n;
    return nextFloatTowards(p + offset, side * n);
}

// Interpolated attributes (corner a = v0 with weight 1-u-v, b = v1 with u, c = v2 with v).
vec2 interpolateUv(TriangleUvs t, float u, float v) { return t.a * (1.0 - u - v) + t.b * u + t.c * v; }
vec4 interpolateColor(TriangleColors t, float u, float v) { return t.a * (1.0 - u - v) + t.b * u + t.c * v; }

float triangleArea(vec3 a, vec3 b, vec3 c) { return 0.5 * length(cross(b - a, c - a)); }
float uvArea(TriangleUvs t) {
    vec2 e1 = t.b - t.a, e2 = t.c - t.a;
    return 0.5 * abs(e1.x * e2.y - e1.y * e2.x);
}

TriangleUvs uvSet(SceneRefs refs, uint set, uint prim) {
    TriangleUvsBuffer b = set == 0u ? refs.uv0 : refs.uv1;
    if (uint64_t(b) == 0ul) return TriangleUvs(vec2(0.0), vec2(0.0), vec2(0.0));
    return b.v[prim];
}

// A material's texture at the hit: lodBase from coneLodBase without the texture's size term
// (ignored when exact0: level 0, as the alpha test samples).
vec4 materialTexture(SceneRefs refs, TextureRef ref, uint prim, float u, float v, float coneWidth, float cosine,
                     float worldArea, bool exact0) {
    if (ref.texture < 0) return vec4(1.0);
    TriangleUvs uvs = uvSet(refs, ref.texCoord, prim);
    vec2 uv = transformUv(ref, interpolateUv(uvs, u, v));
    float lod = 0.0;
    if (!exact0) {
        Texture tex = refs.textures.v[ref.texture];
        float size = float(tex.width) * float(tex.height) * abs(ref.scale.x * ref.scale.y);
        lod = coneLodBase(coneWidth, cosine, uvArea(uvs), worldArea) + 0.5 * log2(max(size, 1e-30));
    }
    return sampleTextureLod(refs.textures, refs.texels, ref.texture, uv, lod);
}

// glTF's normal texture (3.9.3): the texel's rgb * 2 - 1, x and y times the scale, in the frame of
// the interpolated tangent (w: the bitangent's sign) made orthonormal to ns (Gram-Schmidt, so that
// an animated normal or a tangent that was not quite perpendicular still gives a frame). ns as it
// is where the tangent has no part off ns, or the result is zero.
vec3 normalFromTexture(vec3 ns, vec4 tangent, vec3 texel, float scale) {
    vec3 t = tangent.xyz - ns * dot(ns, tangent.xyz);
    if (!(dot(t, t) > 0.0)) return ns;
    t = normalize(t);
    vec3 b = cross(ns, t) * (tangent.w < 0.0 ? -1.0 : 1.0);
    vec3 c = texel * 2.0 - 1.0;
    vec3 n = t * (c.x * scale) + b * (c.y * scale) + ns * c.z;
    return dot(n, n) > 0.0 ? normalize(n) : ns;
}

// Alpha of a MASK material at the hit (texture level 0 and vertex alpha).
float maskAlpha(SceneRefs refs, Material m, uint prim, float u, float v) {
    float a = m.baseColor.a;
    if (m.baseColorTexture.texture >= 0) a *= materialTexture(refs, m.baseColorTexture, prim, u, v, 0.0, 1.0, 0.0, true).a;
    if (uint64_t(refs.colors) != 0ul) a *= interpolateColor(refs.colors.v[prim], u, v).a;
    return a;
}

// Whether a traversal accepts a hit on a triangle with flags (kTriangleAlphaMask, kTriangleCullBack).
bool acceptFlaggedHit(SceneRefsBuffer scene, Triangle tri, uint prim, vec3 dir, float u, float v) {
    if ((tri.flags & kTriangleCullBack) != 0u && dot(cross(tri.v1 - tri.v0, tri.v2 - tri.v0), dir) >= 0.0) return false;
    if ((tri.flags & kTriangleAlphaMask) != 0u) {
        SceneRefs refs = scene.s;
        Material m = refs.materials.v[tri.material];
        if (maskAlpha(refs, m, prim, u, v) < m.alphaCutoff) return false;
    }
    return true;
}

// Shadow rays through kTriangleShadowTransmit triangles (docs/shading.md "Shadow rays"). Such a
// surface is no hit for a shadow ray: the ray goes on, its transmittance times the surface's, and
// a blocked ray (any other accepted hit) adds nothing whatever it crossed. The product lives in
// the ray's own hit record while no hit is accepted (u and v are free then): per channel the
// opacity 1 - T in 21-bit fixed point (bits 0-20 red, 21-41 green, 42-62 blue) and bit 63 set once
// the ray crossed such a surface, so that the record every traversal starts from (u = v = 0) is
// T = 1, and one thread owns the record at a time. Every traversal calls acceptShadowHit for its
// shadow rays; the product is order-independent up to the fixed point's rounding.
const float kOpacityScale = 2097151.0; // 2^21 - 1

uint64_t shadowBits(Hit h) { return uint64_t(floatBitsToUint(h.u)) | (uint64_t(floatBitsToUint(h.v)) << 32); }

// The transmittance folded into an unblocked shadow ray's hit record.
vec3 shadowTransmittance(Hit h) {
    uint64_t b = shadowBits(h);
    uvec3 q = uvec3(uint(b & 0x1FFFFFul), uint((b >> 21) & 0x1FFFFFul), uint((b >> 42) & 0x1FFFFFul));
    return 1.0 - vec3(q) / kOpacityScale;
}
bool crossedTransmissive(Hit h) { return (shadowBits(h) >> 63) != 0ul; }

void attenuateShadow(inout Hit h, vec3 tau) {
    vec3 q = floor((1.0 - clamp(shadowTransmittance(h) * tau, 0.0, 1.0)) * kOpacityScale + 0.5);
    uint64_t b = uint64_t(q.r) | (uint64_t(q.g) << 21) | (uint64_t(q.b) << 42) | (1ul << 63);
    h.u = uintBitsToFloat(uint(b & 0xFFFFFFFFul));
    h.v = uintBitsToFloat(uint(b >> 32));
}

// What an unblocked shadow ray adds: its contribution c times its transmittance (shadows 1,
// --shadows transmissive), or nothing where it crossed a transmissive surface (2, opaque).
vec3 unblockedShadow(Hit h, vec3 c, uint shadows) {
    if (shadows == 1u) return c * shadowTransmittance(h);
    if (shadows == 2u && crossedTransmissive(h)) return vec3(0.0);
    return c;
}

// The exact dielectric Fresnel reflectance (docs/shading.md "At a hit"), 1 under total internal reflection.
float dielectricFresnel(float cosi, float eta) {
    float s2 = eta * eta * (1.0 - cosi * cosi);
    if (s2 >= 1.0) return 1.0;
    float cost = sqrt(1.0 - s2);
    float rs = (eta * cosi - cost) / (eta * cosi + cost);
    float rp = (eta * cost - cosi) / (eta * cost + cosi);
    return 0.5 * (rs * rs + rp * rp);
}

// A kTriangleShadowTransmit surface's transmittance for a shadow ray of direction dir:
// (1 - a) + a * t * (1 - Fd) * base.rgb, a the alpha of a BLEND material (else 1), t =
// transmission * (1 - metallic), Fd entering at the geometric normal's cosine (both faces: the
// straight shadow ray is not the refracted path), base and metallic with textures at level 0.
vec3 surfaceTransmittance(SceneRefs refs, Material m, Triangle tri, uint prim, vec3 dir, float u, float v) {
    vec4 base = m.baseColor;
    float metallic = m.metallic;
    if (m.baseColorTexture.texture >= 0) base *= materialTexture(refs, m.baseColorTexture, prim, u, v, 0.0, 1.0, 0.0, true);
    if (m.metallicRoughnessTexture.texture >= 0)
        metallic *= materialTexture(refs, m.metallicRoughnessTexture, prim, u, v, 0.0, 1.0, 0.0, true).b;
    if (uint64_t(refs.colors) != 0ul) base *= interpolateColor(refs.colors.v[prim], u, v);
    float a = m.alphaMode == kAlphaBlend ? clamp(base.a, 0.0, 1.0) : 1.0;
    vec3 through = vec3(0.0);
    float t = m.transmission * (1.0 - metallic);
    if (t > 0.0) {
        float cosi = abs(dot(normalize(cross(tri.v1 - tri.v0, tri.v2 - tri.v0)), normalize(dir)));
        through = t * (1.0 - dielectricFresnel(cosi, 1.0 / m.ior)) * base.rgb;
    }
    return (1.0 - a) + a * through;
}

// What a shadow ray's hit on a flagged triangle is: ignored (the alpha test or culling rejects
// it), a blocker, or a kTriangleShadowTransmit surface that lets tau through (no hit; unless it
// lets nothing through: then it blocks).
const uint kShadowIgnored = 0u, kShadowBlocks = 1u, kShadowTransmits = 2u;
uint shadowHitKind(SceneRefsBuffer scene, Triangle tri, uint prim, vec3 dir, float u, float v, out vec3 tau) {
    tau = vec3(1.0);
    if (!acceptFlaggedHit(scene, tri, prim, dir, u, v)) return kShadowIgnored;
    if ((tri.flags & kTriangleShadowTransmit) == 0u) return kShadowBlocks;
    SceneRefs refs = scene.s;
    tau = surfaceTransmittance(refs, refs.materials.v[tri.material], tri, prim, dir, u, v);
    return max(tau.r, max(tau.g, tau.b)) > 0.0 ? kShadowTransmits : kShadowBlocks;
}

// The filter of a shadow ray (any hit): shadowHitKind, a transmitting surface attenuating the
// ray's record.
bool acceptShadowHit(SceneRefsBuffer scene, Triangle tri, uint prim, vec3 dir, float u, float v, inout Hit record) {
    vec3 tau;
    uint kind = shadowHitKind(scene, tri, prim, dir, u, v, tau);
    if (kind == kShadowTransmits) attenuateShadow(record, tau);
    return kind == kShadowBlocks;
}
