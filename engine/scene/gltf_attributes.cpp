#include "gltf_attributes.h"
#include <cmath>
#include <map>
#include <set>
#include <glm/gtc/matrix_inverse.hpp>
#include <tiny_gltf.h>
#include "gltf_accessors.h"
#include "gltf_source.h"
#include "tangents.h"

namespace canopy::gltf {

std::array<size_t, 3> triangleCorners(int mode, uint64_t t, bool flip) {
    size_t a, b, c;
    if (mode == TINYGLTF_MODE_TRIANGLE_STRIP) {
        a = t, b = t + 1 + t % 2, c = t + 2 - t % 2;
    } else if (mode == TINYGLTF_MODE_TRIANGLE_FAN) {
        a = t + 1, b = t + 2, c = 0;
    } else {
        a = 3 * t, b = 3 * t + 1, c = 3 * t + 2;
    }
    if (flip) std::swap(b, c);
    return {a, b, c};
}

namespace {

class AttributeReader {
public:
    AttributeReader(const tinygltf::Model& m, const std::string& file, const std::vector<uint32_t>& setsRead, Scene& scene)
        : m_(m), file_(file), setsRead_(setsRead), scene_(scene) {}

    void run(const std::vector<PrimitiveInstance>& instances) {
        bool normals = false, colors = false;
        uint32_t sets = 0;
        for (const auto& inst : instances) {
            normals |= has(inst, "NORMAL");
            colors |= has(inst, "COLOR_0");
        }
        for (const auto& t : scene_.triangles)
            if (t.material < setsRead_.size()) sets |= setsRead_[t.material];
        const size_t n = scene_.triangles.size();
        if (normals) scene_.normals.assign(n, gpu::TriangleNormals{});
        if (sets & 1u) scene_.uv0.assign(n, gpu::TriangleUvs{});
        if (sets & 2u) scene_.uv1.assign(n, gpu::TriangleUvs{});
        if (colors) scene_.colors.assign(n, gpu::TriangleColors{glm::vec4(1.0f), glm::vec4(1.0f), glm::vec4(1.0f)});
        for (const auto& inst : instances) {
            if (normals) fillNormals(inst);
            if (sets & 1u) fillUvs(inst, 0, scene_.uv0);
            if (sets & 2u) fillUvs(inst, 1, scene_.uv1);
            if (colors) fillColors(inst);
        }
    }

private:
    const tinygltf::Model& m_;
    const std::string& file_;
    const std::vector<uint32_t>& setsRead_;
    Scene& scene_;
    // Decoded accessors by (accessor, POSITION count), shared by the instances that reuse them.
    std::map<std::pair<int, size_t>, std::vector<glm::vec3>> normals_;
    std::map<std::pair<int, size_t>, std::vector<glm::vec2>> uvs_;
    std::map<std::pair<int, size_t>, std::vector<glm::vec4>> colors_;
    std::set<std::pair<int, size_t>> warned_;

    const tinygltf::Primitive& primitive(const PrimitiveInstance& inst) const {
        return m_.meshes[size_t(inst.mesh)].primitives[inst.primitive];
    }
    bool has(const PrimitiveInstance& inst, const char* name) const { return primitive(inst).attributes.count(name) > 0; }
    int accessorOf(const PrimitiveInstance& inst, const std::string& name) const {
        auto it = primitive(inst).attributes.find(name);
        return it == primitive(inst).attributes.end() ? -1 : it->second;
    }
    std::string use(const PrimitiveInstance& inst, const std::string& name) const {
        return name + " of " + named("mesh", size_t(inst.mesh), m_.meshes[size_t(inst.mesh)].name) + " primitive " +
               std::to_string(inst.primitive);
    }

    template <class T, class Read>
    const std::vector<T>& cached(std::map<std::pair<int, size_t>, std::vector<T>>& cache, int accessor,
                                 const PrimitiveInstance& inst, const std::string& name, Read read) {
        auto key = std::make_pair(accessor, inst.vertexCount);
        auto it = cache.find(key);
        if (it == cache.end()) it = cache.emplace(key, read(m_, accessor, inst.vertexCount, file_, use(inst, name))).first;
        return it->second;
    }

    // Vertex indices of triangle t's corners, in the emitted order.
    std::array<size_t, 3> vertices(const PrimitiveInstance& inst, uint64_t t) const {
        std::array<size_t, 3> c = triangleCorners(primitive(inst).mode, t, inst.flip);
        if (inst.indices)
            for (size_t& k : c) k = (*inst.indices)[k];
        return c;
    }

