// loadScene: glTF -> flattened world-space Scene (see scene.h for the order).
// File handling and the JSON pre-check are in gltf_source.cpp, accessor reading in
// gltf_accessors.cpp, materials and textures in gltf_materials.cpp, per-triangle attributes in
// gltf_attributes.cpp, nodes, skins and animations in gltf_animation.cpp; this file walks the node
// tree and builds triangles, lights, cameras and the dynamic instances' rest-space geometry.
//
// Dynamic instances (animation.h): a (node, primitive) whose triangles can move, i.e. the node or
// an ancestor is the target of a translation/rotation/scale channel, or the node has a skin, or
// the primitive has morph targets and the node's weights are animated or not all zero. Their
// triangles in Scene::triangles are the rest pose (evaluatePose(anim, -1, 0) through
// animatedPositionsReference), so that a frame without the animate pass, and the static BVH
// code, see the scene as it stands at rest. The mirroring flip of a skinned instance comes from
// the determinant of its skin's first joint matrix at rest (the node's own transform does not
// place a skinned mesh), of any other from the node's rest world matrix.
#include <array>
#include <cfloat>
#include <cmath>
#include <map>
#include <new>
#include <set>
#include <glm/gtc/quaternion.hpp>
#include <glm/gtc/type_ptr.hpp>
#include <tiny_gltf.h>
#include "engine/core/error.h"
#include "gltf_accessors.h"
#include "gltf_animation.h"
#include "gltf_attributes.h"
#include "gltf_materials.h"
#include "gltf_schema.h"
#include "gltf_source.h"
#include "scene.h"
#include "scene_pose.h"
#include "scene_recentre.h"

namespace canopy {

namespace {

using gltf::fail;
using gltf::named;
using gltf::number;

constexpr uint64_t kMaxTriangles = 1ull << 31;
constexpr double kPi = 3.14159265358979323846;

class Importer {
public:
    Importer(const tinygltf::Model& model, const std::string& file, const gltf::ImageProblems& problems, Scene& scene)
        : m_(model), file_(file), problems_(problems), scene_(scene) {}

    void run() {
        // Materials first (every one checked), the triangles next, then what the used materials
        // and primitives need: textures, then the attributes their sets and features ask for.
        scene_.materials = gltf::readMaterials(m_, file_, materialTextures_);
        defaultMaterial_ = uint32_t(scene_.materials.size() - 1);
        traverse();
        readAnimationData();
        for (int node : order_) visitNode(node, rest_.world[size_t(node)]);
        placeRelativeToOrigin();
        std::vector<bool> used(scene_.materials.size(), false);
        for (const auto& t : scene_.triangles) used[t.material] = true;
        gltf::resolveTextures(m_, file_, problems_, materialTextures_, used, scene_);
        std::vector<uint32_t> setsRead(scene_.materials.size(), 0);
        for (size_t i = 0; i < scene_.materials.size(); ++i) {
            const gpu::Material& g = scene_.materials[i];
            for (const gpu::TextureRef& r : {g.baseColorTexture, g.metallicRoughnessTexture, g.emissiveTexture,
                                             g.normalTexture, g.occlusionTexture, g.specularTexture,
                                             g.specularColorTexture, g.clearcoatTexture, g.clearcoatRoughnessTexture})
                if (r.texture >= 0) setsRead[i] |= 1u << r.texCoord;
        }
        gltf::readAttributes(m_, file_, instances_, setsRead, scene_);
        placeDynamicNormals();
        std::vector<bool> dynamic(instances_.size(), false);
        for (size_t source : dynamicSource_) dynamic[source] = true;
        gltf::readTangents(m_, file_, instances_, dynamic, scene_);
        finishGeometry();
        finish();
        computeFeatures(scene_);
    }

private:
    const tinygltf::Model& m_;
    const std::string& file_;
    const gltf::ImageProblems& problems_;
    Scene& scene_;
    uint32_t defaultMaterial_ = 0;
    std::vector<gltf::MaterialTextures> materialTextures_;
    std::vector<gltf::PrimitiveInstance> instances_; // every emitted primitive instance, in triangle order
    std::vector<bool> meshUsed_;
    std::array<uint64_t, 4> skippedModes_{}; // POINTS, LINES, LINE_LOOP, LINE_STRIP
    std::set<std::pair<int, size_t>> warnedPrimitives_;
    // Decoded accessors, shared by every primitive and node instance that reuses them.
    std::map<int, std::vector<glm::vec3>> positions_;
    std::map<std::pair<int, int>, std::vector<uint32_t>> indices_; // (indices, POSITION) accessors
    // The rendered tree: nodes depth first (parents before children), and which nodes it holds.
    std::vector<int> order_;
    std::vector<bool> rendered_;
    // Animation: the rest pose, nodes moved by a TRS channel (themselves or an ancestor), nodes
    // whose morph weights a channel animates; per dynamic instance, its PrimitiveInstance.
    AnimationPose rest_;
    std::vector<char> moving_, weightsAnimated_;
    std::vector<size_t> dynamicSource_;
    bool anyNormals_ = false, anyNormalDeltas_ = false, anyJoints0_ = false, anyJoints1_ = false;
    // The vertices' world bounds in double (static instances as emitted; dynamic ones at rest,
    // placeRelativeToOrigin), from which Scene::origin is chosen.
    glm::dvec3 worldLo_{INFINITY}, worldHi_{-INFINITY};
    // Every triangle's extent (its corners' largest axis span, in double), for the detail scale
    // that decides whether the scene keeps re-centring data (scene_recentre.h).
    std::vector<float> extents_;

