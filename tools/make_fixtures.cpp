// make_fixtures DIR: writes the project's glTF fixture scenes, DIR/NAME/NAME.gltf (+ .bin and
// PNGs) or DIR/NAME/NAME.glb, the same folder layout as a scene corpus. The build runs it into
// build/fixtures; the tests read them there, so that a bare clone tests every importer and
// animation feature without anybody's sample scenes. Each fixture is small, built from shapes whose
// values the tests work out by hand (the comments give them):
//
//   trs_animation    five unit cubes; animation 0 'Move' (2 s) drives node 0 with LINEAR, node 1 with
//                    STEP and node 2 with CUBICSPLINE translation, rotation and scale, and node 4 (a
//                    parent) with a LINEAR rotation that moves its child 5; animation 1 'Spin' (1 s)
//                    turns node 1; node 3 is static. Every first key is the node's rest value.
//   skinned          a strip of 8 triangles skinned to a chain of three joints through two joint
//                    sets (JOINTS_1/WEIGHTS_1 carry the tip joint) with inverse bind matrices;
//                    animation 'Bend' (2 s) turns the middle and tip joints
//   morph            a quad with two morph targets (the second one a sparse accessor without a
//                    buffer view), mesh weights (0.5, 0.25), animation 'Morph' (2 s) of the weights
//                    whose first key (0, 0) is not the rest
//   sparse           a 4 x 3 vertex grid (12 triangles) whose POSITION accessor (accessor 1) has a
//                    sparse substitution of two vertices; accessor 0 the indices
//   primitive_modes  seven meshes, modes 0..6 (POINTS, LINES, LINE_LOOP, LINE_STRIP, TRIANGLES 2,
//                    TRIANGLE_STRIP 6, TRIANGLE_FAN 8 triangles: 16), all indexed, no normals
//   negative_scale   a closed octahedron (mesh 0, counter-clockwise outward, single-sided) on three
//                    nodes: unmirrored, scale (-1,1,1) and scale (-1,-1,-1)
//   cameras          a quad, camera 0 perspective (yfov 0.7) and camera 1 orthographic, both on nodes
//                    at (0.5, 0.5, 3) looking down -Z
//   lights           a floor and a cube lit by a point light (range 10), a spot light (cones 0.2 and
//                    0.5) pointing down and a directional light, each on a node with TRS
//   box              a GLB: a textured unit cube (its PNG in a buffer view) under a root matrix
//                    node (Z-up to Y-up), 12 triangles
//   triangle         one indexed triangle, no material, no normals
//   textured         four quads with external PNGs: material 0 base colour (image 0, REPEAT),
//                    metallicRoughness (image 1) and normal (image 2) textures; materials 1-3 base
//                    colour of image 3 through CLAMP_TO_EDGE, MIRRORED_REPEAT, and REPEAT x
//                    MIRRORED_REPEAT with KHR_texture_transform on TEXCOORD_1; UVs run from -1 to 2
//                    so every wrap mode shows; a camera
//   spheres          eight UV spheres of 256 triangles each, of different sizes, clustered
//                    (2048 triangles): a tree of real structure for the traversal tests
//   normal_map       two grey quads side by side facing +z under a grazing directional light,
//                    both with a normal texture of 4 x 4 round bumps (bumps.png, 64 x 64) and an
//                    occlusion texture of vertical bars (occlusion.png: red 255 and 64 in bars of
//                    8 texels; green and blue 255): quad 0 'Generated' has upright uvs and no
//                    TANGENT (the importer generates it), quad 1 'Given' mirrored uvs (u runs
//                    right to left), TANGENT (-1, 0, 0, -1) and normal scale 0.7, occlusion
//                    strength 0.5; a camera
//   moving_camera    a floor and a cube (static) lit by one spot light (cones 0.3 and 0.5, pointing
//                    down from 3 up) on node 'Spot' under 'SpotRig'; camera 0 perspective (yfov 0.8)
//                    on node 'Camera' (at (0, 2, 6), pitched -15 degrees) under 'CameraRig';
//                    camera 1 orthographic (xmag 4, ymag 3, znear 0.5) at (4, 4, 4) looking at
//                    the origin; animation 'Fly' (2 s, LINEAR) turns CameraRig 0 -> 60 degrees about
//                    +Y, moves Camera to (0, 2.5, 5) and SpotRig from x = -2 to x = 2: only the
//                    camera and the light move
//
// The output is a pure function of this code.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>
#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>
#include "engine/image/image.h"
#include "tools/fixtures/gltf_builder.h"

namespace {

using canopy::fixtures::GltfBuilder;
using canopy::fixtures::json;
namespace fs = std::filesystem;
using Channel = GltfBuilder::Channel;

constexpr int kUnsignedByte = 5121, kUnsignedShort = 5123, kFloat = 5126;
constexpr int kRepeat = 10497, kClampToEdge = 33071, kMirroredRepeat = 33648;

std::vector<float> quat(glm::vec3 axis, float degrees) {
    glm::quat q = glm::angleAxis(glm::radians(degrees), glm::normalize(axis));
    return {q.x, q.y, q.z, q.w};
}

template <class... V>
std::vector<float> join(const V&... parts) {
    std::vector<float> out;
    (out.insert(out.end(), parts.begin(), parts.end()), ...);
    return out;
}

// A w x h RGBA8 image as PNG bytes: a 2 x 2 checker of `a` and `b` with a marker texel at the top left.
std::vector<unsigned char> checkerPng(int w, int h, glm::u8vec4 a, glm::u8vec4 b) {
    std::vector<uint8_t> rgba(size_t(w * h * 4));
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            glm::u8vec4 c = ((x * 2 / w) ^ (y * 2 / h)) ? b : a;
            if (x == 0 && y == 0) c = {255, 255, 0, 255};
            for (int k = 0; k < 4; ++k) rgba[size_t((y * w + x) * 4 + k)] = c[k];
        }
    return canopy::encodePng(canopy::Image8{uint32_t(w), uint32_t(h), rgba});
}

