// Materials through the importer: factors and extensions as glTF and its KHR extensions define
// them, Triangle.flags and SceneFeatures (docs/shading.md), and the one-line errors of bad values.
#include <cmath>
#include <cstring>
#include <functional>
#include "engine/scene/hard_cases.h"
#include "gltf_fixture.h"

namespace canopy::test::import {
namespace {

std::string withMaterials(GltfBuilder& g, const fs::path& dir, const std::string& name, const std::vector<json>& materials) {
    std::vector<int> used;
    for (const json& m : materials) used.push_back(g.material(m));
    quadScene(g, used);
    return g.write(dir, name);
}

} // namespace

TEST_F(Import, MaterialFactorsAndExtensions) {
    GltfBuilder g;
    g.doc["extensionsUsed"] = {"KHR_materials_emissive_strength", "KHR_materials_transmission", "KHR_materials_ior"};
    std::string path = withMaterials(
        g, dir, "factors",
        {{{"pbrMetallicRoughness", {{"baseColorFactor", {0.1, 0.2, 0.3, 0.4}}, {"metallicFactor", 0.25}, {"roughnessFactor", 0.75}}},
          {"emissiveFactor", {0.5, 0.25, 1.0}},
          {"alphaMode", "MASK"},
          {"alphaCutoff", 0.3},
          {"doubleSided", true},
          {"extensions",
           {{"KHR_materials_emissive_strength", {{"emissiveStrength", 4}}},
            {"KHR_materials_transmission", {{"transmissionFactor", 0.6}}},
            {"KHR_materials_ior", {{"ior", 1.33}}}}}},
         {{"extensions", {{"KHR_materials_ior", {{"ior", 0}}}, {"KHR_materials_transmission", json::object()}}}},
         json::object()});
    Scene s = loadScene(path);
    ASSERT_EQ(s.materials.size(), 4u);
    const gpu::Material& m = s.materials[0];
    EXPECT_EQ(m.baseColor, glm::vec4(0.1f, 0.2f, 0.3f, 0.4f));
    EXPECT_EQ(m.metallic, 0.25f);
    EXPECT_EQ(m.roughness, 0.75f);
    EXPECT_EQ(m.emissive, glm::vec3(2.0f, 1.0f, 4.0f)) << "emissiveFactor x emissiveStrength";
    EXPECT_EQ(m.alphaMode, gpu::kAlphaMask);
    EXPECT_EQ(m.alphaCutoff, 0.3f);
    EXPECT_EQ(m.doubleSided, 1u);
    EXPECT_EQ(m.transmission, 0.6f);
    EXPECT_EQ(m.ior, 1.33f);
    // ior 0: KHR_materials_ior's "infinite" ior (Fresnel 1), kept finite for single precision.
    const gpu::Material& inf = s.materials[1];
    EXPECT_GT(inf.ior, 1e15f);
    EXPECT_TRUE(std::isfinite(inf.ior));
    float f0 = (inf.ior - 1.0f) / (inf.ior + 1.0f);
    EXPECT_EQ(f0 * f0, 1.0f);
    EXPECT_EQ(inf.transmission, 0.0f) << "transmissionFactor defaults to 0";
    // An empty material and the default material (last) are glTF's defaults.
    for (size_t i : {size_t(2), size_t(3)}) {
        const gpu::Material& d = s.materials[i];
        const gpu::Material def{};
        EXPECT_EQ(d.baseColor, glm::vec4(1.0f));
        EXPECT_EQ(d.metallic, 1.0f);
        EXPECT_EQ(d.roughness, 1.0f);
        EXPECT_EQ(d.emissive, glm::vec3(0.0f));
        EXPECT_EQ(d.ior, 1.5f);
        EXPECT_EQ(d.alphaCutoff, 0.5f);
        EXPECT_EQ(d.alphaMode, gpu::kAlphaOpaque);
        EXPECT_EQ(d.doubleSided, 0u);
        EXPECT_EQ(std::memcmp(&d, &def, sizeof d), 0) << "material " << i << " is Material{}";
    }
}

TEST_F(Import, TriangleFlagsFromTheirMaterials) {
    GltfBuilder g;
    std::string path = withMaterials(g, dir, "flags",
                                     {{{"alphaMode", "MASK"}, {"doubleSided", true}},                      // 0
                                      {{"alphaMode", "OPAQUE"}},                                            // 1: single-sided
                                      {{"extensions", {{"KHR_materials_transmission", {{"transmissionFactor", 0.5}}}}},
                                       {"pbrMetallicRoughness", {{"metallicFactor", 0}}}},                 // 2
                                      {{"alphaMode", "BLEND"}, {"doubleSided", true}, {"name", "Glass"}},   // 3
                                      {{"alphaMode", "MASK"}}});                                            // 4
    Scene s = loadScene(path);
    ASSERT_EQ(s.triangles.size(), 10u); // two per material, in primitive order
    // Transmissive and BLEND: shadow rays cross them (docs/shading.md "Shadow rays").
    const uint32_t want[5] = {gpu::kTriangleAlphaMask, gpu::kTriangleCullBack, gpu::kTriangleShadowTransmit,
                              gpu::kTriangleShadowTransmit, gpu::kTriangleAlphaMask | gpu::kTriangleCullBack};
    for (size_t t = 0; t < s.triangles.size(); ++t) {
        EXPECT_EQ(s.triangles[t].material, t / 2) << t;
        EXPECT_EQ(s.triangles[t].flags, want[t / 2]) << t;
    }
    EXPECT_EQ(s.materials[3].alphaMode, gpu::kAlphaBlend);
    const SceneFeatures& f = s.features;
    EXPECT_TRUE(f.alphaMask);
    EXPECT_TRUE(f.cullBack);
    EXPECT_TRUE(f.transmission);
    EXPECT_FALSE(f.reflection) << "every roughness is 1, no metallicRoughness texture";
    EXPECT_FALSE(f.emissive);
    EXPECT_FALSE(f.textures);
    EXPECT_FALSE(f.normals);
    EXPECT_FALSE(f.vertexColors);
    EXPECT_TRUE(f.alphaBlend);
    EXPECT_TRUE(s.warnings.empty()) << "BLEND is modelled (continuation rays): " << s.warnings.size();
}

TEST_F(Import, FeaturesCountOnlyUsedMaterials) {
    GltfBuilder g;
    g.material({{"pbrMetallicRoughness", {{"roughnessFactor", 0.1}}},
                {"emissiveFactor", {1, 0, 0}},
                {"alphaMode", "MASK"},
                {"extensions", {{"KHR_materials_transmission", {{"transmissionFactor", 1}}}}}});
    g.material({{"doubleSided", true}});
    quadScene(g, {1});
    Scene s = loadScene(g.write(dir, "unused"));
    const SceneFeatures& f = s.features;
    EXPECT_FALSE(f.reflection || f.emissive || f.alphaMask || f.transmission || f.cullBack);
}

// The project's own scenes: the box fixture (a base colour texture), the assets' glass, alpha
// mask and vertex colours.
TEST_F(Import, FeaturesOfTheProjectScenes) {
    Scene box = loadScene(test::fixturePath("box"));
    EXPECT_TRUE(box.features.textures);
    EXPECT_FALSE(box.features.transmission || box.features.alphaMask || box.features.vertexColors || box.features.emissive);
    Scene glass = loadScene(test::scenePathOf("asset:cornell_box_glass"));
    EXPECT_TRUE(glass.features.transmission);
    EXPECT_FALSE(glass.features.textures);
    Scene mask = loadScene(test::scenePathOf("asset:alpha_mask"));
    EXPECT_TRUE(mask.features.alphaMask);
    EXPECT_TRUE(mask.features.textures);
    size_t masked = 0;
    for (const auto& tri : mask.triangles) masked += (tri.flags & gpu::kTriangleAlphaMask) != 0;
    EXPECT_GT(masked, 0u);
    Scene colours = loadScene(test::scenePathOf("asset:vertex_colors"));
    EXPECT_TRUE(colours.features.vertexColors);
    EXPECT_EQ(colours.colors.size(), colours.triangles.size());
}

TEST_F(Import, FeaturesOfRealScenes) {
    struct Want {
        const char* scene;
        bool textures, transmission, reflection;
    };
    const std::vector<Want> wants = {Want{"BoxTextured", true, false, false}, Want{"Duck", true, false, false},
                                     Want{"TransmissionTest", true, true, true}, Want{"MetalRoughSpheresNoTextures", false, false, true},
                                     Want{"2CylinderEngine", false, false, false}};
    for (const char* name : {"BoxTextured", "Duck", "TransmissionTest", "MetalRoughSpheresNoTextures", "2CylinderEngine", "CornellBox"}) {
        CANOPY_SCENE(path, name);
    }
    for (const Want& w : wants) {
        SCOPED_TRACE(w.scene);
        Scene s = loadScene(test::corpusScene(w.scene));
        EXPECT_EQ(s.features.textures, w.textures);
        EXPECT_EQ(s.features.transmission, w.transmission);
        EXPECT_EQ(s.features.reflection, w.reflection);
        EXPECT_EQ(s.textures.empty(), !w.textures);
    }
    Scene t = loadScene(test::corpusScene("TransmissionTest"));
    EXPECT_TRUE(t.features.alphaMask); // README: alpha:MASK
    EXPECT_TRUE(t.features.emissive);
    size_t masked = 0;
    for (const auto& tri : t.triangles) masked += (tri.flags & gpu::kTriangleAlphaMask) != 0;
    EXPECT_GT(masked, 0u);
    Scene c = loadScene(test::corpusScene("CornellBox"));
    EXPECT_TRUE(c.features.vertexColors); // README: COLOR_0
    EXPECT_TRUE(c.features.emissive);
    EXPECT_EQ(c.colors.size(), c.triangles.size());
}

TEST_F(Import, GeneratedScenesAreDoubleSided) {
    Scene s = hard::box(glm::vec3(0.0f), glm::vec3(1.0f));
    ASSERT_FALSE(s.triangles.empty());
    EXPECT_EQ(s.materials[0].doubleSided, 1u);
    for (const auto& t : s.triangles) EXPECT_EQ(t.flags, 0u);
    EXPECT_FALSE(s.features.cullBack);
    EXPECT_FALSE(s.features.reflection);
}

// ---- bad values: one line naming the file and the material -----------------------------------

TEST_F(Import, BadMaterialValues) {
    struct Case {
        std::string name, expected;
        json material;
    };
    auto ext = [](const char* name, json value) { return json{{"name", "M"}, {"extensions", {{name, value}}}}; };
    auto pbr = [](json value) { return json{{"name", "M"}, {"pbrMetallicRoughness", value}}; };
    auto texInfo = [](json info) { return json{{"name", "M"}, {"pbrMetallicRoughness", {{"baseColorTexture", info}}}}; };
    const std::vector<Case> cases = {
        {"negior", "material 0 'M': ior -1 is negative", ext("KHR_materials_ior", {{"ior", -1}})},
        {"smallior", "material 0 'M': ior 0.5 is below 1", ext("KHR_materials_ior", {{"ior", 0.5}})},
        {"iortype", "/materials/0/extensions/KHR_materials_ior/ior: expected a number, got a string", ext("KHR_materials_ior", {{"ior", "glass"}})},
        {"transmission", "material 0 'M': transmissionFactor 2 is outside [0, 1]",
         ext("KHR_materials_transmission", {{"transmissionFactor", 2}})},
        {"strength", "material 0 'M': emissiveStrength -3 is negative",
         ext("KHR_materials_emissive_strength", {{"emissiveStrength", -3}})},
        {"basecolor", "material 0 'M': baseColorFactor 1.5 is outside [0, 1]", pbr({{"baseColorFactor", {1, 1.5, 0, 1}}})},
        {"basecolor3", "/materials/0/pbrMetallicRoughness/baseColorFactor: expected an array of 4 numbers, got 3", pbr({{"baseColorFactor", {1, 1, 1}}})},
        {"metallic", "material 0 'M': metallicFactor -0.5 is outside [0, 1]", pbr({{"metallicFactor", -0.5}})},
        {"roughness", "material 0 'M': roughnessFactor 7 is outside [0, 1]", pbr({{"roughnessFactor", 7}})},
        {"emissive", "material 0 'M': emissiveFactor 2 is outside [0, 1]", json{{"name", "M"}, {"emissiveFactor", {2, 0, 0}}}},
        {"alphamode", "material 0 'M': alphaMode 'CUTOUT' is not OPAQUE, MASK or BLEND",
         json{{"name", "M"}, {"alphaMode", "CUTOUT"}}},
        {"cutoff", "material 0 'M': alphaCutoff -1 must be a finite number >= 0", json{{"name", "M"}, {"alphaCutoff", -1}}},
        {"texcoord2", "material 0 'M': baseColorTexture texCoord 2 is not supported", texInfo({{"index", 0}, {"texCoord", 2}})},
        {"transformtexcoord", "material 0 'M': baseColorTexture texCoord 3 is not supported",
         texInfo({{"index", 0}, {"extensions", {{"KHR_texture_transform", {{"texCoord", 3}}}}}})},
        {"transformoffset", "/materials/0/pbrMetallicRoughness/baseColorTexture/extensions/KHR_texture_transform/offset: expected an array of 2 numbers, got 1",
         texInfo({{"index", 0}, {"extensions", {{"KHR_texture_transform", {{"offset", {1}}}}}}})},
        {"notexture", "material 0 'M': baseColorTexture: texture 4 does not exist", texInfo({{"index", 4}})},
    };
    for (const auto& c : cases) {
        SCOPED_TRACE(c.name);
        GltfBuilder g;
        g.texture(g.image({{"uri", "unused.png"}}));
        expectError(withMaterials(g, dir, c.name, {c.material}), c.expected);
    }
    // Attributes of the wrong kind or count.
    const std::vector<std::pair<std::string, std::function<void(GltfBuilder&)>>> attributes = {
        {"count 3 differs from the POSITION count 4",
         [](GltfBuilder& g) {
             int n = g.attribute(std::vector<glm::vec3>(3, glm::vec3(0, 0, 1)), 5126, 3, "VEC3");
             g.doc["meshes"][0]["primitives"][0]["attributes"]["NORMAL"] = n;
         }},
        {"componentType 5121 (UNSIGNED_BYTE) must be normalized",
         [](GltfBuilder& g) {
             int c = g.attribute(std::vector<uint8_t>(16, 255), 5121, 4, "VEC4");
             g.doc["meshes"][0]["primitives"][0]["attributes"]["COLOR_0"] = c;
         }},
        {"type VEC2, expected VEC3 or VEC4",
         [](GltfBuilder& g) {
             int c = g.attribute(std::vector<float>(8, 1.0f), 5126, 4, "VEC2");
             g.doc["meshes"][0]["primitives"][0]["attributes"]["COLOR_0"] = c;
         }},
        {"normalized must not be set for 5126 (FLOAT)",
         [](GltfBuilder& g) { g.doc["accessors"][2]["normalized"] = true; }}, // TEXCOORD_0
    };
    for (const auto& [expected, mutate] : attributes) {
        SCOPED_TRACE(expected);
        GltfBuilder g;
        int tex = g.texture(g.image({{"uri", dataUri("image/png", pngBytes(1, 1, {1, 2, 3, 4}))}}));
        g.material({{"pbrMetallicRoughness", {{"baseColorTexture", {{"index", tex}}}}}});
        quadScene(g, {0});
        mutate(g);
        expectError(g.write(dir, "attr"), expected);
    }
}

} // namespace canopy::test::import
