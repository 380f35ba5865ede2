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
/// TANGENT: FLOAT VEC4 (xyz as stored, w the bitangent's sign; the caller transforms them).
std::vector<glm::vec4> readTangents(const tinygltf::Model& model, int accessor, size_t vertexCount,
                                    const std::string& file, const std::string& use);
/// TEXCOORD_n: VEC2 of FLOAT, or of normalized UNSIGNED_BYTE / UNSIGNED_SHORT.
std::vector<glm::vec2> readTexCoords(const tinygltf::Model& model, int accessor, size_t vertexCount,
                                     const std::string& file, const std::string& use);
/// COLOR_0: VEC3 (alpha 1) or VEC4 of FLOAT, or of normalized UNSIGNED_BYTE / UNSIGNED_SHORT.
std::vector<glm::vec4> readColors(const tinygltf::Model& model, int accessor, size_t vertexCount,
                                  const std::string& file, const std::string& use);

/// Animation and skin data, sparse applied, every component finite.
/// Sampler input (times): FLOAT SCALAR.
std::vector<double> readScalars(const tinygltf::Model& model, int accessor, const std::string& file,
                                const std::string& use);
/// Sampler output: `components` per element (1: SCALAR, 3: VEC3, 4: VEC4) of FLOAT, or where
/// `normalizedIntegers` (rotation, weights: glTF 2.0 3.11) also of normalized BYTE, UNSIGNED_BYTE,
/// SHORT or UNSIGNED_SHORT, decoded to [-1, 1] / [0, 1].
std::vector<double> readAnimationValues(const tinygltf::Model& model, int accessor, const std::string& file,
                                        const std::string& use, int components, bool normalizedIntegers);
/// inverseBindMatrices: MAT4 of FLOAT, column-major as stored.
std::vector<glm::dmat4> readMatrices(const tinygltf::Model& model, int accessor, const std::string& file,
                                     const std::string& use);
/// JOINTS_n: VEC4 of UNSIGNED_BYTE / UNSIGNED_SHORT (not normalized), `vertexCount` elements.
std::vector<glm::uvec4> readJoints(const tinygltf::Model& model, int accessor, size_t vertexCount,
                                   const std::string& file, const std::string& use);
/// WEIGHTS_n: VEC4 of FLOAT, or of normalized UNSIGNED_BYTE / UNSIGNED_SHORT, `vertexCount` elements.
std::vector<glm::vec4> readWeights(const tinygltf::Model& model, int accessor, size_t vertexCount,
                                   const std::string& file, const std::string& use);

} // namespace canopy::gltf
