#include "gltf_animation.h"
#include <cmath>
#include <glm/gtc/type_ptr.hpp>
#include <tiny_gltf.h>
#include "gltf_accessors.h"
#include "gltf_source.h"

namespace canopy::gltf {

namespace {

std::string nodeName(const tinygltf::Model& m, size_t i) { return named("node", i, m.nodes[i].name); }

void checkValues(const tinygltf::Model& m, const std::string& file, int node, const char* what,
                 const std::vector<double>& v, size_t expected) {
    if (v.size() != expected)
        fail(file, nodeName(m, size_t(node)) + ": " + what + " has " + std::to_string(v.size()) + " values, expected " +
                       std::to_string(expected));
    for (double x : v)
        if (!std::isfinite(x)) fail(file, nodeName(m, size_t(node)) + ": " + what + " is not finite");
}

const char* pathName(ChannelPath p) {
    switch (p) {
    case ChannelPath::Translation: return "translation";
    case ChannelPath::Rotation: return "rotation";
    case ChannelPath::Scale: return "scale";
    case ChannelPath::Weights: return "weights";
    }
    return "?";
}

} // namespace

size_t morphTargetCount(const tinygltf::Model& m, int mesh, const std::string& file) {
    if (mesh < 0 || size_t(mesh) >= m.meshes.size()) return 0; // the importer names a missing mesh
    const auto& prims = m.meshes[size_t(mesh)].primitives;
    if (prims.empty()) return 0;
    const size_t count = prims[0].targets.size();
    for (size_t p = 1; p < prims.size(); ++p)
        if (prims[p].targets.size() != count)
            fail(file, named("mesh", size_t(mesh), m.meshes[size_t(mesh)].name) + ": primitive " + std::to_string(p) +
                           " has " + std::to_string(prims[p].targets.size()) + " morph targets, primitive 0 has " +
                           std::to_string(count) + " (glTF wants the same count in every primitive)");
    return count;
}

AnimNode readNode(const tinygltf::Model& m, int i, const std::string& file) {
    const auto& n = m.nodes[size_t(i)];
    AnimNode a;
    if (!n.matrix.empty()) {
        checkValues(m, file, i, "matrix", n.matrix, 16);
        a.hasMatrix = true;
        a.matrix = glm::make_mat4(n.matrix.data()); // both column-major
    } else {
        if (!n.translation.empty()) {
            checkValues(m, file, i, "translation", n.translation, 3);
            a.translation = glm::dvec3(n.translation[0], n.translation[1], n.translation[2]);
        }
        if (!n.rotation.empty()) {
            checkValues(m, file, i, "rotation", n.rotation, 4);
            glm::dquat q(n.rotation[3], n.rotation[0], n.rotation[1], n.rotation[2]); // glTF: x y z w
            double len = glm::length(q);
            if (len < 1e-12) fail(file, nodeName(m, size_t(i)) + ": rotation is a zero quaternion");
            a.rotation = q / len; // exporters round; the spec wants unit quaternions
        }
        if (!n.scale.empty()) {
            checkValues(m, file, i, "scale", n.scale, 3);
            a.scale = glm::dvec3(n.scale[0], n.scale[1], n.scale[2]);
        }
    }
    const size_t targets = morphTargetCount(m, n.mesh, file);
    if (n.mesh == -1) return a; // weights without a mesh morph nothing (glTF allows them only with one)
    if (!n.weights.empty()) {
        checkValues(m, file, i, "weights", n.weights, targets);
        a.weights = n.weights;
    } else if (targets) {
        const auto& mesh = m.meshes[size_t(n.mesh)];
        if (!mesh.weights.empty()) {
            if (mesh.weights.size() != targets)
                fail(file, named("mesh", size_t(n.mesh), mesh.name) + ": weights has " + std::to_string(mesh.weights.size()) +
                               " values, expected " + std::to_string(targets) + " (one per morph target)");
            for (double w : mesh.weights)
                if (!std::isfinite(w)) fail(file, named("mesh", size_t(n.mesh), mesh.name) + ": weights is not finite");
            a.weights = mesh.weights;
        } else {
            a.weights.assign(targets, 0.0);
        }
    }
    return a;
}

void readOtherNodes(const tinygltf::Model& m, const std::string& file, const std::vector<bool>& rendered,
                    std::vector<AnimNode>& nodes) {
    const size_t count = m.nodes.size();
    nodes.resize(count);
    for (size_t i = 0; i < count; ++i)
        if (!rendered[i]) nodes[i] = readNode(m, int(i), file);
    // Parents of the nodes outside the rendered scene (joints may live there): the first node
    // that lists them, unless that closes a cycle (the rendered tree was checked by the importer).
    std::vector<char> claimed(count, 0);
    for (size_t p = 0; p < count; ++p) {
        if (rendered[p]) continue;
        for (int c : m.nodes[p].children) {
            if (c < 0 || size_t(c) >= count || rendered[size_t(c)] || claimed[size_t(c)]) continue;
            claimed[size_t(c)] = 1;
            nodes[size_t(c)].parent = int(p);
        }
    }
    // Cut cycles: walk each chain once (0 unvisited, 1 on the current walk, 2 done).
    std::vector<char> state(count, 0);
    std::vector<size_t> walk;
    for (size_t i = 0; i < count; ++i) {
        size_t at = i;
        while (state[at] == 0) {
            state[at] = 1;
            walk.push_back(at);
            if (nodes[at].parent < 0) break;
            size_t p = size_t(nodes[at].parent);
            if (state[p] == 1) { // back on this walk: a cycle
                nodes[at].parent = -1;
                break;
            }
            at = p;
        }
        for (size_t w : walk) state[w] = 2;
        walk.clear();
    }
}

std::vector<Skin> readSkins(const tinygltf::Model& m, const std::string& file) {
    std::vector<Skin> skins;
    for (size_t s = 0; s < m.skins.size(); ++s) {
        const tinygltf::Skin& src = m.skins[s];
        const std::string who = named("skin", s, src.name);
        if (src.joints.empty()) fail(file, who + ": has no joints");
        Skin skin;
        for (size_t j = 0; j < src.joints.size(); ++j) {
            int node = src.joints[j];
            if (node < 0 || size_t(node) >= m.nodes.size())
                fail(file, who + ": joint " + std::to_string(j) + " is node " + std::to_string(node) + ", which does not exist");
            skin.joints.push_back(uint32_t(node));
        }
        if (src.inverseBindMatrices == -1) {
            skin.inverseBind.assign(skin.joints.size(), glm::dmat4(1.0));
        } else {
            skin.inverseBind = readMatrices(m, src.inverseBindMatrices, file, "inverseBindMatrices of " + who);
            if (skin.inverseBind.size() < skin.joints.size())
                fail(file, who + ": inverseBindMatrices has " + std::to_string(skin.inverseBind.size()) +
                               " matrices for " + std::to_string(skin.joints.size()) + " joints");
            skin.inverseBind.resize(skin.joints.size());
        }
        skins.push_back(std::move(skin));
    }
    return skins;
}

std::vector<Animation> readAnimations(const tinygltf::Model& m, const std::string& file,
                                      const std::vector<AnimNode>& nodes, std::vector<std::string>& warnings) {
    std::vector<Animation> out;
    for (size_t ai = 0; ai < m.animations.size(); ++ai) {
        const tinygltf::Animation& src = m.animations[ai];
        const std::string who = named("animation", ai, src.name);
        Animation anim;
        anim.name = src.name;
        anim.samplers.resize(src.samplers.size());
        // What each sampler's output is, from the channels that use it: its path and component count.
        std::vector<int> samplerPath(src.samplers.size(), -1);
        for (size_t ci = 0; ci < src.channels.size(); ++ci) {
            const tinygltf::AnimationChannel& c = src.channels[ci];
            const std::string where = who + " channel " + std::to_string(ci);
            if (c.sampler < 0 || size_t(c.sampler) >= src.samplers.size())
                fail(file, where + ": sampler " + std::to_string(c.sampler) + " does not exist (" +
                               std::to_string(src.samplers.size()) + " samplers)");
            if (c.target_node < 0 || size_t(c.target_node) >= nodes.size())
                fail(file, where + ": target node " + std::to_string(c.target_node) + " does not exist");
            ChannelPath path;
            if (c.target_path == "translation") path = ChannelPath::Translation;
            else if (c.target_path == "rotation") path = ChannelPath::Rotation;
            else if (c.target_path == "scale") path = ChannelPath::Scale;
            else if (c.target_path == "weights") path = ChannelPath::Weights;
            else if (c.target_path == "pointer") { // KHR_animation_pointer
                warnings.push_back(file + ": " + where + ": target path 'pointer' (KHR_animation_pointer) is not supported, channel ignored");
                continue;
            } else {
                fail(file, where + ": target path '" + firstLine(c.target_path) +
                               "' is not translation, rotation, scale or weights");
            }
            const AnimNode& node = nodes[size_t(c.target_node)];
            if (node.hasMatrix) {
                warnings.push_back(file + ": " + where + ": " + nodeName(m, size_t(c.target_node)) +
                                   " has a matrix, which glTF never animates: channel ignored");
                continue;
            }
            if (path == ChannelPath::Weights && node.weights.empty())
                fail(file, where + ": animates the weights of " + nodeName(m, size_t(c.target_node)) +
                               ", which has no morph targets");
            // Translation and scale samplers may be shared (both VEC3); anything else may not.
            int kind = path == ChannelPath::Scale ? int(ChannelPath::Translation) : int(path);
            AnimationSampler& s = anim.samplers[size_t(c.sampler)];
            uint32_t components = path == ChannelPath::Rotation ? 4 : path == ChannelPath::Weights ? uint32_t(node.weights.size()) : 3;
            if (samplerPath[size_t(c.sampler)] != -1 &&
                (samplerPath[size_t(c.sampler)] != kind || s.components != components))
                fail(file, who + " sampler " + std::to_string(c.sampler) + ": shared by channels of different paths or target counts (channel " +
                               std::to_string(ci) + ": " + pathName(path) + ")");
            samplerPath[size_t(c.sampler)] = kind;
            s.components = components;
            anim.channels.push_back({uint32_t(c.sampler), uint32_t(c.target_node), path});
        }
        for (size_t si = 0; si < src.samplers.size(); ++si) {
            const tinygltf::AnimationSampler& ss = src.samplers[si];
            const std::string where = who + " sampler " + std::to_string(si);
            AnimationSampler& s = anim.samplers[si];
            if (ss.interpolation == "LINEAR") s.interpolation = Interpolation::Linear;
            else if (ss.interpolation == "STEP") s.interpolation = Interpolation::Step;
            else if (ss.interpolation == "CUBICSPLINE") s.interpolation = Interpolation::CubicSpline;
            else
                fail(file, where + ": interpolation '" + firstLine(ss.interpolation) + "' is not LINEAR, STEP or CUBICSPLINE");
            s.times = readScalars(m, ss.input, file, where + " input");
            if (s.times.empty()) fail(file, where + ": input has no keys");
            for (size_t k = 1; k < s.times.size(); ++k)
                if (!(s.times[k] > s.times[k - 1]))
                    fail(file, where + ": input times are not strictly increasing (key " + std::to_string(k) + ": " +
                                   number(s.times[k]) + " after " + number(s.times[k - 1]) + ")");
            anim.duration = std::max(anim.duration, s.times.back());
            if (samplerPath[si] == -1) { // no channel uses it: its output is never read
                s.components = 0;
                continue;
            }
            const bool rotation = samplerPath[si] == int(ChannelPath::Rotation);
            const bool weights = samplerPath[si] == int(ChannelPath::Weights);
            const bool cubic = s.interpolation == Interpolation::CubicSpline;
            s.values = readAnimationValues(m, ss.output, file, where + " output", weights ? 1 : int(s.components),
                                           rotation || weights);
            const size_t perKey = (cubic ? 3 : 1) * s.components;
            const size_t expected = s.times.size() * perKey;
            if (s.values.size() != expected) {
                const size_t elements = weights ? s.values.size() : s.values.size() / s.components;
                const size_t want = weights ? expected : expected / s.components;
                std::string why = std::to_string(s.times.size()) + " input times" + (cubic ? " x 3 (CUBICSPLINE)" : "") +
                                  (weights ? " x " + std::to_string(s.components) + " morph targets" : "");
                fail(file, where + ": output has " + std::to_string(elements) + " elements, expected " +
                               std::to_string(want) + " (" + why + ")");
            }
            if (rotation)
                for (size_t k = 0; k < s.times.size(); ++k) {
                    const double* q = s.values.data() + k * perKey + (cubic ? 4 : 0);
                    if (std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]) < 1e-12)
                        fail(file, where + ": output key " + std::to_string(k) + " is a zero quaternion");
                }
        }
        out.push_back(std::move(anim));
    }
    return out;
}

} // namespace canopy::gltf
