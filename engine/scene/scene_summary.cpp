#include "scene_summary.h"
#include <cstdio>
#include <sstream>

namespace canopy {

namespace {

std::string vec(const glm::vec3& v) {
    char buf[96];
    std::snprintf(buf, sizeof buf, "(%g, %g, %g)", v.x, v.y, v.z);
    return buf;
}

// 1234567 -> "1,234,567", as the scenes README writes counts.
std::string grouped(uint64_t n) {
    std::string digits = std::to_string(n), out;
    for (size_t i = 0; i < digits.size(); ++i) {
        if (i && (digits.size() - i) % 3 == 0) out += ',';
        out += digits[i];
    }
    return out;
}

std::string lightSummary(const Scene& s) {
    if (s.defaultLight) return "1 (default directional light; the scene has none)";
    size_t counts[3] = {0, 0, 0};
    for (const auto& l : s.lights)
        if (l.type < 3) ++counts[l.type];
    std::string out = std::to_string(s.lights.size()) + " (";
    const char* names[3] = {"directional", "point", "spot"};
    bool first = true;
    for (int t = 0; t < 3; ++t) {
        if (!counts[t]) continue;
        out += (first ? "" : ", ") + std::to_string(counts[t]) + " " + names[t];
        first = false;
    }
    return out + ")";
}

std::string cameraSummary(const Scene& s) {
    std::string out = std::to_string(s.cameras.size());
    for (size_t i = 0; i < s.cameras.size(); ++i) {
        const auto& c = s.cameras[i];
        out += i ? ", " : " (";
        out += c.orthographic ? "orthographic" : "perspective";
        if (!c.name.empty()) out += " '" + c.name + "'";
        if (i + 1 == s.cameras.size()) out += ")";
    }
    return out;
}

std::string joined(const std::vector<std::string>& names) {
    std::string out;
    for (const auto& n : names) out += (out.empty() ? "" : ", ") + n;
    return out.empty() ? "none" : out;
}

} // namespace

std::vector<std::string> featureNames(const SceneFeatures& f) {
    const std::pair<bool, const char*> all[] = {
        {f.textures, "textures"},         {f.vertexColors, "vertex_colors"}, {f.normals, "normals"},
        {f.reflection, "reflection"},     {f.transmission, "transmission"},  {f.alphaMask, "alpha_mask"},
        {f.emissive, "emissive"},         {f.cullBack, "single_sided"}};
    std::vector<std::string> names;
    for (const auto& [on, name] : all)
        if (on) names.push_back(name);
    return names;
}

std::string describeScene(const Scene& s) {
    std::ostringstream o;
    o << "scene: " << s.path << "\n";
    o << "triangles: " << grouped(s.triangles.size()) << "\n";
    o << "meshes: " << s.meshCount << "\n";
    o << "materials: " << s.materials.size() << " (including the default material)\n";
    o << "textures: " << s.textureCount << " (" << s.textures.size() << " decoded)\n";
    // Every texture's mip chain, RGBA8; KiB rounded up.
    o << "texture memory: " << grouped((uint64_t(s.texels.size()) * 4 + 1023) / 1024) << " KiB\n";
    o << "features: " << joined(featureNames(s.features)) << "\n";
    o << "lights: " << lightSummary(s) << "\n";
    o << "cameras: " << cameraSummary(s) << "\n";
    o << "animated: " << (s.animated ? "yes" : "no") << "\n";
    if (s.triangles.empty())
        o << "bounds: empty\n";
    else
        o << "bounds: min " << vec(s.boundsMin) << " max " << vec(s.boundsMax) << " size "
          << vec(s.boundsMax - s.boundsMin) << "\n";
    o << "warnings: " << s.warnings.size() << "\n";
    return o.str();
}

} // namespace canopy
