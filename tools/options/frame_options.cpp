#include "frame_options.h"
#include <algorithm>
#include "engine/core/error.h"
#include "engine/frame/tunables.h"
#include "engine/scene/scene_summary.h"

namespace canopy::cli {

std::set<std::string> frameValueOptions() {
    std::set<std::string> names = {"device", "width", "height", "camera", "eye", "target", "up", "fov", "time", "animation", "environment"};
    for (const Tunable& t : tunableTable()) names.insert(t.name);
    return names;
}

std::set<std::string> frameFlags() { return {"validate"}; }

const char* traversalName(Traversal t) { return findTunable("traversal")->choices.at(size_t(t)).c_str(); }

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

// The tunables, each by its row of engine/frame/tunables.h: absent ones keep their defaults.
static void parseTunables(const Args& a, FrameOptions& o) {
    Tunables v{o.settings, o.lbvh};
    for (const Tunable& t : tunableTable()) {
        if (std::optional<std::string> text = a.get(t.name)) setTunable(t, v, *text);
        else if (t.defaultFrom) t.set(v, tunableDefault(t, v));
    }
    checkTunables(v);
    o.settings = v.settings;
    o.lbvh = v.lbvh;
    o.settings.stats = a.has("stats");
}

void applyEnvironment(const FrameOptions& options, Scene& scene) {
    try {
        setEnvironment(scene, options.environment);
    } catch (const Error& e) {
        throw Error(std::string("option --environment: ") + e.what());
    }
}

SessionOptions sessionOptions(const FrameOptions& options, const Scene& scene, ContextOptions context) {
    SessionOptions o;
    o.context = std::move(context);
    o.context.device = options.device;
    o.context.validation = options.validate;
    o.context.rayTracing = o.context.rayTracing || options.rayTracing;
    o.width = options.width;
    o.height = options.height;
    o.lbvh = options.lbvh;
    o.traversal = options.settings.traversal;
    if (scene.animated) {
        o.animation = resolveAnimation(options.animation, scene);
        o.time = options.time;
    }
    return o;
}

FrameOptions parseFrameOptions(const Args& a) {
    FrameOptions o;
    o.device = a.getOr("device", "auto");
    o.validate = a.has("validate");
    o.time = parseTime(a);
    o.animation = a.getOr("animation", "");
    o.environment = a.getOr("environment", "sky");
    if (o.environment.empty()) throw Error("option --environment: empty value (sky, none or an equirectangular .hdr file)");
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
    parseTunables(a, o);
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
    nlohmann::json config = {{"device", o.device},
            {"width", o.width},
            {"height", o.height},
            {"camera", {{"eye", v3(pose.eye)}, {"target", v3(pose.target)}, {"up", v3(pose.up)}, {"fov", pose.fovDegrees}}},
            {"stats", o.settings.stats},
            {"spp", 1},
            {"time", o.time},
            {"animation", o.animation},
            {"environment", o.environment},
            {"bvh_build", o.settings.traversal == Traversal::Driver ? "driver" : o.settings.tree == TreeKind::Sah ? "cpu"
                              : o.settings.tree == TreeKind::Auto ? "auto" : "gpu"}};
    const Tunables values{o.settings, o.lbvh};
    for (const Tunable& t : tunableTable()) {
        std::string key = t.name;
        std::replace(key.begin(), key.end(), '-', '_');
        config[key] = tunableJson(t, values);
    }
    return config;
}

} // namespace canopy::cli
