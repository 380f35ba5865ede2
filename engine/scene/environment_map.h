// The environment that lights a scene from outside (docs/shading.md, "Sampled lights"):
// --environment sky (the default: an analytic gradient, with the default sun where the scene has
// no light), none (the scene's own lights alone), or FILE.hdr (an equirectangular Radiance HDR,
// read with stb_image, sampled by a 2D CDF over its texels weighted by luminance x sin(theta):
// PBRT v3, 14.2.4).
#pragma once
#include <cstdint>
#include <string>
#include <vector>
#include <glm/glm.hpp>

namespace canopy {

struct ImageF;
struct Scene;

enum class EnvironmentKind : uint32_t { None = 0, Sky = 1, Map = 2 }; ///< shade.comp's ENVIRONMENT

struct EnvironmentMap {
    EnvironmentKind kind = EnvironmentKind::Sky;
    std::string path;                  ///< the map's file (Map)
    uint32_t width = 0, height = 0;
    std::vector<glm::vec3> radiance;   ///< row-major, row 0 at +Y (theta 0), u = 0.5 looks down -Z
    /// rowCdf[j]: the probability of rows 0..j (the last is 1 exactly); texelCdf[j * width + i]: of
    /// texels 0..i within row j (each row's last is 1; a row of zero weight is uniform).
    std::vector<float> rowCdf, texelCdf;
};

/// The map of an RGB float image (row 0 at the top) with its CDFs. Throws canopy::Error naming
/// `path` for an empty image or non-finite or negative texels.
EnvironmentMap environmentFromImage(const ImageF& image, const std::string& path);
/// Reads FILE.hdr (stb_image). Throws canopy::Error "FILE: ..." when it is missing or unreadable.
EnvironmentMap loadEnvironmentMap(const std::string& path);

/// --environment SPEC: "sky", "none" or a .hdr file. For none and a map, the default sun that
/// import added (Scene::defaultLight) is removed: it belongs to the default sky.
void setEnvironment(Scene& scene, const std::string& spec);

} // namespace canopy
