// Per-triangle vertex attributes (NORMAL, TEXCOORD_0/1, COLOR_0, TANGENT) of the primitive instances the
// importer emitted, in the order of their triangles, corners in the emitted order. Internal to
// engine/scene.
#pragma once
#include <array>
#include <cstdint>
#include <string>
#include <vector>
#include <glm/glm.hpp>
#include "scene.h"

namespace tinygltf {
class Model;
}

namespace canopy::gltf {

/// Positions in a primitive's vertex (or index) list of the corners of triangle t, as the
/// triangle is emitted: glTF 2.0 3.7.2.1 for TRIANGLES (4), TRIANGLE_STRIP (5) and
/// TRIANGLE_FAN (6), then corners b and c swapped when `flip` (a mirroring world transform),
/// so that the winding stays counter-clockwise seen from the front.
std::array<size_t, 3> triangleCorners(int mode, uint64_t t, bool flip);

/// One node's instance of one mesh primitive, and where its triangles are in Scene::triangles.
struct PrimitiveInstance {
    int mesh = 0;
    size_t primitive = 0;
    glm::dmat4 world{1.0};
    bool flip = false;
    const std::vector<uint32_t>* indices = nullptr; // nullptr: not indexed (lives in the importer's cache)
    size_t vertexCount = 0;                          // the POSITION count
    size_t firstTriangle = 0;
    uint64_t triangles = 0;
};

/// Fills the attribute arrays of `scene` (one entry per triangle): normals when some instance
/// has NORMAL (transformed by the inverse transpose of its world matrix and normalised; the
/// face normal where a primitive has none or a normal does not survive the transform), uv0 /
/// uv1 when a triangle's material samples that set (zeros where a primitive lacks it; a warning
/// where its own material samples it), colors when some instance has COLOR_0 (white elsewhere).
/// `setsRead[m]`: bit n set when material m samples TEXCOORD_n.
void readAttributes(const tinygltf::Model& model, const std::string& file, const std::vector<PrimitiveInstance>& instances,
                    const std::vector<uint32_t>& setsRead, Scene& scene);

/// Fills scene.tangents when a triangle's material has a normal texture (after readAttributes and
/// the dynamic instances' rest normals): for each instance whose material has one, TANGENT
/// transformed by its world matrix (w times the sign of its determinant) where the primitive has
/// it and the instance is static (`dynamic[i]` false), else generated from its placed triangles,
/// their normals and the normal texture's uvs (tangents.h), with one warning for the animated
/// instances (their tangents stay the rest pose's).
void readTangents(const tinygltf::Model& model, const std::string& file, const std::vector<PrimitiveInstance>& instances,
                  const std::vector<bool>& dynamic, Scene& scene);

} // namespace canopy::gltf
