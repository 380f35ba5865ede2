// Generated scenes for benchmarks and stress tests, named on the command line as
// "soup:N" (N random small triangles in a unit cube, seeded) — no file involved.
#pragma once
#include <optional>
#include <string>
#include "scene.h"

namespace canopy {

/// The scene for "soup:N", or nullopt when `name` is not a generated-scene name. Throws
/// canopy::Error for a malformed count.
std::optional<Scene> generatedScene(const std::string& name);

/// A file or a generated scene.
Scene loadAnyScene(const std::string& name);

} // namespace canopy
