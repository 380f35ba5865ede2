// The shading at one hit, docs/shading.md "At a hit", in single precision.
// Fresnel: Schlick 1994, "An Inexpensive BRDF Model for Physically-based Rendering" (Computer
// Graphics Forum 13(3)) for the specular lobe; the exact unpolarised Fresnel equations of a
// dielectric for transmission (PBRT v3, 8.2.1). Ray origins: Pharr, Jakob & Humphreys,
// "Physically Based Rendering" 3rd ed., 3.9.4-3.9.5 (the error bound of the barycentric hit point).
// Lights: KHR_lights_punctual as shaders/shade.comp evaluates them. Normal and occlusion textures:
// glTF 2.0 3.9.3-3.9.4.
#include "hit_shading.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "reference/scene_query.h"
#include "reference/texture_sampling.h"

namespace canopy::reference {
namespace {

constexpr float kGamma7 = (7.0f * 5.9604645e-8f) / (1.0f - 7.0f * 5.9604645e-8f);

// Each component one float step towards dir's sign in it (none where that is 0); an exact 0
// becomes +-1.2e-38, a normal float (docs/shading.md), as the GPU's nextFloatTowards does.
glm::vec3 nextFloatTowards(glm::vec3 p, glm::vec3 dir) {
    for (int i = 0; i < 3; ++i) {
        if (dir[i] == 0.0f) continue;
        const bool up = dir[i] > 0.0f;
        if (p[i] == 0.0f) p[i] = up ? 1.2e-38f : -1.2e-38f;
        else p[i] = std::nextafter(p[i], up ? std::numeric_limits<float>::infinity() : -std::numeric_limits<float>::infinity());
    }
    return p;
}

} // namespace

glm::vec3 skyColor(glm::vec3 d) {
    const float up = std::clamp(d.y * 0.5f + 0.5f, 0.0f, 1.0f);
    return glm::mix(glm::vec3(0.28f, 0.30f, 0.34f), glm::vec3(0.52f, 0.62f, 0.78f), up);
}

glm::vec3 schlickFresnel(glm::vec3 f0, float cosi) { return f0 + (1.0f - f0) * std::pow(1.0f - cosi, 5.0f); }

float dielectricFresnel(float cosi, float eta, float& cost, bool& tir) {
    const float s2 = eta * eta * (1.0f - cosi * cosi);
    if (s2 >= 1.0f) {
        tir = true;
        cost = 0.0f;
        return 1.0f;
    }
    tir = false;
    cost = std::sqrt(1.0f - s2);
    const float rs = (eta * cosi - cost) / (eta * cosi + cost);
    const float rp = (eta * cost - cosi) / (eta * cost + cosi);
    return 0.5f * (rs * rs + rp * rp);
}

glm::vec3 offsetOrigin(const gpu::Triangle& tri, float u, float v, glm::vec3 p, glm::vec3 n, float side) {
    const float w0 = 1.0f - u - v;
    const glm::vec3 e = kGamma7 * (glm::abs(tri.v0) * w0 + glm::abs(tri.v1) * u + glm::abs(tri.v2) * v);
    const float delta = glm::dot(glm::abs(n), e);
    return nextFloatTowards(p + delta * side * n, side * n);
}

LightSample sampleLight(const gpu::Light& light, glm::vec3 p) {
    LightSample s;
    s.irradiance = light.color * light.intensity;
    if (light.type == gpu::kLightDirectional) {
        s.toLight = -glm::normalize(light.direction);
        s.dist = kBigDistance;
        return s;
    }
    const glm::vec3 d = light.position - p;
    const float d2 = std::max(glm::dot(d, d), 1e-30f);
    s.dist = std::sqrt(d2);
    s.toLight = d / s.dist;
    float window = 1.0f;
    if (light.range > 0.0f) {
        const float r = s.dist / light.range;
        window = std::clamp(1.0f - r * r * r * r, 0.0f, 1.0f);
    }
    s.irradiance *= window / d2;
    if (light.type == gpu::kLightSpot) {
        const float cd = glm::dot(glm::normalize(light.direction), -s.toLight);
        const float k = std::clamp((cd - light.outerCos) / std::max(light.innerCos - light.outerCos, 1e-4f), 0.0f, 1.0f);
        s.irradiance *= k * k;
    }
    return s;
}

glm::vec3 normalFromTexture(glm::vec3 ns, glm::vec4 tangent, glm::vec3 texel, float scale) {
    glm::vec3 t = glm::vec3(tangent) - ns * glm::dot(ns, glm::vec3(tangent));
    if (!(glm::dot(t, t) > 0.0f)) return ns;
    t = glm::normalize(t);
    const glm::vec3 b = glm::cross(ns, t) * (tangent.w < 0.0f ? -1.0f : 1.0f);
    const glm::vec3 c = texel * 2.0f - 1.0f;
    const glm::vec3 n = t * (c.x * scale) + b * (c.y * scale) + ns * c.z;
    return glm::dot(n, n) > 0.0f ? glm::normalize(n) : ns;
}

HitShading shadeHit(const Scene& scene, const gpu::Ray& ray, const gpu::Hit& hit, const RayContext& context) {
    HitShading h;
    const uint32_t prim = hit.prim;
    const gpu::Triangle& tri = scene.triangles.at(prim);
    const gpu::Material& m = scene.materials.at(tri.material);
    const float u = hit.u, v = hit.v, w0 = 1.0f - u - v;
    const glm::vec3 d = ray.dir;

    // Surface: point, normals facing the ray.
    h.p = tri.v0 * w0 + tri.v1 * u + tri.v2 * v;
    h.ng = glm::normalize(glm::cross(tri.v1 - tri.v0, tri.v2 - tri.v0));
    h.front = glm::dot(h.ng, d) < 0.0f;
    h.ns = h.ng;
    if (prim < scene.normals.size()) {
        const gpu::TriangleNormals& tn = scene.normals[prim];
        const glm::vec3 n = tn.a * w0 + tn.b * u + tn.c * v;
        if (glm::dot(n, n) > 0.0f) h.ns = glm::normalize(n);
    }
    h.coneWidth = context.coneWidth + context.coneSpread * hit.t;
    auto tex = [&](const gpu::TextureRef& ref, float cosGeo) {
        if (ref.texture < 0) return glm::vec4(1.0f);
        return sampleTexture(scene, ref, hitUv(scene, ref.texCoord, prim, u, v),
                             textureLod(scene, ref, prim, h.coneWidth, cosGeo));
    };
    // The normal texture bends the front side's normal; the flips below turn it with ng.
    if (m.normalTexture.texture >= 0 && prim < scene.tangents.size()) {
        const gpu::TriangleTangents& tt = scene.tangents[prim];
        const glm::vec4 tangent = tt.a * w0 + tt.b * u + tt.c * v;
        h.ns = normalFromTexture(h.ns, tangent, glm::vec3(tex(m.normalTexture, glm::dot(h.ng, d))), m.normalScale);
    }
    if (!h.front) {
        h.ng = -h.ng;
        h.ns = -h.ns;
    }
    if (glm::dot(h.ns, -d) <= 0.0f) h.ns = h.ng;
    h.cosi = std::clamp(glm::dot(-d, h.ns), 0.0f, 1.0f);
    // A ray that leaves a volume through its surface lost what it travelled inside (Beer-Lambert).
    h.weight = context.weight;
    if (!h.front && (m.layers & gpu::kLayerVolume) != 0 && m.transmission > 0.0f)
        h.weight *= glm::exp(-m.attenuation * hit.t);

    // Material values, textures at the ray cone's level of detail.
    const float cosGeo = glm::dot(h.ng, d);
    h.base = m.baseColor;
    h.base *= tex(m.baseColorTexture, cosGeo);
    h.base *= hitColor(scene, prim, u, v);
    // BLEND: the surface shades with weight alpha, the rest goes straight on.
    h.blended = scene.features.alphaBlend && m.alphaMode == gpu::kAlphaBlend && h.base.a < 1.0f;
    if (h.blended) {
        const float alpha = std::max(h.base.a, 0.0f);
        h.wc = h.weight * (1.0f - alpha);
        h.weight *= alpha;
    }
    const glm::vec4 mr = tex(m.metallicRoughnessTexture, cosGeo);
    h.metallic = m.metallic * mr.b;
    h.roughness = m.roughness * mr.g;
    h.emissive = m.emissive * glm::vec3(tex(m.emissiveTexture, cosGeo));
    h.occlusion = 1.0f;
    if (m.occlusionTexture.texture >= 0) h.occlusion = 1.0f + m.occlusionStrength * (tex(m.occlusionTexture, cosGeo).r - 1.0f);

    // Fresnel and weights.
    const float g = (1.0f - h.roughness) * (1.0f - h.roughness);
    const float t = m.transmission * (1.0f - h.metallic);
    h.transmission = t;
    float f0d = (m.ior - 1.0f) / (m.ior + 1.0f);
    f0d *= f0d;
    const glm::vec3 f0 = glm::mix(glm::vec3(f0d), glm::vec3(h.base), h.metallic);
    glm::vec3 fs = schlickFresnel(f0, h.cosi);
    const float c5 = std::pow(1.0f - h.cosi, 5.0f);
    // KHR_materials_specular: the dielectric F0 times its colour (at most 1), its lobe times the weight.
    const bool specularLayered = (m.layers & gpu::kLayerSpecular) != 0;
    glm::vec4 specular(1.0f);
    if (specularLayered) {
        specular = glm::vec4(m.specularColor * glm::vec3(tex(m.specularColorTexture, cosGeo)),
                             m.specular * tex(m.specularTexture, cosGeo).a);
        const glm::vec3 f0s = glm::min(glm::vec3(f0d) * glm::vec3(specular), glm::vec3(1.0f));
        const glm::vec3 b = glm::vec3(h.base);
        fs = glm::mix(specular.a * (f0s + (1.0f - f0s) * c5), b + (1.0f - b) * c5, h.metallic);
    }
    // KHR_materials_clearcoat: a mirror coat of ior 1.5 (F0 0.04) over the rest.
    glm::vec3 wcoat(0.0f);
    if ((m.layers & gpu::kLayerClearcoat) != 0) {
        const float coat = m.clearcoat * tex(m.clearcoatTexture, cosGeo).r;
        const float rough = m.clearcoatRoughness * tex(m.clearcoatRoughnessTexture, cosGeo).g;
        const float fc = coat * (0.04f + 0.96f * c5);
        wcoat = h.weight * (fc * (1.0f - rough) * (1.0f - rough));
        h.weight *= 1.0f - fc;
    }
    float fd = 0.0f, eta = 1.0f, cost = 1.0f;
    if (t > 0.0f) {
        eta = h.front ? 1.0f / m.ior : m.ior;
        fd = dielectricFresnel(h.cosi, eta, cost, h.tir);
    }
    const glm::vec3 base = glm::vec3(h.base);
    glm::vec3 fdv(fd);
    if (specularLayered && !h.tir) fdv = specular.a * glm::min(fd * glm::vec3(specular), glm::vec3(1.0f));
    h.kd = (1.0f - t) * (1.0f - g * fs) * (1.0f - h.metallic * g) * base;
    h.emitted = h.weight * h.emissive;
    h.ambient = h.weight * h.kd * context.ambient;
    if (m.occlusionTexture.texture >= 0) h.ambient = h.ambient * h.occlusion; // as shade.comp: one more product
    h.wr = h.weight * ((1.0f - t) * g * fs + t * fdv) + wcoat;
    h.wt = h.weight * t * (1.0f - fdv) * base;

    // Directions and origins.
    glm::vec3 r = d + 2.0f * h.cosi * h.ns;
    if (glm::dot(r, h.ng) <= 0.0f) r = d - 2.0f * glm::dot(d, h.ng) * h.ng;
    h.reflectDir = glm::normalize(r);
    if (h.blended) {
        h.refractDir = d; // straight on
    } else if (t > 0.0f && !h.tir) {
        glm::vec3 tr = glm::normalize(eta * d + (eta * h.cosi - cost) * h.ns);
        if (glm::dot(tr, h.ng) >= 0.0f) {
            const float cg = std::clamp(glm::dot(-d, h.ng), 0.0f, 1.0f);
            const float s2g = eta * eta * (1.0f - cg * cg);
            tr = glm::normalize(eta * d + (eta * cg - std::sqrt(std::max(1.0f - s2g, 0.0f))) * h.ng);
        }
        h.refractDir = tr;
    }
    h.originAbove = offsetOrigin(tri, u, v, h.p, h.ng, 1.0f);
    h.originBelow = offsetOrigin(tri, u, v, h.p, h.ng, -1.0f);
    return h;
}

ShadowCandidate shadowCandidate(const HitShading& hit, const gpu::Light& light, glm::vec3 weight) {
    ShadowCandidate s;
    const LightSample l = sampleLight(light, hit.p);
    const float cosl = glm::dot(hit.ns, l.toLight);
    s.facing = cosl > 0.0f && glm::dot(hit.ng, l.toLight) > 0.0f;
    s.contribution = weight * hit.kd / kPi * l.irradiance * cosl;
    s.ray = gpu::Ray{hit.originAbove, 0.0f, l.toLight, l.dist};
    return s;
}

} // namespace canopy::reference
