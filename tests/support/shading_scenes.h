// Scenes built in code for the shading tests (docs/shading.md), shared by the CPU reference's
// tests (tests/test_cpu_render.cpp) and the GPU's (tests/test_shading_gpu.cpp): materials,
// quads and boxes, lights, cameras given by their vectors, and the small analytic scenes whose
// answers are known without the code under test.
#pragma once
#include <cstdint>
#include <glm/glm.hpp>
#include "engine/scene/scene.h"

namespace canopy::test {

constexpr float kShadingPi = 3.14159265358979f;

// ---- materials ---------------------------------------------------------------------------

gpu::Material diffuse(glm::vec3 colour);               ///< metallic 0, roughness 1 (one-sided)
gpu::Material mirror(float roughness = 0.0f);          ///< white metal
gpu::Material glass(float ior, float roughness = 1.0f); ///< transmission 1, metallic 0

// ---- geometry ----------------------------------------------------------------------------

uint32_t addMaterial(Scene& s, const gpu::Material& m);
void addTriangle(Scene& s, glm::vec3 a, glm::vec3 b, glm::vec3 c, uint32_t material);
/// a, b, c, d counter-clockwise seen from the side the quad faces.
void addQuad(Scene& s, glm::vec3 a, glm::vec3 b, glm::vec3 c, glm::vec3 d, uint32_t material);
/// The box centre +- half along the columns of `axes` (orthonormal, right-handed), faces outward.
void addBox(Scene& s, glm::vec3 centre, glm::vec3 half, const glm::mat3& axes, uint32_t material);
gpu::Light directional(glm::vec3 direction, float intensity);
gpu::Light pointLight(glm::vec3 position, glm::vec3 colour, float intensity);
/// Bounds, flags and features, as the importer leaves a scene.
void finish(Scene& s);
/// The scene under --environment none, its own lights kept: no sampled sky (the tests of the
/// punctual lights' and the ray stack's arithmetic, whose answers are worked out without it).
Scene withoutEnvironment(Scene s);

/// A camera given by its vectors (they need not come from a look-at: a mirrored camera is
/// left-handed), square pixels.
gpu::CameraGpu camera(glm::vec3 eye, glm::vec3 forward, glm::vec3 up, glm::vec3 right, float fovDegrees, uint32_t w,
                      uint32_t h);
glm::vec3 reflectAbout(glm::vec3 v, glm::vec3 n);

// ---- the analytic scenes -----------------------------------------------------------------

/// A mirror at 45 degrees about y sends the camera's rays to +x, onto a diffuse wall at x = 5 lit
/// by one directional light. `direct` is the wall alone; mirroredCamera is the camera mirrored in
/// the mirror's plane, which sees in `direct` what the mirror shows, pixel for pixel.
struct MirrorScenes {
    Scene withMirror, direct;
    uint32_t mirrorMaterial = 0;
    glm::vec3 wallColour{0.8f, 0.3f, 0.2f};
    glm::vec3 centre{0.0f}, normal{0.0f}; ///< the mirror's plane
    gpu::CameraGpu camera(uint32_t w, uint32_t h) const;
    gpu::CameraGpu mirroredCamera(uint32_t w, uint32_t h) const;
};
MirrorScenes mirrorScenes();

/// A tilted glass box of IOR 1, transmission 1, roughness 0 before the sky (`slab`), and the same
/// light without it (`sky`): Fresnel 0, no bending, so the slab is invisible.
struct GlassSlabScenes {
    Scene slab, sky;
    gpu::CameraGpu camera(uint32_t w, uint32_t h) const;
};
GlassSlabScenes glassSlabScenes();

/// One quad at y = 0 facing up (out of the glass), glass of IOR 1.5, roughness 1; rays from
/// below meet it from inside the glass. Critical angle asin(1/1.5) = 41.81 degrees. No light.
Scene tirScene();
/// A camera in the glass at (0, -1, 0) looking up at `degrees` from the normal, towards +x.
gpu::CameraGpu tirCamera(double degrees, float fovDegrees, uint32_t w, uint32_t h);

/// Glass faces at z = -2 (front) and z = -2.5 (back), IOR 1.5, roughness 1, before a metal at z = -5
/// of g = 1/2, lit head-on by a directional light; camera at the origin looking down -z, fov 10:
/// every pixel alike (the ray counts per pixel by depth are in test_cpu_render).
Scene glassBeforeMetalScene();
gpu::CameraGpu glassBeforeMetalCamera(uint32_t w, uint32_t h);

/// Two thin glass boxes (IOR 1.5): one at 45 degrees before the camera (where the mirror of
/// mirrorScenes is), whose reflection meets the other, at x = 4 facing -x; diffuse walls behind
/// both. A pixel's ray stack holds rays of two levels at once (refractions into both panes), so
/// that the depth-first order of docs/shading.md (the deepest waiting ray first) shows.
Scene glassPanesScene();
gpu::CameraGpu glassPanesCamera(uint32_t w, uint32_t h);

/// A diffuse floor and block, a glossy block, lit by a directional and a point light (two shadow
/// rays per hit, shadows of both), seen from above at an angle.
Scene twoLightsScene();
gpu::CameraGpu twoLightsCamera(uint32_t w, uint32_t h);

} // namespace canopy::test
