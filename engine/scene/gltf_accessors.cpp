#include "gltf_accessors.h"
#include <algorithm>
#include <cmath>
#include <cstring>
#include <tiny_gltf.h>
#include "gltf_source.h"

namespace canopy::gltf {

namespace {

constexpr uint64_t kMaxElements = 1ull << 31;
// An accessor without a bufferView is zeros (plus sparse entries): a count with no data behind
// it. Capped so that a few bytes of JSON cannot ask for gigabytes.
constexpr uint64_t kMaxUnbackedElements = 1ull << 24;

std::string str(uint64_t v) { return std::to_string(v); }

size_t componentSize(int ct) {
    switch (ct) {
    case TINYGLTF_COMPONENT_TYPE_BYTE:
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return 1;
    case TINYGLTF_COMPONENT_TYPE_SHORT:
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: return 2;
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
    case TINYGLTF_COMPONENT_TYPE_FLOAT: return 4;
    default: return 0; // INT (5124) and DOUBLE are not glTF 2.0 component types
    }
}

std::string componentName(int ct) {
    switch (ct) {
    case TINYGLTF_COMPONENT_TYPE_BYTE: return "5120 (BYTE)";
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return "5121 (UNSIGNED_BYTE)";
    case TINYGLTF_COMPONENT_TYPE_SHORT: return "5122 (SHORT)";
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: return "5123 (UNSIGNED_SHORT)";
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: return "5125 (UNSIGNED_INT)";
    case TINYGLTF_COMPONENT_TYPE_FLOAT: return "5126 (FLOAT)";
    default: return std::to_string(ct) + " (not a glTF component type)";
    }
}

int componentCount(int type) {
    switch (type) {
    case TINYGLTF_TYPE_SCALAR: return 1;
    case TINYGLTF_TYPE_VEC2: return 2;
    case TINYGLTF_TYPE_VEC3: return 3;
    case TINYGLTF_TYPE_VEC4: return 4;
    case TINYGLTF_TYPE_MAT4: return 16; // FLOAT only (inverseBindMatrices): no column padding
    default: return 0; // MAT2, MAT3: not read by the importer
    }
}

std::string typeName(int type) {
    switch (type) {
    case TINYGLTF_TYPE_SCALAR: return "SCALAR";
    case TINYGLTF_TYPE_VEC2: return "VEC2";
    case TINYGLTF_TYPE_VEC3: return "VEC3";
    case TINYGLTF_TYPE_VEC4: return "VEC4";
    case TINYGLTF_TYPE_MAT2: return "MAT2";
    case TINYGLTF_TYPE_MAT3: return "MAT3";
    case TINYGLTF_TYPE_MAT4: return "MAT4";
    default: return std::to_string(type);
    }
}

template <class T> T load(const unsigned char* p) {
    T v;
    std::memcpy(&v, p, sizeof v);
    return v;
}

// glTF's normalized-integer decoding (spec 3.11): signed values clamp at -1.
double readComponent(const unsigned char* p, int ct, bool normalized) {
    switch (ct) {
    case TINYGLTF_COMPONENT_TYPE_BYTE: {
        double v = load<int8_t>(p);
        return normalized ? std::max(v / 127.0, -1.0) : v;
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: {
        double v = load<uint8_t>(p);
        return normalized ? v / 255.0 : v;
    }
    case TINYGLTF_COMPONENT_TYPE_SHORT: {
        double v = load<int16_t>(p);
        return normalized ? std::max(v / 32767.0, -1.0) : v;
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
        double v = load<uint16_t>(p);
        return normalized ? v / 65535.0 : v;
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: return load<uint32_t>(p);
    default: return load<float>(p);
    }
}

// Checks that `count` elements of `elementSize` bytes, `stride` apart from `offset`, lie inside
// bufferView `view`; returns the first element's address (nullptr when count is 0).
const unsigned char* viewRange(const tinygltf::Model& m, int view, uint64_t offset, uint64_t count,
                               uint64_t stride, uint64_t elementSize, const std::string& file,
                               const std::string& who) {
    if (view < 0 || size_t(view) >= m.bufferViews.size())
        fail(file, who + ": bufferView " + std::to_string(view) + " does not exist");
    const tinygltf::BufferView& bv = m.bufferViews[size_t(view)];
    if (count == 0) return nullptr;
    uint64_t span = 0, end = 0;
    if (__builtin_mul_overflow(count - 1, stride, &span) || __builtin_add_overflow(span, elementSize, &span) ||
        __builtin_add_overflow(span, offset, &end))
        fail(file, who + ": byte range overflows (count " + str(count) + ", stride " + str(stride) + ")");
    if (end > bv.byteLength)
        fail(file, who + ": byte range " + str(offset) + ".." + str(end) + " exceeds bufferView " +
                       std::to_string(view) + " length " + str(bv.byteLength));
    // checkBufferViews already proved byteOffset + byteLength <= buffer size.
    return m.buffers[size_t(bv.buffer)].data.data() + bv.byteOffset + offset;
}

// What an accessor of one role may be.
struct Spec {
    std::vector<int> componentTypes;
    std::vector<int> types;
    // Integer components must be normalized (TEXCOORD_n, COLOR_0); otherwise (POSITION, NORMAL,
    // indices) normalized must not be set at all.
    bool normalizedIntegers = false;
};

std::string allowedList(const Spec& spec) {
    std::string s;
    for (int ct : spec.componentTypes) s += (s.empty() ? "" : " or ") + componentName(ct);
    return s;
}

std::string allowedTypes(const Spec& spec) {
    std::string s;
    for (int t : spec.types) s += (s.empty() ? "" : " or ") + typeName(t);
    return s;
}

// An accessor's components as doubles, `components` per element.
struct Components {
    std::vector<double> values;
    size_t components = 0;
    size_t count() const { return components ? values.size() / components : 0; }
};

void applySparse(const tinygltf::Model& m, const tinygltf::Accessor& a, const std::string& file,
                 const std::string& who, std::vector<double>& out) {
    const auto& sp = a.sparse;
    const int ct = a.componentType;
    const size_t cs = componentSize(ct), n = size_t(componentCount(a.type)), elem = cs * n;
    if (sp.count < 1 || uint64_t(sp.count) > a.count)
        fail(file, who + ": sparse count " + std::to_string(sp.count) + " is outside 1.." + str(a.count));
    const int ict = sp.indices.componentType;
    if (ict != TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE && ict != TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT &&
        ict != TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT)
        fail(file, who + ": sparse indices componentType " + componentName(ict) + " is not an unsigned integer type");
    if (sp.indices.byteOffset < 0 || sp.values.byteOffset < 0) fail(file, who + ": negative sparse byteOffset");
    const size_t ics = componentSize(ict);
    const uint64_t count = uint64_t(sp.count);
    const unsigned char* ip = viewRange(m, sp.indices.bufferView, uint64_t(sp.indices.byteOffset), count, ics, ics,
                                        file, who + " sparse indices");
    const unsigned char* vp = viewRange(m, sp.values.bufferView, uint64_t(sp.values.byteOffset), count, elem, elem,
                                        file, who + " sparse values");
    for (uint64_t k = 0; k < count; ++k) {
        uint64_t target = uint64_t(readComponent(ip + k * ics, ict, false));
        if (target >= a.count)
            fail(file, who + ": sparse index " + str(target) + " (entry " + str(k) + ") is out of range (count " +
                           str(a.count) + ")");
        for (size_t c = 0; c < n; ++c)
            out[target * n + c] = readComponent(vp + k * elem + c * cs, ct, a.normalized);
    }
}

// All components of an accessor as doubles (exact for every glTF component type; normalized
// integers decoded to [0, 1] or [-1, 1]).
Components readComponents(const tinygltf::Model& m, int index, const std::string& file, const std::string& use,
                          const Spec& spec) {
    if (index < 0 || size_t(index) >= m.accessors.size())
        fail(file, use + ": accessor " + std::to_string(index) + " does not exist");
    const tinygltf::Accessor& a = m.accessors[size_t(index)];
    const std::string who = "accessor " + std::to_string(index) + " (" + use + ")";
    const int ct = a.componentType;
    if (std::find(spec.componentTypes.begin(), spec.componentTypes.end(), ct) == spec.componentTypes.end())
        fail(file, who + ": componentType " + componentName(ct) + ", expected " + allowedList(spec));
    if (std::find(spec.types.begin(), spec.types.end(), a.type) == spec.types.end())
        fail(file, who + ": type " + typeName(a.type) + ", expected " + allowedTypes(spec));
    // glTF forbids normalized for FLOAT and for indices; TEXCOORD_n and COLOR_0 integers need it.
    if (a.normalized && (!spec.normalizedIntegers || ct == TINYGLTF_COMPONENT_TYPE_FLOAT))
        fail(file, who + ": normalized must not be set for " + componentName(ct));
    if (!a.normalized && spec.normalizedIntegers && ct != TINYGLTF_COMPONENT_TYPE_FLOAT)
        fail(file, who + ": componentType " + componentName(ct) + " must be normalized");
    const bool backed = a.bufferView != -1;
    const uint64_t limit = backed ? kMaxElements : kMaxUnbackedElements;
    if (a.count > limit) fail(file, who + ": count " + str(a.count) + " exceeds the limit of " + str(limit));

    const size_t cs = componentSize(ct), n = size_t(componentCount(a.type)), elem = cs * n;
    uint64_t stride = elem;
    const unsigned char* base = nullptr;
    if (backed) { // range first: the count is only believed once the bytes behind it exist
        if (a.bufferView >= 0 && size_t(a.bufferView) < m.bufferViews.size()) {
            uint64_t declared = m.bufferViews[size_t(a.bufferView)].byteStride;
            if (declared != 0 && declared < elem)
                fail(file, who + ": bufferView " + std::to_string(a.bufferView) + " byteStride " + str(declared) +
                               " is smaller than the element size " + str(elem));
            if (declared != 0) stride = declared;
        }
        base = viewRange(m, a.bufferView, a.byteOffset, a.count, stride, elem, file, who);
    }
    Components out;
    out.components = n;
    out.values.assign(a.count * n, 0.0);
    if (backed) {
        for (uint64_t i = 0; i < a.count; ++i)
            for (size_t c = 0; c < n; ++c)
                out.values[i * n + c] = readComponent(base + i * stride + c * cs, ct, a.normalized);
    }
    if (a.sparse.isSparse) applySparse(m, a, file, who, out.values);
    return out;
}

std::string accessorName(int accessor, const std::string& use) {
    return "accessor " + std::to_string(accessor) + " (" + use + ")";
}

// A vertex attribute has one element per vertex: as many as POSITION has.
void checkCount(const Components& c, size_t vertexCount, int accessor, const std::string& file, const std::string& use) {
    if (c.count() != vertexCount)
        fail(file, accessorName(accessor, use) + ": count " + str(c.count()) + " differs from the POSITION count " +
                       str(vertexCount));
}

void checkFinite(const Components& c, int accessor, const std::string& file, const std::string& use) {
    for (size_t i = 0; i < c.values.size(); ++i)
        if (!std::isfinite(c.values[i]))
            fail(file, accessorName(accessor, use) + ": element " + str(i / c.components) +
                           " has a non-finite component (NaN or Inf)");
}

} // namespace

void checkBufferViews(const tinygltf::Model& model, const std::string& file) {
    for (size_t i = 0; i < model.bufferViews.size(); ++i) {
        const auto& bv = model.bufferViews[i];
        const std::string who = "bufferView " + std::to_string(i);
        if (bv.buffer < 0 || size_t(bv.buffer) >= model.buffers.size())
            fail(file, who + ": buffer " + std::to_string(bv.buffer) + " does not exist");
        uint64_t end = 0, size = model.buffers[size_t(bv.buffer)].data.size();
        if (__builtin_add_overflow(uint64_t(bv.byteOffset), uint64_t(bv.byteLength), &end) || end > size)
            fail(file, who + ": byte range " + str(bv.byteOffset) + ".." + str(bv.byteOffset + bv.byteLength) +
                           " exceeds buffer " + std::to_string(bv.buffer) + " length " + str(size));
    }
}

std::vector<glm::vec3> readPositions(const tinygltf::Model& model, int accessor, const std::string& file,
                                     const std::string& use) {
    const std::vector<double> v =
        readComponents(model, accessor, file, use, {{TINYGLTF_COMPONENT_TYPE_FLOAT}, {TINYGLTF_TYPE_VEC3}}).values;
    // NaN/Inf positions are refused rather than dropped: they would poison the BVH bounds and
    // Morton codes of the whole scene, and silently losing triangles hides a broken exporter.
    std::vector<glm::vec3> out(v.size() / 3);
    for (size_t i = 0; i < out.size(); ++i) {
        if (!std::isfinite(v[3 * i]) || !std::isfinite(v[3 * i + 1]) || !std::isfinite(v[3 * i + 2]))
            fail(file, "accessor " + std::to_string(accessor) + " (" + use + "): vertex " + str(i) +
                           " has a non-finite coordinate (NaN or Inf)");
        out[i] = glm::vec3(float(v[3 * i]), float(v[3 * i + 1]), float(v[3 * i + 2]));
    }
    return out;
}

std::vector<uint32_t> readIndices(const tinygltf::Model& model, int accessor, size_t vertexCount,
                                  const std::string& file, const std::string& use) {
    const std::vector<double> v =
        readComponents(model, accessor, file, use,
                       {{TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE, TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT,
                         TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT},
                        {TINYGLTF_TYPE_SCALAR}})
            .values;
    std::vector<uint32_t> out(v.size());
    for (size_t i = 0; i < v.size(); ++i) {
        if (v[i] >= double(vertexCount))
            fail(file, "accessor " + std::to_string(accessor) + " (" + use + "): index " + str(uint64_t(v[i])) +
                           " at position " + str(i) + " is out of range (" + str(vertexCount) + " vertices)");
        out[i] = uint32_t(v[i]);
    }
    return out;
}

std::vector<glm::vec3> readNormals(const tinygltf::Model& model, int accessor, size_t vertexCount,
                                   const std::string& file, const std::string& use) {
    Components c = readComponents(model, accessor, file, use, {{TINYGLTF_COMPONENT_TYPE_FLOAT}, {TINYGLTF_TYPE_VEC3}});
    checkCount(c, vertexCount, accessor, file, use);
    checkFinite(c, accessor, file, use);
    std::vector<glm::vec3> out(c.count());
    for (size_t i = 0; i < out.size(); ++i)
        out[i] = glm::vec3(float(c.values[3 * i]), float(c.values[3 * i + 1]), float(c.values[3 * i + 2]));
    return out;
}

std::vector<glm::vec4> readTangents(const tinygltf::Model& model, int accessor, size_t vertexCount,
                                    const std::string& file, const std::string& use) {
    Components c = readComponents(model, accessor, file, use, {{TINYGLTF_COMPONENT_TYPE_FLOAT}, {TINYGLTF_TYPE_VEC4}});
    checkCount(c, vertexCount, accessor, file, use);
    checkFinite(c, accessor, file, use);
    std::vector<glm::vec4> out(c.count());
    for (size_t i = 0; i < out.size(); ++i) {
        const double* v = &c.values[4 * i];
        out[i] = glm::vec4(float(v[0]), float(v[1]), float(v[2]), float(v[3]));
    }
    return out;
}

std::vector<glm::vec2> readTexCoords(const tinygltf::Model& model, int accessor, size_t vertexCount,
                                     const std::string& file, const std::string& use) {
    Components c = readComponents(model, accessor, file, use,
                                  {{TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE,
                                    TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT},
                                   {TINYGLTF_TYPE_VEC2},
                                   true});
    checkCount(c, vertexCount, accessor, file, use);
    checkFinite(c, accessor, file, use);
    std::vector<glm::vec2> out(c.count());
    for (size_t i = 0; i < out.size(); ++i) out[i] = glm::vec2(float(c.values[2 * i]), float(c.values[2 * i + 1]));
    return out;
}

std::vector<glm::vec4> readColors(const tinygltf::Model& model, int accessor, size_t vertexCount,
                                  const std::string& file, const std::string& use) {
    Components c = readComponents(model, accessor, file, use,
                                  {{TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE,
                                    TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT},
                                   {TINYGLTF_TYPE_VEC3, TINYGLTF_TYPE_VEC4},
                                   true});
    checkCount(c, vertexCount, accessor, file, use);
    checkFinite(c, accessor, file, use);
    const size_t n = c.components;
    std::vector<glm::vec4> out(c.count());
    for (size_t i = 0; i < out.size(); ++i) {
        const double* v = &c.values[n * i];
        out[i] = glm::vec4(float(v[0]), float(v[1]), float(v[2]), n == 4 ? float(v[3]) : 1.0f);
    }
    return out;
}

std::vector<double> readScalars(const tinygltf::Model& model, int accessor, const std::string& file, const std::string& use) {
    Components c = readComponents(model, accessor, file, use, {{TINYGLTF_COMPONENT_TYPE_FLOAT}, {TINYGLTF_TYPE_SCALAR}});
    checkFinite(c, accessor, file, use);
    return c.values;
}

std::vector<double> readAnimationValues(const tinygltf::Model& model, int accessor, const std::string& file,
                                        const std::string& use, int components, bool normalizedIntegers) {
    const int type = components == 1 ? TINYGLTF_TYPE_SCALAR : components == 3 ? TINYGLTF_TYPE_VEC3 : TINYGLTF_TYPE_VEC4;
    Spec spec{{TINYGLTF_COMPONENT_TYPE_FLOAT}, {type}, normalizedIntegers};
    if (normalizedIntegers)
        spec.componentTypes.insert(spec.componentTypes.end(),
                                   {TINYGLTF_COMPONENT_TYPE_BYTE, TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE,
                                    TINYGLTF_COMPONENT_TYPE_SHORT, TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT});
    Components c = readComponents(model, accessor, file, use, spec);
    checkFinite(c, accessor, file, use);
    return c.values;
}

std::vector<glm::dmat4> readMatrices(const tinygltf::Model& model, int accessor, const std::string& file,
                                     const std::string& use) {
    Components c = readComponents(model, accessor, file, use, {{TINYGLTF_COMPONENT_TYPE_FLOAT}, {TINYGLTF_TYPE_MAT4}});
    checkFinite(c, accessor, file, use);
    std::vector<glm::dmat4> out(c.count());
    for (size_t i = 0; i < out.size(); ++i)
        for (int col = 0; col < 4; ++col)
            for (int row = 0; row < 4; ++row) out[i][col][row] = c.values[16 * i + size_t(4 * col + row)];
    return out;
}

std::vector<glm::uvec4> readJoints(const tinygltf::Model& model, int accessor, size_t vertexCount,
                                   const std::string& file, const std::string& use) {
    Components c = readComponents(model, accessor, file, use,
                                  {{TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE, TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT},
                                   {TINYGLTF_TYPE_VEC4}});
    checkCount(c, vertexCount, accessor, file, use);
    std::vector<glm::uvec4> out(c.count());
    for (size_t i = 0; i < out.size(); ++i)
        out[i] = glm::uvec4(uint32_t(c.values[4 * i]), uint32_t(c.values[4 * i + 1]), uint32_t(c.values[4 * i + 2]),
                            uint32_t(c.values[4 * i + 3]));
    return out;
}

std::vector<glm::vec4> readWeights(const tinygltf::Model& model, int accessor, size_t vertexCount,
                                   const std::string& file, const std::string& use) {
    Components c = readComponents(model, accessor, file, use,
                                  {{TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE,
                                    TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT},
                                   {TINYGLTF_TYPE_VEC4},
                                   true});
    checkCount(c, vertexCount, accessor, file, use);
    checkFinite(c, accessor, file, use);
    std::vector<glm::vec4> out(c.count());
    for (size_t i = 0; i < out.size(); ++i)
        out[i] = glm::vec4(float(c.values[4 * i]), float(c.values[4 * i + 1]), float(c.values[4 * i + 2]),
                           float(c.values[4 * i + 3]));
    return out;
}

} // namespace canopy::gltf
