// Animation on the CPU: sampling glTF animation channels (glTF 2.0 3.11 and Appendix C), the
// node hierarchy's world matrices, joint matrices, and the double-precision reference of the
// GPU animate pass (morph targets 3.7.2.2, then linear blend skinning 3.7.3, else the node's
// world transform). Everything here is per frame and small (a few matrices per node), except
// the reference, which tests and the importer's rest pose use.
#include "animation.h"
#include <algorithm>
#include <cctype>
#include <cmath>
#include <thread>
#include <glm/gtc/matrix_inverse.hpp>
#include "engine/core/error.h"

namespace canopy {

namespace {

// Quaternions travel as x y z w (glTF's order) in sampler values.
glm::dquat quatAt(const double* v) { return glm::dquat(v[3], v[0], v[1], v[2]); }

glm::dquat normalizedOrIdentity(glm::dquat q) {
    double len = glm::length(q);
    if (!(len > 0.0) || !std::isfinite(len)) return glm::dquat(1.0, 0.0, 0.0, 0.0);
    return q / len;
}

// Spherical linear interpolation along the shorter arc, of normalised quaternions.
glm::dquat slerpShortest(glm::dquat a, glm::dquat b, double s) {
    a = normalizedOrIdentity(a);
    b = normalizedOrIdentity(b);
    double d = glm::dot(a, b);
    if (d < 0.0) {
        b = -b;
        d = -d;
    }
    glm::dquat r;
    if (d > 1.0 - 1e-12) {
        r = a * (1.0 - s) + b * s; // (nearly) the same rotation: sin(theta) would vanish
    } else {
        double theta = std::acos(std::min(d, 1.0));
        double sinTheta = std::sin(theta);
        r = a * (std::sin((1.0 - s) * theta) / sinTheta) + b * (std::sin(s * theta) / sinTheta);
    }
    return normalizedOrIdentity(r);
}

// The sampler's value at `time`, `components` doubles into out. Rotations (isRotation) are
// slerped (LINEAR) and normalised (every mode).
void sample(const AnimationSampler& s, double time, bool isRotation, double* out) {
    const size_t n = s.components, keys = s.times.size();
    if (keys == 0 || n == 0) return;
    const bool cubic = s.interpolation == Interpolation::CubicSpline;
    const size_t stride = cubic ? 3 * n : n;   // per key
    const size_t valueAt = cubic ? n : 0;      // the value inside a key's block (after the in-tangent)
    auto value = [&](size_t k) { return s.values.data() + k * stride + valueAt; };
    auto finishRotation = [&] {
        if (!isRotation) return;
        glm::dquat q = normalizedOrIdentity(quatAt(out));
        out[0] = q.x, out[1] = q.y, out[2] = q.z, out[3] = q.w;
    };
    if (keys == 1 || !(time > s.times.front())) { // before the first key (or NaN): the first value
        std::copy(value(0), value(0) + n, out);
        return finishRotation();
    }
    if (time >= s.times.back()) {
        std::copy(value(keys - 1), value(keys - 1) + n, out);
        return finishRotation();
    }
    // times[k] <= time < times[k + 1]
    const size_t k = size_t(std::upper_bound(s.times.begin(), s.times.end(), time) - s.times.begin()) - 1;
    const double t0 = s.times[k], t1 = s.times[k + 1], dt = t1 - t0;
    const double u = (time - t0) / dt;
    switch (s.interpolation) {
    case Interpolation::Step:
        std::copy(value(k), value(k) + n, out);
        return finishRotation();
    case Interpolation::Linear:
        if (isRotation) {
            glm::dquat q = slerpShortest(quatAt(value(k)), quatAt(value(k + 1)), u);
            out[0] = q.x, out[1] = q.y, out[2] = q.z, out[3] = q.w;
            return;
        }
        for (size_t c = 0; c < n; ++c) out[c] = value(k)[c] * (1.0 - u) + value(k + 1)[c] * u;
        return;
    case Interpolation::CubicSpline: {
        // Appendix C: v_k, out-tangent b_k of key k; v_k+1, in-tangent a_k+1 of key k + 1.
        const double u2 = u * u, u3 = u2 * u;
        const double hv0 = 2 * u3 - 3 * u2 + 1, hb0 = (u3 - 2 * u2 + u) * dt;
        const double hv1 = -2 * u3 + 3 * u2, ha1 = (u3 - u2) * dt;
        const double* v0 = value(k);
        const double* b0 = s.values.data() + k * stride + 2 * n;
        const double* a1 = s.values.data() + (k + 1) * stride;
        const double* v1 = value(k + 1);
        for (size_t c = 0; c < n; ++c) out[c] = hv0 * v0[c] + hb0 * b0[c] + hv1 * v1[c] + ha1 * a1[c];
        return finishRotation();
    }
    }
}

// fn(i) for i in [0, n): on up to four threads where the work (n items, or `work` for items of
// several) is large (a pose of thousands of nodes), else on this one. Each i writes its own
// outputs only, so the result does not depend on the split.
template <class F>
void parallelFor(size_t n, const F& fn, size_t work = 0) {
    const size_t threads = std::max(work, n) < 2048 || n < 2 ? 1 : std::min<size_t>({4, n, std::max<size_t>(1, std::thread::hardware_concurrency())});
    if (threads <= 1) {
        for (size_t i = 0; i < n; ++i) fn(i);
        return;
    }
    auto range = [&](size_t t) {
        for (size_t i = n * t / threads, end = n * (t + 1) / threads; i < end; ++i) fn(i);
    };
    std::vector<std::thread> helpers;
    for (size_t t = 1; t < threads; ++t) helpers.emplace_back(range, t);
    range(0);
    for (std::thread& h : helpers) h.join();
}

} // namespace

glm::dmat4 nodeLocalMatrix(const AnimNode& n) {
    if (n.hasMatrix) return n.matrix;
    return nodeLocalMatrix(n.translation, n.rotation, n.scale);
}

glm::dmat4 nodeLocalMatrix(const glm::dvec3& translation, const glm::dquat& rotation, const glm::dvec3& scale) {
    glm::dmat4 t(1.0), s(1.0);
    t[3] = glm::dvec4(translation, 1.0);
    s[0][0] = scale.x, s[1][1] = scale.y, s[2][2] = scale.z;
    return t * glm::mat4_cast(rotation) * s;
}

// World matrices from local ones, parents first; `done` and `chain` are working storage.
static void worldMatricesInto(const std::vector<AnimNode>& nodes, const std::vector<glm::dmat4>& local,
                              std::vector<glm::dmat4>& world, std::vector<char>& done, std::vector<uint32_t>& chain) {
    const size_t count = nodes.size();
    world.assign(count, glm::dmat4(1.0));
    done.assign(count, 0);
    chain.clear(); // explicit: a chain of 10^5 nodes must not need 10^5 C++ frames
    for (size_t i = 0; i < count; ++i) {
        if (done[i]) continue;
        // Walk up to a root or a node already done, then down again.
        for (int at = int(i); at >= 0 && !done[size_t(at)]; at = nodes[size_t(at)].parent) {
            if (chain.size() >= count || size_t(at) >= count)
                throw Error("animation: node hierarchy has a cycle or a parent out of range at node " + std::to_string(at));
            chain.push_back(uint32_t(at));
        }
        while (!chain.empty()) {
            uint32_t n = chain.back();
            chain.pop_back();
            int p = nodes[n].parent;
            world[n] = p >= 0 ? world[size_t(p)] * local[n] : local[n];
            done[n] = 1;
        }
    }
}

std::vector<glm::dmat4> worldMatrices(const std::vector<AnimNode>& nodes, const std::vector<glm::dmat4>& local) {
    std::vector<glm::dmat4> world;
    std::vector<char> done;
    std::vector<uint32_t> chain;
    worldMatricesInto(nodes, local, world, done, chain);
    return world;
}

AnimationPose evaluatePose(const SceneAnimation& anim, int animation, double time) {
    AnimationPose pose;
    evaluatePoseInto(anim, animation, time, pose);
    pose.scratch = AnimationPose::Scratch{};
    return pose;
}

void evaluatePoseInto(const SceneAnimation& anim, int animation, double time, AnimationPose& pose) {
    if (animation >= int(anim.animations.size()))
        throw Error("animation " + std::to_string(animation) + " does not exist (" +
                    std::to_string(anim.animations.size()) + " animations)");
    const size_t count = anim.nodes.size();
    AnimationPose::Scratch& lp = pose.scratch; // the local TRS of every node, as the animation leaves it
    lp.translation.resize(count);
    lp.rotation.resize(count);
    lp.scale.resize(count);
    pose.weights.resize(count);
    for (size_t i = 0; i < count; ++i) {
        const AnimNode& n = anim.nodes[i];
        lp.translation[i] = n.translation;
        lp.rotation[i] = n.rotation;
        lp.scale[i] = n.scale;
        pose.weights[i].assign(n.weights.begin(), n.weights.end());
    }
    lp.animated.assign(count, 0); // a TRS channel set this node's local transform
    if (animation >= 0) {
        const Animation& a = anim.animations[size_t(animation)];
        auto used = [&](const AnimationChannel& c) {
            return c.node < count && c.sampler < a.samplers.size() && !anim.nodes[c.node].hasMatrix;
        };
        // Every channel's value first (the slerps are most of a big pose's time: spread over
        // threads), each into its own place; then applied in channel order, as glTF lists them.
        lp.valueAt.assign(a.channels.size() + 1, 0);
        for (size_t k = 0; k < a.channels.size(); ++k)
            lp.valueAt[k + 1] = lp.valueAt[k] + (used(a.channels[k]) ? a.samplers[a.channels[k].sampler].components : 0);
        lp.value.assign(lp.valueAt.back(), 0.0);
        parallelFor(a.channels.size(), [&](size_t k) {
            const AnimationChannel& c = a.channels[k];
            if (used(c)) sample(a.samplers[c.sampler], time, c.path == ChannelPath::Rotation, lp.value.data() + lp.valueAt[k]);
        });
        for (size_t k = 0; k < a.channels.size(); ++k) {
            const AnimationChannel& c = a.channels[k];
            if (!used(c)) continue;
            const double* v = lp.value.data() + lp.valueAt[k];
            const size_t n = lp.valueAt[k + 1] - lp.valueAt[k];
            switch (c.path) {
            case ChannelPath::Translation:
                if (n == 3) lp.translation[c.node] = glm::dvec3(v[0], v[1], v[2]), lp.animated[c.node] = 1;
                break;
            case ChannelPath::Rotation:
                if (n == 4) lp.rotation[c.node] = quatAt(v), lp.animated[c.node] = 1;
                break;
            case ChannelPath::Scale:
                if (n == 3) lp.scale[c.node] = glm::dvec3(v[0], v[1], v[2]), lp.animated[c.node] = 1;
                break;
            case ChannelPath::Weights: pose.weights[c.node].assign(v, v + n); break;
            }
        }
    }
    lp.local.resize(count);
    parallelFor(count, [&](size_t i) {
        lp.local[i] = lp.animated[i] ? nodeLocalMatrix(lp.translation[i], lp.rotation[i], lp.scale[i]) : nodeLocalMatrix(anim.nodes[i]);
    });
    worldMatricesInto(anim.nodes, lp.local, pose.world, lp.done, lp.chain);
    pose.skinJointOffset.clear();
    size_t joints = 0;
    for (const Skin& skin : anim.skins) {
        pose.skinJointOffset.push_back(uint32_t(joints));
        joints += skin.joints.size();
    }
    pose.jointMatrices.resize(joints);
    parallelFor(anim.skins.size(), [&](size_t s) {
        const Skin& skin = anim.skins[s];
        for (size_t j = 0; j < skin.joints.size(); ++j) {
            glm::dmat4 w = skin.joints[j] < count ? pose.world[skin.joints[j]] : glm::dmat4(1.0);
            glm::dmat4 ib = j < skin.inverseBind.size() ? skin.inverseBind[j] : glm::dmat4(1.0);
            pose.jointMatrices[pose.skinJointOffset[s] + j] = w * ib;
        }
    }, joints);
}

namespace {

// The morphed rest-space position (normals: `deltas` = normalDeltas) of vertex v of `inst`.
glm::dvec3 morphed(const std::vector<glm::vec3>& base, const std::vector<glm::vec3>& deltas,
                   const DynamicInstance& inst, const std::vector<double>& weights, uint32_t v) {
    glm::dvec3 p(base[inst.firstVertex + v]);
    if (deltas.empty()) return p;
    for (uint32_t t = 0; t < inst.targetCount && t < weights.size(); ++t)
        p += weights[t] * glm::dvec3(deltas[inst.firstDelta + size_t(t) * inst.vertexCount + v]);
    return p;
}

// Sum over the vertex's influences of weight * joint matrix (linear blend skinning).
glm::dmat4 skinMatrix(const AnimatedGeometry& g, const AnimationPose& pose, const DynamicInstance& inst, uint32_t v) {
    glm::dmat4 m(0.0);
    const uint32_t offset = pose.skinJointOffset[size_t(inst.skin)];
    const size_t at = size_t(inst.firstVertex) + v;
    for (uint32_t set = 0; set < inst.jointSets; ++set) {
        const glm::uvec4 j = set == 0 ? g.joints0[at] : g.joints1[at];
        const glm::vec4 w = set == 0 ? g.weights0[at] : g.weights1[at];
        for (int c = 0; c < 4; ++c) m += double(w[c]) * pose.jointMatrices[offset + j[c]];
    }
    return m;
}

} // namespace

std::vector<glm::dvec3> animatedPositionsReference(const SceneAnimation& anim, const AnimationPose& pose) {
    const AnimatedGeometry& g = anim.geometry;
    std::vector<glm::dvec3> out(g.positions.size());
    for (const DynamicInstance& inst : g.instances) {
        const std::vector<double>& weights = pose.weights[inst.node];
        for (uint32_t v = 0; v < inst.vertexCount; ++v) {
            glm::dvec4 p(morphed(g.positions, g.positionDeltas, inst, weights, v), 1.0);
            glm::dmat4 m = inst.skin >= 0 ? skinMatrix(g, pose, inst, v) : pose.world[inst.node];
            out[inst.firstVertex + v] = glm::dvec3(m * p);
        }
    }
    return out;
}

std::vector<glm::dvec3> animatedNormalsReference(const SceneAnimation& anim, const AnimationPose& pose) {
    const AnimatedGeometry& g = anim.geometry;
    std::vector<glm::dvec3> out(g.positions.size(), glm::dvec3(0.0));
    if (g.normals.empty()) return out;
    for (const DynamicInstance& inst : g.instances) {
        const std::vector<double>& weights = pose.weights[inst.node];
        glm::dmat3 nodeNormal = glm::inverseTranspose(glm::dmat3(pose.world[inst.node]));
        for (uint32_t v = 0; v < inst.vertexCount; ++v) {
            glm::dvec3 rest(g.normals[inst.firstVertex + v]);
            if (rest == glm::dvec3(0.0)) continue; // the primitive has no NORMAL
            glm::dvec3 n = morphed(g.normals, g.normalDeltas, inst, weights, v);
            n = inst.skin >= 0 ? glm::inverseTranspose(glm::dmat3(skinMatrix(g, pose, inst, v))) * n : nodeNormal * n;
            double len = glm::length(n);
            out[inst.firstVertex + v] = len > 0.0 && std::isfinite(len) ? n / len : glm::dvec3(0.0);
        }
    }
    return out;
}

int findAnimation(const SceneAnimation& anim, const std::string& spec) {
    if (spec.empty()) return anim.animations.empty() ? -1 : 0;
    const std::string where = "option --animation " + spec + ": ";
    if (anim.animations.empty()) throw Error(where + "the scene has no animations");
    if (std::all_of(spec.begin(), spec.end(), [](unsigned char c) { return std::isdigit(c); }) && spec.size() < 10) {
        size_t index = std::stoul(spec);
        if (index < anim.animations.size()) return int(index);
    }
    for (size_t i = 0; i < anim.animations.size(); ++i)
        if (anim.animations[i].name == spec) return int(i);
    std::string list;
    for (size_t i = 0; i < anim.animations.size(); ++i) {
        const Animation& a = anim.animations[i];
        list += (i ? ", " : "") + std::to_string(i) + (a.name.empty() ? "" : " '" + a.name + "'");
    }
    throw Error(where + "no animation of that number or name (the scene has " + std::to_string(anim.animations.size()) +
                ": " + list + ")");
}

} // namespace canopy