    std::string nodeName(int i) const { return named("node", size_t(i), m_.nodes[size_t(i)].name); }
    std::string meshName(int i) const { return named("mesh", size_t(i), m_.meshes[size_t(i)].name); }

    // The default scene (`scene`), else scene 0; a file with no scenes at all shows every root
    // node (a node that is nobody's child) in node order.
    std::vector<int> rootNodes(std::string& owner) const {
        if (m_.defaultScene != -1) {
            if (m_.defaultScene < 0 || size_t(m_.defaultScene) >= m_.scenes.size())
                fail(file_, "default scene " + std::to_string(m_.defaultScene) + " does not exist");
            owner = "scene " + std::to_string(m_.defaultScene);
            return m_.scenes[size_t(m_.defaultScene)].nodes;
        }
        if (!m_.scenes.empty()) {
            owner = "scene 0";
            return m_.scenes[0].nodes;
        }
        owner = "root nodes";
        std::vector<bool> isChild(m_.nodes.size(), false);
        for (const auto& n : m_.nodes)
            for (int c : n.children)
                if (c >= 0 && size_t(c) < m_.nodes.size()) isChild[size_t(c)] = true;
        std::vector<int> roots;
        for (size_t i = 0; i < m_.nodes.size(); ++i)
            if (!isChild[i]) roots.push_back(int(i));
        return roots;
    }

    void traverse() {
        struct Item {
            int node;
            int parent; // -1 for a scene root
        };
        std::string owner;
        std::vector<int> roots = rootNodes(owner);
        meshUsed_.assign(m_.meshes.size(), false);
        std::vector<bool> visited(m_.nodes.size(), false);
        std::vector<Item> stack; // explicit stack: a deep node chain must not overflow the C++ one
        for (auto it = roots.rbegin(); it != roots.rend(); ++it) stack.push_back({*it, -1});
        scene_.animation.nodes.assign(m_.nodes.size(), AnimNode{});
        while (!stack.empty()) {
            Item item = stack.back();
            stack.pop_back();
            if (item.node < 0 || size_t(item.node) >= m_.nodes.size())
                fail(file_, (item.parent < 0 ? owner : nodeName(item.parent)) + ": node " +
                                std::to_string(item.node) + " does not exist");
            if (visited[size_t(item.node)])
                fail(file_, nodeName(item.node) + " is reached twice (node cycle, or a node with two parents)");
            visited[size_t(item.node)] = true;
            AnimNode& node = scene_.animation.nodes[size_t(item.node)];
            node = gltf::readNode(m_, item.node, file_);
            node.parent = item.parent;
            order_.push_back(item.node);
            const auto& children = m_.nodes[size_t(item.node)].children;
            for (auto it = children.rbegin(); it != children.rend(); ++it) stack.push_back({*it, item.node});
        }
        rendered_ = std::move(visited);
    }

    // Everything but the rendered nodes' transforms (traverse): the other nodes, skins and
    // animations; then the rest pose and which rendered nodes move.
    void readAnimationData() {
        SceneAnimation& anim = scene_.animation;
        gltf::readOtherNodes(m_, file_, rendered_, anim.nodes);
        anim.skins = gltf::readSkins(m_, file_);
        anim.animations = gltf::readAnimations(m_, file_, anim.nodes, scene_.warnings);
        rest_ = evaluatePose(anim, -1, 0.0);
        std::vector<char> targeted(m_.nodes.size(), 0);
        weightsAnimated_.assign(m_.nodes.size(), 0);
        for (const Animation& a : anim.animations)
            for (const AnimationChannel& c : a.channels)
                (c.path == ChannelPath::Weights ? weightsAnimated_ : targeted)[c.node] = 1;
        moving_.assign(m_.nodes.size(), 0);
        for (int n : order_) { // parents first
            int parent = anim.nodes[size_t(n)].parent;
            moving_[size_t(n)] = targeted[size_t(n)] || (parent >= 0 && moving_[size_t(parent)]);
        }
    }

