// make_malformed_corpus OUTDIR: writes the malformed glTF corpus of tests/data/malformed (see its
// README.md). Every file is tiny and wrong in exactly one way; most start from one valid triangle
// and break a single field. --pending adds the cases whose current answer is wrong or vague
// (README.md lists them); they are not part of the committed corpus. The expected `canopy info` message of each is in expected.txt.
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <vector>
#include <nlohmann/json.hpp>
#include "fixtures/base64.h"

namespace fs = std::filesystem;
using json = nlohmann::json;

namespace {

fs::path g_out;
int g_written = 0;
bool g_pending = false;

void writeBytes(const std::string& name, const std::vector<unsigned char>& bytes) {
    std::ofstream f(g_out / name, std::ios::binary | std::ios::trunc);
    f.write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size()));
    if (!f) {
        std::fprintf(stderr, "make_malformed_corpus: cannot write %s\n", (g_out / name).string().c_str());
        std::exit(1);
    }
    ++g_written;
}

void writeText(const std::string& name, const std::string& text) {
    writeBytes(name, std::vector<unsigned char>(text.begin(), text.end()));
}

void writeJson(const std::string& name, const json& doc) { writeText(name, doc.dump(1) + "\n"); }

using canopy::fixtures::base64;

std::string dataUri(const std::vector<unsigned char>& bytes) {
    return "data:application/octet-stream;base64," + base64(bytes);
}

template <class T> void append(std::vector<unsigned char>& b, T v) {
    unsigned char raw[sizeof v];
    std::memcpy(raw, &v, sizeof v);
    b.insert(b.end(), raw, raw + sizeof v);
}

// Three FLOAT VEC3 positions: (0,0,0) (1,0,0) (0,1,0), 36 bytes.
std::vector<unsigned char> trianglePositions(float poison = 0.0f, bool usePoison = false) {
    std::vector<unsigned char> b;
    const float p[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
    for (int i = 0; i < 9; ++i) append(b, usePoison && i == 4 ? poison : p[i]);
    return b;
}

// One valid triangle; `uri` names its 36-byte buffer (a data: URI unless told otherwise).
json triangle(const std::string& uri, uint64_t byteLength = 36) {
    return json{
        {"asset", {{"version", "2.0"}}},
        {"buffers", json::array({{{"uri", uri}, {"byteLength", byteLength}}})},
        {"bufferViews", json::array({{{"buffer", 0}, {"byteOffset", 0}, {"byteLength", 36}}})},
        {"accessors", json::array({{{"bufferView", 0},
                                    {"componentType", 5126},
                                    {"count", 3},
                                    {"type", "VEC3"},
                                    {"min", {0, 0, 0}},
                                    {"max", {1, 1, 0}}}})},
        {"meshes", json::array({{{"primitives", json::array({{{"attributes", {{"POSITION", 0}}}}})}}})},
        {"nodes", json::array({{{"mesh", 0}}})},
        {"scenes", json::array({{{"nodes", {0}}}})},
        {"scene", 0},
    };
}

json triangle() { return triangle(dataUri(trianglePositions())); }

// The triangle plus an index buffer: buffer = 36 bytes of positions + `indexBytes`, bufferView 1
// holding the indices, accessor 1 reading them, used by the primitive.
json indexedTriangle(const std::vector<unsigned char>& indexBytes, int componentType, uint64_t count) {
    std::vector<unsigned char> b = trianglePositions();
    b.insert(b.end(), indexBytes.begin(), indexBytes.end());
    json doc = triangle(dataUri(b), b.size());
    doc["bufferViews"].push_back({{"buffer", 0}, {"byteOffset", 36}, {"byteLength", indexBytes.size()}});
    doc["accessors"].push_back({{"bufferView", 1}, {"componentType", componentType}, {"count", count}, {"type", "SCALAR"}});
    doc["meshes"][0]["primitives"][0]["indices"] = 1;
    return doc;
}

// GLB: header, JSON chunk (space-padded), optional BIN chunk (zero-padded).
std::vector<unsigned char> glb(const std::string& jsonText, const std::vector<unsigned char>* bin) {
    std::string j = jsonText;
    while (j.size() % 4) j += ' ';
    std::vector<unsigned char> out;
    append(out, uint32_t(0x46546C67)); // "glTF"
    append(out, uint32_t(2));
    append(out, uint32_t(0)); // length, patched below
    append(out, uint32_t(j.size()));
    append(out, uint32_t(0x4E4F534A)); // JSON
    out.insert(out.end(), j.begin(), j.end());
    if (bin) {
        std::vector<unsigned char> b = *bin;
        while (b.size() % 4) b.push_back(0);
        append(out, uint32_t(b.size()));
        append(out, uint32_t(0x004E4942)); // BIN
        out.insert(out.end(), b.begin(), b.end());
    }
    uint32_t length = uint32_t(out.size());
    std::memcpy(out.data() + 8, &length, 4);
    return out;
}

void setU32(std::vector<unsigned char>& b, size_t at, uint32_t v) { std::memcpy(b.data() + at, &v, 4); }

// A GLB whose JSON uses the BIN chunk for the triangle.
std::vector<unsigned char> triangleGlb() {
    json doc = triangle();
    doc["buffers"][0].erase("uri");
    std::vector<unsigned char> bin = trianglePositions();
    return glb(doc.dump(), &bin);
}

} // namespace

