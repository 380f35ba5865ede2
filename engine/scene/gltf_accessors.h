// Reading glTF accessors with every range checked (tinygltf 2.7 checks almost none of them):
// bufferView inside its buffer, accessor elements inside their bufferView, strides, component
// types, sparse substitution (indices and values ranges too). Internal to engine/scene.
#pragma once
#include <cstdint>
#include <string>
#include <vector>
#include <glm/glm.hpp>

namespace tinygltf {
class Model;
}

namespace canopy::gltf {

/// Every bufferView must lie inside its buffer's data (catches truncated buffers).
void checkBufferViews(const tinygltf::Model& model, const std::string& file);

/// `use` names the accessor's role in messages, e.g. "POSITION of mesh 0 'Cube' primitive 0".
/// POSITION: FLOAT VEC3, sparse applied, every coordinate finite.
std::vector<glm::vec3> readPositions(const tinygltf::Model& model, int accessor, const std::string& file,
                                     const std::string& use);

/// Indices: UNSIGNED_BYTE/SHORT/INT SCALAR, not normalized, sparse applied, each < vertexCount.
std::vector<uint32_t> readIndices(const tinygltf::Model& model, int accessor, size_t vertexCount,
                                  const std::string& file, const std::string& use);

/// Vertex attributes, each with exactly `vertexCount` elements (the primitive's POSITION count)
/// and every component finite, sparse applied.
/// NORMAL: FLOAT VEC3 (as stored; the caller transforms and normalises).
std::vector<glm::vec3> readNormals(const tinygltf::Model& model, int accessor, size_t vertexCount,
                                   const std::string& file, const std::string& use);
/// TEXCOORD_n: VEC2 of FLOAT, or of normalized UNSIGNED_BYTE / UNSIGNED_SHORT.
std::vector<glm::vec2> readTexCoords(const tinygltf::Model& model, int accessor, size_t vertexCount,
                                     const std::string& file, const std::string& use);
/// COLOR_0: VEC3 (alpha 1) or VEC4 of FLOAT, or of normalized UNSIGNED_BYTE / UNSIGNED_SHORT.
std::vector<glm::vec4> readColors(const tinygltf::Model& model, int accessor, size_t vertexCount,
                                  const std::string& file, const std::string& use);

} // namespace canopy::gltf
