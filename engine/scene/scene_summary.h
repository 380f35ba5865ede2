// A short human-readable description of an imported scene (what `canopy info` prints).
#pragma once
#include <string>
#include <vector>
#include "scene.h"

namespace canopy {

/// Several lines, each "key: value", ending in a newline: path, triangles, meshes, materials,
/// textures, texture memory, features, lights, cameras, animated, animations, dynamic instances,
/// bounds, warnings (their count; the lines are in scene.warnings).
std::string describeScene(const Scene& scene);

/// "2 (0 'Walk' 2.5 s, 1 3 s)": the count, then each animation's index, name and duration.
std::string animationSummary(const SceneAnimation& anim);

/// One line "pose: animation N 'NAME' at T s: bounds min (..) max (..)\n" ("pose: rest at ..."
/// for animation -1): the scene's bounds with its dynamic instances posed by the CPU reference.
std::string describePose(const Scene& scene, int animation, double time);

/// The names of the true features, in SceneFeatures' order, as scene.h's comments spell them
/// ("textures", "vertex_colors", "normals", "reflection", "transmission", "alpha_mask",
/// "emissive", "normal_textures", "occlusion_textures", "single_sided", "specular", "clearcoat",
/// "volume", "alpha_blend", "shadow_transmit"): `canopy info` and stats.scene.features list these.
std::vector<std::string> featureNames(const SceneFeatures& features);

} // namespace canopy
