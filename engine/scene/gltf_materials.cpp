// glTF 2.0 materials (spec 3.9, metallic-roughness, normal and occlusion textures) with
// KHR_materials_emissive_strength, KHR_materials_transmission, KHR_materials_ior,
// KHR_materials_specular, KHR_materials_clearcoat, KHR_materials_volume and
// KHR_texture_transform, each value checked against the schema's range; then the textures of the
// used materials (spec 3.8: textures, images, samplers) decoded and mipmapped (textures.cpp), and
// one warning line per material feature that the used materials ask for and Canopy ignores.
#include "gltf_materials.h"
#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <tuple>
#include <tiny_gltf.h>
#include "textures.h"

namespace canopy::gltf {

namespace {

// KHR_materials_ior: "a value of zero ... effective IOR becomes positive infinity and the Fresnel
// term must evaluate to 1". A large finite value keeps docs/shading.md's formulas finite in
// single precision: f0 = ((ior - 1) / (ior + 1))^2 rounds to 1, 1/ior^2 stays a normal float.
constexpr float kInfiniteIor = 1e18f;

constexpr const char* kSlotNames[kMaterialTextureSlots] = {
    "baseColorTexture", "metallicRoughnessTexture", "emissiveTexture", "normalTexture", "occlusionTexture",
    "specularTexture", "specularColorTexture", "clearcoatTexture", "clearcoatRoughnessTexture"};
// Colour (sRGB) or data (linear) per slot: glTF 3.9.2-3.9.5, the extensions' own text.
constexpr bool kSlotSrgb[kMaterialTextureSlots] = {true, false, true, false, false, false, true, false, false};

// The material extensions Canopy models (docs/shading.md); any other a used material has is one
// warning line naming the materials.
constexpr const char* kModelledExtensions[] = {"KHR_materials_emissive_strength", "KHR_materials_transmission",
                                               "KHR_materials_ior", "KHR_materials_specular", "KHR_materials_clearcoat",
                                               "KHR_materials_volume"};

// attenuationColor 0 has no logarithm: the darkest colour absorbs as this one (e^-13.8 per
// attenuationDistance).
constexpr double kDarkestAttenuation = 1e-6;

class MaterialReader {
public:
    MaterialReader(const tinygltf::Model& m, const std::string& file, size_t index)
        : m_(m), file_(file), mat_(m.materials[index]), who_(named("material", index, mat_.name)) {}

    gpu::Material read(MaterialTextures& textures) {
        gpu::Material g; // glTF's defaults
        const auto& pbr = mat_.pbrMetallicRoughness;
        const auto& f = pbr.baseColorFactor;
        // tinygltf keeps its default for a baseColorFactor of the wrong length (and only warns);
        // the raw values are in its legacy parameter map.
        if (auto raw = mat_.values.find("baseColorFactor"); raw != mat_.values.end() && raw->second.number_array.size() != 4)
            bad("baseColorFactor has " + std::to_string(raw->second.number_array.size()) + " values, expected 4");
        if (f.size() != 4) bad("baseColorFactor has " + std::to_string(f.size()) + " values, expected 4");
        for (int c = 0; c < 4; ++c) g.baseColor[c] = unit("baseColorFactor", f[size_t(c)]);
        g.metallic = unit("metallicFactor", pbr.metallicFactor);
        g.roughness = unit("roughnessFactor", pbr.roughnessFactor);
        const auto& e = mat_.emissiveFactor;
        if (e.size() != 3) bad("emissiveFactor has " + std::to_string(e.size()) + " values, expected 3");
        double strength = 1.0;
        if (const tinygltf::Value* ext = extension(mat_.extensions, "KHR_materials_emissive_strength")) {
            strength = numberIn(*ext, "KHR_materials_emissive_strength", "emissiveStrength", 1.0);
            if (!(strength >= 0.0)) bad("emissiveStrength " + number(strength) + " is negative");
        }
        for (int c = 0; c < 3; ++c) g.emissive[c] = float(unit("emissiveFactor", e[size_t(c)]) * strength);
        if (!std::isfinite(g.emissive.x + g.emissive.y + g.emissive.z)) bad("emissive factor x strength overflows");
        if (const tinygltf::Value* ext = extension(mat_.extensions, "KHR_materials_transmission")) {
            g.transmission = unit("transmissionFactor",
                                  numberIn(*ext, "KHR_materials_transmission", "transmissionFactor", 0.0));
            textures.transmissionTexture = ext->Has("transmissionTexture");
        }
        if (const tinygltf::Value* ext = extension(mat_.extensions, "KHR_materials_ior")) g.ior = ior(*ext);
        g.alphaMode = alphaMode();
        if (!std::isfinite(mat_.alphaCutoff) || mat_.alphaCutoff < 0.0)
            bad("alphaCutoff " + number(mat_.alphaCutoff) + " must be a finite number >= 0");
        g.alphaCutoff = float(mat_.alphaCutoff);
        g.doubleSided = mat_.doubleSided ? 1u : 0u;
        g.baseColorTexture = textureRef(pbr.baseColorTexture, 0, textures);
        g.metallicRoughnessTexture = textureRef(pbr.metallicRoughnessTexture, 1, textures);
        g.emissiveTexture = textureRef(mat_.emissiveTexture, 2, textures);
        g.normalTexture = textureRef(mat_.normalTexture, 3, textures);
        g.occlusionTexture = textureRef(mat_.occlusionTexture, 4, textures);
        if (textures.index[3] >= 0) {
            // The schema gives scale no range; a non-finite one would make every normal NaN.
            if (!std::isfinite(mat_.normalTexture.scale)) bad("normalTexture scale " + number(mat_.normalTexture.scale) + " is not finite");
            g.normalScale = float(mat_.normalTexture.scale);
        }
        if (textures.index[4] >= 0) g.occlusionStrength = unit("occlusionTexture strength", mat_.occlusionTexture.strength);
        layers(g, textures);
        return g;
    }

private:
    const tinygltf::Model& m_;
    const std::string& file_;
    const tinygltf::Material& mat_;
    std::string who_;

