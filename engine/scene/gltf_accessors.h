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

} // namespace canopy::gltf
