// glTF nodes, skins and animations into SceneAnimation (animation.h), every value checked with a
// one-line error that names the file and the object: rest transforms and morph weights of the
// nodes, the skins' joints and inverse bind matrices, the animations' channels and samplers
// (glTF 2.0 3.11). The dynamic instances' geometry is the importer's (gltf_import.cpp).
// Internal to engine/scene.
#pragma once
#include <string>
#include <vector>
#include "animation.h"

namespace tinygltf {
class Model;
}

namespace canopy::gltf {

/// Node `node`'s rest transform (translation / rotation, normalised / scale, or matrix) and its
/// morph weights (the node's, else its mesh's, else zeros, one per morph target of the mesh's
/// primitives); `parent` left at -1. Bad values (wrong counts, non-finite numbers, a zero
/// quaternion, weights that do not match the targets) are errors naming the node.
AnimNode readNode(const tinygltf::Model& model, int node, const std::string& file);

/// The morph target count of mesh `mesh`'s primitives (an error where they differ), 0 without targets.
size_t morphTargetCount(const tinygltf::Model& model, int mesh, const std::string& file);

/// Completes `nodes` (one per glTF node, the rendered ones already read with their parents):
/// the others are read too, with their parent from the nodes' `children` (where that makes no
/// cycle and the child is not rendered under another parent).
void readOtherNodes(const tinygltf::Model& model, const std::string& file, const std::vector<bool>& rendered,
                    std::vector<AnimNode>& nodes);

/// Every skin: joints (existing nodes), inverse bind matrices (MAT4 FLOAT, at least one per joint;
/// identity where the skin has none).
std::vector<Skin> readSkins(const tinygltf::Model& model, const std::string& file);

/// Every animation, against `nodes` (filled): channels (an existing sampler and node; paths
/// translation, rotation, scale, weights; a channel on a node with `matrix` or of path `pointer`
/// (KHR_animation_pointer) is a warning and dropped, any other path an error), samplers (input FLOAT SCALAR, finite and strictly increasing; output
/// FLOAT VEC3 / VEC4 / SCALAR or normalized integers for rotation and weights, one element per
/// input time, three for CUBICSPLINE, times the target count for weights), duration.
std::vector<Animation> readAnimations(const tinygltf::Model& model, const std::string& file,
                                      const std::vector<AnimNode>& nodes, std::vector<std::string>& warnings);

} // namespace canopy::gltf