    // KHR_materials_specular, _clearcoat and _volume (docs/shading.md "Material layers").
    void layers(gpu::Material& g, MaterialTextures& textures) const {
        if (const tinygltf::Value* ext = extension(mat_.extensions, "KHR_materials_specular")) {
            g.layers |= gpu::kLayerSpecular;
            g.specular = unit("specularFactor", numberIn(*ext, "KHR_materials_specular", "specularFactor", 1.0));
            const glm::dvec3 c = triple(*ext, "KHR_materials_specular", "specularColorFactor", glm::dvec3(1.0));
            for (int k = 0; k < 3; ++k) {
                if (c[k] < 0.0) bad("specularColorFactor " + number(c[k]) + " is negative");
                g.specularColor[k] = float(c[k]);
            }
            g.specularTexture = extensionTexture(*ext, "specularTexture", 5, textures);
            g.specularColorTexture = extensionTexture(*ext, "specularColorTexture", 6, textures);
        }
        if (const tinygltf::Value* ext = extension(mat_.extensions, "KHR_materials_clearcoat")) {
            g.clearcoat = unit("clearcoatFactor", numberIn(*ext, "KHR_materials_clearcoat", "clearcoatFactor", 0.0));
            g.clearcoatRoughness =
                unit("clearcoatRoughnessFactor", numberIn(*ext, "KHR_materials_clearcoat", "clearcoatRoughnessFactor", 0.0));
            g.clearcoatTexture = extensionTexture(*ext, "clearcoatTexture", 7, textures);
            g.clearcoatRoughnessTexture = extensionTexture(*ext, "clearcoatRoughnessTexture", 8, textures);
            textures.clearcoatNormalTexture = ext->Has("clearcoatNormalTexture");
            if (g.clearcoat > 0.0f) g.layers |= gpu::kLayerClearcoat;
        }
        if (const tinygltf::Value* ext = extension(mat_.extensions, "KHR_materials_volume")) {
            // thicknessFactor (and its texture) stands in for geometry a rasteriser lacks: a ray
            // tracer measures the distance inside, so it is read for its range alone.
            if (numberIn(*ext, "KHR_materials_volume", "thicknessFactor", 0.0) < 0.0) bad("thicknessFactor is negative");
            const double distance = numberIn(*ext, "KHR_materials_volume", "attenuationDistance", HUGE_VAL);
            if (!(distance > 0.0)) bad("attenuationDistance " + number(distance) + " must be > 0");
            const glm::dvec3 c = triple(*ext, "KHR_materials_volume", "attenuationColor", glm::dvec3(1.0));
            for (int k = 0; k < 3; ++k) {
                const double ck = unit("attenuationColor", c[k]);
                g.attenuation[k] = std::isinf(distance) ? 0.0f : float(-std::log(std::max(ck, kDarkestAttenuation)) / distance);
            }
            if (g.transmission > 0.0f && (g.attenuation.x > 0.0f || g.attenuation.y > 0.0f || g.attenuation.z > 0.0f))
                g.layers |= gpu::kLayerVolume;
        }
    }