    void visitNode(int i, const glm::dmat4& world) {
        const auto& n = m_.nodes[size_t(i)];
        if (n.mesh != -1) {
            if (n.mesh < 0 || size_t(n.mesh) >= m_.meshes.size())
                fail(file_, nodeName(i) + ": mesh " + std::to_string(n.mesh) + " does not exist");
            meshUsed_[size_t(n.mesh)] = true;
            if (n.skin != -1 && (n.skin < 0 || size_t(n.skin) >= m_.skins.size()))
                fail(file_, nodeName(i) + ": skin " + std::to_string(n.skin) + " does not exist");
            emitMesh(n.mesh, i, world);
        }
        if (n.camera != -1) {
            if (n.camera < 0 || size_t(n.camera) >= m_.cameras.size())
                fail(file_, nodeName(i) + ": camera " + std::to_string(n.camera) + " does not exist");
            addCamera(n.camera, i, world);
        }
        if (auto ext = n.extensions.find("KHR_lights_punctual"); ext != n.extensions.end()) {
            const tinygltf::Value& v = ext->second;
            if (!v.IsObject() || !v.Has("light") || !v.Get("light").IsNumber())
                fail(file_, nodeName(i) + ": KHR_lights_punctual has no 'light' index");
            double li = v.Get("light").GetNumberAsDouble();
            if (li != std::floor(li)) fail(file_, nodeName(i) + ": KHR_lights_punctual 'light' is not an integer");
            if (li < 0 || li >= double(m_.lights.size()))
                fail(file_, nodeName(i) + ": light " + number(li) + " does not exist");
            addLight(int(li), i, world);
        }
    }

    const std::vector<glm::vec3>& positions(int accessor, const std::string& use) {
        auto it = positions_.find(accessor);
        if (it == positions_.end()) it = positions_.emplace(accessor, gltf::readPositions(m_, accessor, file_, use)).first;
        return it->second;
    }

    const std::vector<uint32_t>& indices(int accessor, int positionAccessor, size_t vertexCount, const std::string& use) {
        auto key = std::make_pair(accessor, positionAccessor);
        auto it = indices_.find(key);
        if (it == indices_.end())
            it = indices_.emplace(key, gltf::readIndices(m_, accessor, vertexCount, file_, use)).first;
        return it->second;
    }

    void warnOnce(int mesh, size_t prim, const std::string& text) {
        if (warnedPrimitives_.insert({mesh, prim}).second) scene_.warnings.push_back(file_ + ": " + text);
    }

    // Whether the node's instance of `prim` can move (the file header's definition).
    bool isDynamic(int nodeIndex, const tinygltf::Primitive& prim) const {
        if (moving_[size_t(nodeIndex)] || m_.nodes[size_t(nodeIndex)].skin >= 0) return true;
        return !prim.targets.empty() && morphed(nodeIndex);
    }
    bool morphed(int nodeIndex) const {
        if (weightsAnimated_[size_t(nodeIndex)]) return true;
        for (double w : scene_.animation.nodes[size_t(nodeIndex)].weights)
            if (w != 0.0) return true;
        return false;
    }

    // A mirroring transform turns counter-clockwise into clockwise: swap to stay front-facing.
    // Skinned: the skin's first joint matrix at rest places the mesh, not the node (spec 3.7.3).
    bool mirrors(int nodeIndex, const glm::dmat4& world) const {
        int skin = m_.nodes[size_t(nodeIndex)].skin;
        if (skin >= 0) {
            double det = glm::determinant(glm::dmat3(rest_.jointMatrices[rest_.skinJointOffset[size_t(skin)]]));
            if (det != 0.0 && std::isfinite(det)) return det < 0.0;
        }
        return glm::determinant(glm::dmat3(world)) < 0.0;
    }

