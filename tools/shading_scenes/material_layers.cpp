// make_shading_scenes' material-layer and transparency scenes: specular_layer, volume_glass,
// clearcoat_layer, blend_pane and glass_lantern.
#include <cmath>
#include <glm/gtc/quaternion.hpp>
#include "gltf_document.h"
#include "scenes.h"

namespace shading_scenes {

// ---------------------------------------------------------------------------------------------
// The material-layer and transparency scenes (docs/shading.md "Material layers", "Shadow rays").

namespace {

// A checker wall 6 x 4 m at z = -1.5 of six colours and a dark one (glass_slab's), as one mesh.
void checkerWall(Gltf& g) {
    const glm::dvec4 palette[7] = {{0.75, 0.15, 0.12, 1}, {0.85, 0.6, 0.1, 1}, {0.2, 0.6, 0.2, 1},
                                   {0.12, 0.5, 0.75, 1},  {0.35, 0.2, 0.7, 1}, {0.8, 0.8, 0.78, 1},
                                   {0.12, 0.12, 0.14, 1}};
    const char* names[7] = {"red", "orange", "green", "blue", "violet", "white", "dark"};
    std::vector<MeshData> cells(7);
    const float size = 0.4f, x0 = -3.0f, y0 = -1.0f, z = -1.5f;
    for (int j = 0; j < 10; ++j)
        for (int i = 0; i < 15; ++i) {
            int k = (i + j) % 2 ? 6 : (i / 2 + j) % 6;
            float x = x0 + size * float(i), y = y0 + size * float(j);
            addQuad(cells[size_t(k)], {x, y, z}, {x + size, y, z}, {x + size, y + size, z}, {x, y + size, z});
        }
    json prims = json::array();
    for (int k = 0; k < 7; ++k) prims.push_back(g.primitive(cells[size_t(k)], g.material(names[k], palette[k], 0.0, 1.0)));
    g.node({{"name", "checker_wall"}, {"mesh", g.mesh("checker_wall", prims)}});
}

} // namespace

// Three glossy dark-blue dielectric spheres (roughness 0.1) in front of the checker wall, lit by a
// sun from the front left: KHR_materials_specular with specularFactor 0 (left: no reflection at
// all), specularColorFactor (4, 2, 0.5) (middle: F0 0.16, 0.08, 0.02, a golden reflection), and
// none (right: glTF's F0 0.04).
json specularLayer() {
    Gltf g("specular_layer");
    g.use("KHR_materials_specular");
    checkerWall(g);
    const glm::dvec4 blue = {0.05, 0.1, 0.3, 1};
    int none = g.material("specular_0", blue, 0.0, 0.1, {{"extensions", {{"KHR_materials_specular", {{"specularFactor", 0.0}}}}}});
    int gold = g.material("specular_gold", blue, 0.0, 0.1,
                          {{"extensions", {{"KHR_materials_specular", {{"specularColorFactor", {4.0, 2.0, 0.5}}}}}}});
    int plain = g.material("plain", blue, 0.0, 0.1);
    int mats[3] = {none, gold, plain};
    const char* names[3] = {"sphere_specular_0", "sphere_specular_gold", "sphere_plain"};
    for (int k = 0; k < 3; ++k) {
        MeshData sphere;
        addSphere(sphere, {0, 0, 0}, 0.5f, 32, 16);
        g.object(names[k], sphere, mats[k], false, Colours::None, {{"translation", {-1.15 + 1.15 * k, 1.0, 0.0}}});
    }
    g.aimedLight({{"name", "sun"}, {"type", "directional"}, {"color", {1, 1, 1}}, {"intensity", 3.0}}, {-2, 3, 3}, {0, 1, 0});
    g.camera("camera", {0.0, 1.2, 4.2}, {0.0, 1.0, -1.0}, 40.0);
    return g.finish();
}

// A thick glass block (1.2 x 0.8 x 0.6 m, ior 1.5) of KHR_materials_volume attenuationColor
// (0.9, 0.45, 0.15) at attenuationDistance 0.4 m beside a thin pane (2 cm) of the same glass, in
// front of the checker wall: the block is tinted deep amber, the pane hardly at all.
json volumeGlass() {
    Gltf g("volume_glass");
    g.use("KHR_materials_transmission");
    g.use("KHR_materials_volume");
    checkerWall(g);
    int amber = g.material("amber_glass", {1, 1, 1, 1}, 0.0, 0.0,
                           {{"extensions",
                             {{"KHR_materials_transmission", {{"transmissionFactor", 1.0}}},
                              {"KHR_materials_volume",
                               {{"thicknessFactor", 0.6}, {"attenuationDistance", 0.4}, {"attenuationColor", {0.9, 0.45, 0.15}}}}}}});
    MeshData block, pane;
    addBox(block, {0.6f, 0.4f, 0.3f});
    addBox(pane, {0.5f, 0.4f, 0.01f});
    g.object("thick_block", block, amber, false, Colours::None,
             {{"translation", {-0.8, 1.0, 0.0}}, {"rotation", axisRotation({0, 1, 0}, 0.3)}});
    g.object("thin_pane", pane, amber, false, Colours::None,
             {{"translation", {0.9, 1.0, 0.0}}, {"rotation", axisRotation({0, 1, 0}, -0.3)}});
    g.aimedLight({{"name", "sun"}, {"type", "directional"}, {"color", {1, 1, 1}}, {"intensity", 3.0}}, {-1, 3, 4}, {0, 1, -1.5});
    g.camera("camera", {0.0, 1.2, 4.0}, {0.0, 1.0, -1.0}, 40.0);
    return g.finish();
}

// Two rough red spheres (roughness 0.9) in front of the checker wall: the left one with a
// KHR_materials_clearcoat coat (clearcoatFactor 1, clearcoatRoughness 0) that mirrors the wall at
// grazing angles, the right one bare.
json clearcoatLayer() {
    Gltf g("clearcoat_layer");
    g.use("KHR_materials_clearcoat");
    checkerWall(g);
    const glm::dvec4 red = {0.7, 0.08, 0.06, 1};
    int coated = g.material("red_clearcoat", red, 0.0, 0.9,
                            {{"extensions", {{"KHR_materials_clearcoat", {{"clearcoatFactor", 1.0}, {"clearcoatRoughnessFactor", 0.0}}}}}});
    int bare = g.material("red_bare", red, 0.0, 0.9);
    MeshData left, right;
    addSphere(left, {0, 0, 0}, 0.6f, 32, 16);
    addSphere(right, {0, 0, 0}, 0.6f, 32, 16);
    g.object("sphere_clearcoat", left, coated, false, Colours::None, {{"translation", {-0.75, 1.0, 0.0}}});
    g.object("sphere_bare", right, bare, false, Colours::None, {{"translation", {0.75, 1.0, 0.0}}});
    g.aimedLight({{"name", "sun"}, {"type", "directional"}, {"color", {1, 1, 1}}, {"intensity", 3.0}}, {-2, 3, 3}, {0, 1, 0});
    g.camera("camera", {0.0, 1.2, 4.0}, {0.0, 1.0, -1.0}, 40.0);
    return g.finish();
}

// A double-sided alphaMode BLEND pane (baseColor (0.2, 0.4, 1.0), alpha 0.3) in front of the
// checker wall, turned 20 degrees, lit by a sun from the front right so that its light shadow
// (1 - alpha of the light passes) falls on the wall beside it.
json blendPane() {
    Gltf g("blend_pane");
    checkerWall(g);
    int tint = g.material("blue_tint_alpha_0.3", {0.2, 0.4, 1.0, 0.3}, 0.0, 1.0,
                          {{"alphaMode", "BLEND"}, {"doubleSided", true}});
    MeshData pane;
    addQuad(pane, {-0.7f, -0.6f, 0}, {0.7f, -0.6f, 0}, {0.7f, 0.6f, 0}, {-0.7f, 0.6f, 0});
    g.object("blend_pane", pane, tint, false, Colours::None,
             {{"translation", {-0.3, 1.0, 0.3}}, {"rotation", axisRotation({0, 1, 0}, 0.35)}});
    g.aimedLight({{"name", "sun"}, {"type", "directional"}, {"color", {1, 1, 1}}, {"intensity", 3.0}}, {3, 2.5, 3}, {0, 1, -1.5});
    g.camera("camera", {0.0, 1.0, 4.0}, {0.0, 1.0, -1.5}, 40.0);
    return g.finish();
}

// A point light inside an amber glass lantern (a solid block 0.4 x 0.6 x 0.4 m of transmission 1,
// ior 1.5, base colour (1, 0.8, 0.5)) on a white floor before a white wall: every shadow ray to
// the light crosses the glass once, so the room is lit amber (with --shadows opaque: black but for
// the ambient term).
json glassLantern() {
    Gltf g("glass_lantern");
    g.use("KHR_materials_transmission");
    g.use("KHR_materials_ior");
    int white = g.material("white", {0.8, 0.8, 0.8, 1}, 0.0, 1.0);
    int amber = g.material("amber_glass", {1.0, 0.8, 0.5, 1}, 0.0, 0.0,
                           {{"extensions",
                             {{"KHR_materials_transmission", {{"transmissionFactor", 1.0}}}, {"KHR_materials_ior", {{"ior", 1.5}}}}}});
    MeshData floor, wall, lantern;
    addQuad(floor, {-3, 0, 3}, {3, 0, 3}, {3, 0, -1.5f}, {-3, 0, -1.5f});
    addQuad(wall, {-3, 0, -1.5f}, {3, 0, -1.5f}, {3, 3, -1.5f}, {-3, 3, -1.5f});
    addBox(lantern, {0.2f, 0.3f, 0.2f}, {0, 0.3f, 0});
    g.object("floor", floor, white);
    g.object("back_wall", wall, white);
    g.object("glass_lantern", lantern, amber, false, Colours::None, {{"translation", {0.0, 0.02, -0.3}}}); // off the floor
    g.light(pointLight("candle", {1.0, 0.9, 0.7}, 3.0), {{"translation", {0.0, 0.37, -0.3}}});
    g.camera("camera", {0.0, 1.6, 3.4}, {0.0, 0.4, -0.6}, 45.0);
    return g.finish();
}

} // namespace shading_scenes
