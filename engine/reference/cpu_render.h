// The CPU reference renderer: docs/shading.md to the letter, the oracle that GPU frames are
// checked against. Eye rays by DESIGN.md's camera model (shaders/raygen.comp), then per pixel the
// report's ray stack (III.E) with a pending bit per depth, modelled literally so that the ray
// counts equal the GPU's. Shading in float (hit_shading.h), hits from the double-precision oracle
// with the triangles' flags honoured (scene_query.h).
#pragma once
#include <cstdint>
#include <optional>
#include <vector>
#include <glm/glm.hpp>
#include "image/image.h"
#include "image/tonemap.h"
#include "reference/scene_query.h"
#include "scene/scene.h"

namespace canopy::reference {

struct CpuRenderSettings {
    uint32_t depth = 4;       ///< --depth: a hit of a ray at depth k spawns rays only when k < depth (at most 32)
    float minWeight = 1e-4f;  ///< FrameSettings::minWeight: lighter rays and shadow contributions are not traced
    float ambient = 0.05f;    ///< FrameSettings::ambient: fraction of kd added everywhere
    float exposure = 0.0f;    ///< FrameSettings::exposure: the image's radiance times 2^exposure
    ToneMap toneMap = ToneMap::KhrNeutral; ///< FrameSettings::toneMap: the operator before the sRGB encode
    bool opaqueShadows = false; ///< FrameSettings::opaqueShadows: shadow rays stop at transmissive and BLEND surfaces
    /// Samples per pixel: samples 0..spp-1 of the sequence (shaders/shared/sample_sequence.h), summed
    /// in that order, times sampleScale(spp). One GPU frame of --spp N, and N frames of --spp 1
    /// accumulated, are both this with spp = N.
    uint32_t spp = 1;
    /// The compiled-in variants; unset: scene.features.reflection / .transmission, as the frame
    /// picks them. R is kept with either variant (a transmissive material reflects too), T only
    /// with transmission.
    std::optional<bool> reflection, transmission;
};

/// A pixel's sum of samples as accumulate.comp keeps it: the first sample written, every later one
/// added with Kahan's compensation (the low bits the float additions lost, added back with the next).
struct SampleSum {
    glm::vec3 sum{0.0f}, lost{0.0f};
    void add(const glm::vec3& radiance, bool first) {
        if (first) {
            sum = radiance;
            lost = glm::vec3(0.0f);
            return;
        }
        const glm::vec3 y = radiance - lost;
        const glm::vec3 next = sum + y;
        lost = (next - sum) - y;
        sum = next;
    }
};

struct CpuRayCounts {
    uint64_t primary = 0, shadow = 0, reflection = 0, refraction = 0;
    uint64_t total() const { return primary + shadow + reflection + refraction; }
};

struct CpuRender {
    uint32_t width = 0, height = 0;
    std::vector<glm::vec3> linear;  ///< row-major, row 0 at the top: the samples' mean, before exposure and tone mapping
    /// Exposed, tone mapped, clamped, 8-bit sRGB (round to nearest); NaN pixels magenta as the GPU's resolve.
    Image8 image;
    CpuRayCounts rays;
    bool nanFound = false;          ///< some pixel's sum has a NaN component
};

/// The eye ray of pixel (x, y)'s sample `sample` (0: through its centre), exactly as
/// shaders/raygen.comp computes it.
gpu::Ray eyeRay(const gpu::CameraGpu& camera, uint32_t x, uint32_t y, uint32_t sample = 0);

/// One pixel's (or any ray's) path through the ray stack.
struct CpuPath {
    glm::vec3 radiance{0.0f};  ///< the sum, before clamping
    CpuRayCounts rays;         ///< primary = 1
    uint32_t maxDepth = 0;     ///< deepest ray traced (0: only the first)
};

/// The ray stack from `ray` (depth 0, weight 1, cone width 0; coneSpread: the camera's); the
/// sampled lights draw the random numbers of (pixel, sample) (docs/shading.md, "Sampled lights").
CpuPath tracePath(const CpuScene& scene, const gpu::Ray& ray, float coneSpread, const CpuRenderSettings& settings,
                  uint32_t pixel = 0, uint32_t sample = 0);

/// tracePath of pixel (x, y)'s eye ray of sample `sample`.
CpuPath shadePixel(const CpuScene& scene, const gpu::CameraGpu& camera, const CpuRenderSettings& settings, uint32_t x,
                   uint32_t y, uint32_t sample = 0);

/// The whole frame (camera.width x camera.height), settings.spp samples per pixel. Throws
/// canopy::Error for depth > 32 or spp 0.
CpuRender renderReference(const Scene& scene, const gpu::CameraGpu& camera, const CpuRenderSettings& settings = {});

} // namespace canopy::reference