    void emitMesh(int meshIndex, int nodeIndex, const glm::dmat4& world) {
        const auto& mesh = m_.meshes[size_t(meshIndex)];
        const bool flip = mirrors(nodeIndex, world);
        for (size_t pi = 0; pi < mesh.primitives.size(); ++pi) {
            const auto& prim = mesh.primitives[pi];
            const std::string where = meshName(meshIndex) + " primitive " + std::to_string(pi);
            if (prim.mode >= 0 && prim.mode <= 3) {
                ++skippedModes_[size_t(prim.mode)];
                continue;
            }
            if (prim.mode < 4 || prim.mode > 6) fail(file_, where + ": invalid mode " + std::to_string(prim.mode));
            uint32_t material = defaultMaterial_;
            if (prim.material != -1) {
                if (prim.material < 0 || size_t(prim.material) >= m_.materials.size())
                    fail(file_, where + ": material " + std::to_string(prim.material) + " does not exist");
                material = uint32_t(prim.material);
            }
            auto pos = prim.attributes.find("POSITION");
            if (pos == prim.attributes.end()) {
                warnOnce(meshIndex, pi, where + ": no POSITION attribute, skipped");
                continue;
            }
            const auto& local = positions(pos->second, "POSITION of " + where);
            const std::vector<uint32_t>* idx = nullptr;
            if (prim.indices != -1) idx = &indices(prim.indices, pos->second, local.size(), "indices of " + where);
            const size_t corners = idx ? idx->size() : local.size();

            uint64_t tris = 0;
            if (prim.mode == TINYGLTF_MODE_TRIANGLES) {
                tris = corners / 3;
                if (corners % 3)
                    warnOnce(meshIndex, pi, where + ": " + std::to_string(corners) +
                                                " vertices is not a multiple of 3, the last " +
                                                std::to_string(corners % 3) + " ignored");
            } else if (corners >= 3) {
                tris = corners - 2;
            }
            if (scene_.triangles.size() + tris > kMaxTriangles)
                fail(file_, "more than 2^31 triangles (at " + nodeName(nodeIndex) + ", " + where + ")");
            if (tris == 0) continue;
            auto corner = [&](size_t k) { return idx ? (*idx)[k] : uint32_t(k); };
            if (isDynamic(nodeIndex, prim)) {
                // Rest-space data now, world-space triangles in placeDynamicTriangles.
                addDynamicInstance(nodeIndex, meshIndex, pi, local, tris, flip, corner);
                instances_.push_back({meshIndex, pi, world, flip, idx, local.size(), scene_.triangles.size(), tris});
                gpu::Triangle tri{};
                tri.material = material;
                tri.mesh = uint32_t(meshIndex);
                scene_.triangles.insert(scene_.triangles.end(), tris, tri);
                continue;
            }

            // World positions in double; stored as floats relative to the origin (0 until
            // placeRelativeToOrigin knows it, which places them again where it is not).
            std::vector<glm::vec3> wp(local.size());
            std::vector<glm::dvec3> wpd(local.size());
            for (size_t v = 0; v < local.size(); ++v) {
                glm::dvec3 p = glm::dvec3(world * glm::dvec4(glm::dvec3(local[v]), 1.0));
                wp[v] = glm::vec3(p);
                wpd[v] = p;
                worldLo_ = glm::min(worldLo_, p), worldHi_ = glm::max(worldHi_, p); // every vertex of the accessor
                if (!std::isfinite(wp[v].x) || !std::isfinite(wp[v].y) || !std::isfinite(wp[v].z))
                    fail(file_, nodeName(nodeIndex) + ", " + where + ": world-space vertex " + std::to_string(v) +
                                    " is not finite (transform overflow)");
            }
            instances_.push_back({meshIndex, pi, world, flip, idx, local.size(), scene_.triangles.size(), tris});
            for (uint64_t t = 0; t < tris; ++t) {
                const auto [a, b, c] = gltf::triangleCorners(prim.mode, t, flip);
                gpu::Triangle tri{};
                tri.v0 = wp[corner(a)];
                tri.v1 = wp[corner(b)];
                tri.v2 = wp[corner(c)];
                tri.material = material;
                tri.mesh = uint32_t(meshIndex);
                scene_.triangles.push_back(tri);
                extents_.push_back(extentOf(wpd[corner(a)], wpd[corner(b)], wpd[corner(c)]));
            }
        }
    }

