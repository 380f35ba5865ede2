// make_shading_scenes DIR [NAME...]: writes the project-made shading scenes as self-contained
// glTF 2.0 files (buffers and PNG images in base64 data: URIs) into DIR, all of them or the NAMEs
// given (file names without .gltf):
//
//   lights_three   a floor, a back wall and three objects lit by a red point light, a green spot
//                  light and a blue directional light: coloured, overlapping shadows
//   vertex_colors  COLOR_0 as FLOAT VEC3 (a checker floor), FLOAT VEC4 (a colour cube) and
//                  normalized UNSIGNED_BYTE VEC3 (a rainbow sphere)
//   alpha_mask     alphaMode MASK quads (cutoff 0.5, double-sided) with holes in their PNG textures,
//                  lit from behind so the holes show in their shadows on the floor; a cube whose
//                  texture has KHR_texture_transform (scale 2, rotation 0.3) and wrapS
//                  MIRRORED_REPEAT
//   glass_slab     a thin slab of transmission 1, ior 1.0 (so it must be invisible) in front of a
//                  coloured checker wall, lit so that its shadow falls outside the wall
//   glass_prism    a right-angle glass prism (ior 1.5) lying on its hypotenuse over a checker
//                  floor, seen from above the horizon: total internal reflection at its base
//   specular_layer, volume_glass, clearcoat_layer, blend_pane, glass_lantern: the material
//                  layers and transparency (KHR_materials_specular, _volume, _clearcoat, alphaMode
//                  BLEND, a light inside glass), each described above its function
//
// Scene units are metres. Every scene has one perspective camera (aspect ratio 1), written as a
// node at the eye whose -Z looks at a target. The output is a pure function of the code: the
#include <cstdio>
#include <fstream>
#include <map>
#include <string>
#include <vector>
#include <nlohmann/json.hpp>
#include "shading_scenes/scenes.h"

using nlohmann::json;
using namespace shading_scenes;

namespace {

const std::map<std::string, json (*)()> kScenes = {
    {"lights_three", lightsThree},       {"vertex_colors", vertexColors},     {"alpha_mask", alphaMask},
    {"glass_slab", glassSlab},           {"glass_prism", glassPrism},         {"specular_layer", specularLayer},
    {"volume_glass", volumeGlass},       {"clearcoat_layer", clearcoatLayer}, {"blend_pane", blendPane},
    {"glass_lantern", glassLantern},
};

} // namespace

int main(int argc, char** argv) {
    if (argc < 2 || argv[1][0] == '-') {
        std::fprintf(stderr, "usage: make_shading_scenes DIR [NAME...]\n  NAME:");
        for (const auto& [name, make] : kScenes) std::fprintf(stderr, " %s", name.c_str());
        std::fprintf(stderr, "\n");
        return 2;
    }
    std::vector<std::string> names;
    for (int i = 2; i < argc; ++i) {
        if (!kScenes.count(argv[i])) {
            std::fprintf(stderr, "make_shading_scenes: unknown scene '%s'\n", argv[i]);
            return 2;
        }
        names.push_back(argv[i]);
    }
    if (names.empty())
        for (const auto& [name, make] : kScenes) names.push_back(name);
    for (const std::string& name : names) {
        json g = kScenes.at(name)();
        std::string path = std::string(argv[1]) + "/" + name + ".gltf";
        std::ofstream out(path, std::ios::binary);
        out << g.dump(1) << "\n";
        if (!out) {
            std::fprintf(stderr, "make_shading_scenes: %s: cannot write\n", path.c_str());
            return 1;
        }
        size_t triangles = 0;
        for (const json& m : g["meshes"])
            for (const json& p : m["primitives"])
                triangles += g["accessors"][p["indices"].get<size_t>()]["count"].get<size_t>() / 3;
        std::printf("wrote %s: %zu triangles, %zu nodes\n", path.c_str(), triangles, g["nodes"].size());
    }
    return 0;
}