void writeFile(const fs::path& p, const std::vector<unsigned char>& bytes) {
    std::ofstream(p, std::ios::binary).write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size()));
}

// A unit cube centred at the origin: 24 vertices (flat normals, uvs), 12 triangles counter-clockwise
// outward. Returns the primitive (attributes and indices) without a material.
json cube(GltfBuilder& g, bool uvs = false) {
    const glm::vec3 faces[6][3] = {// normal, u, v with u x v = normal
                                   {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}},  {{-1, 0, 0}, {0, 0, 1}, {0, 1, 0}},
                                   {{0, 1, 0}, {0, 0, 1}, {1, 0, 0}},  {{0, -1, 0}, {1, 0, 0}, {0, 0, 1}},
                                   {{0, 0, 1}, {1, 0, 0}, {0, 1, 0}},  {{0, 0, -1}, {0, 1, 0}, {1, 0, 0}}};
    std::vector<glm::vec3> p, n;
    std::vector<glm::vec2> t;
    std::vector<uint16_t> idx;
    for (const auto& f : faces) {
        const uint16_t base = uint16_t(p.size());
        const glm::vec2 corners[4] = {{-1, -1}, {1, -1}, {1, 1}, {-1, 1}};
        for (const glm::vec2& c : corners) {
            p.push_back(0.5f * f[0] + 0.5f * c.x * f[1] + 0.5f * c.y * f[2]);
            n.push_back(f[0]);
            t.push_back(0.5f * (c + 1.0f));
        }
        idx.insert(idx.end(), {base, uint16_t(base + 1), uint16_t(base + 2), base, uint16_t(base + 2), uint16_t(base + 3)});
    }
    json prim = {{"attributes", {{"POSITION", g.positions(p)}, {"NORMAL", g.attribute(n, kFloat, n.size(), "VEC3")}}},
                 {"indices", g.indices(idx)}};
    if (uvs) prim["attributes"]["TEXCOORD_0"] = g.attribute(t, kFloat, t.size(), "VEC2");
    return prim;
}

void positionBounds(GltfBuilder& g, int accessor, const std::vector<glm::vec3>& p) {
    glm::vec3 lo(INFINITY), hi(-INFINITY);
    for (const auto& v : p) lo = glm::min(lo, v), hi = glm::max(hi, v);
    g.doc["accessors"][size_t(accessor)]["min"] = {lo.x, lo.y, lo.z};
    g.doc["accessors"][size_t(accessor)]["max"] = {hi.x, hi.y, hi.z};
}

// ---- the fixtures ------------------------------------------------------------------------------

GltfBuilder trsAnimation() {
    GltfBuilder g;
    int mat = g.material({{"name", "Grey"}, {"pbrMetallicRoughness", {{"baseColorFactor", {0.7, 0.7, 0.7, 1.0}}, {"metallicFactor", 0.0}}}});
    json prim = cube(g);
    prim["material"] = mat;
    int m = g.mesh(prim, "Cube");
    int linear = g.node({{"name", "Linear"}, {"mesh", m}, {"translation", {-2, 0, 0}}});
    int step = g.node({{"name", "Step"}, {"mesh", m}});
    int cubic = g.node({{"name", "Cubic"}, {"mesh", m}, {"translation", {2, 0, 0}}});
    int still = g.node({{"name", "Static"}, {"mesh", m}, {"translation", {0, -2, 0}}});
    int child = g.node({{"name", "Child"}, {"mesh", m}, {"translation", {0, 2, 0}}});
    int parent = g.node({{"name", "Parent"}, {"children", {child}}});
    g.scene({linear, step, cubic, still, parent});
    const std::vector<float> t3 = {0, 1, 2};
    const std::vector<float> id = {0, 0, 0, 1};
    const std::vector<float> zero3 = {0, 0, 0}, zero4 = {0, 0, 0, 0}, one3 = {1, 1, 1};
    // CUBICSPLINE: per key an in-tangent, the value, an out-tangent.
    g.animation("Move", {
        {linear, "translation", t3, {-2, 0, 0, -2, 1, 0, -2, 0, 0}},
        {linear, "rotation", t3, join(id, quat({0, 1, 0}, 90), id)},
        {linear, "scale", t3, {1, 1, 1, 1.5f, 1.5f, 1.5f, 1, 1, 1}},
        {step, "translation", t3, {0, 0, 0, 0, 0, 1, 0, 0, 0}, "STEP"},
        {step, "rotation", t3, join(id, quat({1, 0, 0}, 45), id), "STEP"},
        {step, "scale", t3, {1, 1, 1, 0.5f, 0.5f, 0.5f, 1, 1, 1}, "STEP"},
        {cubic, "translation", t3,
         join(zero3, std::vector<float>{2, 0, 0}, std::vector<float>{0, 1, 0}, zero3, std::vector<float>{2, 1, 0}, zero3,
              std::vector<float>{0, -1, 0}, std::vector<float>{2, 0, 0}, zero3),
         "CUBICSPLINE"},
        {cubic, "rotation", t3, join(zero4, id, zero4, zero4, quat({0, 0, 1}, 90), zero4, zero4, id, zero4), "CUBICSPLINE"},
        {cubic, "scale", t3, join(zero3, one3, zero3, zero3, std::vector<float>{2, 1, 1}, zero3, zero3, one3, zero3), "CUBICSPLINE"},
        {parent, "rotation", t3, join(id, quat({0, 0, 1}, 45), id)},
    });
    g.animation("Spin", {{step, "rotation", {0, 1}, join(id, quat({0, 1, 0}, 90))}});
    return g;
}

