// Arbitrary output variables of a frame, written from the eye hits (DESIGN.md, "Output files"):
// PREFIX.depth.pfm (t along the eye ray, +inf on a miss), PREFIX.normal.pfm (geometric normal,
// world space), PREFIX.prim.bin (uint32 LE triangle index in flattened order, 0xFFFFFFFF on a miss).
#pragma once
#include <string>
#include <vector>
#include "scene/scene.h"

namespace canopy {

enum class Aov { Depth, Normal, Prim };

/// Parses "depth,normal,prim"; throws canopy::Error naming the option on an unknown name.
std::vector<Aov> parseAovList(const std::string& list);

void writeAovs(const std::string& prefix, const std::vector<Aov>& aovs, const Scene& scene,
               const std::vector<gpu::Hit>& hits, uint32_t width, uint32_t height);

/// Geometric normal of a triangle (unit, by the winding v0 -> v1 -> v2).
glm::vec3 geometricNormal(const gpu::Triangle& tri);

} // namespace canopy
