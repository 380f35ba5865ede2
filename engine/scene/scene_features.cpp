// computeFeatures: Triangle.flags from each triangle's material (docs/shading.md "Alpha mask and
// single-sided triangles") and SceneFeatures over the materials that triangles use.
#include <vector>
#include "scene.h"

namespace canopy {

namespace {

bool hasTexture(const gpu::Material& m) {
    return m.baseColorTexture.texture >= 0 || m.metallicRoughnessTexture.texture >= 0 || m.emissiveTexture.texture >= 0 ||
           m.normalTexture.texture >= 0 || m.occlusionTexture.texture >= 0 || m.specularTexture.texture >= 0 ||
           m.specularColorTexture.texture >= 0 || m.clearcoatTexture.texture >= 0 ||
           m.clearcoatRoughnessTexture.texture >= 0;
}

uint32_t flagsOf(const gpu::Material& m) {
    uint32_t flags = 0;
    if (m.alphaMode == gpu::kAlphaMask) flags |= gpu::kTriangleAlphaMask;
    // A transmissive surface is entered from the back: never culled.
    if (m.doubleSided == 0 && m.transmission == 0.0f) flags |= gpu::kTriangleCullBack;
    if (m.transmission > 0.0f || m.alphaMode == gpu::kAlphaBlend) flags |= gpu::kTriangleShadowTransmit;
    return flags;
}

} // namespace

void computeFeatures(Scene& scene) {
    SceneFeatures f;
    std::vector<bool> used(scene.materials.size(), false);
    f.everyTriangleCullsBack = !scene.triangles.empty();
    for (gpu::Triangle& t : scene.triangles) {
        if (t.material >= scene.materials.size()) { // no material to read: nothing to check
            t.flags = 0;
            f.everyTriangleCullsBack = false;
            continue;
        }
        t.flags = flagsOf(scene.materials[t.material]);
        used[t.material] = true;
        f.cullBack |= (t.flags & gpu::kTriangleCullBack) != 0;
        f.shadowTransmit |= (t.flags & gpu::kTriangleShadowTransmit) != 0;
        f.everyTriangleCullsBack &= t.flags == gpu::kTriangleCullBack;
    }
    for (size_t i = 0; i < scene.materials.size(); ++i) {
        if (!used[i]) continue;
        const gpu::Material& m = scene.materials[i];
        f.textures |= hasTexture(m);
        // A metallicRoughness texture scales both factors (docs/shading.md): with one, a factor of
        // 1 can still shade below 1.
        const bool mr = m.metallicRoughnessTexture.texture >= 0;
        f.reflection |= m.roughness < 1.0f || mr;
        f.transmission |= m.transmission > 0.0f && (m.metallic < 1.0f || mr);
        f.alphaMask |= m.alphaMode == gpu::kAlphaMask;
        f.emissive |= m.emissive.x > 0.0f || m.emissive.y > 0.0f || m.emissive.z > 0.0f;
        f.normalTextures |= m.normalTexture.texture >= 0;
        f.occlusion |= m.occlusionTexture.texture >= 0;
        f.specular |= (m.layers & gpu::kLayerSpecular) != 0;
        f.clearcoat |= (m.layers & gpu::kLayerClearcoat) != 0;
        f.volume |= (m.layers & gpu::kLayerVolume) != 0 && m.transmission > 0.0f;
        f.alphaBlend |= m.alphaMode == gpu::kAlphaBlend;
    }
    // A normal texture needs the tangents (the importer fills them; a scene made in code without
    // them shades with its vertex normals, as the CPU reference does).
    f.reflection |= f.clearcoat; // the coat's mirror ray
    f.normalTextures &= scene.tangents.size() == scene.triangles.size() && !scene.triangles.empty();
    f.vertexColors = !scene.colors.empty();
    f.normals = !scene.normals.empty();
    scene.features = f;
}

} // namespace canopy
