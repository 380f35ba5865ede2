#include "gltf_source.h"
#include <algorithm>
#include <cctype>
#include <array>
#include <bit>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <optional>
#include <nlohmann/json.hpp>
#include <tiny_gltf.h>
#include "engine/core/error.h"
#include "gltf_schema.h"

namespace fs = std::filesystem;

namespace canopy::gltf {

namespace {

// extensionsRequired entries Canopy accepts (it may not use all of them yet).
constexpr std::array kSupportedExtensions = {
    "KHR_lights_punctual",  "KHR_materials_emissive_strength", "KHR_materials_transmission",
    "KHR_materials_ior",    "KHR_texture_transform",           "KHR_materials_volume",
};

// tinygltf turns JSON into its Value tree recursively; real files nest < 10 levels.
constexpr int kMaxJsonDepth = 128;
constexpr size_t kMaxFileBytes = 0xFFFFFFFFull; // tinygltf takes lengths as unsigned int
constexpr uint32_t kChunkJson = 0x4E4F534Au, kChunkBin = 0x004E4942u;

static_assert(std::endian::native == std::endian::little, "GLB and glTF buffers are little-endian");

uint32_t readU32(const std::vector<unsigned char>& b, size_t at) {
    uint32_t v;
    std::memcpy(&v, b.data() + at, 4);
    return v;
}

bool readFile(const fs::path& p, std::vector<unsigned char>& out) {
    std::ifstream in(p, std::ios::binary);
    if (!in) return false;
    in.seekg(0, std::ios::end);
    std::streamoff size = in.tellg();
    if (size < 0) return false;
    in.seekg(0);
    out.resize(size_t(size));
    return size == 0 || bool(in.read(reinterpret_cast<char*>(out.data()), size));
}

// True when p, with "..", "." and symlinks resolved, is inside folder (itself canonical).
bool insideFolder(const fs::path& folder, const fs::path& p) {
    std::error_code ec;
    fs::path c = fs::weakly_canonical(fs::absolute(p, ec), ec);
    if (ec) return false;
    auto mismatch = std::mismatch(folder.begin(), folder.end(), c.begin(), c.end());
    return mismatch.first == folder.end();
}

// ---- file-system callbacks handed to tinygltf ------------------------------------------------

struct FsGuard {
    fs::path folder;
};

bool fsFileExists(const std::string& path, void* user) {
    std::error_code ec;
    return insideFolder(static_cast<FsGuard*>(user)->folder, path) && fs::is_regular_file(path, ec);
}

// tinygltf's default expands "~" and $VARS (wordexp); a scene file must not do that.
std::string fsExpandFilePath(const std::string& path, void*) { return path; }

bool fsReadWholeFile(std::vector<unsigned char>* out, std::string* err, const std::string& path,
                     void* user) {
    if (!insideFolder(static_cast<FsGuard*>(user)->folder, path)) {
        if (err) *err = "refused: outside the scene folder";
        return false;
    }
    if (!readFile(path, *out)) {
        if (err) *err = "cannot read the file";
        return false;
    }
    return true;
}

bool fsWriteWholeFile(std::string* err, const std::string&, const std::vector<unsigned char>&, void*) {
    if (err) *err = "writing is disabled";
    return false;
}

// Keeps the encoded bytes (PNG, JPEG, ...) in image.image, as_is set: only the images that a
// used material reads are decoded, later, by gltf_materials.cpp.
bool keepEncodedImage(tinygltf::Image* image, const int, std::string*, std::string*, int, int,
                      const unsigned char* bytes, int size, void*) {
    image->image.assign(bytes, bytes + std::max(size, 0));
    image->as_is = true;
    image->width = image->height = -1;
    image->component = image->bits = -1;
    return true;
}

// ---- URI checks ------------------------------------------------------------------------------

// RFC 3986 scheme: ALPHA *( ALPHA / DIGIT / "+" / "-" / "." ) ":"
std::optional<std::string> uriScheme(const std::string& uri) {
    if (uri.empty() || !std::isalpha(static_cast<unsigned char>(uri[0]))) return std::nullopt;
    for (size_t i = 1; i < uri.size(); ++i) {
        unsigned char c = static_cast<unsigned char>(uri[i]);
        if (c == ':') return uri.substr(0, i);
        if (!std::isalnum(c) && c != '+' && c != '-' && c != '.') return std::nullopt;
    }
    return std::nullopt;
}

int hexValue(char c) {
    if (c >= '0' && c <= '9') return c - '0';
    if (c >= 'a' && c <= 'f') return c - 'a' + 10;
    if (c >= 'A' && c <= 'F') return c - 'A' + 10;
    return -1;
}

// Decodes the way tinygltf will before opening the file ('%XX', and '+' as a space), so that the
// path checked here is the path it opens. Malformed escapes are refused rather than guessed.
std::optional<std::string> decodeUri(const std::string& uri) {
    std::string out;
    for (size_t i = 0; i < uri.size(); ++i) {
        if (uri[i] == '+') {
            out += ' ';
        } else if (uri[i] == '%') {
            int hi = i + 2 < uri.size() ? hexValue(uri[i + 1]) : -1;
            int lo = hi >= 0 ? hexValue(uri[i + 2]) : -1;
            if (lo < 0) return std::nullopt;
            out += char(hi * 16 + lo);
            i += 2;
        } else {
            out += uri[i];
        }
    }
    return out;
}

std::string shortUri(const std::string& uri) {
    return uri.size() <= 80 ? uri : uri.substr(0, 77) + "...";
}

// Returns the file a URI names (inside the folder), or nullopt for a data: URI.
std::optional<fs::path> resolveUri(const SourceFile& src, const std::string& what, const std::string& uri) {
    if (uri.empty()) fail(src.path, what + ": empty uri");
    if (auto scheme = uriScheme(uri)) {
        std::string lower = *scheme;
        std::transform(lower.begin(), lower.end(), lower.begin(), [](unsigned char c) { return std::tolower(c); });
        if (lower == "data") return std::nullopt;
        fail(src.path, what + ": uri '" + shortUri(uri) + "' has scheme '" + *scheme +
                           ":' (only data: URIs and relative paths are allowed)");
    }
    auto decoded = decodeUri(uri);
    if (!decoded) fail(src.path, what + ": uri '" + shortUri(uri) + "' has a malformed %-escape");
    if (std::any_of(decoded->begin(), decoded->end(), [](unsigned char c) { return c < 0x20; }))
        fail(src.path, what + ": uri '" + shortUri(uri) + "' contains control characters");
    if ((*decoded)[0] == '/' || (*decoded)[0] == '\\')
        fail(src.path, what + ": uri '" + shortUri(uri) + "' is an absolute path (must be relative to the scene folder)");
    fs::path p = src.folder / *decoded;
    if (!insideFolder(src.folder, p))
        fail(src.path, what + ": uri '" + shortUri(uri) + "' resolves outside the scene folder");
    return p;
}

void checkBufferUri(const SourceFile& src, size_t index, const nlohmann::json& buffer) {
    std::string what = "buffer " + std::to_string(index);
    auto uri = buffer.find("uri");
    if (uri == buffer.end() || !uri->is_string()) {
        if (!src.binary) fail(src.path, what + ": has no uri");
        return; // GLB: the BIN chunk
    }
    std::string u = uri->get<std::string>();
    auto file = resolveUri(src, what, u);
    if (!file) {
        if (!tinygltf::IsDataURI(u))
            fail(src.path, what + ": unsupported data URI (expected base64 application/octet-stream or application/gltf-buffer)");
        return; // decoded and size-checked by tinygltf
    }
    what += " '" + shortUri(u) + "'";
    std::error_code ec;
    if (!fs::is_regular_file(*file, ec)) fail(src.path, what + ": file not found");
    auto size = fs::file_size(*file, ec);
    if (ec) fail(src.path, what + ": cannot read the file");
    auto length = buffer.find("byteLength");
    if (length != buffer.end() && length->is_number_unsigned()) {
        uint64_t expected = length->get<uint64_t>();
        if (size < expected)
            fail(src.path, what + ": file is truncated: " + std::to_string(size) + " bytes, byteLength is " +
                               std::to_string(expected));
        if (size > expected) // tinygltf 2.7 insists on equality
            fail(src.path, what + ": file is " + std::to_string(size) + " bytes but byteLength is " +
                               std::to_string(expected));
    }
}

// An image URI must be safe to open (else the whole file is refused); one whose bytes will be
// missing gets its reason in `problem`, an error only once a used material reads the image.
void checkImageUri(const SourceFile& src, size_t index, const nlohmann::json& image, std::string& problem) {
    auto uri = image.find("uri");
    if (uri == image.end() || !uri->is_string()) return; // bufferView image (or tinygltf's error)
    std::string u = uri->get<std::string>();
    std::string what = "image " + std::to_string(index);
    auto file = resolveUri(src, what, u);
    if (!file) {
        if (!tinygltf::IsDataURI(u)) problem = "unsupported data URI media type (PNG and JPEG are supported)";
        return;
    }
    std::error_code ec;
    if (!fs::is_regular_file(*file, ec)) {
        problem = "file not found";
        return;
    }
    // tinygltf refuses the whole file for an empty image file, in words that name nothing.
    if (fs::file_size(*file, ec) == 0 && !ec) fail(src.path, what + " '" + shortUri(u) + "': file is empty");
}

// tinygltf 2.7 takes &buffer.data[view.byteOffset] for every bufferView image before any range
// check (ours run after parsing): make sure that address is inside the declared buffer.
void checkImageView(const SourceFile& src, const nlohmann::json& doc, size_t index, const nlohmann::json& image) {
    auto view = image.find("bufferView");
    auto views = doc.find("bufferViews");
    auto buffers = doc.find("buffers");
    if (view == image.end() || !view->is_number_unsigned() || views == doc.end() || !views->is_array() ||
        buffers == doc.end() || !buffers->is_array())
        return; // tinygltf reports these
    // An unsigned field, or nullopt when absent or of another type (tinygltf judges those).
    auto field = [](const nlohmann::json& o, const char* key, std::optional<uint64_t> absent) -> std::optional<uint64_t> {
        auto it = o.find(key);
        if (it == o.end()) return absent;
        if (!it->is_number_unsigned()) return std::nullopt;
        return it->get<uint64_t>();
    };
    uint64_t v = view->get<uint64_t>();
    if (v >= views->size() || !(*views)[v].is_object()) return;
    const auto& bv = (*views)[v];
    auto b = field(bv, "buffer", std::nullopt), offset = field(bv, "byteOffset", 0), len = field(bv, "byteLength", 0);
    if (!b || !offset || !len || *b >= buffers->size() || !(*buffers)[*b].is_object()) return;
    auto bufferLength = field((*buffers)[*b], "byteLength", std::nullopt);
    if (!bufferLength) return;
    uint64_t size = *bufferLength, end = 0, length = *len;
    if (*offset >= size || __builtin_add_overflow(*offset, length, &end) || end > size)
        fail(src.path, "image " + std::to_string(index) + ": bufferView " + std::to_string(v) + " byte range " +
                           std::to_string(*offset) + ".." + std::to_string(*offset + length) + " exceeds buffer " +
                           std::to_string(*b) + " length " + std::to_string(size));
}

void checkNesting(const SourceFile& src) {
    int depth = 0;
    bool inString = false, escaped = false;
    for (char c : src.json) {
        if (inString) {
            if (escaped) escaped = false;
            else if (c == '\\') escaped = true;
            else if (c == '"') inString = false;
        } else if (c == '"') {
            inString = true;
        } else if (c == '{' || c == '[') {
            if (++depth > kMaxJsonDepth)
                fail(src.path, "JSON nests deeper than " + std::to_string(kMaxJsonDepth) + " levels");
        } else if (c == '}' || c == ']') {
            --depth;
        }
    }
}

// GLB: 12-byte header, JSON chunk, optional BIN chunk. tinygltf 2.7 lets a BIN chunk claim 8
// bytes more than the file holds (it forgets the chunk header), so the layout is checked here.
void checkGlb(SourceFile& s) {
    const auto& b = s.bytes;
    if (b.size() < 20) fail(s.path, "GLB file is too short (" + std::to_string(b.size()) + " bytes)");
    uint32_t version = readU32(b, 4), length = readU32(b, 8);
    if (version != 2) fail(s.path, "GLB version " + std::to_string(version) + " is not 2");
    if (length > b.size())
        fail(s.path, "GLB header length " + std::to_string(length) + " exceeds the file size " +
                         std::to_string(b.size()) + " (truncated file?)");
    uint64_t jsonLength = readU32(b, 12);
    if (readU32(b, 16) != kChunkJson) fail(s.path, "GLB first chunk is not JSON");
    if (jsonLength == 0 || 20 + jsonLength > length)
        fail(s.path, "GLB JSON chunk length " + std::to_string(jsonLength) + " does not fit the file");
    uint64_t binAt = 20 + jsonLength;
    if (binAt < length) {
        if (binAt + 8 > length) fail(s.path, "GLB chunk header after the JSON chunk is cut off");
        uint64_t binLength = readU32(b, size_t(binAt));
        if (readU32(b, size_t(binAt) + 4) == kChunkBin && binAt + 8 + binLength > length)
            fail(s.path, "GLB BIN chunk length " + std::to_string(binLength) + " exceeds the file (truncated file?)");
    }
    s.binary = true;
    s.glbLength = length;
    s.json = std::string_view(reinterpret_cast<const char*>(b.data()) + 20, size_t(jsonLength));
}

} // namespace

std::string firstLine(const std::string& text) {
    size_t start = 0;
    while (start < text.size()) {
        size_t end = text.find_first_of("\r\n", start);
        if (end == std::string::npos) end = text.size();
        std::string line;
        for (size_t i = start; i < end; ++i)
            if (static_cast<unsigned char>(text[i]) >= 0x20 || text[i] == '\t') line += text[i] == '\t' ? ' ' : text[i];
        size_t a = line.find_first_not_of(' '), z = line.find_last_not_of(' ');
        if (a != std::string::npos) {
            line = line.substr(a, z - a + 1);
            return line.size() <= 300 ? line : line.substr(0, 297) + "...";
        }
        start = end + 1;
    }
    return "";
}

std::string named(const std::string& kind, size_t index, const std::string& name) {
    return kind + " " + std::to_string(index) + (name.empty() ? "" : " '" + name + "'");
}

std::string number(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%g", v);
    return buf;
}

void fail(const std::string& file, const std::string& what) {
    std::string line = firstLine(what);
    throw Error(firstLine(file) + ": " + (line.empty() ? "unknown error" : line));
}

SourceFile readSource(const std::string& path) {
    SourceFile s;
    s.path = path;
    std::error_code ec;
    if (!fs::exists(path, ec)) fail(path, "file not found");
    if (!fs::is_regular_file(path, ec)) fail(path, "not a regular file");
    s.folder = fs::weakly_canonical(fs::absolute(path, ec), ec).parent_path();
    if (ec) fail(path, "cannot resolve the file's folder");
    if (!readFile(path, s.bytes)) fail(path, "cannot read the file");
    if (s.bytes.empty()) fail(path, "file is empty");
    if (s.bytes.size() > kMaxFileBytes) fail(path, "file is larger than 4 GiB");

    bool magic = s.bytes.size() >= 4 && std::memcmp(s.bytes.data(), "glTF", 4) == 0;
    if (magic) {
        checkGlb(s);
    } else {
        std::string ext = fs::path(path).extension().string();
        std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
        if (ext == ".glb") fail(path, "not a GLB file (no 'glTF' magic)");
        // Neither GLB nor JSON (an OBJ, an image): named as such, not as a JSON parse error.
        size_t first = 0;
        if (s.bytes.size() >= 3 && std::memcmp(s.bytes.data(), "\xEF\xBB\xBF", 3) == 0) first = 3; // a UTF-8 BOM
        while (first < s.bytes.size() && std::isspace(s.bytes[first])) ++first;
        if (ext != ".gltf" && (first == s.bytes.size() || s.bytes[first] != '{'))
            fail(path, "not a glTF file (Canopy reads .gltf and .glb scenes)");
        s.json = std::string_view(reinterpret_cast<const char*>(s.bytes.data()), s.bytes.size());
    }
    return s;
}
// glTF 2.0 only (asset.version "2.x"), and sizes and offsets that are non-negative integers:
// tinygltf 2.7 reads a negative byteOffset as 0 and never looks at the version.
static void checkVersionAndCounts(const SourceFile& src, const nlohmann::json& doc) {
    auto asset = doc.find("asset");
    if (asset == doc.end() || !asset->is_object()) fail(src.path, "invalid glTF: no 'asset' object");
    auto version = asset->find("version");
    if (version == asset->end() || !version->is_string())
        fail(src.path, "invalid glTF: asset.version is missing or not a string");
    std::string v = version->get<std::string>();
    if (v.rfind("2.", 0) != 0) fail(src.path, "glTF version '" + v + "' is not supported (Canopy reads glTF 2.x)");
    const std::pair<const char*, std::vector<const char*>> counted[] = {
        {"buffers", {"byteLength"}},
        {"bufferViews", {"byteOffset", "byteLength", "byteStride"}},
        {"accessors", {"byteOffset", "count"}}};
    for (const auto& [array, keys] : counted) {
        auto list = doc.find(array);
        if (list == doc.end() || !list->is_array()) continue;
        std::string singular = std::string(array).substr(0, std::string(array).size() - 1);
        for (size_t i = 0; i < list->size(); ++i) {
            const nlohmann::json& item = (*list)[i];
            if (!item.is_object()) continue;
            for (const char* key : keys) {
                auto f = item.find(key);
                if (f != item.end() && !(f->is_number_unsigned() || (f->is_number_integer() && f->get<int64_t>() >= 0)))
                    fail(src.path, singular + " " + std::to_string(i) + ": " + key + " " + f->dump() +
                                       " is not a non-negative integer");
            }
        }
    }
}


ImageProblems precheckJson(const SourceFile& src) {
    checkNesting(src);
    nlohmann::json doc;
    try {
        doc = nlohmann::json::parse(src.json.begin(), src.json.end());
    } catch (const nlohmann::json::exception& e) {
        // A file that does not even start as a JSON object (an OBJ, a PNG renamed) is no glTF at
        // all; one that does (or starts with a comment, as JSON-with-comments) is broken JSON.
        size_t first = src.json.find_first_not_of(" \t\r\n");
        if (first != std::string_view::npos && src.json[first] != '{' && src.json[first] != '/' && src.json[first] != '[')
            fail(src.path, "not a glTF file (neither glTF JSON nor GLB)");
        std::string msg = e.what();
        if (auto close = msg.find("] "); msg.rfind("[json.exception", 0) == 0 && close != std::string::npos)
            msg = msg.substr(close + 2); // drop nlohmann's "[json.exception.parse_error.101] "
        fail(src.path, "invalid JSON: " + msg);
    }
    if (!doc.is_object()) fail(src.path, "invalid glTF: the JSON root is not an object");
    checkVersionAndCounts(src, doc);
    checkSchemaTypes(src.path, doc); // tinygltf drops a property of the wrong type silently

    if (auto req = doc.find("extensionsRequired"); req != doc.end() && req->is_array()) {
        for (const auto& e : *req) {
            if (!e.is_string()) continue;
            std::string name = e.get<std::string>();
            if (std::find(kSupportedExtensions.begin(), kSupportedExtensions.end(), name) == kSupportedExtensions.end())
                fail(src.path, "required extension '" + name + "' is not supported by Canopy");
        }
    }
    if (auto buffers = doc.find("buffers"); buffers != doc.end() && buffers->is_array())
        for (size_t i = 0; i < buffers->size(); ++i)
            if ((*buffers)[i].is_object()) checkBufferUri(src, i, (*buffers)[i]);
    ImageProblems problems;
    if (auto images = doc.find("images"); images != doc.end() && images->is_array()) {
        problems.resize(images->size());
        for (size_t i = 0; i < images->size(); ++i)
            if ((*images)[i].is_object()) {
                checkImageUri(src, i, (*images)[i], problems[i]);
                checkImageView(src, doc, i, (*images)[i]);
            }
    }
    return problems;
}

void parseModel(const SourceFile& src, tinygltf::Model& model, std::vector<std::string>& warnings) {
    tinygltf::TinyGLTF loader;
    FsGuard guard{src.folder};
    loader.SetFsCallbacks({&fsFileExists, &fsExpandFilePath, &fsReadWholeFile, &fsWriteWholeFile, &guard});
    loader.SetImageLoader(&keepEncodedImage, nullptr);
    std::string err, warn;
    std::string base = src.folder.string();
    bool ok = false;
    try {
        if (src.binary)
            ok = loader.LoadBinaryFromMemory(&model, &err, &warn, src.bytes.data(), unsigned(src.glbLength), base);
        else
            ok = loader.LoadASCIIFromString(&model, &err, &warn, src.json.data(), unsigned(src.json.size()), base);
    } catch (const std::bad_alloc&) {
        throw;
    } catch (const std::exception& e) {
        fail(src.path, std::string("glTF parse failed: ") + e.what());
    }
    if (!ok) fail(src.path, err.empty() ? "tinygltf could not load the file" : err);
    // tinygltf's `warn` only ever speaks about images that precheckJson already judged in its
    // own words (ImageProblems); non-fatal complaints it left in `err` become warnings.
    for (size_t start = 0; start < err.size();) {
        size_t end = err.find('\n', start);
        if (end == std::string::npos) end = err.size();
        std::string line = firstLine(err.substr(start, end - start));
        if (!line.empty()) warnings.push_back(src.path + ": " + line);
        start = end + 1;
    }
    (void)warn;
}

} // namespace canopy::gltf
