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
// same bytes on every run. assets/README.md describes each file.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <functional>
#include <map>
#include <string>
#include <vector>
#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>
#include <nlohmann/json.hpp>

#define STB_IMAGE_WRITE_STATIC
#define STB_IMAGE_WRITE_IMPLEMENTATION
#if defined(__GNUC__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wunused-function"
#pragma GCC diagnostic ignored "-Wmissing-field-initializers"
#pragma GCC diagnostic ignored "-Wshadow"
#endif
#include <stb_image_write.h>
#if defined(__GNUC__)
#pragma GCC diagnostic pop
#endif

using nlohmann::json;

namespace {

constexpr double kPi = 3.14159265358979323846;

// glTF enums.
constexpr int kFloat = 5126, kUnsignedByte = 5121, kUnsignedShort = 5123, kUnsignedInt = 5125;
constexpr int kArrayBuffer = 34962, kElementArrayBuffer = 34963;
constexpr int kNearest = 9728, kLinear = 9729, kLinearMipmapLinear = 9987;
constexpr int kRepeat = 10497, kClampToEdge = 33071, kMirroredRepeat = 33648;

std::string base64(const std::vector<uint8_t>& bytes) {
    static const char* digits = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    std::string out;
    for (size_t i = 0; i < bytes.size(); i += 3) {
        uint32_t chunk = uint32_t(bytes[i]) << 16;
        if (i + 1 < bytes.size()) chunk |= uint32_t(bytes[i + 1]) << 8;
        if (i + 2 < bytes.size()) chunk |= bytes[i + 2];
        for (size_t k = 0; k < 4; ++k) out += i + k <= bytes.size() ? digits[(chunk >> (18 - 6 * k)) & 63] : '=';
    }
    return out;
}

json dvec(glm::dvec3 v) { return json::array({v.x, v.y, v.z}); }

// The rotation whose -Z looks from `eye` at `target` with +Y as close to `up` as it goes, as a
// glTF quaternion [x, y, z, w]. Used for cameras, spot and directional lights.
json lookRotation(glm::dvec3 eye, glm::dvec3 target, glm::dvec3 up = {0, 1, 0}) {
    glm::dvec3 f = glm::normalize(target - eye);
    glm::dvec3 r = glm::normalize(glm::cross(f, up));
    glm::dvec3 u = glm::cross(r, f);
    glm::dmat3 m(r, u, -f); // columns: local X, Y, Z in world space
    glm::dquat q = glm::normalize(glm::quat_cast(m));
    if (q.w < 0) q = -q;
    return json::array({q.x, q.y, q.z, q.w});
}

json axisRotation(glm::dvec3 axis, double angle) {
    glm::dquat q = glm::angleAxis(angle, glm::normalize(axis));
    return json::array({q.x, q.y, q.z, q.w});
}

// ---------------------------------------------------------------------------------------------
// Geometry: triangle lists with optional per-vertex attributes (all-or-nothing per mesh).

struct MeshData {
    std::vector<glm::vec3> positions, normals;
    std::vector<glm::vec2> uvs;
    std::vector<glm::vec4> colors;
    std::vector<uint32_t> indices;