    void fillNormals(const PrimitiveInstance& inst) {
        const int accessor = accessorOf(inst, "NORMAL");
        std::vector<glm::vec3> world;
        std::vector<bool> valid;
        if (accessor != -1) {
            const auto& local = cached(normals_, accessor, inst, "NORMAL", readNormals);
            const glm::dmat3 toWorld = glm::inverseTranspose(glm::dmat3(inst.world));
            world.resize(local.size());
            valid.resize(local.size());
            for (size_t v = 0; v < local.size(); ++v) {
                glm::dvec3 d = toWorld * glm::dvec3(local[v]);
                double len = glm::length(d);
                valid[v] = std::isfinite(len) && len > 0.0;
                world[v] = valid[v] ? glm::vec3(d / len) : glm::vec3(0.0f);
            }
        }
        for (uint64_t t = 0; t < inst.triangles; ++t) {
            const gpu::Triangle& tri = scene_.triangles[inst.firstTriangle + t];
            glm::dvec3 cross = glm::cross(glm::dvec3(tri.v1 - tri.v0), glm::dvec3(tri.v2 - tri.v0));
            double len = glm::length(cross);
            glm::vec3 face = len > 0.0 && std::isfinite(len) ? glm::vec3(cross / len) : glm::vec3(0.0f);
            std::array<size_t, 3> v = vertices(inst, t);
            glm::vec3 n[3];
            for (int k = 0; k < 3; ++k) n[k] = accessor != -1 && valid[v[size_t(k)]] ? world[v[size_t(k)]] : face;
            scene_.normals[inst.firstTriangle + t] = {n[0], n[1], n[2]};
        }
    }

    void fillUvs(const PrimitiveInstance& inst, uint32_t set, std::vector<gpu::TriangleUvs>& out) {
        const std::string name = "TEXCOORD_" + std::to_string(set);
        const int accessor = accessorOf(inst, name);
        if (accessor == -1) {
            uint32_t material = inst.triangles ? scene_.triangles[inst.firstTriangle].material : 0;
            if (material < setsRead_.size() && (setsRead_[material] >> set & 1u) &&
                warned_.insert({inst.mesh, inst.primitive}).second)
                scene_.warnings.push_back(file_ + ": " + named("mesh", size_t(inst.mesh), m_.meshes[size_t(inst.mesh)].name) +
                                          " primitive " + std::to_string(inst.primitive) + ": its material reads " + name +
                                          ", which the primitive lacks (zeros used)");
            return; // zeros, as assigned
        }
        const auto& uv = cached(uvs_, accessor, inst, name, readTexCoords);
        for (uint64_t t = 0; t < inst.triangles; ++t) {
            std::array<size_t, 3> v = vertices(inst, t);
            out[inst.firstTriangle + t] = {uv[v[0]], uv[v[1]], uv[v[2]]};
        }
    }

    void fillColors(const PrimitiveInstance& inst) {
        const int accessor = accessorOf(inst, "COLOR_0");
        if (accessor == -1) return; // white, as assigned
        const auto& c = cached(colors_, accessor, inst, "COLOR_0", readColors);
        for (uint64_t t = 0; t < inst.triangles; ++t) {
            std::array<size_t, 3> v = vertices(inst, t);
            scene_.colors[inst.firstTriangle + t] = {c[v[0]], c[v[1]], c[v[2]]};
        }
    }
};

// The tangents of the instances whose material has a normal texture: TANGENT by the world matrix
// (w flipped by a mirroring one) where a static primitive has it, else generated from the placed
// triangles, their normals and the normal texture's uvs.
class TangentReader {
public:
    TangentReader(const tinygltf::Model& m, const std::string& file, Scene& scene) : m_(m), file_(file), scene_(scene) {}

    void run(const std::vector<PrimitiveInstance>& instances, const std::vector<bool>& dynamic) {
        bool any = false;
        for (const auto& t : scene_.triangles) any |= needs(t.material);
        if (!any) return;
        const gpu::TriangleTangents none{glm::vec4(1, 0, 0, 1), glm::vec4(1, 0, 0, 1), glm::vec4(1, 0, 0, 1)};
        scene_.tangents.assign(scene_.triangles.size(), none);
        std::vector<std::string> animated;
        for (size_t i = 0; i < instances.size(); ++i) {
            const PrimitiveInstance& inst = instances[i];
            if (!inst.triangles || !needs(scene_.triangles[inst.firstTriangle].material)) continue;
            const auto& attributes = m_.meshes[size_t(inst.mesh)].primitives[inst.primitive].attributes;
            auto it = attributes.find("TANGENT");
            // An animated instance's TANGENT would need the animate pass to move it; its rest
            // pose's generated tangents are the nearer thing (shade orthonormalises them against the
            // animated normal).
            if (i < dynamic.size() && dynamic[i]) {
                animated.push_back(named("mesh", size_t(inst.mesh), m_.meshes[size_t(inst.mesh)].name));
                generate(inst);
            } else if (it != attributes.end()) {
                fromAttribute(inst, it->second);
            } else {
                generate(inst);
            }
        }
        if (!animated.empty())
            scene_.warnings.push_back(file_ + ": " + animated[0] +
                                      (animated.size() > 1 ? " (and " + std::to_string(animated.size() - 1) + " more instances)" : "") +
                                      ": normal texture on an animated mesh: its tangents stay those of the rest pose");
    }

private:
    const tinygltf::Model& m_;
    const std::string& file_;
    Scene& scene_;

