// The property types of the glTF 2.0 schema (https://registry.khronos.org/glTF/specs/2.0/,
// schema/*.schema.json) for the properties Canopy reads, and of the extensions it reads
// (KHR_lights_punctual, KHR_materials_transmission, KHR_materials_ior,
// KHR_materials_emissive_strength, KHR_texture_transform). Properties Canopy never reads (extras,
// other extensions, names of things it does not name) are not checked.
#include "gltf_schema.h"
#include <cmath>
#include <initializer_list>
#include <memory>
#include <utility>
#include <vector>
#include <tiny_gltf.h>
#include "gltf_source.h"
#include "scene.h"

namespace canopy::gltf {
namespace {

using json = nlohmann::json;

enum class Kind { Object, Map, Array, Index, Integer, Number, String, Bool };

/// One schema node: an object's known fields, a map's values, an array's items (of a fixed length
/// where `length` > 0), or a leaf type.
struct Type {
    Kind kind;
    std::vector<std::pair<const char*, std::shared_ptr<const Type>>> fields;
    std::shared_ptr<const Type> items;
    size_t length = 0;
};
using T = std::shared_ptr<const Type>;

T leaf(Kind k) { return std::make_shared<Type>(Type{k, {}, nullptr, 0}); }
T object(std::initializer_list<std::pair<const char*, T>> fields) { return std::make_shared<Type>(Type{Kind::Object, fields, nullptr, 0}); }
T map(T values) { return std::make_shared<Type>(Type{Kind::Map, {}, std::move(values), 0}); }
T array(T items, size_t length = 0) { return std::make_shared<Type>(Type{Kind::Array, {}, std::move(items), length}); }

T makeSchema() {
    const T index = leaf(Kind::Index), integer = leaf(Kind::Integer), number = leaf(Kind::Number),
            string = leaf(Kind::String), boolean = leaf(Kind::Bool);
    const T numbers = array(number), vec2 = array(number, 2), vec3 = array(number, 3), vec4 = array(number, 4);
    const T textureInfo = object({{"index", index},
                                  {"texCoord", integer},
                                  {"scale", number},
                                  {"strength", number},
                                  {"extensions", object({{"KHR_texture_transform", object({{"offset", vec2},
                                                                                           {"rotation", number},
                                                                                           {"scale", vec2},
                                                                                           {"texCoord", integer}})}})}});
    const T material = object(
        {{"name", string},
         {"pbrMetallicRoughness", object({{"baseColorFactor", vec4},
                                          {"baseColorTexture", textureInfo},
                                          {"metallicFactor", number},
                                          {"roughnessFactor", number},
                                          {"metallicRoughnessTexture", textureInfo}})},
         {"normalTexture", textureInfo},
         {"occlusionTexture", textureInfo},
         {"emissiveTexture", textureInfo},
         {"emissiveFactor", vec3},
         {"alphaMode", string},
         {"alphaCutoff", number},
         {"doubleSided", boolean},
         {"extensions", object({{"KHR_materials_transmission", object({{"transmissionFactor", number},
                                                                       {"transmissionTexture", textureInfo}})},
                                {"KHR_materials_ior", object({{"ior", number}})},
                                {"KHR_materials_emissive_strength", object({{"emissiveStrength", number}})}})}});
    const T primitive = object({{"attributes", map(index)},
                                {"indices", index},
                                {"material", index},
                                {"mode", integer},
                                {"targets", array(map(index))}});
    const T sparse = object({{"count", integer},
                             {"indices", object({{"bufferView", index}, {"byteOffset", integer}, {"componentType", integer}})},
                             {"values", object({{"bufferView", index}, {"byteOffset", integer}})}});
    const T light = object({{"name", string},
                            {"type", string},
                            {"color", vec3},
                            {"intensity", number},
                            {"range", number},
                            {"spot", object({{"innerConeAngle", number}, {"outerConeAngle", number}})}});
    return object({
        {"extensionsUsed", array(string)},
        {"extensionsRequired", array(string)},
        {"scene", index},
        {"scenes", array(object({{"name", string}, {"nodes", array(index)}}))},
        {"nodes", array(object({{"name", string},
                                {"children", array(index)},
                                {"mesh", index},
                                {"camera", index},
                                {"skin", index},
                                {"matrix", array(number, 16)},
                                {"translation", vec3},
                                {"rotation", vec4},
                                {"scale", vec3},
                                {"weights", numbers},
                                {"extensions", object({{"KHR_lights_punctual", object({{"light", index}})}})}}))},
        {"meshes", array(object({{"name", string}, {"primitives", array(primitive)}, {"weights", numbers}}))},
        {"accessors", array(object({{"bufferView", index},
                                    {"byteOffset", integer},
                                    {"componentType", integer},
                                    {"normalized", boolean},
                                    {"count", integer},
                                    {"type", string},
                                    {"max", numbers},
                                    {"min", numbers},
                                    {"sparse", sparse}}))},
        {"bufferViews", array(object({{"buffer", index},
                                      {"byteOffset", integer},
                                      {"byteLength", integer},
                                      {"byteStride", integer},
                                      {"target", integer}}))},
        {"buffers", array(object({{"uri", string}, {"byteLength", integer}}))},
        {"materials", array(material)},
        {"textures", array(object({{"sampler", index}, {"source", index}}))},
        {"images", array(object({{"uri", string}, {"mimeType", string}, {"bufferView", index}}))},
        {"samplers", array(object({{"magFilter", integer}, {"minFilter", integer}, {"wrapS", integer}, {"wrapT", integer}}))},
        {"cameras", array(object({{"name", string},
                                  {"type", string},
                                  {"perspective", object({{"aspectRatio", number}, {"yfov", number}, {"zfar", number}, {"znear", number}})},
                                  {"orthographic", object({{"xmag", number}, {"ymag", number}, {"zfar", number}, {"znear", number}})}}))},
        {"skins", array(object({{"name", string}, {"inverseBindMatrices", index}, {"skeleton", index}, {"joints", array(index)}}))},
        {"animations", array(object({{"name", string},
                                     {"channels", array(object({{"sampler", index},
                                                                {"target", object({{"node", index}, {"path", string}})}}))},
                                     {"samplers", array(object({{"input", index}, {"output", index}, {"interpolation", string}}))}}))},
        {"extensions", object({{"KHR_lights_punctual", object({{"lights", array(light)}})}})},
    });
}

const Type& schema() {
    static const T root = makeSchema();
    return *root;
}

// A JSON pointer's reference token (RFC 6901: '~' as ~0, '/' as ~1).
std::string token(const std::string& key) {
    std::string out;
    for (char c : key) out += c == '~' ? std::string("~0") : c == '/' ? std::string("~1") : std::string(1, c);
    return out;
}

bool isIntegral(const json& v) {
    if (v.is_number_integer()) return true; // unsigned too
    if (!v.is_number_float()) return false;
    double x = v.get<double>();
    return std::isfinite(x) && x == std::floor(x); // 2.0 is an integer in JSON Schema
}

std::string got(const json& v) {
    switch (v.type()) {
    case json::value_t::null: return "null";
    case json::value_t::boolean: return "a boolean";
    case json::value_t::string: return "a string";
    case json::value_t::array: return "an array";
    case json::value_t::object: return "an object";
    case json::value_t::number_integer:
    case json::value_t::number_unsigned: return v.is_number_integer() && v.get<int64_t>() < 0 ? "the negative integer " + v.dump() : "an integer";
    case json::value_t::number_float: return "the number " + v.dump();
    default: return "a " + std::string(v.type_name());
    }
}

const char* expected(const Type& t) {
    switch (t.kind) {
    case Kind::Object:
    case Kind::Map: return "an object";
    case Kind::Array: return "an array";
    case Kind::Index: return "an integer index";
    case Kind::Integer: return "an integer";
    case Kind::Number: return "a number";
    case Kind::String: return "a string";
    case Kind::Bool: return "a boolean";
    }
    return "";
}

void check(const std::string& file, const json& v, const Type& t, const std::string& path) {
    auto wrong = [&] { fail(file, (path.empty() ? "/" : path) + ": expected " + expected(t) + ", got " + got(v)); };
    switch (t.kind) {
    case Kind::Object:
        if (!v.is_object()) wrong();
        for (const auto& [name, type] : t.fields)
            if (auto it = v.find(name); it != v.end()) check(file, *it, *type, path + "/" + token(name));
        return;
    case Kind::Map:
        if (!v.is_object()) wrong();
        for (auto it = v.begin(); it != v.end(); ++it) check(file, it.value(), *t.items, path + "/" + token(it.key()));
        return;
    case Kind::Array:
        if (!v.is_array()) wrong();
        if (t.length && v.size() != t.length)
            fail(file, path + ": expected an array of " + std::to_string(t.length) + " " +
                           (t.items->kind == Kind::Number ? "numbers" : "items") + ", got " + std::to_string(v.size()));
        for (size_t i = 0; i < v.size(); ++i) check(file, v[i], *t.items, path + "/" + std::to_string(i));
        return;
    case Kind::Index:
        if (!isIntegral(v) || v.get<double>() < 0.0) wrong();
        return;
    case Kind::Integer:
        if (!isIntegral(v)) wrong();
        return;
    case Kind::Number:
        if (!v.is_number()) wrong();
        return;
    case Kind::String:
        if (!v.is_string()) wrong();
        return;
    case Kind::Bool:
        if (!v.is_boolean()) wrong();
        return;
    }
}

} // namespace

void checkSchemaTypes(const std::string& file, const json& doc) { check(file, doc, schema(), ""); }

std::string nothingToDrawWarning(const std::string& file, const tinygltf::Model& model, const Scene& scene) {
    if (!scene.triangles.empty()) return "";
    std::string why;
    if (model.meshes.empty()) why = "the file has no meshes";
    else if (model.nodes.empty()) why = "the file has no nodes: its meshes are placed nowhere";
    else if (model.scenes.empty()) why = "the file has no scene, and no root node holds a mesh with triangles";
    else why = "the scene's nodes hold no mesh with triangles";
    return file + ": nothing to draw: " + why + " (the image is the sky alone)";
}

} // namespace canopy::gltf
