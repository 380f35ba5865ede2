// "skinned:N": a generated skinned scene for the animate benchmark (issue: animation): a grid of
// tubes, every tube a chain of 16 joints that sway over 2 s, about N triangles in all, each vertex
// weighted to its two nearest joints (linear blend skinning as glTF defines it).
#include <cmath>
#include <cstdlib>
#include <glm/gtc/matrix_transform.hpp>
#include "core/error.h"
#include "generated_scene.h"

namespace canopy {

namespace {

constexpr uint32_t kJoints = 16;
constexpr uint32_t kAround = 16; // vertices around a ring

glm::dquat axisAngle(glm::dvec3 axis, double angle) { return glm::angleAxis(angle, glm::normalize(axis)); }

} // namespace

Scene skinnedScene(const std::string& name, uint64_t triangles) {
    Scene s;
    s.path = name;
    SceneAnimation& a = s.animation;
    // One tube: rings along y from 0 to 4, 2 * kAround triangles between two rings.
    const uint32_t ringsPerTube = 65, trianglesPerTube = (ringsPerTube - 1) * kAround * 2;
    const uint32_t tubes = uint32_t(std::max<uint64_t>(1, (triangles + trianglesPerTube - 1) / trianglesPerTube));
    const uint32_t side = uint32_t(std::ceil(std::sqrt(double(tubes))));
    // Nodes: per tube a root at its place and a chain of kJoints joints.
    Animation sway;
    sway.name = "sway";
    sway.duration = 2.0;
    AnimatedGeometry& g = a.geometry;
    for (uint32_t k = 0; k < tubes; ++k) {
        AnimNode root;
        root.translation = glm::dvec3(double(k % side) * 1.5, 0.0, double(k / side) * 1.5);
        const uint32_t rootIndex = uint32_t(a.nodes.size());
        a.nodes.push_back(root);
        Skin skin;
        for (uint32_t j = 0; j < kJoints; ++j) {
            AnimNode joint;
            joint.parent = int(j == 0 ? rootIndex : rootIndex + j);
            joint.translation = glm::dvec3(0.0, j == 0 ? 0.0 : 4.0 / kJoints, 0.0);
            const uint32_t index = uint32_t(a.nodes.size());
            a.nodes.push_back(joint);
            skin.joints.push_back(index);
            // Bind pose: joint j at height j * 4 / kJoints, no rotation.
            skin.inverseBind.push_back(glm::translate(glm::dmat4(1.0), glm::dvec3(0.0, -4.0 * j / kJoints, 0.0)));
            // Each joint sways about z (and x, phase by tube) by a few degrees, 3 keys over 2 s.
            AnimationSampler sm;
            sm.components = 4;
            sm.times = {0.0, 1.0, 2.0};
            const double phase = 0.3 * k, amp = 0.12;
            for (double t : sm.times) {
                glm::dquat q = axisAngle({std::cos(phase), 0.0, 1.0}, amp * std::sin(3.14159265 * t + phase + 0.2 * j));
                sm.values.insert(sm.values.end(), {q.x, q.y, q.z, q.w});
            }
            sway.samplers.push_back(sm);
            sway.channels.push_back({uint32_t(sway.samplers.size() - 1), index, ChannelPath::Rotation});
        }
        DynamicInstance in;
        in.node = rootIndex;
        in.skin = int(a.skins.size());
        in.firstVertex = uint32_t(g.positions.size());
        in.firstTriangle = uint32_t(s.triangles.size());
        in.firstCorner = uint32_t(g.corners.size());
        in.jointSets = 1;
        for (uint32_t r = 0; r < ringsPerTube; ++r) {
            const double y = 4.0 * r / (ringsPerTube - 1), radius = 0.25 * (1.0 - 0.6 * y / 4.0);
            const double jointAt = y / (4.0 / kJoints);
            const uint32_t j0 = std::min<uint32_t>(uint32_t(jointAt), kJoints - 1), j1 = std::min(j0 + 1, kJoints - 1);
            const float w1 = float(std::min(1.0, jointAt - j0)) * (j1 != j0 ? 1.0f : 0.0f);
            for (uint32_t c = 0; c < kAround; ++c) {
                const double phi = 2.0 * 3.14159265358979 * c / kAround;
                g.positions.push_back(glm::vec3(float(radius * std::cos(phi)), float(y), float(radius * std::sin(phi))));
                g.normals.push_back(glm::vec3(float(std::cos(phi)), 0.0f, float(std::sin(phi))));
                g.joints0.push_back(glm::uvec4(j0, j1, 0, 0));
                g.weights0.push_back(glm::vec4(1.0f - w1, w1, 0.0f, 0.0f));
            }
        }
        for (uint32_t r = 0; r + 1 < ringsPerTube; ++r)
            for (uint32_t c = 0; c < kAround; ++c) {
                const uint32_t a0 = r * kAround + c, a1 = r * kAround + (c + 1) % kAround;
                const uint32_t b0 = a0 + kAround, b1 = a1 + kAround;
                for (uint32_t v : {a0, b1, a1, a0, b0, b1}) g.corners.push_back(v);
                for (int t = 0; t < 2; ++t) {
                    gpu::Triangle tri{};
                    tri.material = 0;
                    s.triangles.push_back(tri);
                    s.normals.push_back({});
                }
            }
        in.vertexCount = uint32_t(g.positions.size()) - in.firstVertex;
        in.triangleCount = uint32_t(s.triangles.size()) - in.firstTriangle;
        g.instances.push_back(in);
        a.skins.push_back(skin);
    }
    a.animations.push_back(sway);
    // The rest pose on the CPU, so that the scene is right before any frame animates it.
    const std::vector<glm::dvec3> rest = animatedPositionsReference(a, evaluatePose(a, -1, 0.0));
    for (const DynamicInstance& in : g.instances)
        for (uint32_t t = 0; t < in.triangleCount; ++t) {
            gpu::Triangle& tri = s.triangles[in.firstTriangle + t];
            const uint32_t* c = &g.corners[in.firstCorner + 3 * t];
            tri.v0 = glm::vec3(rest[in.firstVertex + c[0]]);
            tri.v1 = glm::vec3(rest[in.firstVertex + c[1]]);
            tri.v2 = glm::vec3(rest[in.firstVertex + c[2]]);
            const glm::vec3 n = glm::normalize(glm::cross(tri.v1 - tri.v0, tri.v2 - tri.v0));
            s.normals[in.firstTriangle + t] = gpu::TriangleNormals{n, n, n};
        }
    gpu::Material m{glm::vec4(0.7f, 0.75f, 0.8f, 1.0f)};
    m.doubleSided = 1;
    s.materials.push_back(m);
    s.lights.push_back(defaultSunLight());
    s.defaultLight = true;
    s.meshCount = 1;
    s.animated = true;
    s.boundsMin = glm::vec3(-0.5f, -0.5f, -0.5f);
    s.boundsMax = glm::vec3(float(side) * 1.5f, 4.5f, float(side) * 1.5f);
    computeFeatures(s);
    return s;
}

} // namespace canopy
