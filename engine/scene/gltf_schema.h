// The JSON types of every glTF property Canopy reads, checked against the glTF 2.0 schema before
// tinygltf parses the file: tinygltf 2.7 drops a property of the wrong type without a word (an
// object where the schema wants an array, a string where it wants an index), so a file that is
// wrong would load as a different scene. Internal to engine/scene.
#pragma once
#include <string>
#include <nlohmann/json.hpp>

namespace tinygltf {
class Model;
}

namespace canopy {
struct Scene;
}

namespace canopy::gltf {

/// Throws canopy::Error "FILE: /meshes/0/primitives/0/indices: expected an integer index, got a
/// string" (the property's JSON pointer) for the first property of the wrong type.
void checkSchemaTypes(const std::string& file, const nlohmann::json& doc);

/// For a scene without a triangle: the one warning line that says why ("FILE: nothing to draw:
/// the file has no meshes"); "" where the scene has triangles.
std::string nothingToDrawWarning(const std::string& file, const tinygltf::Model& model, const Scene& scene);

} // namespace canopy::gltf
