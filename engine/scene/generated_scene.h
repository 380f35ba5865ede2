// Generated scenes for benchmarks and stress tests, named on the command line as
// "soup:N" (N random small triangles in a unit cube, seeded), "skinned:N" (about N triangles
// of skinned tubes swaying over 2 s, engine/scene/skinned_scene.cpp) and "city:N" (exactly N
// triangles of procedural buildings, trees and ground, engine/scene/city_scene.cpp) — no file involved.
#pragma once
#include <optional>
#include <string>
#include "scene.h"

namespace canopy {

/// The scene for "soup:N", or nullopt when `name` is not a generated-scene name. Throws
/// canopy::Error for a malformed count.
std::optional<Scene> generatedScene(const std::string& name);

/// The "skinned:N" scene (called by generatedScene).
Scene skinnedScene(const std::string& name, uint64_t triangles);

/// The "city:N" scene (called by generatedScene): exactly N triangles.
Scene cityScene(const std::string& name, uint64_t triangles);

/// The end of soup:N and city:N (skinned:N sets bounds of its own for the whole animation): the
/// default sun light, the bounds of the triangles (left as they are when there are none) and
/// computeFeatures.
void finishGeneratedScene(Scene& scene);

/// A file or a generated scene.
Scene loadAnyScene(const std::string& name);

} // namespace canopy