GltfBuilder skinned() {
    GltfBuilder g;
    // Rows y = 0..4 of two vertices; row r is skinned as: 0 root; 1 half root, half middle;
    // 2 middle; 3 half middle, half tip (the tip through the second joint set); 4 tip.
    std::vector<glm::vec3> p;
    std::vector<glm::u8vec4> j0, j1;
    std::vector<glm::vec4> w0, w1;
    const glm::u8vec4 joints0[5] = {{0, 0, 0, 0}, {0, 1, 0, 0}, {1, 0, 0, 0}, {1, 0, 0, 0}, {0, 0, 0, 0}};
    const glm::vec4 weights0[5] = {{1, 0, 0, 0}, {0.5f, 0.5f, 0, 0}, {1, 0, 0, 0}, {0.5f, 0, 0, 0}, {0, 0, 0, 0}};
    const glm::vec4 weights1[5] = {{0, 0, 0, 0}, {0, 0, 0, 0}, {0, 0, 0, 0}, {0.5f, 0, 0, 0}, {1, 0, 0, 0}};
    for (int r = 0; r < 5; ++r)
        for (float x : {-0.5f, 0.5f}) {
            p.push_back({x, float(r), 0});
            j0.push_back(joints0[r]);
            w0.push_back(weights0[r]);
            j1.push_back({2, 0, 0, 0});
            w1.push_back(weights1[r]);
        }
    std::vector<uint16_t> idx;
    for (uint16_t r = 0; r < 4; ++r) {
        const uint16_t a = uint16_t(2 * r);
        idx.insert(idx.end(), {a, uint16_t(a + 1), uint16_t(a + 3), a, uint16_t(a + 3), uint16_t(a + 2)});
    }
    int pos = g.positions(p);
    positionBounds(g, pos, p);
    json prim = {{"attributes", {{"POSITION", pos},
                                 {"JOINTS_0", g.attribute(j0, kUnsignedByte, j0.size(), "VEC4")},
                                 {"WEIGHTS_0", g.attribute(w0, kFloat, w0.size(), "VEC4")},
                                 {"JOINTS_1", g.attribute(j1, kUnsignedByte, j1.size(), "VEC4")},
                                 {"WEIGHTS_1", g.attribute(w1, kFloat, w1.size(), "VEC4")}}},
                 {"indices", g.indices(idx)},
                 {"material", g.material({{"name", "Skin"}, {"doubleSided", true}, {"pbrMetallicRoughness", {{"metallicFactor", 0.0}}}})}};
    int m = g.mesh(prim, "Strip");
    // Joints: root at the origin, middle 2 up, tip 2 above the middle. Inverse binds undo the
    // joints' world translations (column-major).
    const std::vector<float> ibm = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, //
                                    1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, -2, 0, 1, //
                                    1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, -4, 0, 1};
    int inverseBinds = g.floats(ibm, "MAT4", 16);
    int tip = 3, middle = 2, root = 1; // node indices, given in order below
    g.node({{"name", "Strip"}, {"mesh", m}, {"skin", 0}});
    g.node({{"name", "Root"}, {"children", {middle}}});
    g.node({{"name", "Middle"}, {"translation", {0, 2, 0}}, {"children", {tip}}});
    g.node({{"name", "Tip"}, {"translation", {0, 2, 0}}});
    g.doc["skins"] = json::array({{{"joints", {root, middle, tip}}, {"inverseBindMatrices", inverseBinds}, {"skeleton", root}}});
    g.scene({0, root});
    const std::vector<float> id = {0, 0, 0, 1};
    g.animation("Bend", {{middle, "rotation", {0, 1, 2}, join(id, quat({0, 0, 1}, 30), id)},
                         {tip, "rotation", {0, 1, 2}, join(id, quat({0, 0, 1}, 45), id)}});
    return g;
}

