// Getting a glTF file into a tinygltf::Model safely: the container (GLB chunks checked here,
// tinygltf 2.7 checks them loosely), a JSON pre-check (required extensions, every buffer and image
// URI) and file-system callbacks that refuse any read outside the scene file's folder.
// Internal to engine/scene.
#pragma once
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace tinygltf {
class Model;
}

namespace canopy::gltf {

/// Throws canopy::Error "FILE: WHAT", WHAT collapsed to its first meaningful line.
[[noreturn]] void fail(const std::string& file, const std::string& what);

/// "material 3 'Glass'" (or "material 3" without a name): how messages name a glTF object.
std::string named(const std::string& kind, size_t index, const std::string& name);

/// A number as messages write it (%g).
std::string number(double v);

/// The first non-empty line of a (possibly multi-line) message, trimmed, control characters
/// dropped, cut to a readable length (tinygltf likes to echo whole data URIs).
std::string firstLine(const std::string& text);

struct SourceFile {
    std::string path;                 // as the caller gave it: the name used in messages
    std::filesystem::path folder;     // canonical folder of the file: reads must stay inside it
    std::vector<unsigned char> bytes; // the whole file
    bool binary = false;              // GLB container
    size_t glbLength = 0;             // GLB header length (checked <= bytes.size())
    std::string_view json;            // the JSON text: the whole file, or the GLB JSON chunk
};

/// Reads the file and, for GLB, checks the header and chunk layout.
SourceFile readSource(const std::string& path);

/// Per image of the JSON, why its bytes will be missing after parsing ("file not found",
/// "unsupported data URI media type ..."), or "" where they should be there.
using ImageProblems = std::vector<std::string>;

/// Parses the JSON (good parse errors), then checks extensionsRequired against what Canopy
/// supports and every buffer/image URI (data: or a relative path inside the folder; buffers must
/// exist with the declared byteLength). A missing image is no error here (only a used one is).
ImageProblems precheckJson(const SourceFile& src);

/// tinygltf with the restricted file-system callbacks and an image loader that keeps each
/// image's encoded bytes in Image::image (as_is = true) and decodes nothing.
void parseModel(const SourceFile& src, tinygltf::Model& model, std::vector<std::string>& warnings);

} // namespace canopy::gltf
