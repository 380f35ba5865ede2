// make_cornell_box [--glass] OUT.gltf: writes the Cornell box as one self-contained glTF 2.0 file.
//
// Geometry, camera and colours follow the measured "Cornell Box Data" published by the Cornell
// University Program of Computer Graphics. Scene units are the published millimetres (1 unit =
// 1 mm, not glTF's metres) so every coordinate reads as in the data. The area light is replaced
// by one KHR_lights_punctual point light just below the ceiling; the ceiling has no light hole.
//
// --glass writes the shading variant (assets/cornell_box_glass.gltf): the same room, short block,
// light and camera; the tall block, same geometry, is a perfect mirror (metallic 1, roughness 0,
// base colour 0.95), and a clear glass sphere (transmission 1, ior 1.5, roughness 0, metallic 0;
// 24 x 16 UV sphere, 720 triangles, smooth vertex normals) of radius 80 rests on the short block.
// Without --glass the output is the plain box, unchanged.
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <string>
#include <vector>
#include <glm/glm.hpp>
#include <nlohmann/json.hpp>
#include "fixtures/base64.h"

using nlohmann::json;
using Quad = std::array<glm::vec3, 4>;

namespace {

enum Material { kWhite, kRed, kGreen, kMirror, kGlass }; // the last two: --glass only

struct Part {
    const char* name;
    Material material;
    bool isRoom;               // room surfaces face the room's inside, blocks face outwards
    std::vector<Quad> quads;
};

// The published vertex lists, in published order.
std::vector<Part> cornellParts() {
    return {
        {"floor", kWhite, true, {{{{552.8f, 0, 0}, {0, 0, 0}, {0, 0, 559.2f}, {549.6f, 0, 559.2f}}}}},
        {"ceiling", kWhite, true, {{{{556, 548.8f, 0}, {556, 548.8f, 559.2f}, {0, 548.8f, 559.2f}, {0, 548.8f, 0}}}}},
        {"back_wall", kWhite, true, {{{{549.6f, 0, 559.2f}, {0, 0, 559.2f}, {0, 548.8f, 559.2f}, {556, 548.8f, 559.2f}}}}},
        {"left_wall_red", kRed, true, {{{{552.8f, 0, 0}, {549.6f, 0, 559.2f}, {556, 548.8f, 559.2f}, {556, 548.8f, 0}}}}},
        {"right_wall_green", kGreen, true, {{{{0, 0, 559.2f}, {0, 0, 0}, {0, 548.8f, 0}, {0, 548.8f, 559.2f}}}}},
        {"short_block", kWhite, false,
         {{{{130, 165, 65}, {82, 165, 225}, {240, 165, 272}, {290, 165, 114}}},
          {{{290, 0, 114}, {290, 165, 114}, {240, 165, 272}, {240, 0, 272}}},
          {{{130, 0, 65}, {130, 165, 65}, {290, 165, 114}, {290, 0, 114}}},
          {{{82, 0, 225}, {82, 165, 225}, {130, 165, 65}, {130, 0, 65}}},
          {{{240, 0, 272}, {240, 165, 272}, {82, 165, 225}, {82, 0, 225}}}}},
        {"tall_block", kWhite, false,
         {{{{423, 330, 247}, {265, 330, 296}, {314, 330, 456}, {472, 330, 406}}},
          {{{423, 0, 247}, {423, 330, 247}, {472, 330, 406}, {472, 0, 406}}},
          {{{472, 0, 406}, {472, 330, 406}, {314, 330, 456}, {314, 0, 456}}},
          {{{314, 0, 456}, {314, 330, 456}, {265, 330, 296}, {265, 0, 296}}},
          {{{265, 0, 296}, {265, 330, 296}, {423, 330, 247}, {423, 0, 247}}}}},
    };
}

// Reflectances commonly derived from the published spectral data (linear RGB).
const std::array<std::pair<const char*, std::array<double, 3>>, 3> kMaterials = {{
    {"white", {0.725f, 0.71f, 0.68f}},
    {"red", {0.63f, 0.065f, 0.05f}},
    {"green", {0.14f, 0.45f, 0.091f}},
}};

const glm::vec3 kLightPosition(278.0f, 540.0f, 279.5f); // ceiling centre, 8.8 mm below it
// Point light intensity in candela (glTF: E = I / d^2 lux). Chosen so that with Canopy's
// Lambert shading (albedo/pi * E * cos, linear, clamped at 1) nothing the camera sees clips
// except a spot on the ceiling right over the light: the brightest visible surface is the top
// of the back wall (d = 279.7 mm, cos = 1) at 0.725/pi * 3e5/279.7^2 = 0.885; the red wall's
// top reaches 0.78 in red; the floor under the light gets 1.03 lux (linear 0.24, sRGB ~0.53).
// The tall block's top (which would reach ~1.6) is above the eye (y = 273) and not visible.
// Brighter lights (2.5 lux on the floor needs 7.3e5 cd) saturate the upper walls.
constexpr double kLightIntensity = 3.0e5;

// Published camera: eye (278, 273, -800) looking along +z, focal length 0.035, film 0.025 x 0.025.
const glm::vec3 kEye(278.0f, 273.0f, -800.0f);
const double kYFov = 2.0 * std::atan(0.025 * 0.5 / 0.035); // 0.6860 rad, 39.3 degrees

struct Mesh {
    std::vector<glm::vec3> positions, normals; // boxes: flat, three own vertices per triangle
    std::vector<uint16_t> indices;
};

// --glass: the sphere on the short block's top (y = 165), centred over the top quad's corner mean.
const glm::vec3 kSphereCentre(185.5f, 165.0f + 80.0f, 169.0f);
constexpr float kSphereRadius = 80.0f;
constexpr int kSphereSlices = 24, kSphereStacks = 16; // 2 * 24 * 15 = 720 triangles

// UV sphere with shared vertices (a seam column and one vertex per pole ring position), vertex
// normals pointing outwards, counter-clockwise seen from outside; the pole rows are fans.
Mesh buildSphere(glm::vec3 centre, float radius, int slices, int stacks) {
    Mesh mesh;
    const double pi = 3.14159265358979323846;
    for (int i = 0; i <= stacks; ++i) {
        double theta = pi * i / stacks; // from +y down
        for (int j = 0; j <= slices; ++j) {
            double phi = 2.0 * pi * j / slices;
            glm::vec3 n(float(std::sin(theta) * std::cos(phi)), float(std::cos(theta)),
                        float(-std::sin(theta) * std::sin(phi)));
            if (i == 0 || i == stacks) n = glm::vec3(0.0f, i == 0 ? 1.0f : -1.0f, 0.0f);
            mesh.positions.push_back(centre + radius * n);
            mesh.normals.push_back(n);
        }
    }
    auto at = [&](int i, int j) { return uint16_t(i * (slices + 1) + j); };
    for (int i = 0; i < stacks; ++i)
        for (int j = 0; j < slices; ++j) {
            uint16_t a = at(i, j), b = at(i + 1, j), c = at(i + 1, j + 1), d = at(i, j + 1);
            if (i != 0) mesh.indices.insert(mesh.indices.end(), {a, b, d});
            if (i != stacks - 1) mesh.indices.insert(mesh.indices.end(), {d, b, c});
        }
    return mesh;
}

// Each quad becomes two triangles whose winding (counter-clockwise seen from the front, as glTF
// wants) and normal point away from `inside`: the room's centre or the block's centre.
void addTriangle(Mesh& mesh, glm::vec3 a, glm::vec3 b, glm::vec3 c, glm::vec3 inside, bool facesInside) {
    glm::vec3 n = glm::normalize(glm::cross(b - a, c - a));
    bool towardInside = glm::dot(n, inside - a) > 0.0f;
    if (towardInside != facesInside) {
        std::swap(b, c);
        n = -n;
    }
    for (glm::vec3 p : {a, b, c}) {
        mesh.indices.push_back(uint16_t(mesh.positions.size()));
        mesh.positions.push_back(p);
        mesh.normals.push_back(n);
    }
}

Mesh buildMesh(const Part& part) {
    glm::vec3 centre(278.0f, 274.4f, 279.6f); // the room's
    if (!part.isRoom) {
        centre = glm::vec3(0.0f);
        for (const Quad& q : part.quads)
            for (glm::vec3 p : q) centre += p;
        centre /= float(part.quads.size() * 4);
    }
    Mesh mesh;
    for (const Quad& q : part.quads) {
        addTriangle(mesh, q[0], q[1], q[2], centre, part.isRoom);
        addTriangle(mesh, q[0], q[2], q[3], centre, part.isRoom);
    }
    return mesh;
}

using canopy::fixtures::base64;

template <typename T> void append(std::vector<uint8_t>& buffer, const std::vector<T>& values) {
    size_t at = buffer.size();
    buffer.resize(at + values.size() * sizeof(T));
    std::memcpy(buffer.data() + at, values.data(), values.size() * sizeof(T));
}

json vec(glm::vec3 v) { return json::array({v.x, v.y, v.z}); }

json buildGltf(bool glass) {
    std::vector<Part> parts = cornellParts();
    std::vector<Mesh> meshes;
    std::vector<std::string> names;
    std::vector<Material> materials;
    for (const Part& p : parts) {
        meshes.push_back(buildMesh(p));
        names.push_back(p.name);
        materials.push_back(p.material);
    }
    if (glass) {
        materials.back() = kMirror;
        names.back() = "tall_block_mirror";
        meshes.push_back(buildSphere(kSphereCentre, kSphereRadius, kSphereSlices, kSphereStacks));
        names.push_back("glass_sphere");
        materials.push_back(kGlass);
    }
    size_t vertexCount = 0, indexCount = 0;
    for (const Mesh& m : meshes) {
        vertexCount += m.positions.size();
        indexCount += m.indices.size();
    }
    // One buffer, three views: all positions, then all normals, then all indices. Several
    // accessors share a vertex view, so glTF wants its byteStride spelled out.
    std::vector<uint8_t> buffer;
    for (const Mesh& m : meshes) append(buffer, m.positions);
    for (const Mesh& m : meshes) append(buffer, m.normals);
    for (const Mesh& m : meshes) append(buffer, m.indices);
    const size_t vertexBytes = vertexCount * sizeof(glm::vec3);

    json g;
    g["asset"] = {{"version", "2.0"},
                  {"generator", glass ? "Canopy tools/make_cornell_box --glass" : "Canopy tools/make_cornell_box"},
                  {"copyright", "Geometry: Cornell Box Data, Cornell University Program of Computer Graphics"},
                  {"extras", {{"units", "millimetres (1 scene unit = 1 mm)"}}}};
    g["extensionsUsed"] = {"KHR_lights_punctual"};
    if (glass) g["extensionsUsed"] = {"KHR_lights_punctual", "KHR_materials_transmission", "KHR_materials_ior"};
    g["buffers"] = {{{"byteLength", buffer.size()},
                     {"uri", "data:application/octet-stream;base64," + base64(buffer)}}};
    g["bufferViews"] = {
        {{"buffer", 0}, {"byteOffset", 0}, {"byteLength", vertexBytes}, {"byteStride", 12}, {"target", 34962}},
        {{"buffer", 0}, {"byteOffset", vertexBytes}, {"byteLength", vertexBytes}, {"byteStride", 12},
         {"target", 34962}},
        {{"buffer", 0}, {"byteOffset", 2 * vertexBytes}, {"byteLength", indexCount * 2}, {"target", 34963}},
    };
    g["materials"] = json::array();
    for (const auto& [name, albedo] : kMaterials)
        g["materials"].push_back({{"name", name},
                                  {"pbrMetallicRoughness",
                                   {{"baseColorFactor", {albedo[0], albedo[1], albedo[2], 1.0}},
                                    {"metallicFactor", 0.0},
                                    {"roughnessFactor", 1.0}}}});
    if (glass) {
        // docs/shading.md: roughness 0 + metallic 1 is a perfect mirror (F0 = base colour);
        // transmission 1, metallic 0, roughness 0 is clear glass.
        g["materials"].push_back({{"name", "mirror"},
                                  {"pbrMetallicRoughness",
                                   {{"baseColorFactor", {0.95, 0.95, 0.95, 1.0}},
                                    {"metallicFactor", 1.0},
                                    {"roughnessFactor", 0.0}}}});
        g["materials"].push_back({{"name", "glass"},
                                  {"pbrMetallicRoughness",
                                   {{"baseColorFactor", {1.0, 1.0, 1.0, 1.0}},
                                    {"metallicFactor", 0.0},
                                    {"roughnessFactor", 0.0}}},
                                  {"extensions",
                                   {{"KHR_materials_transmission", {{"transmissionFactor", 1.0}}},
                                    {"KHR_materials_ior", {{"ior", 1.5}}}}}});
    }
    g["accessors"] = json::array();
    g["meshes"] = json::array();
    g["nodes"] = json::array();
    size_t vertexBase = 0, indexBase = 0;
    for (size_t i = 0; i < meshes.size(); ++i) {
        const Mesh& m = meshes[i];
        glm::vec3 lo(INFINITY), hi(-INFINITY);
        for (glm::vec3 p : m.positions) lo = glm::min(lo, p), hi = glm::max(hi, p);
        size_t first = g["accessors"].size();
        g["accessors"].push_back({{"bufferView", 0}, {"byteOffset", vertexBase * 12}, {"componentType", 5126},
                                  {"count", m.positions.size()}, {"type", "VEC3"}, {"min", vec(lo)}, {"max", vec(hi)}});
        g["accessors"].push_back({{"bufferView", 1}, {"byteOffset", vertexBase * 12}, {"componentType", 5126},
                                  {"count", m.normals.size()}, {"type", "VEC3"}});
        g["accessors"].push_back({{"bufferView", 2}, {"byteOffset", indexBase * 2}, {"componentType", 5123},
                                  {"count", m.indices.size()}, {"type", "SCALAR"}});
        g["meshes"].push_back({{"name", names[i]},
                               {"primitives", {{{"attributes", {{"POSITION", first}, {"NORMAL", first + 1}}},
                                                {"indices", first + 2},
                                                {"material", int(materials[i])},
                                                {"mode", 4}}}}});
        g["nodes"].push_back({{"name", names[i]}, {"mesh", i}});
        vertexBase += m.positions.size();
        indexBase += m.indices.size();
    }
    g["extensions"]["KHR_lights_punctual"]["lights"] = {
        {{"name", "ceiling_light"}, {"type", "point"}, {"color", {1.0, 1.0, 1.0}}, {"intensity", kLightIntensity}}};
    g["nodes"].push_back({{"name", "ceiling_light"},
                          {"translation", vec(kLightPosition)},
                          {"extensions", {{"KHR_lights_punctual", {{"light", 0}}}}}});
    g["cameras"] = {{{"name", "cornell_camera"},
                     {"type", "perspective"},
                     {"perspective", {{"yfov", kYFov}, {"aspectRatio", 1.0}, {"znear", 1.0}}}}};
    // glTF cameras look down their local -Z: half a turn about Y makes them look down +Z.
    g["nodes"].push_back(
        {{"name", "cornell_camera"}, {"camera", 0}, {"translation", vec(kEye)}, {"rotation", {0.0, 1.0, 0.0, 0.0}}});
    json sceneNodes = json::array();
    for (size_t i = 0; i < g["nodes"].size(); ++i) sceneNodes.push_back(i);
    g["scenes"] = {{{"name", glass ? "cornell_box_glass" : "cornell_box"}, {"nodes", sceneNodes}}};
    g["scene"] = 0;
    return g;
}

} // namespace

int main(int argc, char** argv) {
    bool glass = argc == 3 && std::strcmp(argv[1], "--glass") == 0;
    if (argc != 2 + int(glass) || argv[argc - 1][0] == '-') {
        std::fprintf(stderr, "usage: make_cornell_box [--glass] OUT.gltf\n");
        return 2;
    }
    const char* path = argv[argc - 1];
    json g = buildGltf(glass);
    std::ofstream out(path, std::ios::binary);
    out << g.dump(1) << "\n";
    if (!out) {
        std::fprintf(stderr, "make_cornell_box: %s: cannot write\n", path);
        return 1;
    }
    size_t triangles = 0;
    for (const json& a : g["accessors"])
        if (a["type"] == "SCALAR") triangles += a["count"].get<size_t>() / 3;
    std::printf("wrote %s: %zu triangles, %zu nodes\n", path, triangles, g["nodes"].size());
    return 0;
}