GltfBuilder morph() {
    GltfBuilder g;
    // The quad (0,0,0) (1,0,0) (0,1,0) (1,1,0); target 0 lifts vertex 3 by (0,0,1); target 1
    // (sparse, no buffer view) moves vertex 2 by (0.5,0,0). Rest: weights 0.5, 0.25.
    const std::vector<glm::vec3> p = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}};
    const std::vector<glm::vec3> lift = {{0, 0, 0}, {0, 0, 0}, {0, 0, 0}, {0, 0, 1}};
    int pos = g.positions(p), t0 = g.positions(lift);
    positionBounds(g, pos, p);
    positionBounds(g, t0, lift);
    const std::vector<uint16_t> which = {2};
    const std::vector<glm::vec3> shift = {{0.5f, 0, 0}};
    int iv = g.view(which.data(), 2), vv = g.view(shift.data(), 12);
    int t1 = g.accessor({{"componentType", kFloat}, {"count", 4}, {"type", "VEC3"}, {"min", {0, 0, 0}}, {"max", {0.5, 0, 0}},
                         {"sparse", {{"count", 1}, {"indices", {{"bufferView", iv}, {"componentType", kUnsignedShort}}},
                                     {"values", {{"bufferView", vv}}}}}});
    json prim = {{"attributes", {{"POSITION", pos}}}, {"indices", g.indices({0, 1, 2, 2, 1, 3})},
                 {"targets", json::array({{{"POSITION", t0}}, {{"POSITION", t1}}})},
                 {"material", g.material({{"name", "Morphed"}, {"doubleSided", true}, {"pbrMetallicRoughness", {{"metallicFactor", 0.0}}}})}};
    g.doc["meshes"].push_back({{"name", "Quad"}, {"primitives", json::array({prim})}, {"weights", {0.5, 0.25}}});
    int node = g.node({{"name", "Quad"}, {"mesh", 0}});
    g.scene({node});
    g.animation("Morph", {{node, "weights", {0, 1, 2}, {0, 0, 1, 0, 0, 1}}});
    return g;
}

GltfBuilder sparse() {
    GltfBuilder g;
    std::vector<glm::vec3> p;
    for (int y = 0; y < 3; ++y)
        for (int x = 0; x < 4; ++x) p.push_back({float(x), float(y), 0});
    std::vector<uint16_t> idx;
    for (uint16_t y = 0; y < 2; ++y)
        for (uint16_t x = 0; x < 3; ++x) {
            const uint16_t a = uint16_t(y * 4 + x);
            idx.insert(idx.end(), {a, uint16_t(a + 1), uint16_t(a + 5), a, uint16_t(a + 5), uint16_t(a + 4)});
        }
    g.indices(idx); // accessor 0
    int base = g.view(p.data(), p.size() * sizeof(glm::vec3));
    // Vertices 5 and 6 (the inner ones) move up by 0.5; the bounds describe the substituted data.
    const std::vector<uint16_t> which = {5, 6};
    const std::vector<glm::vec3> values = {{1, 1.5f, 0}, {2, 1.5f, 0}};
    int iv = g.view(which.data(), 4), vv = g.view(values.data(), 24);
    g.accessor({{"bufferView", base}, {"componentType", kFloat}, {"count", p.size()}, {"type", "VEC3"},
                {"min", {0, 0, 0}}, {"max", {3, 2, 0}},
                {"sparse", {{"count", 2}, {"indices", {{"bufferView", iv}, {"componentType", kUnsignedShort}}},
                            {"values", {{"bufferView", vv}}}}}}); // accessor 1
    int m = g.mesh({{"attributes", {{"POSITION", 1}}}, {"indices", 0}}, "Grid");
    g.scene({g.node({{"mesh", m}})});
    return g;
}

GltfBuilder primitiveModes() {
    GltfBuilder g;
    std::vector<int> roots;
    auto add = [&](int mode, std::vector<glm::vec3> p, float x) {
        std::vector<uint16_t> idx;
        for (uint16_t i = 0; i < p.size(); ++i) idx.push_back(i);
        int m = g.mesh({{"attributes", {{"POSITION", g.positions(p)}}}, {"indices", g.indices(idx)}, {"mode", mode}});
        roots.push_back(g.node({{"mesh", m}, {"translation", {x, 0, 0}}}));
    };
    const std::vector<glm::vec3> four = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
    add(0, four, 0);
    add(1, four, 1.5f);
    add(2, four, 3);
    add(3, four, 4.5f);
    add(4, {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 1, 0}, {1, 0, 0}, {1, 1, 0}}, 6); // 2 triangles
    std::vector<glm::vec3> strip, fan = {{0, 0, 0}};
    for (int i = 0; i < 8; ++i) strip.push_back({0.25f * float(i / 2), float(i % 2), 0}); // 6 triangles
    for (int i = 0; i < 9; ++i) {                                                       // 8 triangles
        const float a = 3.14159265f * float(i) / 8.0f;
        fan.push_back({std::cos(a), std::sin(a), 0});
    }
    add(5, strip, 7.5f);
    add(6, fan, 10);
    g.scene(roots);
    return g;
}

GltfBuilder negativeScale() {
    GltfBuilder g;
    // Octahedron: vertices +-x, +-y, +-z; the face of octant (sx, sy, sz) is (sx X, sy Y, sz Z),
    // reversed where sx sy sz < 0, so that every face winds counter-clockwise seen from outside.
    std::vector<glm::vec3> p;
    for (int s = 0; s < 8; ++s) {
        const float sx = s & 1 ? -1.f : 1.f, sy = s & 2 ? -1.f : 1.f, sz = s & 4 ? -1.f : 1.f;
        glm::vec3 a(sx, 0, 0), b(0, sy, 0), c(0, 0, sz);
        if (sx * sy * sz < 0) std::swap(b, c);
        p.insert(p.end(), {a, b, c});
    }
    int pos = g.positions(p);
    positionBounds(g, pos, p);
    int mat = g.material({{"name", "OneSided"}, {"doubleSided", false}, {"pbrMetallicRoughness", {{"metallicFactor", 0.0}}}});
    int m = g.mesh({{"attributes", {{"POSITION", pos}}}, {"material", mat}}, "Octahedron");
    g.scene({g.node({{"name", "Plain"}, {"mesh", m}, {"translation", {-3, 0, 0}}}),
             g.node({{"name", "MirrorX"}, {"mesh", m}, {"scale", {-1, 1, 1}}}),
             g.node({{"name", "MirrorAll"}, {"mesh", m}, {"translation", {3, 0, 0}}, {"scale", {-1, -1, -1}}})});
    return g;
}