    // Appends one dynamic instance's rest-space vertices, morph deltas, joints and weights and
    // its corners (local vertex indices, in the emitted order).
    template <class Corner>
    void addDynamicInstance(int nodeIndex, int meshIndex, size_t pi, const std::vector<glm::vec3>& local, uint64_t tris,
                            bool flip, Corner corner) {
        AnimatedGeometry& g = scene_.animation.geometry;
        const auto& prim = m_.meshes[size_t(meshIndex)].primitives[pi];
        const std::string where = meshName(meshIndex) + " primitive " + std::to_string(pi);
        const size_t vertices = local.size();
        if (g.positions.size() + vertices > UINT32_MAX || g.corners.size() + 3 * tris > UINT32_MAX)
            fail(file_, "more than 2^32 animated vertices or corners (at " + nodeName(nodeIndex) + ", " + where + ")");
        DynamicInstance inst;
        inst.node = uint32_t(nodeIndex);
        inst.skin = m_.nodes[size_t(nodeIndex)].skin;
        inst.firstVertex = uint32_t(g.positions.size());
        inst.vertexCount = uint32_t(vertices);
        inst.firstTriangle = uint32_t(scene_.triangles.size());
        inst.triangleCount = uint32_t(tris);
        inst.firstCorner = uint32_t(g.corners.size());
        inst.firstDelta = uint32_t(g.positionDeltas.size());
        auto accessorOf = [&](const std::map<std::string, int>& attributes, const char* name) {
            auto it = attributes.find(name);
            return it == attributes.end() ? -1 : it->second;
        };
        g.positions.insert(g.positions.end(), local.begin(), local.end());
        if (int a = accessorOf(prim.attributes, "NORMAL"); a != -1) {
            auto n = gltf::readNormals(m_, a, vertices, file_, "NORMAL of " + where);
            g.normals.insert(g.normals.end(), n.begin(), n.end());
            anyNormals_ = true;
        } else {
            g.normals.resize(g.positions.size(), glm::vec3(0.0f));
        }
        if (!prim.targets.empty() && morphed(nodeIndex)) {
            inst.targetCount = uint32_t(prim.targets.size());
            if (g.positionDeltas.size() + size_t(inst.targetCount) * vertices > UINT32_MAX)
                fail(file_, "more than 2^32 morph target deltas (at " + nodeName(nodeIndex) + ", " + where + ")");
            for (size_t t = 0; t < prim.targets.size(); ++t) {
                const std::string target = " of " + where + " morph target " + std::to_string(t);
                for (const char* name : {"POSITION", "NORMAL"}) {
                    std::vector<glm::vec3>& out = name[0] == 'P' ? g.positionDeltas : g.normalDeltas;
                    if (int a = accessorOf(prim.targets[t], name); a != -1) {
                        auto d = gltf::readNormals(m_, a, vertices, file_, name + target);
                        out.insert(out.end(), d.begin(), d.end());
                        if (name[0] == 'N') anyNormalDeltas_ = true;
                    } else {
                        out.resize(out.size() + vertices, glm::vec3(0.0f));
                    }
                }
            }
        }
        g.joints0.resize(g.positions.size(), glm::uvec4(0));
        g.weights0.resize(g.positions.size(), glm::vec4(0.0f));
        g.joints1.resize(g.positions.size(), glm::uvec4(0));
        g.weights1.resize(g.positions.size(), glm::vec4(0.0f));
        if (inst.skin >= 0) {
            const Skin& skin = scene_.animation.skins[size_t(inst.skin)];
            const std::string skinName = named("skin", size_t(inst.skin), m_.skins[size_t(inst.skin)].name);
            for (uint32_t set = 0; set < 2; ++set) {
                const std::string js = "JOINTS_" + std::to_string(set), ws = "WEIGHTS_" + std::to_string(set);
                int ja = accessorOf(prim.attributes, js.c_str()), wa = accessorOf(prim.attributes, ws.c_str());
                if (ja == -1 || wa == -1) {
                    if (set == 0)
                        fail(file_, nodeName(nodeIndex) + " has " + skinName + " but " + where + " has no " +
                                        (ja == -1 ? js : ws));
                    break;
                }
                auto joints = gltf::readJoints(m_, ja, vertices, file_, js + " of " + where);
                auto weights = gltf::readWeights(m_, wa, vertices, file_, ws + " of " + where);
                for (size_t v = 0; v < vertices; ++v)
                    for (int c = 0; c < 4; ++c)
                        if (joints[v][c] >= skin.joints.size())
                            fail(file_, js + " of " + where + ": vertex " + std::to_string(v) + " names joint " +
                                            std::to_string(joints[v][c]) + ", but " + skinName + " has " +
                                            std::to_string(skin.joints.size()) + " joints");
                std::copy(joints.begin(), joints.end(), (set ? g.joints1 : g.joints0).begin() + inst.firstVertex);
                std::copy(weights.begin(), weights.end(), (set ? g.weights1 : g.weights0).begin() + inst.firstVertex);
                inst.jointSets = set + 1;
                (set ? anyJoints1_ : anyJoints0_) = true;
            }
            if (prim.attributes.count("JOINTS_2"))
                warnOnce(meshIndex, pi, where + ": JOINTS_2 and above ignored (Canopy skins with up to 8 influences)");
        }
        for (uint64_t t = 0; t < tris; ++t) {
            const auto [a, b, c] = gltf::triangleCorners(prim.mode, t, flip);
            g.corners.insert(g.corners.end(), {corner(a), corner(b), corner(c)});
        }
        g.instances.push_back(inst);
        dynamicSource_.push_back(instances_.size()); // the PrimitiveInstance pushed next
    }

