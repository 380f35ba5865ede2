#include "frame_options.h"
#include <climits>
#include "engine/core/error.h"
#include "engine/scene/scene_summary.h"

namespace canopy::cli {

std::set<std::string> frameValueOptions() {
    return {"device",    "width",         "height",      "camera", "eye",      "target", "up", "fov",
            "traversal", "treelet-depth", "treelet-min", "batch",  "ray-hash", "zorder",
            "morton-bits", "leaf-bits", "max-leaf-size", "ambient", "depth", "min-weight", "time", "animation",
            "driver-build"};
}

std::set<std::string> frameFlags() { return {"validate"}; }

const char* traversalName(Traversal t) {
    return t == Traversal::Treelet ? "treelet" : t == Traversal::Driver ? "driver" : "stack";
}

double parseTime(const Args& a) {
    double t = a.getDouble("time", 0.0);
    if (t < 0.0) throw Error("option --time: " + *a.get("time") + " is negative (seconds from the animation's start)");
    return t;
}

int resolveAnimation(const std::string& spec, const Scene& scene) {
    if (!spec.empty() && !scene.animated)
        throw Error("option --animation " + spec + ": " + scene.path + " is static: no animation moves its triangles (animations: " +
                    animationSummary(scene.animation) + ")");
    return findAnimation(scene.animation, spec);
}

static Traversal parseTraversal(const Args& a) {
    std::string name = a.getOr("traversal", traversalName(kDefaultTraversal));
    if (name == "stack") return Traversal::Stack;
    if (name == "treelet") return Traversal::Treelet;
    if (name == "driver") return Traversal::Driver;
    throw Error("option --traversal: '" + name + "' is not stack, treelet or driver");
}

// The tunables of renderFrame; their defaults are FrameSettings' and TreeletSettings'.
static FrameSettings parseFrameSettings(const Args& a) {
    FrameSettings s;
    s.traversal = parseTraversal(a);
    s.treelet.depth = uint32_t(a.getInt("treelet-depth", int(s.treelet.depth), 1, kMaxTreeletDepth));
    s.treelet.minNodes = uint32_t(a.getInt("treelet-min", int(s.treelet.minNodes), 0, INT_MAX));
    if (a.has("batch")) s.treelet.batch = uint32_t(a.getInt("batch", 1, 1, INT_MAX)); // absent: 0, all rays
    s.treelet.rayHash = a.getOnOff("ray-hash", s.treelet.rayHash);
    std::string build = a.getOr("driver-build", "fast-trace");
    if (build != "fast-trace" && build != "fast-build")
        throw Error("option --driver-build: '" + build + "' is not fast-trace or fast-build");
    s.driverFastBuild = build == "fast-build";
    s.zorder = a.getOnOff("zorder", s.zorder);
    s.ambient = float(a.getDouble("ambient", s.ambient));
    if (s.ambient < 0.0f || s.ambient > 1.0f) throw Error("option --ambient: " + *a.get("ambient") + " is not in [0, 1]");
    s.depth = uint32_t(a.getInt("depth", int(s.depth), 0, int(kMaxDepth)));
    s.minWeight = float(a.getDouble("min-weight", s.minWeight));
    if (!(s.minWeight > 0.0f && s.minWeight <= 1.0f))
        throw Error("option --min-weight: " + *a.get("min-weight") + " is not in (0, 1]");
    s.stats = a.has("stats");
    return s;
}

FrameOptions parseFrameOptions(const Args& a) {
    FrameOptions o;
    o.device = a.getOr("device", "auto");
    o.validate = a.has("validate");
    o.time = parseTime(a);
    o.animation = a.getOr("animation", "");
    if (a.has("animation") && o.animation.empty()) throw Error("option --animation: empty value (a number or a name)");
    o.width = uint32_t(a.getInt("width", 512, 1, 16384));
    o.height = uint32_t(a.getInt("height", 512, 1, 16384));
    if (a.has("camera")) o.camera = a.getInt("camera", 0, 0, 1 << 20);
    o.eye = a.getVec3("eye");
    o.target = a.getVec3("target");
    o.up = a.getVec3("up");
    if (a.has("fov")) {
        o.fov = a.getDouble("fov", 45.0);
        if (!(*o.fov > 0.0 && *o.fov < 180.0)) throw Error("option --fov: " + *a.get("fov") + " is not in (0, 180) degrees");
    }
    if (o.camera && (o.eye || o.target || o.up))
        throw Error("option --camera: cannot be combined with --eye/--target/--up");
    int bits = a.getInt("morton-bits", 30, 0, 64);
    if (bits != 30 && bits != 63) throw Error("option --morton-bits: " + std::to_string(bits) + " is not 30 or 63");
    o.lbvh.mortonBits = uint32_t(bits);
    o.lbvh.leafBits = uint32_t(a.getInt("leaf-bits", bits, 1, bits));
    o.lbvh.maxLeafSize = uint32_t(a.getInt("max-leaf-size", 4, 1, 64));
    o.settings = parseFrameSettings(a);
    return o;
}

CameraPose resolveCamera(const FrameOptions& o, const Scene& scene) {
    CameraPose pose = defaultFraming(scene);
    if (o.camera) {
        if (size_t(*o.camera) >= scene.cameras.size())
            throw Error("option --camera: " + scene.path + " has " + std::to_string(scene.cameras.size()) +
                        " cameras, no camera " + std::to_string(*o.camera));
        const SceneCamera& c = scene.cameras[*o.camera];
        if (c.orthographic)
            throw Error("option --camera: camera " + std::to_string(*o.camera) + " of " + scene.path +
                        " is orthographic; Canopy renders perspective cameras");
        pose = poseFromSceneCamera(c);
    } else if (o.eye || o.target || o.up) {
        if (o.eye) pose.eye = *o.eye;
        if (o.target) pose.target = *o.target;
        if (o.up) pose.up = *o.up;
    } else {
        for (const SceneCamera& c : scene.cameras)
            if (!c.orthographic) {
                pose = poseFromSceneCamera(c);
                break;
            }
    }
    if (o.fov) pose.fovDegrees = float(*o.fov);
    return pose;
}

nlohmann::json configJson(const FrameOptions& o, const CameraPose& pose) {
    auto v3 = [](glm::vec3 v) { return nlohmann::json::array({v.x, v.y, v.z}); };
    return {{"device", o.device},
            {"width", o.width},
            {"height", o.height},
            {"camera", {{"eye", v3(pose.eye)}, {"target", v3(pose.target)}, {"up", v3(pose.up)}, {"fov", pose.fovDegrees}}},
            {"traversal", traversalName(o.settings.traversal)},
            {"treelet_depth", o.settings.treelet.depth},
            {"treelet_min", o.settings.treelet.minNodes},
            {"batch", o.settings.treelet.batch},
            {"ray_hash", o.settings.treelet.rayHash},
            {"zorder", o.settings.zorder},
            {"stats", o.settings.stats},
            {"morton_bits", o.lbvh.mortonBits},
            {"leaf_bits", o.lbvh.leafBits},
            {"max_leaf_size", o.lbvh.maxLeafSize},
            {"spp", 1},
            {"depth", o.settings.depth},
            {"min_weight", o.settings.minWeight},
            {"ambient", o.settings.ambient},
            {"time", o.time},
            {"animation", o.animation},
            {"driver_build", o.settings.driverFastBuild ? "fast-build" : "fast-trace"},
            {"bvh_build", o.settings.traversal == Traversal::Driver ? "driver" : "gpu"}};
}

} // namespace canopy::cli