    glm::dvec3 triple(const tinygltf::Value& ext, const char* extName, const char* key, glm::dvec3 absent) const {
        if (!ext.Has(key)) return absent;
        const tinygltf::Value& v = ext.Get(key);
        if (!v.IsArray() || v.ArrayLen() != 3 || !v.Get(0).IsNumber() || !v.Get(1).IsNumber() || !v.Get(2).IsNumber())
            bad(std::string(extName) + " " + key + " is not an array of 3 numbers");
        glm::dvec3 d(v.Get(0).GetNumberAsDouble(), v.Get(1).GetNumberAsDouble(), v.Get(2).GetNumberAsDouble());
        if (!std::isfinite(d.x + d.y + d.z)) bad(std::string(key) + " is not finite");
        return d;
    }

    // A textureInfo inside an extension (tinygltf leaves those as JSON values).
    gpu::TextureRef extensionTexture(const tinygltf::Value& ext, const char* key, int slotIndex, MaterialTextures& textures) const {
        tinygltf::TextureInfo info;
        if (!ext.Has(key)) return textureRef(info, slotIndex, textures);
        const tinygltf::Value& v = ext.Get(key);
        if (!v.IsObject() || !v.Has("index") || !v.Get("index").IsInt()) bad(std::string(key) + " has no integer index");
        info.index = v.Get("index").Get<int>();
        if (v.Has("texCoord")) {
            if (!v.Get("texCoord").IsInt()) bad(std::string(key) + " texCoord is not an integer");
            info.texCoord = v.Get("texCoord").Get<int>();
        }
        if (v.Has("extensions") && v.Get("extensions").Has("KHR_texture_transform"))
            info.extensions["KHR_texture_transform"] = v.Get("extensions").Get("KHR_texture_transform");
        return textureRef(info, slotIndex, textures);
    }

    [[noreturn]] void bad(const std::string& what) const { fail(file_, who_ + ": " + what); }

    // A factor of the core spec or an extension: a number in [0, 1].
    float unit(const std::string& what, double v) const {
        if (!std::isfinite(v)) bad(what + " " + number(v) + " is not finite");
        if (v < 0.0 || v > 1.0) bad(what + " " + number(v) + " is outside [0, 1]");
        return float(v);
    }

    const tinygltf::Value* extension(const tinygltf::ExtensionMap& map, const char* name) const {
        auto it = map.find(name);
        if (it == map.end()) return nullptr;
        if (!it->second.IsObject()) bad(std::string(name) + " is not a JSON object");
        return &it->second;
    }

    double numberIn(const tinygltf::Value& ext, const char* extName, const char* key, double absent) const {
        if (!ext.Has(key)) return absent;
        const tinygltf::Value& v = ext.Get(key);
        if (!v.IsNumber()) bad(std::string(extName) + " " + key + " is not a number");
        double d = v.GetNumberAsDouble();
        if (!std::isfinite(d)) bad(std::string(key) + " " + number(d) + " is not finite");
        return d;
    }

    // The schema: ior is 0 (the specular-glossiness compatibility mode) or >= 1; default 1.5.
    float ior(const tinygltf::Value& ext) const {
        double v = numberIn(ext, "KHR_materials_ior", "ior", 1.5);
        if (v < 0.0) bad("ior " + number(v) + " is negative (KHR_materials_ior allows 0 or >= 1)");
        if (v == 0.0) return kInfiniteIor;
        if (v < 1.0) bad("ior " + number(v) + " is below 1 (KHR_materials_ior allows 0 or >= 1)");
        return float(v);
    }

    uint32_t alphaMode() const {
        if (mat_.alphaMode == "OPAQUE") return gpu::kAlphaOpaque;
        if (mat_.alphaMode == "MASK") return gpu::kAlphaMask;
        if (mat_.alphaMode == "BLEND") return gpu::kAlphaBlend;
        bad("alphaMode '" + firstLine(mat_.alphaMode) + "' is not OPAQUE, MASK or BLEND");
    }