GltfBuilder cameras() {
    GltfBuilder g;
    int m = g.mesh({{"attributes", {{"POSITION", g.positions({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}})}}},
                    {"indices", g.indices({0, 1, 2, 2, 1, 3})}},
                   "Quad");
    g.doc["cameras"] = json::array({{{"type", "perspective"}, {"perspective", {{"aspectRatio", 1.0}, {"yfov", 0.7}, {"znear", 0.01}, {"zfar", 100}}}},
                                    {{"type", "orthographic"}, {"orthographic", {{"xmag", 1.0}, {"ymag", 1.0}, {"znear", 0.01}, {"zfar", 100}}}}});
    g.scene({g.node({{"mesh", m}}), g.node({{"camera", 0}, {"translation", {0.5, 0.5, 3}}}),
             g.node({{"camera", 1}, {"translation", {0.5, 0.5, 3}}})});
    return g;
}

/// The lights' and the moving camera's stage: an 8x8 grey floor at y = 0 (mesh "Floor") and a unit
/// cube (mesh "Cube") of the given pbrMetallicRoughness; returns the two meshes.
std::pair<int, int> floorAndCube(GltfBuilder& g, const json& cubePbr) {
    int floorMat = g.material({{"name", "Floor"}, {"pbrMetallicRoughness", {{"baseColorFactor", {0.8, 0.8, 0.8, 1}}, {"metallicFactor", 0.0}}}});
    int cubeMat = g.material({{"name", "Cube"}, {"pbrMetallicRoughness", cubePbr}});
    int fl = g.mesh({{"attributes", {{"POSITION", g.positions({{-4, 0, 4}, {4, 0, 4}, {4, 0, -4}, {-4, 0, -4}})},
                                     {"NORMAL", g.attribute(std::vector<glm::vec3>(4, {0, 1, 0}), kFloat, 4, "VEC3")}}},
                     {"indices", g.indices({0, 1, 2, 0, 2, 3})}, {"material", floorMat}},
                    "Floor");
    json c = cube(g);
    c["material"] = cubeMat;
    return {fl, g.mesh(c, "Cube")};
}

GltfBuilder lights() {
    GltfBuilder g;
    const auto [fl, cm] = floorAndCube(g, {{"baseColorFactor", {0.9, 0.4, 0.2, 1}}, {"metallicFactor", 0.0}});
    g.doc["extensionsUsed"] = {"KHR_lights_punctual"};
    g.doc["extensions"]["KHR_lights_punctual"]["lights"] = json::array({
        {{"name", "Point"}, {"type", "point"}, {"color", {1.0, 0.5, 0.25}}, {"intensity", 20.0}, {"range", 10.0}},
        {{"name", "Spot"}, {"type", "spot"}, {"intensity", 50.0}, {"spot", {{"innerConeAngle", 0.2}, {"outerConeAngle", 0.5}}}},
        {{"name", "Sun"}, {"type", "directional"}, {"color", {0.9, 0.9, 1.0}}, {"intensity", 2.0}},
    });
    auto light = [](int k) { return json{{"KHR_lights_punctual", {{"light", k}}}}; };
    const std::vector<float> down = quat({1, 0, 0}, -90), slant = quat(glm::vec3(1, 1, 0), -50);
    g.doc["cameras"] = json::array({{{"type", "perspective"}, {"perspective", {{"aspectRatio", 1.0}, {"yfov", 0.8}, {"znear", 0.01}}}}});
    g.scene({g.node({{"name", "Floor"}, {"mesh", fl}}), g.node({{"name", "Cube"}, {"mesh", cm}, {"translation", {0, 0.5, 0}}}),
             g.node({{"name", "PointNode"}, {"translation", {-1.5, 2.5, 1}}, {"extensions", light(0)}}),
             g.node({{"name", "SpotNode"}, {"translation", {1.5, 3, 0}}, {"rotation", down}, {"extensions", light(1)}}),
             g.node({{"name", "SunNode"}, {"rotation", slant}, {"extensions", light(2)}}),
             g.node({{"name", "Camera"}, {"camera", 0}, {"translation", {0, 3, 7}}, {"rotation", quat({1, 0, 0}, -22)}})});
    return g;
}

