// The imported scene, flattened to world space (DESIGN.md's triangle order: scene nodes depth
// first in glTF order, each node's mesh primitives in order, triangles in index order).
#pragma once
#include <cstdint>
#include <string>
#include <vector>
#include <glm/glm.hpp>
#include "../../shaders/shared/gpu_layout.h"
#include "animation.h"
#include "environment_map.h"

namespace canopy {

struct SceneCamera {
    std::string name;
    int node = -1;                        // the glTF node that holds it
    bool animated = false;                // an animation moves the node or an ancestor (posedCamera, scene_pose.h)
    bool orthographic = false;
    glm::dvec3 eye{0.0};                  // world space (the node's origin at rest), not relative to Scene::origin
    glm::vec3 forward{0.0f, 0.0f, -1.0f}; // world-space view direction (node's -Z)
    glm::vec3 up{0.0f, 1.0f, 0.0f};       // world-space up (node's +Y)
    float yfov = 0.0f;                    // radians, perspective only
    float xmag = 1.0f, ymag = 1.0f;       // orthographic: the view's half-width and half-height (glTF)
    float znear = 0.0f;                   // orthographic: where its rays start along forward
};

/// What a scene's triangles can need from the frame (engine/frame picks shader variants and ray
/// kinds from it; `stats.scene.features` lists the true ones by these names).
struct SceneFeatures {
    bool textures = false;      ///< "textures": a used material samples a texture
    bool vertexColors = false;  ///< "vertex_colors": a used primitive has COLOR_0
    bool normals = false;       ///< "normals": a used primitive has NORMAL (smooth shading)
    bool reflection = false;    ///< "reflection": a used material can spawn mirror rays (roughness < 1 somewhere)
    bool transmission = false;  ///< "transmission": a used material has transmission > 0 (refraction rays)
    bool alphaMask = false;     ///< "alpha_mask": a used material has alphaMode MASK
    bool emissive = false;      ///< "emissive": a used material emits
    bool normalTextures = false; ///< "normal_textures": a used material has a normal texture (Scene::tangents filled)
    bool occlusion = false;     ///< "occlusion_textures": a used material has an occlusion texture
    bool cullBack = false;      ///< "single_sided": some triangle has kTriangleCullBack
    bool specular = false;      ///< "specular": a used material has KHR_materials_specular (kLayerSpecular)
    bool clearcoat = false;     ///< "clearcoat": a used material has clearcoat > 0 (kLayerClearcoat; reflection rays)
    bool volume = false;        ///< "volume": a used transmissive material absorbs (KHR_materials_volume, kLayerVolume)
    bool alphaBlend = false;    ///< "alpha_blend": a used material has alphaMode BLEND (continuation rays)
    bool shadowTransmit = false; ///< "shadow_transmit": some triangle has kTriangleShadowTransmit (transmissive or BLEND)
    /// Every triangle is single-sided and none alpha-masked (kTriangleCullBack alone): the driver's
    /// ray tracing culls them by a ray flag, with no any-hit stage (not a feature of the summary).
    bool everyTriangleCullsBack = false;
};

/// What re-centring a scene about another origin needs (engine/scene/scene_recentre.h). Import
/// fills it only for a scene that reaches farther from its origin than the re-centring threshold
/// (kOriginKeptWithin x scale, scene_pose.h); elsewhere scale is 0 and the vectors are empty.
struct SceneRecentring {
    double scale = 0.0; ///< the scene's detail scale s (a power of two; 0: the scene never re-centres)
    /// Per triangle, each corner's rounding residual: origin + v + r, summed in double, is the
    /// corner's world position (to double precision). 36 bytes per triangle.
    struct Residual { glm::vec3 r0, r1, r2; };
    std::vector<Residual> triangles;
    std::vector<glm::vec3> lights; ///< per light, its position's residual (0 for directional lights)
};

struct Scene {
    std::string path;                       // the file it came from
    /// Where the coordinates of triangles, lights and bounds start: they are stored in float as
    /// (world position - origin), composed in double before the subtraction. Import picks it from
    /// the scene's bounds (chooseOrigin, engine/scene/scene_pose.h): 0 for a scene near the world origin.
    glm::dvec3 origin{0.0};
    std::vector<gpu::Triangle> triangles;   // world space relative to origin, flattened order
    std::vector<gpu::Material> materials;   // index = glTF material index; last = default material
    // Per-triangle attributes, each empty or one entry per triangle (see gpu_layout.h).
    std::vector<gpu::TriangleNormals> normals;  // empty unless features.normals
    std::vector<gpu::TriangleUvs> uv0, uv1;      // empty unless a used texture reads that set
    std::vector<gpu::TriangleColors> colors;     // empty unless features.vertexColors
    std::vector<gpu::TriangleTangents> tangents; // empty unless a used material has a normal texture
    std::vector<gpu::Texture> textures;          // decoded textures with their mip chains
    std::vector<uint32_t> texels;                // every texture's RGBA8 texels (Texture.texelOffset)
    SceneFeatures features;                      // computed from the used materials and primitives
    std::vector<gpu::Light> lights;         // world space relative to origin, at rest; never empty after import
    std::vector<int> lightNodes;            // per light, the glTF node that holds it (-1: the default light)
    bool animatedLights = false;            // an animation moves some light's node (posedLights, scene_pose.h)
    uint32_t animatedLightCount = 0;        // how many lights such nodes hold
    bool defaultLight = false;              // true when the scene had no KHR_lights_punctual light
    std::vector<SceneCamera> cameras;       // in node order (nodes that reference a camera)
    uint32_t meshCount = 0;                 // glTF meshes referenced by the scene's nodes
    uint32_t textureCount = 0;              // glTF textures (the file's; `textures` may hold fewer or more: one per image and colour space used)
    bool animated = false;                  // animation.dynamic(): an animation and a dynamic instance (animate + rebuild per frame)
    SceneAnimation animation;               // nodes, skins, animations, dynamic instances (animation.h)
    std::vector<std::string> warnings;      // one line each, already naming the file
    glm::vec3 boundsMin{0.0f}, boundsMax{0.0f}; // of all triangle vertices, relative to origin (zero when empty)
    /// The light from outside the scene (--environment): the default sky, none, or an HDR map
    /// (environment_map.h: setEnvironment also drops the default sun for none and a map).
    EnvironmentMap environment;
    SceneRecentring recentring;             ///< empty unless the scene can re-centre (scene_recentre.h)
};

/// Recomputes scene.features (and Triangle.flags) from materials and attribute arrays: for scenes
/// made in code (tests, generators) after they set materials and triangles.
void computeFeatures(Scene& scene);

/// The light of a scene that has none (and of the generated scenes): directional, pi lux, from
/// above front-right.
gpu::Light defaultSunLight();

/// Loads a .gltf or .glb. Throws canopy::Error with one line "FILE: what is wrong" on bad input.
Scene loadScene(const std::string& path);

} // namespace canopy
