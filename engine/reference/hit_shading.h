// What happens at one hit, by docs/shading.md "At a hit", in single precision as the GPU's shade
// pass: the surface (point, normals, material values), Fresnel (Schlick and exact dielectric),
// the weights and directions of the two candidate secondary rays, the origin offset, the light
// model (KHR_lights_punctual as shaders/shade.comp) and the sky. No ray is traced here.
#pragma once
#include <cstdint>
#include <glm/glm.hpp>
#include "scene/scene.h"

namespace canopy::reference {

constexpr float kBigDistance = 3.0e38f;  ///< tmax of rays without an end (shaders' kBig)
constexpr float kPi = 3.14159265358979f;

/// sky(d) = mix((0.28, 0.30, 0.34), (0.52, 0.62, 0.78), clamp(d.y * 0.5 + 0.5, 0, 1)).
glm::vec3 skyColor(glm::vec3 d);

/// Schlick 1994 (vec3 F0): F0 + (1 - F0) * (1 - cosi)^5.
glm::vec3 schlickFresnel(glm::vec3 f0, float cosi);

/// Exact unpolarised dielectric Fresnel reflectance for relative index eta (n_incident / n_transmitted)
/// and cosi in [0, 1]; 1 under total internal reflection (then cost = 0, tir = true).
float dielectricFresnel(float cosi, float eta, float& cost, bool& tir);

/// The ray origin of docs/shading.md "Ray origins" (PBRT v3, 3.9): p moved off the triangle by the
/// error bound of its barycentric evaluation along side * n, then one float step further.
glm::vec3 offsetOrigin(const gpu::Triangle& tri, float u, float v, glm::vec3 p, glm::vec3 n, float side);

/// One light as seen from p: unit direction to it, its distance (kBigDistance for directional
/// lights) and the unoccluded irradiance (inverse square, range window, spot smoothing).
struct LightSample {
    glm::vec3 toLight{0.0f};
    float dist = 0.0f;
    glm::vec3 irradiance{0.0f};
};
LightSample sampleLight(const gpu::Light& light, glm::vec3 p);

/// glTF's normal texture: `texel` (rgb in [0, 1]) * 2 - 1 with x and y times `scale`, in the frame
/// of `tangent` (xyz; w the bitangent's sign) made orthonormal to the unit normal `ns`, normalised;
/// `ns` where the tangent has no part off ns or the result is zero (shared/surface.glsl's
/// normalFromTexture, operation for operation).
glm::vec3 normalFromTexture(glm::vec3 ns, glm::vec4 tangent, glm::vec3 texel, float scale);

/// The state a ray brings to its hit.
struct RayContext {
    glm::vec3 weight{1.0f};
    float coneWidth = 0.0f;   ///< ray-cone width at the ray's origin (0 for eye rays)
    float coneSpread = 0.0f;  ///< coneSpread() of the camera
    float ambient = 0.05f;
};

/// Everything docs/shading.md computes at a hit before tracing anything.
struct HitShading {
    glm::vec3 p{0.0f};            ///< v0*w0 + v1*u + v2*v
    glm::vec3 ng{0.0f}, ns{0.0f}; ///< unit geometric and shading normals, both on the side the ray came from
    bool front = true;            ///< dot(ng from the winding, d) < 0
    float cosi = 0.0f;
    float coneWidth = 0.0f;       ///< at the hit: the secondary rays' width at their origin
    glm::vec4 base{1.0f};
    float metallic = 0.0f, roughness = 0.0f, transmission = 0.0f; ///< transmission: t = transmission * (1 - metallic)
    glm::vec3 emissive{0.0f};
    float occlusion = 1.0f;       ///< 1 + strength * (occlusion texel.r - 1); 1 without an occlusion texture
    glm::vec3 kd{0.0f};           ///< Lambertian albedo
    /// The weight the surface shades with: the ray's, times the volume's absorption where it
    /// leaves one, times alpha at a BLEND surface, times 1 - the coat's Fresnel (material layers).
    glm::vec3 weight{1.0f};
    bool blended = false;         ///< a BLEND surface with alpha < 1: wc goes straight on
    glm::vec3 wc{0.0f};           ///< the BLEND continuation's weight (direction d, from originBelow)
    glm::vec3 emitted{0.0f};      ///< weight * emissive (the pixel gains it first)
    glm::vec3 ambient{0.0f};      ///< weight * kd * ambient * occlusion (then this)
    glm::vec3 wr{0.0f}, wt{0.0f}; ///< candidate weights (weight included; wr the coat's mirror too; wt without wc)
    bool tir = false;             ///< total internal reflection (T impossible)
    glm::vec3 reflectDir{0.0f};   ///< R, normalised
    glm::vec3 refractDir{0.0f};   ///< T, normalised (zero where t = 0 or tir)
    glm::vec3 originAbove{0.0f};  ///< offset(p, +ng): R and shadow rays start here
    glm::vec3 originBelow{0.0f};  ///< offset(p, -ng): T starts here
};

/// The shading of `hit` (prim != kInvalid) of `ray`.
HitShading shadeHit(const Scene& scene, const gpu::Ray& ray, const gpu::Hit& hit, const RayContext& context);

/// A light's candidate shadow ray at a hit: `facing` when cosl = dot(ns, L) > 0 and dot(ng, L) > 0;
/// then `contribution` = weight * kd / pi * E * cosl is what the ray adds when unblocked.
struct ShadowCandidate {
    bool facing = false;
    glm::vec3 contribution{0.0f};
    gpu::Ray ray{};  ///< origin offset(p, +ng), direction L, tmin 0, tmax the light's distance
};
ShadowCandidate shadowCandidate(const HitShading& hit, const gpu::Light& light, glm::vec3 weight);

} // namespace canopy::reference
