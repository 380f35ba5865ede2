// Exposure and tone mapping: linear radiance to the [0, 1] that the sRGB encode takes, the CPU
// side of shaders/resolve.comp (docs/shading.md, "Exposure and tone mapping"). The operators:
//  - clamp: none (the encode clamps to [0, 1]), the engine's old output.
//  - khr-neutral: the Khronos PBR Neutral tone mapper, as its specification defines it
//    (Khronos Group 2024, KhronosGroup/ToneMapping, PBR_Neutral/README.md): base colours of 0.08..0.8
//    under unit white light come out as they went in, less F90 = 0.04; highlights compress toward
//    white without hue shifts.
//  - aces: Narkowicz's fit of the ACES RRT + sRGB ODT (K. Narkowicz 2016, "ACES Filmic Tone
//    Mapping Curve"), per channel, pre-exposed as he fitted it (1 maps to about 0.8).
#pragma once
#include <cstdint>
#include <glm/glm.hpp>

namespace canopy {

/// --tonemap: the order of the option's choices and of resolve.comp's TONEMAP constant.
enum class ToneMap { Clamp = 0, Aces = 1, KhrNeutral = 2 };

/// --exposure EV: the factor 2^EV that radiance is multiplied by before the operator.
float exposureScale(float ev);
/// The factor that turns a pixel's sum of `samples` samples (--spp, accumulation) into their mean,
/// before exposure: 1 / samples in float (1 for one sample, so the sum passes exactly).
float sampleScale(uint32_t samples);

/// Khronos PBR Neutral of a non-negative linear colour: linear, in [0, 1].
glm::vec3 khrPbrNeutral(glm::vec3 c);
/// Narkowicz's ACES fit, each channel clamped to [0, 1].
glm::vec3 acesNarkowicz(glm::vec3 c);
/// The operator `op` of `c` (clamp returns c as it is: the sRGB encode clamps).
glm::vec3 toneMap(ToneMap op, glm::vec3 c);

} // namespace canopy
