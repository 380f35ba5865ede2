// glTF animation as the frame needs it: the node tree with its rest TRS, skins, morph weights and
// animation channels (evaluated on the CPU per frame: a few matrices, never geometry), and the
// rest-space vertex data of every dynamic mesh instance (animated, skinned or morphed), which the
// GPU `animate` pass (shaders/animate.comp) turns into world-space triangles each frame.
// Semantics: glTF 2.0 spec 3.11 (animations), 3.7.3 (skins), 3.7.2.2 (morph targets).
#pragma once
#include <cstdint>
#include <string>
#include <vector>
#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>

namespace canopy {

enum class Interpolation { Linear, Step, CubicSpline };
enum class ChannelPath { Translation, Rotation, Scale, Weights };

struct AnimationSampler {
    std::vector<double> times;   ///< strictly increasing (import checks), seconds
    std::vector<double> values;  ///< flat: per key `components` values (x3 for CUBICSPLINE: in-tangent, value, out-tangent)
    uint32_t components = 0;     ///< 3 (T, S), 4 (R: x y z w), or the morph target count (weights)
    Interpolation interpolation = Interpolation::Linear;
};

struct AnimationChannel {
    uint32_t sampler = 0;
    uint32_t node = 0;
    ChannelPath path = ChannelPath::Translation;
};

struct Animation {
    std::string name;
    std::vector<AnimationSampler> samplers;
    std::vector<AnimationChannel> channels;
    double duration = 0.0;       ///< the last key time over all samplers
};

struct AnimNode {
    int parent = -1;                         ///< -1: a root of the rendered scene
    bool hasMatrix = false;                  ///< a node with `matrix` is never animated (spec)
    glm::dmat4 matrix{1.0};
    glm::dvec3 translation{0.0}, scale{1.0};
    glm::dquat rotation{1.0, 0.0, 0.0, 0.0}; ///< w, x, y, z (glm's constructor order)
    std::vector<double> weights;             ///< morph weights at rest (node's, else the mesh's, else 0)
};

struct Skin {
    std::vector<uint32_t> joints;            ///< node indices
    std::vector<glm::dmat4> inverseBind;     ///< one per joint (identity when the skin has none)
};

/// One dynamic mesh primitive instance: node `node` draws it, its triangles are
/// Scene::triangles[firstTriangle, firstTriangle + triangleCount) (the flattened order), their
/// corners index its vertices [firstVertex, firstVertex + vertexCount) of the rest arrays below.
struct DynamicInstance {
    uint32_t node = 0;
    int skin = -1;                  ///< skinned: positions from the skin's joints (the node's transform ignored, spec)
    uint32_t firstVertex = 0, vertexCount = 0;
    uint32_t firstTriangle = 0, triangleCount = 0;
    uint32_t firstCorner = 0;       ///< into AnimatedGeometry::corners: 3 per triangle, local vertex indices,
                                    ///< winding already as emitted (strips, fans, mirroring flips applied;
                                    ///< the flip is decided once, at rest: the determinant of the node's rest
                                    ///< world matrix, or for a skinned instance of its skin's first joint
                                    ///< matrix at rest. An animation that mirrors later does not re-flip.)
    uint32_t targetCount = 0;       ///< morph targets of this primitive
    uint32_t firstDelta = 0;        ///< into the delta arrays: target t, vertex v at firstDelta + t * vertexCount + v
    uint32_t jointSets = 0;         ///< 0, 1 or 2 (JOINTS_0/WEIGHTS_0, JOINTS_1/WEIGHTS_1)
};

/// Rest-space vertex data of every dynamic instance, concatenated (float, as the GPU reads it).
struct AnimatedGeometry {
    std::vector<glm::vec3> positions, normals;          ///< normals empty when no dynamic primitive has NORMAL,
                                                        ///< else zeros for the vertices of those without (face normals there)
    std::vector<glm::vec3> positionDeltas, normalDeltas; ///< morph targets (zeros for a target without that attribute;
                                                        ///< normalDeltas empty when no target has NORMAL, else as long as positionDeltas)
    std::vector<glm::uvec4> joints0, joints1;            ///< per vertex, empty unless some instance has the set
    std::vector<glm::vec4> weights0, weights1;           ///< (zeros for instances without the set)
    std::vector<uint32_t> corners;
    std::vector<DynamicInstance> instances;
};

struct SceneAnimation {
    std::vector<AnimNode> nodes;            ///< every glTF node (index = glTF node index)
    std::vector<Skin> skins;
    std::vector<Animation> animations;
    AnimatedGeometry geometry;
    /// Whether the scene has anything that moves (an animation channel on a rendered node, or a
    /// skin/morph instance whose pose differs from rest); false: no animate pass, no rebuild.
    bool dynamic() const { return !geometry.instances.empty() && !animations.empty(); }
};

/// The pose at one time: what the animate pass needs for the frame.
struct AnimationPose {
    std::vector<glm::dmat4> world;           ///< per node
    std::vector<std::vector<double>> weights;///< per node (morph weights)
    std::vector<glm::dmat4> jointMatrices;   ///< per skin joint, skins concatenated: world(joint) * inverseBind
    std::vector<uint32_t> skinJointOffset;   ///< first joint matrix of each skin
    /// evaluatePoseInto's working storage, kept so that a frame loop poses without allocating
    /// (a fresh megabyte per frame cost more in page faults than the pose's arithmetic).
    struct Scratch {
        std::vector<glm::dvec3> translation, scale;
        std::vector<glm::dquat> rotation;
        std::vector<char> animated, done;
        std::vector<glm::dmat4> local;
        std::vector<uint32_t> chain;
        std::vector<double> value;     ///< every channel's sampled value, concatenated
        std::vector<size_t> valueAt;   ///< where channel k's value starts in `value`
    } scratch;
};

/// Evaluates animation `animation` (index into SceneAnimation::animations; -1: the rest pose) at
/// `time` seconds: before the first key the first value, after the last the last (no looping here;
/// the viewer loops by wrapping its time), STEP, LINEAR (slerp for rotations, shortest arc),
/// CUBICSPLINE (Hermite with the tangents scaled by the key interval; rotations normalised).
AnimationPose evaluatePose(const SceneAnimation& anim, int animation, double time);
/// The same into `pose`, reusing its storage (the session's per-frame pose).
void evaluatePoseInto(const SceneAnimation& anim, int animation, double time, AnimationPose& pose);

/// The double-precision CPU reference of the animate pass: every dynamic instance's vertices in
/// world space at `pose` (morph, then skin or node transform), concatenated as in the geometry.
std::vector<glm::dvec3> animatedPositionsReference(const SceneAnimation& anim, const AnimationPose& pose);

/// The double-precision CPU reference of the animate pass's shading normals, one per vertex as
/// above: (rest normal + sum_t w_t * normal delta_t), then by the inverse transpose of the blended
/// joint matrix (sum of w * joint matrix) or of the node's world matrix, normalised. Zero where the
/// instance's primitive has no NORMAL (its rest normal is zero) or the normal degenerates: the
/// triangle's face normal stands in there, as the importer does for static triangles.
std::vector<glm::dvec3> animatedNormalsReference(const SceneAnimation& anim, const AnimationPose& pose);

/// A node's local matrix: `matrix`, else T * R * S (the importer's rest transforms use the same code).
glm::dmat4 nodeLocalMatrix(const AnimNode& node);
glm::dmat4 nodeLocalMatrix(const glm::dvec3& translation, const glm::dquat& rotation, const glm::dvec3& scale);

/// World matrices of `nodes` from their local matrices through AnimNode::parent, without
/// recursion (any depth); throws canopy::Error on a parent cycle.
std::vector<glm::dmat4> worldMatrices(const std::vector<AnimNode>& nodes, const std::vector<glm::dmat4>& local);

/// Index of the animation named or numbered by `spec` ("" = the first, or -1 when there are none);
/// throws canopy::Error "--animation SPEC: ..." listing the names when there is no such animation.
int findAnimation(const SceneAnimation& anim, const std::string& spec);

} // namespace canopy
