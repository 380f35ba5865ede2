// A short human-readable description of an imported scene (what `canopy info` prints).
#pragma once
#include <string>
#include <vector>
#include "scene.h"

namespace canopy {

/// Several lines, each "key: value", ending in a newline: path, triangles, meshes, materials,
/// textures, texture memory, features, lights, cameras, animated, bounds, warnings (their count;
/// the lines are in scene.warnings).
std::string describeScene(const Scene& scene);

/// The names of the true features, in SceneFeatures' order, as scene.h's comments spell them
/// ("textures", "vertex_colors", "normals", "reflection", "transmission", "alpha_mask",
/// "emissive", "single_sided"): `canopy info` and stats.scene.features list these.
std::vector<std::string> featureNames(const SceneFeatures& features);

} // namespace canopy
