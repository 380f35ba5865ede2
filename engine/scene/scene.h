// The imported scene, flattened to world space (DESIGN.md's triangle order: scene nodes depth
// first in glTF order, each node's mesh primitives in order, triangles in index order).
#pragma once
#include <cstdint>
#include <string>
#include <vector>
#include <glm/glm.hpp>
#include "../../shaders/shared/gpu_layout.h"

namespace canopy {

struct SceneCamera {
    std::string name;
    bool orthographic = false;
    glm::vec3 eye{0.0f};
    glm::vec3 forward{0.0f, 0.0f, -1.0f}; // world-space view direction (node's -Z)
    glm::vec3 up{0.0f, 1.0f, 0.0f};       // world-space up (node's +Y)
    float yfov = 0.0f;                    // radians, perspective only
};

struct Scene {
    std::string path;                       // the file it came from
    std::vector<gpu::Triangle> triangles;   // world space, flattened order
    std::vector<gpu::Material> materials;   // index = glTF material index; last = default material
    std::vector<gpu::Light> lights;         // world space; never empty after import
    bool defaultLight = false;              // true when the scene had no KHR_lights_punctual light
    std::vector<SceneCamera> cameras;       // in node order (nodes that reference a camera)
    uint32_t meshCount = 0;                 // glTF meshes referenced by the scene's nodes
    uint32_t textureCount = 0;              // glTF textures
    bool animated = false;                  // the file has animations (not evaluated yet)
    std::vector<std::string> warnings;      // one line each, already naming the file
    glm::vec3 boundsMin{0.0f}, boundsMax{0.0f}; // of all triangle vertices (zero when empty)
};

/// Loads a .gltf or .glb. Throws canopy::Error with one line "FILE: what is wrong" on bad input.
Scene loadScene(const std::string& path);

} // namespace canopy