    uint32_t vertex(glm::vec3 p, glm::vec3 n) {
        positions.push_back(p);
        normals.push_back(n);
        return uint32_t(positions.size() - 1);
    }
};

// A planar quad a b c d, counter-clockwise seen from its front: its own four vertices with the
// flat normal and the given uvs; two triangles (a b c) and (a c d).
using QuadUv = std::array<glm::vec2, 4>;
void addQuad(MeshData& m, glm::vec3 a, glm::vec3 b, glm::vec3 c, glm::vec3 d, glm::vec4 colour = glm::vec4(1),
             QuadUv uv = {{{0, 0}, {1, 0}, {1, 1}, {0, 1}}}) {
    glm::vec3 n = glm::normalize(glm::cross(b - a, d - a));
    uint32_t base = uint32_t(m.positions.size());
    const glm::vec3 corners[4] = {a, b, c, d};
    for (int k = 0; k < 4; ++k) {
        m.vertex(corners[k], n);
        m.uvs.push_back(uv[size_t(k)]);
        m.colors.push_back(colour);
    }
    m.indices.insert(m.indices.end(), {base, base + 1, base + 2, base, base + 2, base + 3});
}

// The corners top-left, bottom-left, bottom-right, top-right (counter-clockwise from the front)
// with the image upright on the front: uv (0,0) top-left, v growing downwards.
const QuadUv kUpright = {{{0, 0}, {0, 1}, {1, 1}, {1, 0}}};

// A w x h panel in the z = 0 plane facing +z, centred at the origin, image upright seen from +z.
void addPanel(MeshData& m, float w, float h) {
    addQuad(m, {-w / 2, h / 2, 0}, {-w / 2, -h / 2, 0}, {w / 2, -h / 2, 0}, {w / 2, h / 2, 0}, glm::vec4(1), kUpright);
}

// Axis-aligned box of half extents h centred at `centre`, faces outwards, each face's image upright
// seen from outside (+y up on the side faces; the top's v runs toward +z, the bottom's toward -z).
// Objects standing on a floor are built with centre.y = h.y, so that their bottom is exactly 0.
void addBox(MeshData& m, glm::vec3 h, glm::vec3 centre = glm::vec3(0)) {
    auto p = [&](float x, float y, float z) { return centre + glm::vec3(x * h.x, y * h.y, z * h.z); };
    const std::array<glm::vec3, 4> faces[6] = {
        // top-left, bottom-left, bottom-right, top-right
        {p(-1, 1, 1), p(-1, -1, 1), p(1, -1, 1), p(1, 1, 1)},     // +z
        {p(1, 1, -1), p(1, -1, -1), p(-1, -1, -1), p(-1, 1, -1)}, // -z
        {p(1, 1, 1), p(1, -1, 1), p(1, -1, -1), p(1, 1, -1)},     // +x
        {p(-1, 1, -1), p(-1, -1, -1), p(-1, -1, 1), p(-1, 1, 1)}, // -x
        {p(-1, 1, -1), p(-1, 1, 1), p(1, 1, 1), p(1, 1, -1)},     // +y
        {p(-1, -1, 1), p(-1, -1, -1), p(1, -1, -1), p(1, -1, 1)}, // -y
    };
    for (const auto& f : faces) addQuad(m, f[0], f[1], f[2], f[3], glm::vec4(1), kUpright);
}

// UV sphere, shared vertices (seam column duplicated, pole vertices per column), smooth normals,
// counter-clockwise from outside; uv: u = longitude / 2pi, v = colatitude / pi.
void addSphere(MeshData& m, glm::vec3 centre, float radius, int slices, int stacks) {
    uint32_t base = uint32_t(m.positions.size());
    for (int i = 0; i <= stacks; ++i) {
        double theta = kPi * i / stacks;
        for (int j = 0; j <= slices; ++j) {
            double phi = 2.0 * kPi * j / slices;
            glm::vec3 n(float(std::sin(theta) * std::cos(phi)), float(std::cos(theta)),
                        float(-std::sin(theta) * std::sin(phi)));
            if (i == 0 || i == stacks) n = glm::vec3(0.0f, i == 0 ? 1.0f : -1.0f, 0.0f);
            m.vertex(centre + radius * n, n);
            m.uvs.push_back({float(j) / float(slices), float(i) / float(stacks)});
            m.colors.push_back(glm::vec4(1));
        }
    }
    auto at = [&](int i, int j) { return base + uint32_t(i * (slices + 1) + j); };
    for (int i = 0; i < stacks; ++i)
        for (int j = 0; j < slices; ++j) {
            uint32_t a = at(i, j), b = at(i + 1, j), c = at(i + 1, j + 1), d = at(i, j + 1);
            if (i != 0) m.indices.insert(m.indices.end(), {a, b, d});
            if (i != stacks - 1) m.indices.insert(m.indices.end(), {d, b, c});
        }
}

// Horizontal checker of n x n cells over [-half, half]^2 at height y, facing +y: `pick` chooses
// each cell's mesh (one per material) and vertex colour.
void addChecker(float half, int n, float y, const std::function<void(MeshData*&, glm::vec4&, int, int)>& pick) {
    float cell = 2.0f * half / float(n);
    for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
            float x0 = -half + cell * float(i), z0 = -half + cell * float(j);
            MeshData* target = nullptr;
            glm::vec4 colour(1);
            pick(target, colour, i, j);
            addQuad(*target, {x0, y, z0 + cell}, {x0 + cell, y, z0 + cell}, {x0 + cell, y, z0}, {x0, y, z0}, colour);
        }
}

// ---------------------------------------------------------------------------------------------
// Images.

struct Rgba {
    uint8_t r, g, b, a;
};

struct Picture {
    int width, height;
    std::vector<Rgba> texels; // row 0 is the top row (uv v = 0)
};

uint8_t unorm(double x) { return uint8_t(std::lround(std::clamp(x, 0.0, 1.0) * 255.0)); }

std::vector<uint8_t> encodePng(const Picture& pic) {
    std::vector<uint8_t> png;
    auto sink = [](void* context, void* data, int size) {
        auto* out = static_cast<std::vector<uint8_t>*>(context);
        out->insert(out->end(), static_cast<uint8_t*>(data), static_cast<uint8_t*>(data) + size);
    };
    if (!stbi_write_png_to_func(sink, &png, pic.width, pic.height, 4, pic.texels.data(), pic.width * 4)) {
        std::fprintf(stderr, "make_shading_scenes: PNG encoding failed\n");
        std::exit(1);
    }
    return png;
}