    // Scene::origin from the world bounds of every triangle (the dynamic instances' at rest), then
    // every triangle relative to it: the static ones placed again from their world matrices (in
    // double) where the origin is not 0, the dynamic ones at rest by the animate pass's formula.
    // Where the scene reaches farther than the re-centring threshold from its origin, each corner's
    // rounding residual is kept too (SceneRecentring), the static triangles placed again for it.
    void placeRelativeToOrigin() {
        const AnimatedGeometry& g = scene_.animation.geometry;
        std::vector<glm::dvec3> world;
        if (!g.instances.empty()) world = animatedPositionsReference(scene_.animation, rest_);
        for (const DynamicInstance& inst : g.instances) {
            for (uint32_t c = 0; c < 3 * inst.triangleCount; ++c) {
                const glm::dvec3& p = world[inst.firstVertex + g.corners[inst.firstCorner + c]];
                if (std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z))
                    worldLo_ = glm::min(worldLo_, p), worldHi_ = glm::max(worldHi_, p);
            }
            for (uint32_t t = 0; t < inst.triangleCount; ++t) {
                const uint32_t* c = &g.corners[inst.firstCorner + 3 * size_t(t)];
                extents_.push_back(extentOf(world[inst.firstVertex + c[0]], world[inst.firstVertex + c[1]],
                                            world[inst.firstVertex + c[2]]));
            }
        }
        scene_.origin = chooseOrigin(worldLo_, worldHi_);
        const double scale = detailScale(extents_);
        std::vector<float>().swap(extents_);
        if (reachesBeyondThreshold(worldLo_, worldHi_, scene_.origin, scale)) {
            scene_.recentring.scale = scale;
            scene_.recentring.triangles.resize(scene_.triangles.size());
        }
        if (scene_.origin != glm::dvec3(0.0) || keepsResiduals()) placeStaticTriangles();
        placeDynamicTriangles(world);
    }

    bool keepsResiduals() const { return scene_.recentring.scale > 0.0; }

    static float extentOf(const glm::dvec3& a, const glm::dvec3& b, const glm::dvec3& c) {
        const glm::dvec3 span = glm::max(a, glm::max(b, c)) - glm::min(a, glm::min(b, c));
        return float(std::max(span.x, std::max(span.y, span.z)));
    }

    // A corner relative to the origin: its float, and its residual where the scene keeps them.
    glm::vec3 place(const glm::dvec3& world, glm::vec3* residual) const {
        const glm::dvec3 relative = world - scene_.origin;
        if (residual) *residual = residualOf(relative);
        return glm::vec3(relative);
    }

    void placeStaticTriangles() {
        std::vector<char> dynamic(instances_.size(), 0);
        for (size_t source : dynamicSource_) dynamic[source] = 1;
        for (size_t i = 0; i < instances_.size(); ++i) {
            if (dynamic[i]) continue;
            const gltf::PrimitiveInstance& in = instances_[i];
            const auto& prim = m_.meshes[size_t(in.mesh)].primitives[in.primitive];
            const std::vector<glm::vec3>& local = positions_.at(prim.attributes.at("POSITION"));
            auto at = [&](size_t k, glm::vec3* residual) {
                const uint32_t v = in.indices ? (*in.indices)[k] : uint32_t(k);
                return place(glm::dvec3(in.world * glm::dvec4(glm::dvec3(local[v]), 1.0)), residual);
            };
            for (uint64_t t = 0; t < in.triangles; ++t) {
                const auto [a, b, c] = gltf::triangleCorners(prim.mode, t, in.flip);
                gpu::Triangle& tri = scene_.triangles[in.firstTriangle + t];
                SceneRecentring::Residual* r = keepsResiduals() ? &scene_.recentring.triangles[in.firstTriangle + t] : nullptr;
                tri.v0 = at(a, r ? &r->r0 : nullptr);
                tri.v1 = at(b, r ? &r->r1 : nullptr);
                tri.v2 = at(c, r ? &r->r2 : nullptr);
            }
        }
    }

    // The dynamic instances' triangles at rest: the animate pass's formula on the CPU.
    void placeDynamicTriangles(const std::vector<glm::dvec3>& world) {
        const AnimatedGeometry& g = scene_.animation.geometry;
        if (g.instances.empty()) return;
        for (size_t i = 0; i < g.instances.size(); ++i) {
            const DynamicInstance& inst = g.instances[i];
            for (uint32_t v = 0; v < inst.vertexCount; ++v) {
                glm::dvec3 p = world[inst.firstVertex + v];
                if (!(glm::all(glm::lessThanEqual(glm::abs(p), glm::dvec3(FLT_MAX))))) { // NaN fails too
                    const auto& src = instances_[dynamicSource_[i]];
                    fail(file_, nodeName(int(inst.node)) + ", " + meshName(src.mesh) + " primitive " +
                                    std::to_string(src.primitive) + ": world-space vertex " + std::to_string(v) +
                                    " is not finite at rest (transform overflow)");
                }
            }
            for (uint32_t t = 0; t < inst.triangleCount; ++t) {
                gpu::Triangle& tri = scene_.triangles[inst.firstTriangle + t];
                const uint32_t* c = &g.corners[inst.firstCorner + 3 * size_t(t)];
                SceneRecentring::Residual* r = keepsResiduals() ? &scene_.recentring.triangles[inst.firstTriangle + t] : nullptr;
                tri.v0 = place(world[inst.firstVertex + c[0]], r ? &r->r0 : nullptr);
                tri.v1 = place(world[inst.firstVertex + c[1]], r ? &r->r1 : nullptr);
                tri.v2 = place(world[inst.firstVertex + c[2]], r ? &r->r2 : nullptr);
            }
        }
    }