    bool needs(uint32_t material) const {
        return material < scene_.materials.size() && scene_.materials[material].normalTexture.texture >= 0;
    }

    std::array<size_t, 3> vertices(const PrimitiveInstance& inst, uint64_t t) const {
        std::array<size_t, 3> c = triangleCorners(m_.meshes[size_t(inst.mesh)].primitives[inst.primitive].mode, t, inst.flip);
        if (inst.indices)
            for (size_t& k : c) k = (*inst.indices)[k];
        return c;
    }

    // The corner normals shade would interpolate: the vertex normals, else the face normal.
    std::array<glm::vec3, 3> normalsOf(size_t prim) const {
        if (prim < scene_.normals.size()) {
            const gpu::TriangleNormals& n = scene_.normals[prim];
            return {n.a, n.b, n.c};
        }
        const gpu::Triangle& tri = scene_.triangles[prim];
        glm::dvec3 cross = glm::cross(glm::dvec3(tri.v1 - tri.v0), glm::dvec3(tri.v2 - tri.v0));
        double len = glm::length(cross);
        glm::vec3 face = len > 0.0 && std::isfinite(len) ? glm::vec3(cross / len) : glm::vec3(0.0f, 0.0f, 1.0f);
        return {face, face, face};
    }

    void fromAttribute(const PrimitiveInstance& inst, int accessor) {
        const std::string use = "TANGENT of " + named("mesh", size_t(inst.mesh), m_.meshes[size_t(inst.mesh)].name) +
                                " primitive " + std::to_string(inst.primitive);
        const std::vector<glm::vec4> local = readTangents(m_, accessor, inst.vertexCount, file_, use);
        // A tangent lies in the surface: it moves with the world matrix (normals take its inverse
        // transpose); a mirroring matrix turns the bitangent's side.
        const glm::dmat3 toWorld(inst.world);
        const float mirror = glm::determinant(toWorld) < 0.0 ? -1.0f : 1.0f;
        for (uint64_t t = 0; t < inst.triangles; ++t) {
            const size_t prim = inst.firstTriangle + t;
            const std::array<size_t, 3> v = vertices(inst, t);
            const std::array<glm::vec3, 3> n = normalsOf(prim);
            glm::vec4 out[3];
            for (int k = 0; k < 3; ++k) {
                const glm::vec4 l = local[v[size_t(k)]];
                glm::dvec3 d = toWorld * glm::dvec3(l);
                const double len = glm::length(d);
                const float w = (l.w < 0.0f ? -1.0f : 1.0f) * mirror;
                out[k] = len > 0.0 && std::isfinite(len) ? glm::vec4(glm::vec3(d / len), w)
                                                         : glm::vec4(perpendicularTo(n[size_t(k)]), 1.0f);
            }
            scene_.tangents[prim] = {out[0], out[1], out[2]};
        }
    }

    void generate(const PrimitiveInstance& inst) {
        const uint32_t set = scene_.materials[scene_.triangles[inst.firstTriangle].material].normalTexture.texCoord;
        const std::vector<gpu::TriangleUvs>& uvs = set == 0 ? scene_.uv0 : scene_.uv1;
        std::vector<TangentCorner> corners(3 * inst.triangles);
        for (uint64_t t = 0; t < inst.triangles; ++t) {
            const size_t prim = inst.firstTriangle + t;
            const gpu::Triangle& tri = scene_.triangles[prim];
            const std::array<glm::vec3, 3> n = normalsOf(prim);
            const gpu::TriangleUvs uv = prim < uvs.size() ? uvs[prim] : gpu::TriangleUvs{};
            corners[3 * t] = {tri.v0, n[0], uv.a};
            corners[3 * t + 1] = {tri.v1, n[1], uv.b};
            corners[3 * t + 2] = {tri.v2, n[2], uv.c};
        }
        const std::vector<glm::vec4> tangents = generateTangents(corners);
        for (uint64_t t = 0; t < inst.triangles; ++t)
            scene_.tangents[inst.firstTriangle + t] = {tangents[3 * t], tangents[3 * t + 1], tangents[3 * t + 2]};
    }
};

} // namespace

void readTangents(const tinygltf::Model& model, const std::string& file, const std::vector<PrimitiveInstance>& instances,
                  const std::vector<bool>& dynamic, Scene& scene) {
    TangentReader(model, file, scene).run(instances, dynamic);
}

void readAttributes(const tinygltf::Model& model, const std::string& file, const std::vector<PrimitiveInstance>& instances,
                    const std::vector<uint32_t>& setsRead, Scene& scene) {
    AttributeReader(model, file, setsRead, scene).run(instances);
}

} // namespace canopy::gltf