// 32 x 32: a checker of 8-pixel cells, orange cells opaque (a darker 1-pixel rim), the others
// holes (alpha 0). Sampled NEAREST, so the hole edges stay sharp. Transparent texels keep the rim
// colour, so that filtering (mipmaps) never darkens the edges toward black.
Picture checkerHoles() {
    Picture p{32, 32, {}};
    for (int y = 0; y < 32; ++y)
        for (int x = 0; x < 32; ++x) {
            int cx = x / 8, cy = y / 8;
            bool solid = (cx + cy) % 2 == 0;
            bool rim = x % 8 == 0 || x % 8 == 7 || y % 8 == 0 || y % 8 == 7;
            Rgba t = rim ? Rgba{150, 60, 20, 255} : Rgba{240, 140, 40, 255};
            if (!solid) t = Rgba{150, 60, 20, 0};
            p.texels.push_back(t);
        }
    return p;
}

// 64 x 64: a leaf, alpha 1 inside a pointed ellipse along the diagonal (a darker midrib and side
// veins), alpha 0 outside and in three round holes (bites); transparent texels are leaf green.
Picture leaf() {
    Picture p{64, 64, {}};
    const double c = 31.5;
    for (int y = 0; y < 64; ++y)
        for (int x = 0; x < 64; ++x) {
            // Leaf frame: s along the diagonal from bottom-left (stem) to top-right (tip), t across.
            double dx = x - c, dy = c - y; // y up
            double s = (dx + dy) / std::sqrt(2.0), t = (dx - dy) / std::sqrt(2.0);
            double halfLength = 29.0, along = s / halfLength; // -1 stem .. +1 tip
            double width = along > -1.0 && along < 1.0 ? 14.0 * std::pow(1.0 - along * along, 0.8) : 0.0;
            bool inside = std::abs(t) < width;
            bool stem = s < -halfLength + 2.0 && s > -halfLength - 6.0 && std::abs(t) < 1.2;
            const double holes[3][3] = {{8.0, 5.0, 3.2}, {-6.0, -6.5, 2.6}, {16.0, -3.0, 2.2}}; // s, t, r
            for (const auto& h : holes)
                if ((s - h[0]) * (s - h[0]) + (t - h[1]) * (t - h[1]) < h[2] * h[2]) inside = false;
            bool midrib = std::abs(t) < 0.9;
            bool vein = false;
            for (int k = -3; k <= 3; ++k) {
                double s0 = 7.0 * k; // veins leave the midrib at s0 and run toward the tip at 45 degrees
                if (std::abs((s - s0) - std::abs(t)) < 0.7 && std::abs(t) < width - 1.5) vein = true;
            }
            Rgba col{unorm(0.22), unorm(0.55), unorm(0.16), 0};
            if (inside || stem) {
                double shade = 0.75 + 0.25 * (along * 0.5 + 0.5);
                col = Rgba{unorm(0.25 * shade), unorm(0.62 * shade), unorm(0.18 * shade), 255};
                if (midrib || vein || stem) col = Rgba{unorm(0.50), unorm(0.66), unorm(0.22), 255};
            }
            p.texels.push_back(col);
        }
    return p;
}

// 32 x 32, opaque, deliberately asymmetric so that mirroring and rotation show: a horizontal
// gradient (dark blue at u = 0 to light cyan at u = 1) with a yellow letter F near the top left
// and a red dot in the bottom-right corner.
Picture letterF() {
    Picture p{32, 32, {}};
    for (int y = 0; y < 32; ++y)
        for (int x = 0; x < 32; ++x) {
            double f = (x + 0.5) / 32.0;
            Rgba col{unorm(0.08 + 0.5 * f), unorm(0.15 + 0.7 * f), unorm(0.55 + 0.4 * f), 255};
            bool stemBar = x >= 5 && x < 10 && y >= 4 && y < 28;
            bool topBar = x >= 5 && x < 24 && y >= 4 && y < 9;
            bool midBar = x >= 5 && x < 19 && y >= 14 && y < 19;
            if (stemBar || topBar || midBar) col = Rgba{250, 205, 30, 255};
            if ((x - 26) * (x - 26) + (y - 26) * (y - 26) <= 9) col = Rgba{220, 30, 30, 255};
            p.texels.push_back(col);
        }
    return p;
}

// ---------------------------------------------------------------------------------------------
// A glTF document being written: one buffer, one bufferView per accessor (4-byte aligned).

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

json pointLight(const char* name, glm::dvec3 colour, double candela) {
    return {{"name", name}, {"type", "point"}, {"color", dvec(colour)}, {"intensity", candela}};
}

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

// ---------------------------------------------------------------------------------------------
// The material-layer and transparency scenes (docs/shading.md "Material layers", "Shadow rays").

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
