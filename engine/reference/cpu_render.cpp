// The CPU reference renderer of docs/shading.md. The ray stack is the report's III.E
// (realtime-gpu-raytracing.md): one ray slot per pixel holding the current ray, its weight, depth,
// ray-cone width and a pending bit per depth; depth first, the reflection goes next and the
// refraction waits at its level; a slot with no next ray pops the deepest waiting one. Ray cones:
// Akenine-Moller et al. 2019 (texture_sampling.h).
#include "cpu_render.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <string>

#include "core/error.h"
#include "reference/hit_shading.h"
#include "reference/sampled_lights.h"
#include "reference/texture_sampling.h"
#include "shaders/shared/camera_ray.h"
#include "shaders/shared/sample_sequence.h"

namespace canopy::reference {
namespace {

constexpr uint32_t kMaxDepth = 32;  // pending is one 32-bit word: levels 0..31

float maxOf(glm::vec3 c) { return std::max(c.r, std::max(c.g, c.b)); }

// The slot's current ray and what it carries (the GPU's PathState + Ray).
struct RaySlot {
    gpu::Ray ray{};
    glm::vec3 weight{1.0f};
    uint32_t depth = 0;
    float coneWidth = 0.0f;
    uint32_t pending = 0;  // bit k: a ray of depth k+1 waits at level k
};

// A ray waiting on the stack (the GPU's PendingRay).
struct PendingRay {
    gpu::Ray ray{};
    glm::vec3 weight{0.0f};
    float coneWidth = 0.0f;
};

struct Variants {
    bool reflection = false, transmission = false;
    uint32_t shadows = 0; // the shadow fold: 0 plain, 1 transmittance, 2 opaque (surface.glsl's unblockedShadow)
};

Variants variantsOf(const Scene& scene, const CpuRenderSettings& settings) {
    return {settings.reflection.value_or(scene.features.reflection),
            settings.transmission.value_or(scene.features.transmission),
            scene.features.shadowTransmit ? (settings.opaqueShadows ? 2u : 1u) : 0u};
}

glm::vec3 unblockedShadow(const ShadowTrace& s, glm::vec3 c, uint32_t shadows) {
    if (shadows == 1) return c * s.transmittance;
    if (shadows == 2 && s.crossed) return glm::vec3(0.0f);
    return c;
}

void checkSettings(const CpuRenderSettings& settings) {
    if (settings.depth > kMaxDepth)
        throw Error("CPU reference: depth " + std::to_string(settings.depth) + " exceeds " + std::to_string(kMaxDepth) +
                    " (one pending bit per depth in 32 bits)");
    if (settings.spp == 0) throw Error("CPU reference: spp 0 (at least one sample per pixel)");
}

// The deepest waiting ray becomes the slot's ray; false when nothing waits.
bool popPending(RaySlot& slot, const std::array<PendingRay, kMaxDepth>& stack) {
    if (slot.pending == 0) return false;
    const uint32_t level = 31u - uint32_t(__builtin_clz(slot.pending));
    slot.pending &= ~(1u << level);
    slot.ray = stack[level].ray;
    slot.weight = stack[level].weight;
    slot.coneWidth = stack[level].coneWidth;
    slot.depth = level + 1;
    return true;
}

// The eye rays' ray-cone spread: the angle a pixel subtends at the eye; 0 for the parallel rays of
// an orthographic camera (their cones start at width 0: texture level 0, docs/shading.md).
float coneSpread(const gpu::CameraGpu& camera) {
    return camera.orthographic ? 0.0f : reference::coneSpread(camera.tanHalfFov, camera.height);
}

} // namespace

gpu::Ray eyeRay(const gpu::CameraGpu& cam, uint32_t x, uint32_t y, uint32_t sample) {
    gpu::Ray r = gpu::cameraRay(cam, x, y, gpu::samplePixelOffset(sample));
    r.tmax = kBigDistance;
    return r;
}

CpuPath tracePath(const CpuScene& cpuScene, const gpu::Ray& ray, float coneSpread, const CpuRenderSettings& settings,
                  uint32_t pixel, uint32_t sample) {
    checkSettings(settings);
    const Scene& scene = *cpuScene.scene;
    const Variants variants = variantsOf(scene, settings);
    CpuPath path;
    path.rays.primary = 1;
    RaySlot slot;
    slot.ray = ray;
    std::array<PendingRay, kMaxDepth> stack{};
    // The slot's rays in the order the GPU's iterations shade them: the sampled lights' key.
    for (uint32_t rayIndex = 0;; ++rayIndex) {
        path.maxDepth = std::max(path.maxDepth, slot.depth);
        const gpu::Hit hit = closestHitScene(cpuScene, slot.ray);
        bool haveNext = false;
        if (hit.prim == gpu::kInvalid) {
            if (scene.environment.kind != EnvironmentKind::None)
                path.radiance += slot.weight * environmentRadiance(scene, slot.ray.dir);
        } else {
            const HitShading h = shadeHit(scene, slot.ray, hit, RayContext{slot.weight, slot.coneWidth, coneSpread, settings.ambient});
            path.radiance += h.emitted;
            path.radiance += h.ambient;
            for (const gpu::Light& light : scene.lights) {
                const ShadowCandidate s = shadowCandidate(h, light, h.weight);
                if (!s.facing || !(maxOf(s.contribution) >= settings.minWeight)) continue;
                ++path.rays.shadow;
                const ShadowTrace shadow = traceShadow(cpuScene, s.ray);
                if (!shadow.blocked) path.radiance += unblockedShadow(shadow, s.contribution, variants.shadows);
            }
            // The sampled lights after the lights, in shade.comp's order (environment, emissive).
            const SampleKey key{pixel, sample, rayIndex};
            // Their weight is the surface's (h.weight: after BLEND's alpha and the coat), their rays
            // cross transmissive surfaces as the lights' do.
            for (const SampledShadow& s : {environmentShadow(scene, h, h.weight, key), emissiveShadow(cpuScene, h, h.weight, key)}) {
                if (!s.facing || !(maxOf(s.contribution) >= settings.minWeight)) continue;
                ++path.rays.shadow;
                const ShadowTrace shadow = traceShadow(cpuScene, s.ray);
                if (!shadow.blocked) path.radiance += unblockedShadow(shadow, s.contribution, variants.shadows);
            }
            const bool spawn = slot.depth < settings.depth;
            const bool keepR = (variants.reflection || variants.transmission) && spawn && maxOf(h.wr) >= settings.minWeight;
            bool keepT = variants.transmission && spawn && h.transmission > 0.0f && !h.tir &&
                         maxOf(h.wt) >= settings.minWeight;
            glm::vec3 wt = variants.transmission ? h.wt : glm::vec3(0.0f);
            if (h.blended) { // the BLEND continuation carries the refraction's weight, straight on
                wt += h.wc;
                keepT = spawn && maxOf(wt) >= settings.minWeight;
            }
            const gpu::Ray r{h.originAbove, 0.0f, h.reflectDir, kBigDistance};
            const gpu::Ray t{h.originBelow, 0.0f, h.refractDir, kBigDistance};
            path.rays.reflection += keepR ? 1 : 0;
            path.rays.refraction += keepT ? 1 : 0;
            if (keepR && keepT) {
                stack[slot.depth] = PendingRay{t, wt, h.coneWidth};
                slot.pending |= 1u << slot.depth;
            }
            if (keepR || keepT) {
                slot.ray = keepR ? r : t;
                slot.weight = keepR ? h.wr : wt;
                slot.depth += 1;
                slot.coneWidth = h.coneWidth;
                haveNext = true;
            }
        }
        if (!haveNext && !popPending(slot, stack)) break;
    }
    return path;
}

CpuPath shadePixel(const CpuScene& scene, const gpu::CameraGpu& camera, const CpuRenderSettings& settings, uint32_t x,
                   uint32_t y, uint32_t sample) {
    return tracePath(scene, eyeRay(camera, x, y, sample), coneSpread(camera), settings, y * camera.width + x, sample);
}

CpuRender renderReference(const Scene& scene, const gpu::CameraGpu& camera, const CpuRenderSettings& settings) {
    checkSettings(settings);
    const CpuScene cpuScene = prepareCpuScene(scene);
    CpuRender out;
    out.width = camera.width;
    out.height = camera.height;
    const size_t pixels = size_t(camera.width) * camera.height;
    out.linear.resize(pixels);
    out.image.width = camera.width;
    out.image.height = camera.height;
    out.image.rgba.resize(pixels * 4);
    const float scale = exposureScale(settings.exposure);
    const float mean = sampleScale(settings.spp);
    for (uint32_t y = 0; y < camera.height; ++y)
        for (uint32_t x = 0; x < camera.width; ++x) {
            // The samples in order, the first written and the rest added with Kahan's compensation,
            // as accumulate.comp sums them (the same float operations in the same order).
            SampleSum total;
            for (uint32_t sample = 0; sample < settings.spp; ++sample) {
                const CpuPath path = shadePixel(cpuScene, camera, settings, x, y, sample);
                total.add(path.radiance, sample == 0);
                out.rays.primary += path.rays.primary;
                out.rays.shadow += path.rays.shadow;
                out.rays.reflection += path.rays.reflection;
                out.rays.refraction += path.rays.refraction;
            }
            const size_t i = size_t(y) * camera.width + x;
            glm::vec3 c = total.sum * mean;
            out.linear[i] = c;
            if (std::isnan(c.r) || std::isnan(c.g) || std::isnan(c.b)) {
                out.nanFound = true;
                c = glm::vec3(1.0f, 0.0f, 1.0f); // the marker, never tone mapped
            } else {
                c = toneMap(settings.toneMap, c * scale);
            }
            for (int k = 0; k < 3; ++k) out.image.rgba[i * 4 + size_t(k)] = uint8_t(linearToSrgb(c[k]) * 255.0f + 0.5f);
            out.image.rgba[i * 4 + 3] = 255;
        }
    return out;
}

} // namespace canopy::reference
