// make_hard_case CASE OUT.gltf [ARGS...]: writes one of the hard-case scenes of
// engine/scene/hard_cases.h (Vulkan CTS watertightness square, closed spheres after Embree's
// verify WatertightTest, boxes, needles, shared centroids, ground plane, wide extents) as one
// self-contained glTF 2.0 file, vertices shared bit for bit (indexed), so that other renderers can
// be checked on the same geometry.
//
//   square N SEED            CTS subdivided unit square, N triangles (e.g. 65536 1)
//   sphere X Y Z R SUB       closed icosphere, 20*4^SUB triangles
//   box X0 Y0 Z0 X1 Y1 Z1    axis-aligned box
//   needles N SEED           needle and zero-area triangles
//   centroid N SEED          N triangles sharing one centroid
//   ground HALF R            ground plane of half-size HALF with a sphere of radius R
//   extents                  spheres of radius 1e-4 .. 1e6
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <map>
#include <string>
#include <tuple>
#include <vector>
#include <nlohmann/json.hpp>
#include "engine/scene/hard_cases.h"
#include "fixtures/base64.h"

using nlohmann::json;

namespace {

double number(int argc, char** argv, int i, const char* what) {
    if (i >= argc) {
        std::fprintf(stderr, "make_hard_case: missing %s\n", what);
        std::exit(2);
    }
    char* end = nullptr;
    double v = std::strtod(argv[i], &end);
    if (end == argv[i] || *end != '\0') {
        std::fprintf(stderr, "make_hard_case: %s: not a number: %s\n", what, argv[i]);
        std::exit(2);
    }
    return v;
}

json toGltf(const canopy::Scene& scene, const std::string& name) {
    // Shared vertices by exact bit pattern: the triangles' shared corners are already identical.
    std::map<std::tuple<float, float, float>, uint32_t> index;
    std::vector<float> positions;
    std::vector<uint32_t> indices;
    for (const canopy::gpu::Triangle& t : scene.triangles)
        for (glm::vec3 v : {t.v0, t.v1, t.v2}) {
            auto [it, added] = index.emplace(std::make_tuple(v.x, v.y, v.z), uint32_t(positions.size() / 3));
            if (added) positions.insert(positions.end(), {v.x, v.y, v.z});
            indices.push_back(it->second);
        }
    std::vector<uint8_t> buffer(positions.size() * 4 + indices.size() * 4);
    std::memcpy(buffer.data(), positions.data(), positions.size() * 4);
    std::memcpy(buffer.data() + positions.size() * 4, indices.data(), indices.size() * 4);
    const size_t vertexBytes = positions.size() * 4;
    json g;
    g["asset"] = {{"version", "2.0"}, {"generator", "Canopy tools/make_hard_case"}};
    g["buffers"] = {{{"byteLength", buffer.size()}, {"uri", "data:application/octet-stream;base64," + canopy::fixtures::base64(buffer)}}};
    g["bufferViews"] = {{{"buffer", 0}, {"byteOffset", 0}, {"byteLength", vertexBytes}, {"target", 34962}},
                        {{"buffer", 0}, {"byteOffset", vertexBytes}, {"byteLength", indices.size() * 4}, {"target", 34963}}};
    g["accessors"] = {{{"bufferView", 0},
                       {"componentType", 5126},
                       {"count", positions.size() / 3},
                       {"type", "VEC3"},
                       {"min", {scene.boundsMin.x, scene.boundsMin.y, scene.boundsMin.z}},
                       {"max", {scene.boundsMax.x, scene.boundsMax.y, scene.boundsMax.z}}},
                      {{"bufferView", 1}, {"componentType", 5125}, {"count", indices.size()}, {"type", "SCALAR"}}};
    g["materials"] = {{{"name", "grey"},
                       {"pbrMetallicRoughness", {{"baseColorFactor", {0.8, 0.8, 0.8, 1.0}}, {"metallicFactor", 0.0}, {"roughnessFactor", 1.0}}},
                       {"doubleSided", true}}};
    g["meshes"] = {{{"name", name}, {"primitives", {{{"attributes", {{"POSITION", 0}}}, {"indices", 1}, {"material", 0}, {"mode", 4}}}}}};
    g["nodes"] = {{{"name", name}, {"mesh", 0}}};
    g["scenes"] = {{{"name", name}, {"nodes", {0}}}};
    g["scene"] = 0;
    return g;
}

} // namespace

int main(int argc, char** argv) {
    if (argc < 3) {
        std::fprintf(stderr, "usage: make_hard_case square|sphere|box|needles|centroid|ground|extents OUT.gltf [ARGS...]\n");
        return 2;
    }
    const std::string which = argv[1], outPath = argv[2];
    auto arg = [&](int i, const char* what) { return number(argc, argv, 3 + i, what); };
    namespace hard = canopy::hard;
    canopy::Scene scene;
    if (which == "square") scene = hard::subdividedSquare(uint32_t(arg(0, "N")), uint32_t(arg(1, "SEED")));
    else if (which == "sphere")
        scene = hard::closedSphere({arg(0, "X"), arg(1, "Y"), arg(2, "Z")}, arg(3, "R"), uint32_t(arg(4, "SUB")));
    else if (which == "box")
        scene = hard::box(glm::vec3(float(arg(0, "X0")), float(arg(1, "Y0")), float(arg(2, "Z0"))),
                          glm::vec3(float(arg(3, "X1")), float(arg(4, "Y1")), float(arg(5, "Z1"))));
    else if (which == "needles") scene = hard::needlesAndDegenerates(uint32_t(arg(0, "N")), uint32_t(arg(1, "SEED")));
    else if (which == "centroid") scene = hard::sharedCentroid(uint32_t(arg(0, "N")), glm::vec3(0.0f), uint32_t(arg(1, "SEED")));
    else if (which == "ground") scene = hard::groundPlaneWithTinyObject(float(arg(0, "HALF")), float(arg(1, "R")));
    else if (which == "extents") scene = hard::wideExtents();
    else {
        std::fprintf(stderr, "make_hard_case: unknown case '%s' (square, sphere, box, needles, centroid, ground, extents)\n", which.c_str());
        return 2;
    }
    std::ofstream out(outPath, std::ios::binary);
    out << toGltf(scene, which).dump(1) << "\n";
    if (!out) {
        std::fprintf(stderr, "make_hard_case: %s: cannot write\n", outPath.c_str());
        return 1;
    }
    std::printf("wrote %s: %zu triangles\n", outPath.c_str(), scene.triangles.size());
    return 0;
}