GltfBuilder movingCamera() {
    GltfBuilder g;
    const auto [fl, cm] = floorAndCube(g, {{"baseColorFactor", {0.2, 0.5, 0.9, 1}}, {"metallicFactor", 0.0}, {"roughnessFactor", 1.0}});
    g.doc["extensionsUsed"] = {"KHR_lights_punctual"};
    g.doc["extensions"]["KHR_lights_punctual"]["lights"] = json::array(
        {{{"name", "Spot"}, {"type", "spot"}, {"intensity", 40.0}, {"spot", {{"innerConeAngle", 0.3}, {"outerConeAngle", 0.5}}}}});
    g.doc["cameras"] = json::array({{{"type", "perspective"}, {"perspective", {{"aspectRatio", 1.0}, {"yfov", 0.8}, {"znear", 0.01}}}},
                                    {{"type", "orthographic"}, {"orthographic", {{"xmag", 4.0}, {"ymag", 3.0}, {"znear", 0.5}, {"zfar", 50}}}}});
    const glm::quat look = glm::quatLookAtRH(glm::normalize(glm::vec3(-1, -1, -1)), glm::vec3(0, 1, 0));
    int spot = g.node({{"name", "Spot"}, {"translation", {0, 3, 0}}, {"rotation", quat({1, 0, 0}, -90)},
                       {"extensions", {{"KHR_lights_punctual", {{"light", 0}}}}}});
    int spotRig = g.node({{"name", "SpotRig"}, {"translation", {-2, 0, 0}}, {"children", {spot}}});
    int camera = g.node({{"name", "Camera"}, {"camera", 0}, {"translation", {0, 2, 6}}, {"rotation", quat({1, 0, 0}, -15)}});
    int cameraRig = g.node({{"name", "CameraRig"}, {"children", {camera}}});
    int ortho = g.node({{"name", "Ortho"}, {"camera", 1}, {"translation", {4, 4, 4}}, {"rotation", {look.x, look.y, look.z, look.w}}});
    g.scene({g.node({{"name", "Floor"}, {"mesh", fl}}), g.node({{"name", "Cube"}, {"mesh", cm}, {"translation", {0, 0.5, 0}}}),
             spotRig, cameraRig, ortho});
    const std::vector<float> t2 = {0, 2};
    g.animation("Fly", {{cameraRig, "rotation", t2, join(std::vector<float>{0, 0, 0, 1}, quat({0, 1, 0}, 60))},
                        {camera, "translation", t2, {0, 2, 6, 0, 2.5f, 5}},
                        {spotRig, "translation", t2, {-2, 0, 0, 2, 0, 0}}});
    return g;
}

GltfBuilder box() {
    GltfBuilder g;
    const std::vector<unsigned char> png = checkerPng(8, 8, {200, 40, 40, 255}, {240, 240, 240, 255});
    int image = g.image({{"bufferView", g.view(png.data(), png.size())}, {"mimeType", "image/png"}});
    int tex = g.texture(image);
    int mat = g.material({{"name", "Checker"}, {"pbrMetallicRoughness", {{"baseColorTexture", {{"index", tex}}}, {"metallicFactor", 0.0}}}});
    json prim = cube(g, true);
    prim["material"] = mat;
    int m = g.mesh(prim, "Box");
    // Z-up to Y-up: a rotation of -90 degrees about X, column-major.
    int zUp = g.node({{"name", "ZUp"}, {"matrix", {1, 0, 0, 0, 0, 0, -1, 0, 0, 1, 0, 0, 0, 0, 0, 1}}, {"children", {1}}});
    g.node({{"name", "Box"}, {"mesh", m}});
    g.scene({zUp});
    return g;
}

GltfBuilder triangle() {
    GltfBuilder g;
    int m = g.mesh({{"attributes", {{"POSITION", g.positions({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}})}}}, {"indices", g.indices({0, 1, 2})}});
    g.scene({g.node({{"mesh", m}})});
    return g;
}

// Writes its PNGs beside the .gltf (dir) and returns the document.
GltfBuilder textured(const fs::path& dir) {
    GltfBuilder g;
    writeFile(dir / "base.png", checkerPng(16, 16, {30, 90, 200, 255}, {250, 220, 60, 255}));
    writeFile(dir / "metal_rough.png", checkerPng(8, 8, {0, 200, 0, 255}, {0, 60, 255, 255}));
    writeFile(dir / "normal.png", checkerPng(8, 8, {128, 128, 255, 255}, {160, 128, 240, 255}));
    writeFile(dir / "wrap.png", checkerPng(16, 16, {200, 60, 160, 255}, {90, 230, 200, 255}));
    for (const char* uri : {"base.png", "metal_rough.png", "normal.png", "wrap.png"}) g.image({{"uri", uri}});
    int repeat = g.sampler({{"wrapS", kRepeat}, {"wrapT", kRepeat}, {"magFilter", 9728}});
    int clamp = g.sampler({{"wrapS", kClampToEdge}, {"wrapT", kClampToEdge}, {"magFilter", 9728}});
    int mirror = g.sampler({{"wrapS", kMirroredRepeat}, {"wrapT", kMirroredRepeat}, {"magFilter", 9728}});
    int mixed = g.sampler({{"wrapS", kRepeat}, {"wrapT", kMirroredRepeat}});
    int base = g.texture(0, repeat), mr = g.texture(1, repeat), normal = g.texture(2, repeat);
    int baseClamp = g.texture(3, clamp), baseMirror = g.texture(3, mirror), baseMixed = g.texture(3, mixed);
    g.material({{"name", "Full"},
                {"pbrMetallicRoughness", {{"baseColorTexture", {{"index", base}}}, {"metallicRoughnessTexture", {{"index", mr}}},
                                          {"metallicFactor", 0.5}}},
                {"normalTexture", {{"index", normal}}}});
    g.material({{"name", "Clamp"}, {"pbrMetallicRoughness", {{"baseColorTexture", {{"index", baseClamp}}}, {"metallicFactor", 0.0}}}});
    g.material({{"name", "Mirror"}, {"pbrMetallicRoughness", {{"baseColorTexture", {{"index", baseMirror}}}, {"metallicFactor", 0.0}}}});
    const json transform = {{"offset", {0.25, 0.1}}, {"rotation", 0.4}, {"scale", {1.5, 0.75}}, {"texCoord", 1}};
    const json transformed = {{"index", baseMixed}, {"texCoord", 0}, {"extensions", {{"KHR_texture_transform", transform}}}};
    g.material({{"name", "Transformed"}, {"pbrMetallicRoughness", {{"baseColorTexture", transformed}, {"metallicFactor", 0.0}}}});
    g.doc["extensionsUsed"] = {"KHR_texture_transform"};
    // One quad per material, side by side in the z = 0 plane facing +z; TEXCOORD_0 from -1 to 2,
    // TEXCOORD_1 from 0 to 1.
    json prims = json::array();
    for (int k = 0; k < 4; ++k) {
        const float x = 1.25f * float(k) - 2.5f;
        const std::vector<glm::vec3> p = {{x, 0, 0}, {x + 1, 0, 0}, {x + 1, 1, 0}, {x, 1, 0}};
        const std::vector<glm::vec2> uv0 = {{-1, 2}, {2, 2}, {2, -1}, {-1, -1}};
        const std::vector<glm::vec2> uv1 = {{0, 1}, {1, 1}, {1, 0}, {0, 0}};
        prims.push_back({{"attributes", {{"POSITION", g.positions(p)},
                                         {"NORMAL", g.attribute(std::vector<glm::vec3>(4, {0, 0, 1}), kFloat, 4, "VEC3")},
                                         {"TEXCOORD_0", g.attribute(uv0, kFloat, 4, "VEC2")},
                                         {"TEXCOORD_1", g.attribute(uv1, kFloat, 4, "VEC2")}}},
                         {"indices", g.indices({0, 1, 2, 0, 2, 3})},
                         {"material", k}});
    }
    g.doc["meshes"].push_back({{"name", "Quads"}, {"primitives", prims}});
    g.doc["cameras"] = json::array({{{"type", "perspective"}, {"perspective", {{"aspectRatio", 1.0}, {"yfov", 0.9}, {"znear", 0.01}}}}});
    g.scene({g.node({{"mesh", 0}}), g.node({{"camera", 0}, {"translation", {0, 0.5, 4}}})});
    return g;
}