    glm::vec2 pair(const tinygltf::Value& ext, const char* key, glm::vec2 absent, const std::string& slot) const {
        if (!ext.Has(key)) return absent;
        const tinygltf::Value& v = ext.Get(key);
        if (!v.IsArray() || v.ArrayLen() != 2 || !v.Get(0).IsNumber() || !v.Get(1).IsNumber())
            bad(slot + ": KHR_texture_transform " + key + " is not an array of 2 numbers");
        glm::dvec2 d(v.Get(0).GetNumberAsDouble(), v.Get(1).GetNumberAsDouble());
        if (!std::isfinite(d.x) || !std::isfinite(d.y)) bad(slot + ": KHR_texture_transform " + key + " is not finite");
        return glm::vec2(d);
    }

    // TextureInfo, NormalTextureInfo or OcclusionTextureInfo (tinygltf's three; the same fields).
    template <class Info>
    gpu::TextureRef textureRef(const Info& info, int slotIndex, MaterialTextures& textures) const {
        gpu::TextureRef ref = gpu::Material{}.baseColorTexture; // none, identity transform
        if (info.index == -1) return ref;
        const std::string slot = kSlotNames[slotIndex];
        if (info.index < 0 || size_t(info.index) >= m_.textures.size())
            bad(slot + ": texture " + std::to_string(info.index) + " does not exist");
        int texCoord = info.texCoord;
        if (const tinygltf::Value* t = extension(info.extensions, "KHR_texture_transform")) {
            const std::string ext = slot + ": KHR_texture_transform";
            ref.offset = pair(*t, "offset", glm::vec2(0.0f), slot);
            ref.scale = pair(*t, "scale", glm::vec2(1.0f), slot);
            ref.rotation = float(numberIn(*t, "KHR_texture_transform", "rotation", 0.0));
            if (t->Has("texCoord")) {
                const tinygltf::Value& v = t->Get("texCoord");
                if (!v.IsInt()) bad(ext + " texCoord is not an integer");
                texCoord = v.Get<int>();
            }
        }
        if (texCoord < 0 || texCoord > 1)
            bad(slot + " texCoord " + std::to_string(texCoord) + " is not supported (TEXCOORD_0 and TEXCOORD_1 only)");
        ref.texCoord = uint32_t(texCoord);
        textures.index[slotIndex] = info.index;
        return ref;
    }
};

// Sampler state of a gpu::Texture.
struct SamplerState {
    uint32_t wrapS = gpu::kWrapRepeat, wrapT = gpu::kWrapRepeat, nearest = 0;
    auto key() const { return std::make_tuple(wrapS, wrapT, nearest); }
};

// The mip chain of one (image, colour space) inside Scene::texels.
struct Storage {
    uint32_t texelOffset, width, height, levels;
};

class TextureResolver {
public:
    TextureResolver(const tinygltf::Model& m, const std::string& file, const ImageProblems& problems, Scene& scene)
        : m_(m), file_(file), problems_(problems), scene_(scene) {}

    // scene.textures index for glTF texture `t` read as colour (srgb) or as data.
    int texture(int t, bool srgb) {
        const tinygltf::Texture& tex = m_.textures[size_t(t)];
        const std::string who = named("texture", size_t(t), tex.name);
        if (tex.source == -1) fail(file_, who + ": has no source image (PNG and JPEG images through 'source' only)");
        if (tex.source < 0 || size_t(tex.source) >= m_.images.size())
            fail(file_, who + ": source image " + std::to_string(tex.source) + " does not exist");
        if (tex.sampler < -1 || tex.sampler >= int(m_.samplers.size()))
            fail(file_, who + ": sampler " + std::to_string(tex.sampler) + " does not exist");
        SamplerState s = samplerState(tex.sampler);
        if (missingFile(tex.source)) return -1;
        auto key = std::make_tuple(tex.source, srgb, s.key());
        if (auto it = textures_.find(key); it != textures_.end()) return it->second;
        const Storage& st = storage(tex.source, srgb);
        gpu::Texture g{st.texelOffset, st.width, st.height, st.levels, s.wrapS, s.wrapT, srgb ? 1u : 0u, s.nearest};
        scene_.textures.push_back(g);
        return textures_[key] = int(scene_.textures.size() - 1);
    }

private:
    const tinygltf::Model& m_;
    const std::string& file_;
    const ImageProblems& problems_;
    Scene& scene_;
    std::map<std::tuple<int, bool, std::tuple<uint32_t, uint32_t, uint32_t>>, int> textures_;
    std::map<std::pair<int, bool>, Storage> storage_;
    std::map<int, DecodedImage> decoded_; // each image decoded once, even when used both ways
    std::set<int> warnedMissing_;

