// glTF materials -> gpu::Material (metallic-roughness, normal and occlusion textures,
// KHR_materials_emissive_strength, _transmission, _ior, _specular, _clearcoat, _volume, alpha modes, KHR_texture_transform), and the textures the used
// materials read -> Scene::textures / texels. Internal to engine/scene.
#pragma once
#include <string>
#include <vector>
#include "gltf_source.h"
#include "scene.h"

namespace tinygltf {
class Model;
}

namespace canopy::gltf {

constexpr int kMaterialTextureSlots = 9;

/// The glTF texture index of each TextureRef of a material (-1: none), in the order
/// baseColor, metallicRoughness, emissive, normal, occlusion, specular, specularColor, clearcoat,
/// clearcoatRoughness.
struct MaterialTextures {
    int index[kMaterialTextureSlots] = {-1, -1, -1, -1, -1, -1, -1, -1, -1};
    bool transmissionTexture = false;    // KHR_materials_transmission has one (ignored, with a warning)
    bool clearcoatNormalTexture = false; // KHR_materials_clearcoat has one (ignored, with a warning)
};

/// Every material of the file, checked (one-line errors "material N 'name': ..."), then glTF's
/// default material last. The TextureRefs carry texCoord and the transform; their `texture`
/// stays -1 until resolveTextures. `textures` gets one entry per material of the file.
std::vector<gpu::Material> readMaterials(const tinygltf::Model& model, const std::string& file,
                                         std::vector<MaterialTextures>& textures);

/// For the materials that some triangle uses (`used`, one flag per scene.materials entry):
/// decodes the images their textures read, once per (image, colour space) with the full mip
/// chain (baseColor and emissive sRGB, metallicRoughness, normal and occlusion linear), one
/// gpu::Texture per (image, colour space, sampler state), and points their TextureRefs at
/// scene.textures. Also adds the warnings about what those materials ask for and Canopy ignores
/// (transmissionTexture, clearcoatNormalTexture, one line per material extension it does not model,
/// naming the materials: "FILE: KHR_materials_clearcoat ignored (materials: Coat, Car paint)").
void resolveTextures(const tinygltf::Model& model, const std::string& file, const ImageProblems& problems,
                     const std::vector<MaterialTextures>& textures, const std::vector<bool>& used, Scene& scene);

} // namespace canopy::gltf