    // Shading normals of the dynamic instances with NORMAL at rest, as the animate pass makes
    // them (readAttributes gave the others their face normals from the placed triangles).
    void placeDynamicNormals() {
        const AnimatedGeometry& g = scene_.animation.geometry;
        if (scene_.normals.empty() || !anyNormals_) return;
        const std::vector<glm::dvec3> normals = animatedNormalsReference(scene_.animation, rest_);
        for (size_t i = 0; i < g.instances.size(); ++i) {
            const DynamicInstance& inst = g.instances[i];
            const auto& src = instances_[dynamicSource_[i]];
            if (!m_.meshes[size_t(src.mesh)].primitives[src.primitive].attributes.count("NORMAL")) continue;
            for (uint32_t t = 0; t < inst.triangleCount; ++t) {
                const gpu::Triangle& tri = scene_.triangles[inst.firstTriangle + t];
                glm::dvec3 cross = glm::cross(glm::dvec3(tri.v1 - tri.v0), glm::dvec3(tri.v2 - tri.v0));
                double len = glm::length(cross);
                glm::vec3 face = len > 0.0 && std::isfinite(len) ? glm::vec3(cross / len) : glm::vec3(0.0f);
                const uint32_t* c = &g.corners[inst.firstCorner + 3 * size_t(t)];
                glm::vec3 n[3];
                for (int k = 0; k < 3; ++k) {
                    glm::dvec3 v = normals[inst.firstVertex + c[k]];
                    n[k] = v == glm::dvec3(0.0) ? face : glm::vec3(v);
                }
                scene_.normals[inst.firstTriangle + t] = {n[0], n[1], n[2]};
            }
        }
    }

    // Drops the per-vertex arrays that no dynamic instance uses (animation.h: empty, not zeros).
    void finishGeometry() {
        AnimatedGeometry& g = scene_.animation.geometry;
        auto drop = [](auto& v) { std::decay_t<decltype(v)>().swap(v); };
        if (!anyNormals_) drop(g.normals);
        if (!anyNormalDeltas_) drop(g.normalDeltas);
        if (!anyJoints0_) drop(g.joints0), drop(g.weights0);
        if (!anyJoints1_) drop(g.joints1), drop(g.weights1);
    }

    void addCamera(int ci, int node, const glm::dmat4& world) {
        const auto& c = m_.cameras[size_t(ci)];
        const std::string who = named("camera", size_t(ci), c.name);
        SceneCamera sc;
        sc.name = c.name.empty() ? m_.nodes[size_t(node)].name : c.name;
        sc.node = node;
        sc.animated = moving_[size_t(node)] != 0;
        if (c.type == "orthographic") {
            const auto& o = c.orthographic;
            if (!(std::isfinite(o.xmag) && std::isfinite(o.ymag) && o.xmag != 0.0 && o.ymag != 0.0 &&
                  std::abs(o.xmag) <= FLT_MAX && std::abs(o.ymag) <= FLT_MAX))
                fail(file_, who + ": orthographic xmag " + number(o.xmag) + " and ymag " + number(o.ymag) +
                                " must be finite and not zero");
            if (!(o.znear >= 0.0 && o.znear <= FLT_MAX)) fail(file_, who + ": orthographic znear " + number(o.znear) + " must be >= 0");
            sc.orthographic = true;
            sc.xmag = float(o.xmag);
            sc.ymag = float(o.ymag);
            sc.znear = float(o.znear);
        } else if (c.type == "perspective") {
            if (!(c.perspective.yfov > 0.0 && c.perspective.yfov < kPi))
                fail(file_, who + ": yfov " + number(c.perspective.yfov) + " is not in (0, pi)");
            sc.yfov = float(c.perspective.yfov);
        } else {
            fail(file_, who + ": type '" + c.type + "' is neither perspective nor orthographic");
        }
        if (!placeCamera(sc, world))
            fail(file_, nodeName(node) + ": camera transform is degenerate (zero scale)");
        scene_.cameras.push_back(sc);
    }

