// make_shading_scenes' first scenes: lights_three, vertex_colors, alpha_mask, glass_slab and
// glass_prism (tools/make_shading_scenes.cpp says what each shows).
#include <cmath>
#include <glm/gtc/quaternion.hpp>
#include "gltf_document.h"
#include "scenes.h"

namespace shading_scenes {

// ---------------------------------------------------------------------------------------------
// The scenes. Light intensities are chosen for Canopy's Lambert term (albedo / pi * E * cos,
// clamped at 1): E of about 2 lux per light on surfaces facing it keeps white surfaces below 1.

// Floor 12 x 8 m, back wall at z = -3; a cube, a sphere and a pillar. Point light (red) at the
// front right, spot (green) from the left aimed at the middle, directional (blue) from the front
// left, 50 degrees up: each object casts three shadows (back-left, right, back-right), each one
// missing one colour, and they overlap between the objects.
json lightsThree() {
    Gltf g("lights_three");
    int white = g.material("white", {0.8, 0.8, 0.8, 1}, 0.0, 1.0);
    MeshData floor, wall, cube, sphere, pillar;
    addQuad(floor, {-6, 0, 5}, {6, 0, 5}, {6, 0, -3}, {-6, 0, -3});
    addQuad(wall, {-6, 0, -3}, {6, 0, -3}, {6, 4, -3}, {-6, 4, -3});
    addBox(cube, {0.4f, 0.4f, 0.4f}, {0, 0.4f, 0});
    addSphere(sphere, {0, 0.5f, 0}, 0.5f, 32, 16);
    addBox(pillar, {0.15f, 0.8f, 0.15f}, {0, 0.8f, 0});
    g.object("floor", floor, white);
    g.object("back_wall", wall, white);
    g.object("cube", cube, white, false, Colours::None,
             {{"translation", {-1.1, 0.0, 0.1}}, {"rotation", axisRotation({0, 1, 0}, 0.35)}});
    g.object("sphere", sphere, white, false, Colours::None, {{"translation", {0.5, 0.0, -0.6}}});
    g.object("pillar", pillar, white, false, Colours::None,
             {{"translation", {1.3, 0.0, 0.9}}, {"rotation", axisRotation({0, 1, 0}, 0.5)}});
    g.light(pointLight("point_red", {1.0, 0.15, 0.1}, 40.0), {{"translation", {2.4, 2.6, 2.6}}});
    g.aimedLight({{"name", "spot_green"},
                  {"type", "spot"},
                  {"color", {0.15, 1.0, 0.2}},
                  {"intensity", 60.0},
                  {"spot", {{"innerConeAngle", 0.3}, {"outerConeAngle", 0.5}}}},
                 {-3.6, 3.0, 0.6}, {0.2, 0.0, -0.3});
    g.aimedLight(
        {{"name", "directional_blue"}, {"type", "directional"}, {"color", {0.15, 0.3, 1.0}}, {"intensity", 2.5}},
        {-1.8, 3.6, 2.4}, {-1.8 + 0.45, 3.6 - 0.9, 2.4 - 0.6}); // travels (0.45, -0.9, -0.6)
    g.camera("camera", {0.0, 3.2, 6.4}, {0.0, 0.5, -0.4}, 45.0);
    return g.finish();
}

// Checker floor 4 x 4 m (COLOR_0 FLOAT VEC3, 8 x 8 cells), a colour cube (COLOR_0 FLOAT VEC4:
// each corner's colour is its position in the unit RGB cube) and a rainbow sphere (COLOR_0
// normalized UNSIGNED_BYTE VEC3: hue by longitude, paler toward the poles). Materials are white,
// so the colours are the vertex colours.
json vertexColors() {
    Gltf g("vertex_colors");
    int white = g.material("white", {1, 1, 1, 1}, 0.0, 1.0);
    MeshData floor, cube, sphere;
    addChecker(2.0f, 8, 0.0f, [&](MeshData*& m, glm::vec4& c, int i, int j) {
        m = &floor;
        c = (i + j) % 2 ? glm::vec4(0.25f, 0.25f, 0.28f, 1) : glm::vec4(0.8f, 0.8f, 0.75f, 1);
    });
    addBox(cube, {0.45f, 0.45f, 0.45f}, {0, 0.45f, 0});
    for (size_t v = 0; v < cube.positions.size(); ++v)
        cube.colors[v] = glm::vec4(glm::step(glm::vec3(0.0f, 0.45f, 0.0f), cube.positions[v]), 1.0f);
    addSphere(sphere, {0, 0.55f, 0}, 0.55f, 32, 16);
    for (size_t v = 0; v < sphere.positions.size(); ++v) {
        double hue = 6.0 * sphere.uvs[v].x; // 0..6 around
        double r = std::clamp(std::abs(hue - 3.0) - 1.0, 0.0, 1.0);
        double gr = std::clamp(2.0 - std::abs(hue - 2.0), 0.0, 1.0);
        double b = std::clamp(2.0 - std::abs(hue - 4.0), 0.0, 1.0);
        double pale = std::abs(double(sphere.normals[v].y)); // 0 at the equator, 1 at the poles
        glm::dvec3 c = glm::mix(glm::dvec3(r, gr, b), glm::dvec3(1.0), pale * pale);
        sphere.colors[v] = glm::vec4(glm::vec3(c), 1.0f);
    }
    g.object("checker_floor_rgb_float", floor, white, false, Colours::FloatVec3);
    g.object("colour_cube_rgba_float", cube, white, false, Colours::FloatVec4,
             {{"translation", {-0.75, 0.0, 0.0}}, {"rotation", axisRotation({0, 1, 0}, 0.6)}});
    g.object("rainbow_sphere_rgb_ubyte", sphere, white, false, Colours::UByteVec3,
             {{"translation", {0.75, 0.0, -0.2}}});
    g.light(pointLight("light", {1, 1, 1}, 28.0), {{"translation", {1.2, 3.0, 2.4}}});
    g.camera("camera", {0.6, 2.0, 3.8}, {0.0, 0.4, -0.1}, 45.0);
    return g.finish();
}

// Floor 8 x 7 m. Two alphaMode MASK quads (cutoff 0.5, double-sided):
// a standing "fence" with the checker of holes and a tilted leaf. The key light is a spot behind
// them, high on the left, so their shadows fall forward onto the floor in front of the camera,
// holes and leaf outline included; a weaker point light in front fills the sides the camera sees.
// A cube at the front left wears the letter-F texture through KHR_texture_transform (scale 2,
// rotation 0.3) with wrapS MIRRORED_REPEAT and wrapT REPEAT: each face shows 2 x 2 tiles, turned,
// neighbouring tiles mirrored left-right.
json alphaMask() {
    Gltf g("alpha_mask");
    int white = g.material("white", {0.8, 0.8, 0.8, 1}, 0.0, 1.0);
    int holesTex =
        g.texture("checker_holes", checkerHoles(), kNearest, kLinearMipmapLinear, kClampToEdge, kClampToEdge);
    int leafTex = g.texture("leaf", leaf(), kLinear, kLinearMipmapLinear, kClampToEdge, kClampToEdge);
    int fTex = g.texture("letter_f", letterF(), kLinear, kLinearMipmapLinear, kMirroredRepeat, kRepeat);
    json mask = {{"alphaMode", "MASK"}, {"alphaCutoff", 0.5}, {"doubleSided", true}};
    json holesMat = mask, leafMat = mask;
    holesMat["pbrMetallicRoughness"] = {{"baseColorTexture", {{"index", holesTex}}}};
    leafMat["pbrMetallicRoughness"] = {{"baseColorTexture", {{"index", leafTex}}}};
    int fence = g.material("fence_mask", {1, 1, 1, 1}, 0.0, 1.0, holesMat);
    int leafM = g.material("leaf_mask", {1, 1, 1, 1}, 0.0, 1.0, leafMat);
    g.use("KHR_texture_transform");
    int crate =
        g.material("transformed_mirrored", {1, 1, 1, 1}, 0.0, 1.0,
                   {{"pbrMetallicRoughness",
                     {{"baseColorTexture",
                       {{"index", fTex},
                        {"extensions", {{"KHR_texture_transform", {{"scale", {2.0, 2.0}}, {"rotation", 0.3}}}}}}}}}});

    MeshData floor, fenceQuad, leafQuad, cube;
    addQuad(floor, {-4, 0, 4}, {4, 0, 4}, {4, 0, -3}, {-4, 0, -3});
    addPanel(fenceQuad, 1.6f, 1.2f);
    addPanel(leafQuad, 0.8f, 0.8f);
    addBox(cube, {0.3f, 0.3f, 0.3f}, {0, 0.3f, 0});

    g.object("floor", floor, white);
    g.object("fence_mask", fenceQuad, fence, true, Colours::None,
             {{"translation", {-0.3, 0.8, -0.2}}, {"rotation", axisRotation({0, 1, 0}, 0.25)}});
    g.object("leaf_mask", leafQuad, leafM, true, Colours::None,
             {{"translation", {0.9, 1.0, -0.9}},
              {"rotation", lookRotation({0, 0, 0}, {0.3, -0.9, -0.6})}}); // +z: up, toward the camera
    g.object("cube_texture_transform", cube, crate, true, Colours::None,
             {{"translation", {-1.3, 0.0, 1.3}}, {"rotation", axisRotation({0, 1, 0}, 0.5)}});
    g.aimedLight({{"name", "key_spot"},
                  {"type", "spot"},
                  {"color", {1.0, 0.97, 0.9}},
                  {"intensity", 55.0},
                  {"spot", {{"innerConeAngle", 0.45}, {"outerConeAngle", 0.7}}}},
                 {-1.8, 3.4, -2.2}, {0.4, 0.0, 0.9});
    g.light(pointLight("fill", {0.85, 0.9, 1.0}, 20.0), {{"translation", {1.8, 2.4, 4.2}}});
    g.camera("camera", {0.2, 2.6, 5.6}, {0.0, 0.4, 0.2}, 45.0);
    return g.finish();
}

// Coloured checker wall (6 x 4 m at z = -1.5, 15 x 10 cells of 0.4 m in six colours and dark
// grey, one material per colour) and a 1.2 x 0.9 x 0.06 m slab of transmission 1, ior 1.0 at
// z = 1, turned 25 degrees about y and tilted 10 degrees: every ray goes straight through it
// unweighted, so the image equals the one without the slab. The light is directional and comes
// from the camera's left, 59 degrees off the wall's normal, so the slab's shadow (shadow rays are
// any-hit: glass blocks them) falls beyond the wall's right edge (x = 3) and nowhere in the picture.
json glassSlab() {
    Gltf g("glass_slab");
    const glm::dvec4 palette[7] = {{0.75, 0.15, 0.12, 1}, {0.85, 0.6, 0.1, 1}, {0.2, 0.6, 0.2, 1},
                                   {0.12, 0.5, 0.75, 1},  {0.35, 0.2, 0.7, 1}, {0.8, 0.8, 0.78, 1},
                                   {0.12, 0.12, 0.14, 1}};
    const char* names[7] = {"red", "orange", "green", "blue", "violet", "white", "dark"};
    int mats[7];
    for (int k = 0; k < 7; ++k) mats[k] = g.material(names[k], palette[k], 0.0, 1.0);
    std::vector<MeshData> cells(7);
    const int nx = 15, ny = 10;
    const float size = 0.4f, x0 = -3.0f, y0 = -1.0f, z = -1.5f;
    for (int j = 0; j < ny; ++j)
        for (int i = 0; i < nx; ++i) {
            int k = (i + j) % 2 ? 6 : (i / 2 + j) % 6; // dark every other cell, colours drift by row
            float x = x0 + size * float(i), y = y0 + size * float(j);
            addQuad(cells[size_t(k)], {x, y, z}, {x + size, y, z}, {x + size, y + size, z}, {x, y + size, z});
        }
    json prims = json::array();
    for (int k = 0; k < 7; ++k) prims.push_back(g.primitive(cells[size_t(k)], mats[k]));
    int wallMesh = g.mesh("checker_wall", prims);
    g.node({{"name", "checker_wall"}, {"mesh", wallMesh}});
    int glass = g.glass("glass_ior_1.0", 1.0);
    MeshData slab;
    addBox(slab, {0.6f, 0.45f, 0.03f});
    glm::dquat turn = glm::angleAxis(25.0 * kPi / 180.0, glm::dvec3(0, 1, 0)) *
                      glm::angleAxis(-10.0 * kPi / 180.0, glm::dvec3(1, 0, 0));
    g.object("glass_slab", slab, glass, false, Colours::None,
             {{"translation", {0.0, 1.0, 1.0}}, {"rotation", {turn.x, turn.y, turn.z, turn.w}}});
    g.aimedLight({{"name", "sun"}, {"type", "directional"}, {"color", {1, 1, 1}}, {"intensity", 4.5}}, {-3.2, 2.0, 3.0},
                 {-3.2 + 1.6, 2.0 - 0.5, 3.0 - 1.0});
    g.camera("camera", {0.0, 1.0, 4.5}, {0.0, 1.0, -1.5}, 36.0);
    return g.finish();
}

// Checker floor 4 x 4 m (16 x 16 cells, two materials), a red box and a yellow box behind, and a
// glass prism (ior 1.5) 1.6 m long along x with a right-angle cross-section: hypotenuse 0.8 m on
// the floor (1 cm above it), apex 0.4 m up. The camera looks down at about 22 degrees: rays enter
// the near leg face, meet the base beyond the critical angle (41.8 degrees), are totally reflected
// and leave through the far leg face upwards, so the prism shows the sky and the far side, not
// the floor under it.
json glassPrism() {
    Gltf g("glass_prism");
    int light = g.material("checker_light", {0.8, 0.8, 0.78, 1}, 0.0, 1.0);
    int dark = g.material("checker_dark", {0.1, 0.1, 0.12, 1}, 0.0, 1.0);
    int red = g.material("red", {0.75, 0.12, 0.1, 1}, 0.0, 1.0);
    int yellow = g.material("yellow", {0.85, 0.7, 0.1, 1}, 0.0, 1.0);
    int glass = g.glass("glass_ior_1.5", 1.5);
    MeshData lightCells, darkCells, redBox, yellowBox, prism;
    addChecker(2.0f, 16, 0.0f,
               [&](MeshData*& m, glm::vec4&, int i, int j) { m = (i + j) % 2 ? &darkCells : &lightCells; });
    int floorMesh =
        g.mesh("checker_floor", json::array({g.primitive(lightCells, light), g.primitive(darkCells, dark)}));
    g.node({{"name", "checker_floor"}, {"mesh", floorMesh}});
    addBox(redBox, {0.3f, 0.3f, 0.3f}, {0, 0.3f, 0});
    addBox(yellowBox, {0.2f, 0.45f, 0.2f}, {0, 0.45f, 0});
    g.object("red_box", redBox, red, false, Colours::None,
             {{"translation", {-0.5, 0.0, -1.2}}, {"rotation", axisRotation({0, 1, 0}, 0.4)}});
    g.object("yellow_box", yellowBox, yellow, false, Colours::None, {{"translation", {0.7, 0.0, -1.0}}});
    // Prism: cross-section in yz, base from z = -0.4 to 0.4 at y = 0, apex (0.4, 0); ends at x = +-0.8.
    const float hx = 0.8f, h = 0.4f;
    const glm::vec3 nb(-hx, 0, 0.4f), fb(-hx, 0, -0.4f), ap(-hx, h, 0); // x = -0.8 end: near base, far base, apex
    auto X = [&](glm::vec3 p) { return glm::vec3(-p.x, p.y, p.z); };    // the x = +0.8 end
    addQuad(prism, nb, X(nb), X(ap), ap);                               // near leg, faces +z and up
    addQuad(prism, X(fb), fb, ap, X(ap));                               // far leg, faces -z and up
    addQuad(prism, fb, X(fb), X(nb), nb);                               // base (hypotenuse), faces down
    for (bool left : {true, false}) {                                   // triangular ends
        glm::vec3 a = left ? nb : X(nb), b = left ? ap : X(ap), c = left ? fb : X(fb);
        if (!left) std::swap(b, c);
        glm::vec3 n = glm::normalize(glm::cross(b - a, c - a));
        uint32_t base = uint32_t(prism.positions.size());
        for (glm::vec3 p : {a, b, c}) {
            prism.vertex(p, n);
            prism.uvs.push_back({0, 0});
            prism.colors.push_back(glm::vec4(1));
        }
        prism.indices.insert(prism.indices.end(), {base, base + 1, base + 2});
    }
    g.object("glass_prism", prism, glass, false, Colours::None,
             {{"translation", {0.0, 0.01, 0.2}}, {"rotation", axisRotation({0, 1, 0}, -0.35)}});
    g.light(pointLight("light", {1, 1, 1}, 30.0), {{"translation", {-1.6, 3.2, 1.4}}});
    g.camera("camera", {1.3, 1.25, 2.9}, {0.0, 0.15, 0.0}, 40.0);
    return g.finish();
}

} // namespace shading_scenes
