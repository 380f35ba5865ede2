#include "scene_summary.h"
#include "scene_pose.h"
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

namespace canopy {

namespace {

std::string vec(const glm::dvec3& v) {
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

// " (triangles, 1 camera, 2 lights)": what the animations move, where anything moves.
std::string movingSummary(const Scene& s) {
    std::vector<std::string> parts;
    if (s.animated) parts.push_back("triangles");
    const size_t cameras = size_t(std::count_if(s.cameras.begin(), s.cameras.end(), [](const SceneCamera& c) { return c.animated; }));
    const size_t lights = s.animatedLightCount;
    if (cameras) parts.push_back(std::to_string(cameras) + (cameras == 1 ? " camera" : " cameras"));
    if (lights) parts.push_back(std::to_string(lights) + (lights == 1 ? " light" : " lights"));
    std::string out;
    for (const auto& p : parts) out += (out.empty() ? " (" : ", ") + p;
    return out.empty() ? out : out + ")";
}

std::string joined(const std::vector<std::string>& names) {
    std::string out;
    for (const auto& n : names) out += (out.empty() ? "" : ", ") + n;
    return out.empty() ? "none" : out;
}

std::string seconds(double t) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%g s", t);
    return buf;
}

} // namespace

std::string animationSummary(const SceneAnimation& anim) {
    std::string out = std::to_string(anim.animations.size());
    for (size_t i = 0; i < anim.animations.size(); ++i) {
        const Animation& a = anim.animations[i];
        out += i ? ", " : " (";
        out += std::to_string(i) + (a.name.empty() ? "" : " '" + a.name + "'") + " " + seconds(a.duration);
        if (i + 1 == anim.animations.size()) out += ")";
    }
    return out;
}

std::string describePose(const Scene& s, int animation, double time) {
    const AnimatedGeometry& g = s.animation.geometry;
    const AnimationPose pose = evaluatePose(s.animation, animation, time);
    const std::vector<glm::dvec3> posed = animatedPositionsReference(s.animation, pose);
    std::vector<char> dynamic(s.triangles.size(), 0);
    glm::dvec3 lo(INFINITY), hi(-INFINITY);
    for (const auto& inst : g.instances) {
        std::fill(dynamic.begin() + inst.firstTriangle, dynamic.begin() + inst.firstTriangle + inst.triangleCount, 1);
        for (size_t c = 0; c < 3 * size_t(inst.triangleCount); ++c) {
            glm::dvec3 p = posed[inst.firstVertex + g.corners[inst.firstCorner + c]];
            lo = glm::min(lo, p), hi = glm::max(hi, p);
        }
    }
    for (size_t t = 0; t < s.triangles.size(); ++t)
        if (!dynamic[t])
            for (const glm::vec3& v : {s.triangles[t].v0, s.triangles[t].v1, s.triangles[t].v2}) // relative: back to the world
                lo = glm::min(lo, s.origin + glm::dvec3(v)), hi = glm::max(hi, s.origin + glm::dvec3(v));
    std::ostringstream o;
    o << "pose: ";
    if (animation < 0) {
        o << "rest";
    } else {
        const Animation& a = s.animation.animations[size_t(animation)];
        o << "animation " << animation << (a.name.empty() ? "" : " '" + a.name + "'") << " at " << seconds(time);
    }
    if (s.triangles.empty())
        o << ": bounds empty\n";
    else
        o << ": bounds min " << vec(lo) << " max " << vec(hi) << "\n";
    return o.str();
}

std::vector<std::string> featureNames(const SceneFeatures& f) {
    const std::pair<bool, const char*> all[] = {
        {f.textures, "textures"},         {f.vertexColors, "vertex_colors"}, {f.normals, "normals"},
        {f.reflection, "reflection"},     {f.transmission, "transmission"},  {f.alphaMask, "alpha_mask"},
        {f.emissive, "emissive"},         {f.normalTextures, "normal_textures"}, {f.occlusion, "occlusion_textures"},
        {f.cullBack, "single_sided"},     {f.specular, "specular"},          {f.clearcoat, "clearcoat"},
        {f.volume, "volume"},             {f.alphaBlend, "alpha_blend"},     {f.shadowTransmit, "shadow_transmit"}};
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
    o << "animated: " << (sceneMoves(s) ? "yes" : "no") << movingSummary(s) << "\n";
    o << "animations: " << animationSummary(s.animation) << "\n";
    const AnimatedGeometry& g = s.animation.geometry;
    uint64_t dynamicTriangles = 0;
    for (const auto& inst : g.instances) dynamicTriangles += inst.triangleCount;
    o << "dynamic instances: " << g.instances.size() << " (" << grouped(g.positions.size()) << " vertices, "
      << grouped(dynamicTriangles) << " triangles, " << s.animation.skins.size() << " skins)\n";
    if (s.triangles.empty())
        o << "bounds: empty\n";
    else
        o << "bounds: min " << vec(s.origin + glm::dvec3(s.boundsMin)) << " max " << vec(s.origin + glm::dvec3(s.boundsMax))
          << " size " << vec(s.boundsMax - s.boundsMin) << "\n";
    if (s.origin != glm::dvec3(0.0)) o << "origin: " << vec(s.origin) << " (coordinates stored relative to it)\n";
    o << "warnings: " << s.warnings.size() << "\n";
    return o.str();
}

} // namespace canopy