    void addLight(int li, int node, const glm::dmat4& world) {
        const auto& l = m_.lights[size_t(li)];
        const std::string who = named("light", size_t(li), l.name);
        gpu::Light g{};
        if (l.type == "directional") g.type = gpu::kLightDirectional;
        else if (l.type == "point") g.type = gpu::kLightPoint;
        else if (l.type == "spot") g.type = gpu::kLightSpot;
        else fail(file_, who + ": unknown type '" + l.type + "'");
        g.color = glm::vec3(1.0f);
        if (!l.color.empty()) {
            if (l.color.size() != 3) fail(file_, who + ": color has " + std::to_string(l.color.size()) + " values, expected 3");
            g.color = glm::vec3(float(l.color[0]), float(l.color[1]), float(l.color[2]));
        }
        if (!(l.intensity >= 0.0) || !std::isfinite(l.intensity)) fail(file_, who + ": intensity must be >= 0");
        if (!(l.range >= 0.0)) fail(file_, who + ": range must be > 0");
        g.intensity = float(l.intensity);
        g.range = std::isfinite(l.range) ? float(l.range) : 0.0f;
        if (g.type == gpu::kLightSpot) {
            double inner = l.spot.innerConeAngle, outer = l.spot.outerConeAngle;
            if (!(inner >= 0.0 && inner <= outer && outer <= kPi / 2 + 1e-6))
                fail(file_, who + ": spot cone angles must satisfy 0 <= inner <= outer <= pi/2");
            g.innerCos = float(std::cos(inner));
            g.outerCos = float(std::cos(outer));
        }
        // At the world origin for now: finish() subtracts Scene::origin once it is known.
        if (!placeLight(g, world, glm::dvec3(0.0))) {
            if (g.type != gpu::kLightPoint) fail(file_, nodeName(node) + ": light transform is degenerate (zero scale)");
            g.direction = glm::vec3(0, 0, -1); // a point light has no direction
        }
        scene_.lights.push_back(g);
        scene_.lightNodes.push_back(node);
        if (moving_[size_t(node)]) scene_.animatedLights = true, ++scene_.animatedLightCount;
    }

    void finish() {
        static const char* kModeNames[4] = {"POINTS", "LINES", "LINE_LOOP", "LINE_STRIP"};
        for (size_t mode = 0; mode < 4; ++mode)
            if (skippedModes_[mode])
                scene_.warnings.push_back(file_ + ": skipped " + std::to_string(skippedModes_[mode]) + " " +
                                          kModeNames[mode] + " primitive(s) (only triangles are rendered)");
        if (keepsResiduals()) scene_.recentring.lights.assign(scene_.lights.size(), glm::vec3(0.0f));
        for (size_t i = 0; i < scene_.lights.size(); ++i) // relative to the origin (in double: from the world matrix)
            if (scene_.lights[i].type != gpu::kLightDirectional)
                scene_.lights[i].position = place(glm::dvec3(rest_.world[size_t(scene_.lightNodes[i])][3]),
                                                  keepsResiduals() ? &scene_.recentring.lights[i] : nullptr);
        if (scene_.lights.empty()) {
            scene_.lights.push_back(defaultSunLight());
            scene_.lightNodes.push_back(-1);
            scene_.defaultLight = true;
            if (keepsResiduals()) scene_.recentring.lights.push_back(glm::vec3(0.0f)); // directional
        }
        for (bool used : meshUsed_) scene_.meshCount += used ? 1u : 0u;
        scene_.textureCount = uint32_t(m_.textures.size());
        scene_.animated = scene_.animation.dynamic();
        if (!scene_.triangles.empty()) {
            glm::vec3 lo(INFINITY), hi(-INFINITY);
            for (const auto& t : scene_.triangles)
                for (const glm::vec3& v : {t.v0, t.v1, t.v2}) lo = glm::min(lo, v), hi = glm::max(hi, v);
            scene_.boundsMin = lo;
            scene_.boundsMax = hi;
        }
    }
};

} // namespace

gpu::Light defaultSunLight() {
    // Lux pi: a white Lambertian surface facing the light shades to its albedo.
    gpu::Light sun{};
    sun.type = gpu::kLightDirectional;
    // The direction light travels: it comes from above, front-right.
    sun.direction = glm::normalize(glm::vec3(-0.3f, -1.0f, -0.5f));
    sun.color = glm::vec3(1.0f);
    sun.intensity = float(kPi);
    return sun;
}

Scene loadScene(const std::string& path) {
    try {
        Scene scene;
        scene.path = path;
        gltf::SourceFile src = gltf::readSource(path);
        gltf::ImageProblems problems = gltf::precheckJson(src);
        tinygltf::Model model;
        gltf::parseModel(src, model, scene.warnings);
        gltf::checkBufferViews(model, path);
        Importer(model, path, problems, scene).run();
        if (std::string empty = gltf::nothingToDrawWarning(path, model, scene); !empty.empty()) scene.warnings.push_back(empty);
        return scene;
    } catch (const std::bad_alloc&) {
        throw Error(gltf::firstLine(path) + ": out of memory while importing (scene too large)");
    } catch (const std::length_error&) {
        throw Error(gltf::firstLine(path) + ": out of memory while importing (scene too large)");
    }
}

} // namespace canopy
