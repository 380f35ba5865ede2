// A glTF document that make_shading_scenes writes: one buffer, one bufferView per accessor
// (4-byte aligned), the extensions it uses, and the JSON helpers and glTF enums of its scenes.
#pragma once
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>
#include <glm/glm.hpp>
#include <nlohmann/json.hpp>
#include "meshes.h"
#include "pictures.h"

namespace shading_scenes {

using nlohmann::json;

constexpr double kPi = 3.14159265358979323846;

// glTF enums.
constexpr int kFloat = 5126, kUnsignedByte = 5121, kUnsignedShort = 5123, kUnsignedInt = 5125;
constexpr int kArrayBuffer = 34962, kElementArrayBuffer = 34963;
constexpr int kNearest = 9728, kLinear = 9729, kLinearMipmapLinear = 9987;
constexpr int kRepeat = 10497, kClampToEdge = 33071, kMirroredRepeat = 33648;

std::string base64(const std::vector<uint8_t>& bytes);

json dvec(glm::dvec3 v);

// The rotation whose -Z looks from `eye` at `target` with +Y as close to `up` as it goes, as a
// glTF quaternion [x, y, z, w]. Used for cameras, spot and directional lights.
json lookRotation(glm::dvec3 eye, glm::dvec3 target, glm::dvec3 up = {0, 1, 0});

json axisRotation(glm::dvec3 axis, double angle);

class Gltf {
public:
    explicit Gltf(const std::string& name) : name_(name) {
        g_["asset"] = {{"version", "2.0"},
                       {"generator", "Canopy tools/make_shading_scenes " + name},
                       {"extras", {{"units", "metres"}}}};
        for (const char* k : {"accessors", "bufferViews", "materials", "meshes", "nodes"}) g_[k] = json::array();
    }

    void use(const std::string& extension) {
        for (const auto& e : used_)
            if (e == extension) return;
        used_.push_back(extension);
    }

    int view(const void* data, size_t bytes, int target, int stride = 0) {
        while (buffer_.size() % 4) buffer_.push_back(0);
        size_t at = buffer_.size();
        buffer_.resize(at + bytes);
        std::memcpy(buffer_.data() + at, data, bytes);
        json v = {{"buffer", 0}, {"byteOffset", at}, {"byteLength", bytes}};
        if (stride) v["byteStride"] = stride;
        if (target) v["target"] = target;
        g_["bufferViews"].push_back(v);
        return int(g_["bufferViews"].size() - 1);
    }

    int accessor(json a) {
        g_["accessors"].push_back(std::move(a));
        return int(g_["accessors"].size() - 1);
    }

    int floats(const float* data, size_t count, int components, const char* type, bool minMax = false) {
        int v = view(data, count * components * sizeof(float), kArrayBuffer);
        json a = {{"bufferView", v}, {"componentType", kFloat}, {"count", count}, {"type", type}};
        if (minMax) {
            json lo = json::array(), hi = json::array();
            for (int c = 0; c < components; ++c) {
                float l = INFINITY, h = -INFINITY;
                for (size_t i = 0; i < count; ++i)
                    l = std::min(l, data[i * components + c]), h = std::max(h, data[i * components + c]);
                lo.push_back(l);
                hi.push_back(h);
            }
            a["min"] = lo;
            a["max"] = hi;
        }
        return accessor(a);
    }

    int indices(const std::vector<uint32_t>& idx, size_t vertexCount) {
        if (vertexCount <= 65535) {
            std::vector<uint16_t> small(idx.begin(), idx.end());
            int v = view(small.data(), small.size() * 2, kElementArrayBuffer);
            return accessor(
                {{"bufferView", v}, {"componentType", kUnsignedShort}, {"count", idx.size()}, {"type", "SCALAR"}});
        }
        int v = view(idx.data(), idx.size() * 4, kElementArrayBuffer);
        return accessor(
            {{"bufferView", v}, {"componentType", kUnsignedInt}, {"count", idx.size()}, {"type", "SCALAR"}});
    }

    enum class Colours { None, FloatVec3, FloatVec4, UByteVec3 };

    // One triangle primitive of m with POSITION, NORMAL, optionally TEXCOORD_0 and COLOR_0.
    json primitive(const MeshData& m, int material, bool uvs = false, Colours colours = Colours::None) {
        json attributes;
        attributes["POSITION"] = floats(&m.positions[0].x, m.positions.size(), 3, "VEC3", true);
        attributes["NORMAL"] = floats(&m.normals[0].x, m.normals.size(), 3, "VEC3");
        if (uvs) attributes["TEXCOORD_0"] = floats(&m.uvs[0].x, m.uvs.size(), 2, "VEC2");
        if (colours == Colours::FloatVec4) {
            attributes["COLOR_0"] = floats(&m.colors[0].x, m.colors.size(), 4, "VEC4");
        } else if (colours == Colours::FloatVec3) {
            std::vector<glm::vec3> rgb;
            for (glm::vec4 c : m.colors) rgb.push_back(glm::vec3(c));
            attributes["COLOR_0"] = floats(&rgb[0].x, rgb.size(), 3, "VEC3");
        } else if (colours == Colours::UByteVec3) {
            // Vertex attribute elements must start on 4-byte boundaries: rgb + one padding byte.
            std::vector<uint8_t> rgbx;
            for (glm::vec4 c : m.colors) rgbx.insert(rgbx.end(), {unorm(c.r), unorm(c.g), unorm(c.b), 0});
            int v = view(rgbx.data(), rgbx.size(), kArrayBuffer, 4);
            attributes["COLOR_0"] = accessor({{"bufferView", v},
                                              {"componentType", kUnsignedByte},
                                              {"normalized", true},
                                              {"count", m.colors.size()},
                                              {"type", "VEC3"}});
        }
        json p = {{"attributes", attributes}, {"indices", indices(m.indices, m.positions.size())}, {"mode", 4}};
        if (material >= 0) p["material"] = material;
        return p;
    }

