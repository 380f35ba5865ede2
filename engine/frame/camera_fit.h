// `--camera fit`: the framing of DESIGN.md's default camera (the whole scene), but of the scene's
// bounds over its whole animation clip instead of at time 0, so that nothing that moves leaves
// the picture while the clip plays.
#pragma once
#include <glm/glm.hpp>
#include "camera.h"

namespace canopy {

struct Bounds {
    glm::vec3 min{0.0f}, max{0.0f};
};

/// How many times over the clip animatedBounds poses the scene at least (uniformly, ends
/// included), besides every key time of the clip's samplers (at most kFitMaxKeyTimes of those).
inline constexpr int kFitUniformSamples = 64;
inline constexpr size_t kFitMaxKeyTimes = 1024;

/// The bounds of every triangle of `scene` over animation `animation` (an index into
/// scene.animation.animations; -1 or a static scene: the scene's bounds): the static triangles'
/// bounds, joined with the dynamic instances' vertices posed (on the CPU, the animate pass's
/// reference) at every key time of the clip and at kFitUniformSamples + 1 uniform times over
/// [0, duration]. Linear and step keys reach their extremes at key times; a cubic spline or a
/// skin blend between keys may exceed them slightly, which the uniform times bound closely.
Bounds animatedBounds(const Scene& scene, int animation);

/// The default framing (defaultFraming's formula) of the given bounds.
CameraPose framingOfBounds(const Bounds& bounds);

/// framingOfBounds(animatedBounds(scene, animation)).
CameraPose fitFraming(const Scene& scene, int animation);

} // namespace canopy