int main(int argc, char** argv) {
    if (argc == 3 && std::strcmp(argv[1], "--pending") == 0) {
        g_pending = true;
        ++argv, --argc;
    }
    if (argc != 2) {
        std::fprintf(stderr, "usage: make_malformed_corpus [--pending] OUTDIR\n");
        return 2;
    }
    g_out = argv[1];
    std::error_code ec;
    fs::create_directories(g_out, ec);

    // ---- not JSON at all / JSON syntax -------------------------------------------------------
    writeText("empty.gltf", "");
    {
        std::vector<unsigned char> junk;
        uint32_t x = 0x1234567u; // fixed xorshift: the same bytes on every run
        for (int i = 0; i < 64; ++i) {
            x ^= x << 13, x ^= x >> 17, x ^= x << 5;
            junk.push_back(static_cast<unsigned char>(0x80 | (x & 0x7F))); // no ASCII: never JSON
        }
        junk[0] = 0x01; // a control byte first: the JSON error quotes it as <U+0001>, not raw
        writeBytes("garbage.gltf", junk);
        writeBytes("garbage.glb", junk);
    }
    writeText("json_trailing_comma.gltf", "{\"asset\": {\"version\": \"2.0\"},}\n");
    writeText("json_unclosed_object.gltf", "{\"asset\": {\"version\": \"2.0\"}\n");
    writeText("json_unterminated_string.gltf", "{\"asset\": {\"version\": \"2.0}}\n");
    writeText("json_bad_literal.gltf", "{\"asset\": {\"version\": \"2.0\"}, \"scene\": tru}\n");
    writeText("json_single_quotes.gltf", "{'asset': {'version': '2.0'}}\n");
    writeText("json_comment.gltf", "// a comment\n{\"asset\": {\"version\": \"2.0\"}}\n");
    writeText("json_deep_nesting.gltf", "{\"asset\": {\"version\": \"2.0\"}, \"extras\": " + std::string(200, '[') +
                                            std::string(200, ']') + "}\n");

    // ---- wrong root / asset -------------------------------------------------------------------
    writeText("root_array.gltf", "[{\"asset\": {\"version\": \"2.0\"}}]\n");
    writeText("root_string.gltf", "\"glTF\"\n");
    writeText("missing_asset.gltf", "{\"scenes\": []}\n");
    {
        json doc = triangle();
        doc["extensionsRequired"] = {"KHR_draco_mesh_compression"};
        doc["extensionsUsed"] = {"KHR_draco_mesh_compression"};
        writeJson("unsupported_required_extension.gltf", doc);
    }

    // ---- buffers ------------------------------------------------------------------------------
    {
        json doc = triangle();
        doc["buffers"][0].erase("uri");
        writeJson("buffer_no_uri.gltf", doc);
        writeJson("buffer_missing_bin.gltf", triangle("missing.bin"));
        std::vector<unsigned char> pos = trianglePositions();
        writeBytes("buffer_short.bin", std::vector<unsigned char>(pos.begin(), pos.begin() + 20));
        writeJson("buffer_short.gltf", triangle("buffer_short.bin"));
        std::vector<unsigned char> longer = pos;
        longer.resize(48, 0);
        writeBytes("buffer_long.bin", longer);
        writeJson("buffer_long.gltf", triangle("buffer_long.bin"));
        writeJson("buffer_uri_parent.gltf", triangle("../outside.bin"));
        writeJson("buffer_uri_absolute.gltf", triangle("/etc/passwd"));
        writeJson("buffer_uri_scheme.gltf", triangle("https://example.com/triangle.bin"));
        writeJson("buffer_uri_bad_escape.gltf", triangle("tri%2.bin"));
        writeJson("buffer_data_uri_media_type.gltf", triangle("data:application/zip;base64," + base64(pos)));
    }
    {
        json doc = triangle();
        doc["bufferViews"][0]["buffer"] = 3;
        writeJson("bufferview_buffer_missing.gltf", doc);
        doc = triangle();
        doc["bufferViews"][0]["byteOffset"] = 24;
        writeJson("bufferview_out_of_range.gltf", doc);
        doc = triangle();
        doc["bufferViews"][0]["byteStride"] = 8;
        writeJson("bytestride_too_small.gltf", doc);
    }

    // ---- accessors ----------------------------------------------------------------------------
    {
        json doc = triangle();
        doc["accessors"][0]["count"] = 4;
        writeJson("accessor_out_of_range.gltf", doc);
        doc = triangle();
        doc["accessors"][0]["byteOffset"] = 4;
        writeJson("accessor_offset_out_of_range.gltf", doc);
        doc = triangle();
        doc["accessors"][0]["bufferView"] = 7;
        writeJson("accessor_bufferview_missing.gltf", doc);
        doc = triangle();
        doc["meshes"][0]["primitives"][0]["attributes"]["POSITION"] = 9;
        writeJson("position_accessor_missing.gltf", doc);
        doc = triangle();
        doc["accessors"][0]["componentType"] = 5124; // INT: in tinygltf's range, not glTF 2.0
        writeJson("componenttype_int.gltf", doc);
        doc = triangle();
        doc["accessors"][0]["componentType"] = 1234;
        writeJson("componenttype_invalid.gltf", doc);
        doc = triangle();
        doc["accessors"][0]["componentType"] = 5123; // UNSIGNED_SHORT positions
        writeJson("position_componenttype_ushort.gltf", doc);
        doc = triangle();
        doc["accessors"][0]["type"] = "VEC2";
        writeJson("position_type_vec2.gltf", doc);
        doc = triangle();
        doc["accessors"][0]["type"] = "VEC7";
        writeJson("accessor_type_invalid.gltf", doc);
        doc = triangle();
        doc["accessors"][0]["count"] = 4294967296ull;
        writeJson("accessor_count_huge.gltf", doc);
        doc = triangle();
        doc["accessors"][0].erase("bufferView");
        doc["accessors"][0]["count"] = 100000000;
        writeJson("accessor_unbacked_count_huge.gltf", doc);
    }
    {
        std::vector<unsigned char> nan = trianglePositions(std::numeric_limits<float>::quiet_NaN(), true);
        writeJson("position_nan.gltf", triangle(dataUri(nan)));
        std::vector<unsigned char> inf = trianglePositions(std::numeric_limits<float>::infinity(), true);
        writeJson("position_inf.gltf", triangle(dataUri(inf)));
        json doc = triangle();
        doc["nodes"][0]["scale"] = {1e300, 1e300, 1e300};
        writeJson("node_scale_overflow.gltf", doc);
    }

    // ---- indices ------------------------------------------------------------------------------
    {
        std::vector<unsigned char> idx;
        for (uint16_t i : {0, 1, 5}) append(idx, i);
        idx.push_back(0), idx.push_back(0);
        writeJson("index_out_of_range.gltf", indexedTriangle(idx, 5123, 3));
        std::vector<unsigned char> fidx;
        for (float f : {0.0f, 1.0f, 2.0f}) append(fidx, f);
        writeJson("index_float.gltf", indexedTriangle(fidx, 5126, 3));
        std::vector<unsigned char> ok;
        for (uint16_t i : {0, 1, 2}) append(ok, i);
        ok.push_back(0), ok.push_back(0);
        json doc = indexedTriangle(ok, 5123, 3);
        doc["accessors"][1]["type"] = "VEC3";
        writeJson("index_type_vec3.gltf", doc);
    }

    // ---- sparse -------------------------------------------------------------------------------
    {
        // positions, then sparse indices (one uint16 + pad), then sparse values (one VEC3 float).
        std::vector<unsigned char> b = trianglePositions();
        append(b, uint16_t(7));
        append(b, uint16_t(0));
        for (float f : {0.5f, 0.5f, 0.0f}) append(b, f);
        json doc = triangle(dataUri(b), b.size());
        doc["bufferViews"].push_back({{"buffer", 0}, {"byteOffset", 36}, {"byteLength", 4}});
        doc["bufferViews"].push_back({{"buffer", 0}, {"byteOffset", 40}, {"byteLength", 12}});
        doc["accessors"][0]["sparse"] = {{"count", 1},
                                         {"indices", {{"bufferView", 1}, {"componentType", 5123}}},
                                         {"values", {{"bufferView", 2}}}};
        writeJson("sparse_index_out_of_range.gltf", doc);
        doc["accessors"][0]["sparse"]["count"] = 5;
        writeJson("sparse_count_too_large.gltf", doc);
    }

    // ---- node tree / references ---------------------------------------------------------------
    {
        json doc = triangle();
        doc["nodes"] = json::array({{{"mesh", 0}, {"children", {1}}}, {{"children", {0}}}});
        writeJson("node_cycle.gltf", doc);
        doc = triangle();
        doc["nodes"][0]["children"] = {0};
        writeJson("node_self_child.gltf", doc);
        doc = triangle();
        doc["scenes"][0]["nodes"] = {4};
        writeJson("scene_node_out_of_range.gltf", doc);
        doc = triangle();
        doc["nodes"][0]["children"] = {2};
        writeJson("child_node_out_of_range.gltf", doc);
        doc = triangle();
        doc["nodes"][0]["mesh"] = 3;
        writeJson("mesh_out_of_range.gltf", doc);
        doc = triangle();
        doc["scene"] = 2;
        writeJson("scene_out_of_range.gltf", doc);
        doc = triangle();
        doc["meshes"][0]["primitives"][0]["material"] = 1;
        writeJson("material_out_of_range.gltf", doc);
        doc = triangle();
        doc["meshes"][0]["primitives"][0]["mode"] = 9;
        writeJson("primitive_mode_invalid.gltf", doc);
        doc = triangle();
        doc["nodes"][0]["rotation"] = {0, 0, 0, 0};
        writeJson("node_rotation_zero.gltf", doc);
    }

    // ---- GLB container ------------------------------------------------------------------------
    {
        std::vector<unsigned char> good = triangleGlb();
        std::vector<unsigned char> b = good;
        std::memcpy(b.data(), "gLTF", 4);
        writeBytes("glb_bad_magic.glb", b);
        b = good;
        setU32(b, 4, 1);
        writeBytes("glb_bad_version.glb", b);
        b = good;
        setU32(b, 8, uint32_t(good.size() + 100));
        writeBytes("glb_length_too_big.glb", b);
        b = good;
        b.resize(good.size() - 16); // cut into the BIN chunk, header length left as it was
        writeBytes("glb_truncated.glb", b);
        b = good;
        setU32(b, 16, 0x4E4F5358); // "XSON"
        writeBytes("glb_first_chunk_not_json.glb", b);
        b = good;
        setU32(b, 12, uint32_t(good.size()));
        writeBytes("glb_json_chunk_too_long.glb", b);
        b = good;
        {
            uint32_t jsonLength;
            std::memcpy(&jsonLength, b.data() + 12, 4);
            setU32(b, 20 + jsonLength, 4096); // BIN chunk length
        }
        writeBytes("glb_bin_chunk_too_long.glb", b);
        b.assign(good.begin(), good.begin() + 12);
        writeBytes("glb_too_short.glb", b);
    }

    // ---- pending: the importer's answer is wrong or vague (see README.md); --pending only -----
    if (g_pending) {
        json doc = triangle();
        doc["asset"]["version"] = "1.0"; // accepted (exit 0): the version is never checked
        writeJson("unsupported_version.gltf", doc);
        doc = triangle();
        doc["bufferViews"][0]["byteOffset"] = -4; // accepted (exit 0): read as offset 0
        writeJson("bufferview_offset_negative.gltf", doc);
        doc = triangle();
        doc["accessors"][0]["count"] = -3; // "'count' property is not a positive integer." (which object?)
        writeJson("accessor_count_negative.gltf", doc);
        doc = triangle(dataUri(trianglePositions()), 48); // "Failed to decode 'uri' : data:..." (it decoded: 36 != 48)
        writeJson("buffer_data_uri_short.gltf", doc);
        doc = triangle();
        doc["buffers"][0]["uri"] = "data:text/plain;base64," + base64(trianglePositions()); // accepted (exit 0)
        writeJson("buffer_data_uri_text_plain.gltf", doc);
    }

    // ---- valid, with a warning (not malformed) ------------------------------------------------
    {
        json doc = triangle();
        doc["meshes"][0]["primitives"][0]["mode"] = 0;
        doc["meshes"][0]["primitives"].push_back({{"attributes", {{"POSITION", 0}}}}); // and a triangle to draw
        writeJson("valid_points_warning.gltf", doc);
    }

    // ---- properties of the wrong JSON type (tinygltf drops them silently) ----------------------
    auto typeCase = [](const char* name, auto edit) {
        json doc = triangle();
        edit(doc);
        writeJson(name, doc);
    };
    typeCase("type_indices_string.gltf", [](json& d) { d["meshes"][0]["primitives"][0]["indices"] = "0"; });
    typeCase("type_accessors_object.gltf", [](json& d) { d["accessors"] = d["accessors"][0]; });
    typeCase("type_translation_short.gltf", [](json& d) { d["nodes"][0]["translation"] = {1, 2}; });
    typeCase("type_base_color_string.gltf", [](json& d) {
        d["materials"] = json::array({{{"pbrMetallicRoughness", {{"baseColorFactor", "red"}}}}});
        d["meshes"][0]["primitives"][0]["material"] = 0;
    });
    typeCase("type_attribute_negative.gltf", [](json& d) { d["meshes"][0]["primitives"][0]["attributes"]["POSITION"] = -1; });
    typeCase("type_double_sided_string.gltf", [](json& d) { d["materials"] = json::array({{{"doubleSided", "yes"}}}); });
    typeCase("type_scene_float.gltf", [](json& d) { d["scene"] = 0.5; });
    typeCase("type_light_intensity_string.gltf", [](json& d) {
        d["extensionsUsed"] = {"KHR_lights_punctual"};
        d["extensions"] = {{"KHR_lights_punctual", {{"lights", json::array({{{"type", "point"}, {"intensity", "bright"}}})}}}};
    });
    // Not glTF at all: an OBJ file under a .gltf name.
    writeText("not_gltf_obj.gltf", "# an OBJ file\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
    // Valid files with nothing to draw: one warning line each.
    writeJson("valid_no_meshes.gltf", json{{"asset", {{"version", "2.0"}}}});
    typeCase("valid_no_nodes.gltf", [](json& d) {
        d.erase("nodes");
        d.erase("scenes");
        d.erase("scene");
    });

    std::printf("make_malformed_corpus: wrote %d files to %s\n", g_written, g_out.string().c_str());
    return 0;
}
