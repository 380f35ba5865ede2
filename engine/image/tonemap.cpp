// The operators of tonemap.h, written from their definitions (the PBR Neutral specification's
// equations; Narkowicz's rational fit). shaders/resolve.comp computes the same in the same order,
// in float, so that the GPU image and the CPU reference's agree to within a code value.
#include "tonemap.h"
#include <algorithm>
#include <cmath>

namespace canopy {

float exposureScale(float ev) { return std::exp2(ev); }

float sampleScale(uint32_t samples) { return 1.0f / float(std::max(samples, 1u)); }

glm::vec3 khrPbrNeutral(glm::vec3 c) {
    const float f90 = 0.04f;                      // Fresnel at normal incidence of IOR 1.5
    const float startCompression = 0.8f - f90;    // Ks: compression starts above this peak
    const float desaturation = 0.15f;             // Kd: how fast compressed highlights go white
    // The offset f takes away the F90 that a shiny dielectric adds, easing in from black.
    const float x = std::min(c.r, std::min(c.g, c.b));
    const float offset = x < 2.0f * f90 ? x - 6.25f * x * x : f90; // 6.25 = 1 / (4 F90), a multiply on the GPU too
    c -= offset;
    const float peak = std::max(c.r, std::max(c.g, c.b));
    if (peak < startCompression) return c;
    const float d = 1.0f - startCompression;
    const float newPeak = 1.0f - d * d / (peak + d - startCompression);
    c *= newPeak / peak;
    // The spec's g is 1 / (Kd (p - pn) + 1), the weight of the colour; this is its complement.
    const float g = 1.0f - 1.0f / (desaturation * (peak - newPeak) + 1.0f);
    return c + (glm::vec3(newPeak) - c) * g;
}

glm::vec3 acesNarkowicz(glm::vec3 c) {
    const float a = 2.51f, b = 0.03f, cc = 2.43f, d = 0.59f, e = 0.14f;
    glm::vec3 out;
    for (int k = 0; k < 3; ++k) {
        const float v = c[k];
        out[k] = std::clamp((v * (a * v + b)) / (v * (cc * v + d) + e), 0.0f, 1.0f);
    }
    return out;
}

glm::vec3 toneMap(ToneMap op, glm::vec3 c) {
    switch (op) {
    case ToneMap::Clamp: return c;
    case ToneMap::Aces: return acesNarkowicz(c);
    case ToneMap::KhrNeutral: return khrPbrNeutral(c);
    }
    return c;
}

} // namespace canopy