    int mesh(const std::string& name, json primitives) {
        g_["meshes"].push_back({{"name", name}, {"primitives", std::move(primitives)}});
        return int(g_["meshes"].size() - 1);
    }

    int node(json n) {
        g_["nodes"].push_back(std::move(n));
        return int(g_["nodes"].size() - 1);
    }

    // A node holding a new mesh of one primitive.
    int object(const std::string& name, const MeshData& m, int material, bool uvs = false,
               Colours colours = Colours::None, json transform = json::object()) {
        int mi = mesh(name, json::array({primitive(m, material, uvs, colours)}));
        json n = {{"name", name}, {"mesh", mi}};
        n.update(transform);
        return node(n);
    }

    // Metallic-roughness material; `extra` is merged into the material object.
    int material(const std::string& name, glm::dvec4 base, double metallic, double roughness,
                 json extra = json::object()) {
        json m = {{"name", name},
                  {"pbrMetallicRoughness",
                   {{"baseColorFactor", {base.r, base.g, base.b, base.a}},
                    {"metallicFactor", metallic},
                    {"roughnessFactor", roughness}}}};
        for (auto it = extra.begin(); it != extra.end(); ++it) {
            if (it.key() == "pbrMetallicRoughness")
                m["pbrMetallicRoughness"].update(it.value());
            else
                m[it.key()] = it.value();
        }
        g_["materials"].push_back(m);
        return int(g_["materials"].size() - 1);
    }

    int glass(const std::string& name, double ior) {
        use("KHR_materials_transmission");
        use("KHR_materials_ior");
        return material(
            name, {1, 1, 1, 1}, 0.0, 0.0,
            {{"extensions",
              {{"KHR_materials_transmission", {{"transmissionFactor", 1.0}}}, {"KHR_materials_ior", {{"ior", ior}}}}}});
    }

    int texture(const std::string& name, const Picture& pic, int mag, int min, int wrapS, int wrapT) {
        if (!g_.contains("images")) g_["images"] = g_["samplers"] = g_["textures"] = json::array();
        g_["images"].push_back({{"name", name}, {"uri", "data:image/png;base64," + base64(encodePng(pic))}});
        g_["samplers"].push_back({{"magFilter", mag}, {"minFilter", min}, {"wrapS", wrapS}, {"wrapT", wrapT}});
        int i = int(g_["images"].size() - 1);
        g_["textures"].push_back({{"name", name}, {"sampler", i}, {"source", i}});
        return i;
    }

    int light(json l, json transform) {
        use("KHR_lights_punctual");
        json& lights = g_["extensions"]["KHR_lights_punctual"]["lights"];
        if (lights.is_null()) lights = json::array();
        lights.push_back(l);
        json n = {{"name", l["name"]}, {"extensions", {{"KHR_lights_punctual", {{"light", lights.size() - 1}}}}}};
        n.update(transform);
        return node(n);
    }

    // A light node at `from` whose -Z points at `to` (spot, directional).
    int aimedLight(json l, glm::dvec3 from, glm::dvec3 to) {
        return light(l, {{"translation", dvec(from)}, {"rotation", lookRotation(from, to)}});
    }

    int camera(const std::string& name, glm::dvec3 eye, glm::dvec3 target, double yfovDegrees) {
        if (!g_.contains("cameras")) g_["cameras"] = json::array();
        g_["cameras"].push_back(
            {{"name", name},
             {"type", "perspective"},
             {"perspective", {{"yfov", yfovDegrees * kPi / 180.0}, {"aspectRatio", 1.0}, {"znear", 0.05}}}});
        return node({{"name", name},
                     {"camera", g_["cameras"].size() - 1},
                     {"translation", dvec(eye)},
                     {"rotation", lookRotation(eye, target)}});
    }

    json finish() {
        if (!used_.empty()) g_["extensionsUsed"] = used_;
        g_["buffers"] = {
            {{"byteLength", buffer_.size()}, {"uri", "data:application/octet-stream;base64," + base64(buffer_)}}};
        json nodes = json::array();
        for (size_t i = 0; i < g_["nodes"].size(); ++i) nodes.push_back(i);
        g_["scenes"] = {{{"name", name_}, {"nodes", nodes}}};
        g_["scene"] = 0;
        return g_;
    }

private:
    std::string name_;
    json g_;
    std::vector<uint8_t> buffer_;
    std::vector<std::string> used_;
};

using Colours = Gltf::Colours;

inline json pointLight(const char* name, glm::dvec3 colour, double candela) {
    return {{"name", name}, {"type", "point"}, {"color", dvec(colour)}, {"intensity", candela}};
}

} // namespace shading_scenes
