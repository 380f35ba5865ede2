// A short human-readable description of an imported scene (what `canopy info` prints).
#pragma once
#include <string>
#include "scene.h"

namespace canopy {

/// Several lines, each "key: value", ending in a newline: path, triangles, meshes, materials,
/// textures, lights, cameras, animated, bounds, warnings (their count; the lines are in
/// scene.warnings).
std::string describeScene(const Scene& scene);

} // namespace canopy