    uint32_t wrap(int sampler, const char* key, int mode) const {
        switch (mode) {
        case TINYGLTF_TEXTURE_WRAP_REPEAT: return gpu::kWrapRepeat;
        case TINYGLTF_TEXTURE_WRAP_CLAMP_TO_EDGE: return gpu::kWrapClamp;
        case TINYGLTF_TEXTURE_WRAP_MIRRORED_REPEAT: return gpu::kWrapMirror;
        default:
            fail(file_, named("sampler", size_t(sampler), m_.samplers[size_t(sampler)].name) + ": " + key + " " +
                            std::to_string(mode) + " is not 10497 (REPEAT), 33071 (CLAMP_TO_EDGE) or 33648 (MIRRORED_REPEAT)");
        }
    }

    SamplerState samplerState(int sampler) const {
        SamplerState s;
        if (sampler < 0) return s; // no sampler: repeat, linear
        const tinygltf::Sampler& smp = m_.samplers[size_t(sampler)];
        s.wrapS = wrap(sampler, "wrapS", smp.wrapS);
        s.wrapT = wrap(sampler, "wrapT", smp.wrapT);
        if (smp.magFilter != -1 && smp.magFilter != TINYGLTF_TEXTURE_FILTER_NEAREST &&
            smp.magFilter != TINYGLTF_TEXTURE_FILTER_LINEAR)
            fail(file_, named("sampler", size_t(sampler), smp.name) + ": magFilter " + std::to_string(smp.magFilter) +
                            " is not 9728 (NEAREST) or 9729 (LINEAR)");
        s.nearest = smp.magFilter == TINYGLTF_TEXTURE_FILTER_NEAREST ? 1u : 0u;
        return s; // minFilter: every texture is trilinear over its full chain (docs/shading.md)
    }

    // An external image file that is not there: the material's factor alone, and one warning
    // per image (a scene that lost a texture still renders; an image that is there but broken
    // is an error, in decoded()).
    bool missingFile(int i) {
        const tinygltf::Image& img = m_.images[size_t(i)];
        const bool file = !img.uri.empty() && img.uri.rfind("data:", 0) != 0;
        const std::string& problem = size_t(i) < problems_.size() ? problems_[size_t(i)] : std::string();
        if (!file || !img.image.empty() || problem != "file not found") return false;
        if (warnedMissing_.insert(i).second)
            scene_.warnings.push_back(file_ + ": " + named("image", size_t(i), img.uri) +
                                      ": file not found; the materials that read it use their factors alone");
        return true;
    }

    const DecodedImage& decoded(int i) {
        if (auto it = decoded_.find(i); it != decoded_.end()) return it->second;
        const tinygltf::Image& img = m_.images[size_t(i)];
        // Named by its file where it has one (tinygltf keeps uri only for what it took for a file).
        const bool file = !img.uri.empty() && img.uri.rfind("data:", 0) != 0;
        const std::string who = named("image", size_t(i), file ? img.uri : img.name);
        if (img.image.empty()) {
            const std::string& problem = size_t(i) < problems_.size() ? problems_[size_t(i)] : std::string();
            fail(file_, who + ": " + (!problem.empty() ? problem : file ? "cannot read the file" : "has no data"));
        }
        DecodedImage out;
        std::string error;
        if (!decodeImage(img.image.data(), img.image.size(), out, error)) fail(file_, who + ": " + error);
        return decoded_[i] = std::move(out);
    }