GltfBuilder spheres() {
    GltfBuilder g;
    std::vector<glm::vec3> p, n;
    std::vector<uint32_t> idx;
    const int slices = 16, stacks = 8;
    const glm::vec4 placed[8] = {{0, 0, 0, 1},     {1.6f, 0.2f, 0.3f, 0.5f}, {-1.2f, 0.5f, 0.8f, 0.7f}, {0.3f, 1.4f, -0.6f, 0.4f},
                                 {0.9f, -1.1f, 1, 0.3f}, {-0.7f, -0.9f, -1.3f, 0.6f}, {2.4f, 1.1f, -1, 0.25f}, {-2, -0.2f, -0.4f, 0.45f}};
    for (const glm::vec4& sp : placed) {
        const uint32_t base = uint32_t(p.size());
        for (int i = 0; i <= stacks; ++i)
            for (int j = 0; j <= slices; ++j) {
                const float th = 3.14159265f * float(i) / float(stacks), ph = 2 * 3.14159265f * float(j) / float(slices);
                const glm::vec3 d(std::sin(th) * std::cos(ph), std::cos(th), std::sin(th) * std::sin(ph));
                p.push_back(glm::vec3(sp) + sp.w * d);
                n.push_back(d);
            }
        for (int i = 0; i < stacks; ++i)
            for (int j = 0; j < slices; ++j) {
                const uint32_t a = base + uint32_t(i * (slices + 1) + j), b = a + uint32_t(slices + 1);
                idx.insert(idx.end(), {a, a + 1, b, a + 1, b + 1, b}); // counter-clockwise outward
            }
    }
    int pos = g.positions(p);
    positionBounds(g, pos, p);
    int iv = g.view(idx.data(), idx.size() * 4);
    int ia = g.accessor({{"bufferView", iv}, {"componentType", 5125}, {"count", idx.size()}, {"type", "SCALAR"}});
    int mat = g.material({{"name", "Clay"}, {"pbrMetallicRoughness", {{"baseColorFactor", {0.6, 0.7, 0.8, 1}}, {"metallicFactor", 0.0}}}});
    int m = g.mesh({{"attributes", {{"POSITION", pos}, {"NORMAL", g.attribute(n, kFloat, n.size(), "VEC3")}}}, {"indices", ia}, {"material", mat}},
                   "Spheres");
    g.scene({g.node({{"mesh", m}})});
    return g;
}

// A tangent-space normal texture of 4 x 4 round bumps (spherical caps tilting up to 60 degrees),
// +Y up in the image as glTF's normal textures are: a texel's y is minus its row's direction.
std::vector<unsigned char> bumpsPng(int size) {
    std::vector<uint8_t> rgba(size_t(size * size * 4));
    const float cell = float(size) / 4.0f;
    for (int y = 0; y < size; ++y)
        for (int x = 0; x < size; ++x) {
            const float fx = std::fmod(float(x) + 0.5f, cell) / cell * 2.0f - 1.0f; // -1..1 across the cell
            const float fy = std::fmod(float(y) + 0.5f, cell) / cell * 2.0f - 1.0f;
            const float r2 = fx * fx + fy * fy;
            glm::vec3 n(0.0f, 0.0f, 1.0f);
            if (r2 < 0.81f) n = glm::normalize(glm::vec3(0.9f * fx, -0.9f * fy, std::sqrt(1.0f - 0.75f * r2) * 0.6f));
            const glm::vec3 c = (n * 0.5f + 0.5f) * 255.0f + 0.5f;
            for (int k = 0; k < 3; ++k) rgba[size_t((y * size + x) * 4 + k)] = uint8_t(c[k]);
            rgba[size_t((y * size + x) * 4 + 3)] = 255;
        }
    return canopy::encodePng(canopy::Image8{uint32_t(size), uint32_t(size), rgba});
}

