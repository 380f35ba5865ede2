// Emissive triangles as lights (docs/shading.md, "Sampled lights"): the table that shade.comp and
// the CPU reference sample a triangle from, in proportion to its power.
#pragma once
#include <vector>
#include "scene/scene.h"

namespace canopy {

/// Every triangle whose material emits, with power luminance(emissive x the emissive texture's
/// mean, its last mip level) x area at the scene's triangles as given (an animated scene's rest
/// pose: the shading divides by the triangle's current area, so moving lights stay unbiased),
/// and the CDF over them (float, the last 1 exactly; probability = cdf - the previous cdf, as the
/// search picks). Triangles of zero power are left out; none emit: empty.
std::vector<gpu::EmissiveTriangle> emissiveLightTable(const Scene& scene);
/// The same with the scene's triangles placed elsewhere (`triangles`: the scene's, re-centred).
std::vector<gpu::EmissiveTriangle> emissiveLightTable(const Scene& scene, const std::vector<gpu::Triangle>& triangles);

} // namespace canopy