    const Storage& storage(int image, bool srgb) {
        auto key = std::make_pair(image, srgb);
        if (auto it = storage_.find(key); it != storage_.end()) return it->second;
        const DecodedImage& img = decoded(image);
        uint64_t at = scene_.texels.size();
        if (at + mipChainTexels(img.width, img.height) > 0xFFFFFFFFull)
            fail(file_, named("image", size_t(image), m_.images[size_t(image)].name) +
                            ": the scene's textures exceed 2^32 texels");
        appendMipChain(img, srgb, scene_.texels);
        return storage_[key] = Storage{uint32_t(at), img.width, img.height, mipLevelCount(img.width, img.height)};
    }
};

// "material 2 'Glass' (and 3 more)": the first of `list` and how many follow.
std::string firstOf(const tinygltf::Model& m, const std::vector<size_t>& list) {
    std::string s = named("material", list[0], m.materials[list[0]].name);
    if (list.size() > 1) s += " (and " + std::to_string(list.size() - 1) + " more)";
    return s;
}

// "Coat, Car paint, material 4": each material's name, or its index where it has none; the
// first kNamesShown and how many more.
std::string materialNames(const tinygltf::Model& m, const std::vector<size_t>& list) {
    constexpr size_t kNamesShown = 8;
    std::string s;
    for (size_t k = 0; k < list.size() && k < kNamesShown; ++k) {
        const std::string& name = m.materials[list[k]].name;
        s += (k ? ", " : "") + (name.empty() ? "material " + std::to_string(list[k]) : firstLine(name));
    }
    if (list.size() > kNamesShown) s += " and " + std::to_string(list.size() - kNamesShown) + " more";
    return s;
}

// One line per material extension that a used material has and Canopy does not model
// (KHR_materials_clearcoat, _sheen, _specular, _volume, _iridescence, _anisotropy, ...), in name
// order; KHR_materials_variants lives on primitives, so it is named from extensionsUsed.
void warnUnmodelledExtensions(const tinygltf::Model& model, const std::string& file, const std::vector<bool>& used,
                              std::vector<std::string>& warnings) {
    std::map<std::string, std::vector<size_t>> users;
    for (size_t i = 0; i < model.materials.size(); ++i) {
        if (i >= used.size() || !used[i]) continue;
        for (const auto& [name, value] : model.materials[i].extensions) {
            bool modelled = false;
            for (const char* known : kModelledExtensions) modelled |= name == known;
            if (!modelled) users[name].push_back(i);
        }
    }
    for (const auto& [name, list] : users)
        warnings.push_back(file + ": " + firstLine(name) + " ignored (materials: " + materialNames(model, list) + ")");
    for (const std::string& name : model.extensionsUsed)
        if (name == "KHR_materials_variants")
            warnings.push_back(file + ": KHR_materials_variants ignored (each primitive's own material is used)");
}

} // namespace

std::vector<gpu::Material> readMaterials(const tinygltf::Model& model, const std::string& file,
                                         std::vector<MaterialTextures>& textures) {
    std::vector<gpu::Material> out;
    textures.assign(model.materials.size(), MaterialTextures{});
    for (size_t i = 0; i < model.materials.size(); ++i) out.push_back(MaterialReader(model, file, i).read(textures[i]));
    out.push_back(gpu::Material{}); // what primitives without a material use
    return out;
}

void resolveTextures(const tinygltf::Model& model, const std::string& file, const ImageProblems& problems,
                     const std::vector<MaterialTextures>& textures, const std::vector<bool>& used, Scene& scene) {
    TextureResolver resolver(model, file, problems, scene);
    std::vector<size_t> clearcoatNormal, transmissionTexture;
    for (size_t i = 0; i < textures.size(); ++i) {
        if (!used[i]) continue;
        gpu::Material& g = scene.materials[i];
        gpu::TextureRef* refs[kMaterialTextureSlots] = {&g.baseColorTexture,     &g.metallicRoughnessTexture,
                                                        &g.emissiveTexture,      &g.normalTexture,
                                                        &g.occlusionTexture,     &g.specularTexture,
                                                        &g.specularColorTexture, &g.clearcoatTexture,
                                                        &g.clearcoatRoughnessTexture};
        for (int slot = 0; slot < kMaterialTextureSlots; ++slot)
            if (textures[i].index[slot] >= 0) refs[slot]->texture = resolver.texture(textures[i].index[slot], kSlotSrgb[slot]);
        if (textures[i].clearcoatNormalTexture && (g.layers & gpu::kLayerClearcoat) != 0) clearcoatNormal.push_back(i);
        if (textures[i].transmissionTexture) transmissionTexture.push_back(i);
    }
    if (!clearcoatNormal.empty())
        scene.warnings.push_back(file + ": KHR_materials_clearcoat clearcoatNormalTexture ignored (materials: " +
                                 materialNames(model, clearcoatNormal) + "; the coat reflects about the base normal)");
    if (!transmissionTexture.empty())
        scene.warnings.push_back(file + ": " + firstOf(model, transmissionTexture) +
                                 ": transmissionTexture ignored (transmissionFactor alone is used)");
    warnUnmodelledExtensions(model, file, used, scene.warnings);
}

} // namespace canopy::gltf