std::vector<unsigned char> barsPng(int size) {
    std::vector<uint8_t> rgba(size_t(size * size * 4), 255);
    for (int y = 0; y < size; ++y)
        for (int x = 0; x < size; ++x) rgba[size_t((y * size + x) * 4)] = (x / 8) % 2 ? 64 : 255;
    return canopy::encodePng(canopy::Image8{uint32_t(size), uint32_t(size), rgba});
}

// Writes its PNGs beside the .gltf (dir) and returns the document.
GltfBuilder normalMap(const fs::path& dir) {
    GltfBuilder g;
    writeFile(dir / "bumps.png", bumpsPng(64));
    writeFile(dir / "occlusion.png", barsPng(32));
    g.image({{"uri", "bumps.png"}});
    g.image({{"uri", "occlusion.png"}});
    int bumps = g.texture(0), bars = g.texture(1);
    const json grey = {{"baseColorFactor", {0.8, 0.8, 0.8, 1}}, {"metallicFactor", 0.0}};
    g.material({{"name", "Generated"}, {"pbrMetallicRoughness", grey}, {"normalTexture", {{"index", bumps}}},
                {"occlusionTexture", {{"index", bars}}}});
    g.material({{"name", "Given"}, {"pbrMetallicRoughness", grey}, {"normalTexture", {{"index", bumps}, {"scale", 0.7}}},
                {"occlusionTexture", {{"index", bars}, {"strength", 0.5}}}});
    json prims = json::array();
    for (int k = 0; k < 2; ++k) {
        const float x = 2.1f * float(k) - 2.05f;
        const std::vector<glm::vec3> p = {{x, -1, 0}, {x + 2, -1, 0}, {x + 2, 1, 0}, {x, 1, 0}};
        // Upright: u to the right, v down (v = 0 is the image's top row); mirrored: u to the left.
        std::vector<glm::vec2> uv = {{0, 1}, {1, 1}, {1, 0}, {0, 0}};
        if (k == 1)
            for (glm::vec2& t : uv) t.x = 1.0f - t.x;
        json attributes = {{"POSITION", g.positions(p)},
                           {"NORMAL", g.attribute(std::vector<glm::vec3>(4, {0, 0, 1}), kFloat, 4, "VEC3")},
                           {"TEXCOORD_0", g.attribute(uv, kFloat, 4, "VEC2")}};
        if (k == 1) attributes["TANGENT"] = g.attribute(std::vector<glm::vec4>(4, {-1, 0, 0, -1}), kFloat, 4, "VEC4");
        prims.push_back({{"attributes", attributes}, {"indices", g.indices({0, 1, 2, 0, 2, 3})}, {"material", k}});
    }
    g.doc["meshes"].push_back({{"name", "Quads"}, {"primitives", prims}});
    g.doc["extensionsUsed"] = {"KHR_lights_punctual"};
    // The light comes from the right, 20 degrees above the quads' plane (bumps lit on their right):
    // 70 degrees about +Y turn the light's -Z into (-cos 20, 0, -sin 20).
    g.doc["extensions"] = {{"KHR_lights_punctual", {{"lights", json::array({{{"type", "directional"}, {"intensity", 3.0}}})}}}};
    g.doc["cameras"] = json::array({{{"type", "perspective"}, {"perspective", {{"aspectRatio", 1.0}, {"yfov", 0.9}, {"znear", 0.01}}}}});
    g.scene({g.node({{"mesh", 0}}),
             g.node({{"name", "Sun"}, {"rotation", quat({0, 1, 0}, 70)}, {"extensions", {{"KHR_lights_punctual", {{"light", 0}}}}}}),
             g.node({{"camera", 0}, {"translation", {0, 0, 5.5}}})});
    return g;
}

} // namespace

int main(int argc, char** argv) {
    if (argc != 2) {
        std::fprintf(stderr, "usage: make_fixtures DIR\n");
        return 2;
    }
    const fs::path root = argv[1];
    auto folder = [&](const char* name) {
        fs::path d = root / name;
        fs::create_directories(d);
        return d;
    };
    trsAnimation().write(folder("trs_animation"), "trs_animation");
    skinned().write(folder("skinned"), "skinned");
    morph().write(folder("morph"), "morph");
    sparse().write(folder("sparse"), "sparse");
    primitiveModes().write(folder("primitive_modes"), "primitive_modes");
    negativeScale().write(folder("negative_scale"), "negative_scale");
    cameras().write(folder("cameras"), "cameras");
    lights().write(folder("lights"), "lights");
    movingCamera().write(folder("moving_camera"), "moving_camera");
    box().writeGlb(folder("box"), "box");
    triangle().write(folder("triangle"), "triangle");
    const fs::path tex = folder("textured");
    textured(tex).write(tex, "textured");
    spheres().write(folder("spheres"), "spheres");
    const fs::path maps = folder("normal_map");
    normalMap(maps).write(maps, "normal_map");
    return 0;
}
