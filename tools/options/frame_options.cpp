#include "frame_options.h"
#include <algorithm>
#include <cstdlib>
#include "engine/core/error.h"
#include "engine/frame/camera_fit.h"
#include "engine/frame/tunables.h"
#include "engine/scene/scene_pose.h"
#include "engine/scene/scene_summary.h"

namespace canopy::cli {

std::set<std::string> frameValueOptions() {
    std::set<std::string> names;
    for (const OptionRow* r : allRows(frameSections()))
        if (r->kind != OptionKind::Flag) names.insert(r->name);
    return names;
}

std::set<std::string> frameFlags() {
    std::set<std::string> names;
    for (const OptionRow* r : allRows(frameSections()))
        if (r->kind == OptionKind::Flag) names.insert(r->name);
    return names;
}

// A number of a frame option by its row of frameSections(): checked, else the row's default.
static double frameNumber(const Args& a, const char* name) {
    const OptionRow& row = *findRow(frameSections(), name);
    auto v = a.get(name);
    if (!v) return row.defaultValue.value_or(0.0);
    checkOptionValue(row, *v);
    return std::strtod(v->c_str(), nullptr);
}

const char* traversalName(Traversal t) { return findTunable("traversal")->choices.at(size_t(t)).c_str(); }

double parseTime(const Args& a) { return frameNumber(a, "time"); }

int resolveAnimation(const std::string& spec, const Scene& scene) {
    if (!spec.empty() && !sceneMoves(scene))
        throw Error("option --animation " + spec + ": " + scene.path + " is static: no animation moves its triangles, lights or cameras (animations: " +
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
    if (sceneMoves(scene)) {
        o.animation = resolveAnimation(options.animation, scene);
        o.time = options.time;
    }
    return o;
}

// Everything here judges the command line alone (the scene is not loaded yet): each Error it
// throws is a UsageError (parseFrameOptions).
static FrameOptions parseFrameOptionsOnly(const Args& a) {
    FrameOptions o;
    o.device = a.getOr("device", "auto");
    if (o.device != "auto" && o.device != "gpu" && o.device != "lavapipe" && o.device != "cpu" &&
        (o.device.empty() || o.device.find_first_not_of("0123456789") != std::string::npos))
        throw Error("option --device: '" + o.device + "' is not auto, gpu, lavapipe or a device index");
    o.validate = a.has("validate");
    o.time = parseTime(a);
    o.animation = a.getOr("animation", "");
    o.environment = a.getOr("environment", "sky");
    if (o.environment.empty()) throw Error("option --environment: empty value (sky, none or an equirectangular .hdr file)");
    if (a.has("animation") && o.animation.empty()) throw Error("option --animation: empty value (a number or a name)");
    o.width = uint32_t(frameNumber(a, "width"));
    o.height = uint32_t(frameNumber(a, "height"));
    if (std::optional<std::string> c = a.get("camera")) {
        if (*c == "fit") o.cameraFit = true;
        else if (c->empty() || c->find_first_not_of("0123456789") != std::string::npos)
            throw UsageError("option --camera: '" + *c + "' is neither a glTF camera's number nor fit");
        else o.camera = a.getInt("camera", 0, 0, 1 << 20);
    }
    o.eye = a.getVec3("eye");
    o.target = a.getVec3("target");
    o.up = a.getVec3("up");
    if (a.has("fov")) o.fov = frameNumber(a, "fov");
    if ((o.camera || o.cameraFit) && (o.eye || o.target || o.up))
        throw Error("option --camera: cannot be combined with --eye/--target/--up");
    parseTunables(a, o);
    return o;
}

FrameOptions parseFrameOptions(const Args& a) {
    try {
        return parseFrameOptionsOnly(a);
    } catch (const UsageError&) {
        throw;
    } catch (const Error& e) { // the tunables' own checks (engine/frame/tunables.cpp)
        throw UsageError(e.what());
    }
}

int sceneCameraOf(const FrameOptions& o, const Scene& scene) {
    if (o.camera) {
        if (size_t(*o.camera) >= scene.cameras.size())
            throw Error("option --camera: " + scene.path + " has " + std::to_string(scene.cameras.size()) +
                        " cameras, no camera " + std::to_string(*o.camera));
        return *o.camera;
    }
    if (o.cameraFit || o.eye || o.target || o.up) return -1;
    for (size_t i = 0; i < scene.cameras.size(); ++i)
        if (!scene.cameras[i].orthographic) return int(i);
    return -1;
}

CameraPose sceneCameraAt(const Scene& scene, int camera, int animation, double time) {
    const SceneCamera& c = scene.cameras.at(size_t(camera));
    if (!c.animated) return poseFromSceneCamera(c);
    return poseFromSceneCamera(posedCamera(scene, size_t(camera), evaluatePose(scene.animation, animation, time)));
}

CameraPose resolveCamera(const FrameOptions& o, const Scene& scene, std::optional<double> time) {
    CameraPose pose = defaultFraming(scene);
    if (o.cameraFit) {
        pose = fitFraming(scene, sceneMoves(scene) ? resolveAnimation(o.animation, scene) : -1);
    } else if (int c = sceneCameraOf(o, scene); c >= 0) {
        if (o.fov && scene.cameras[size_t(c)].orthographic)
            throw Error("option --fov: camera " + std::to_string(c) + " of " + scene.path + " is orthographic (no field of view)");
        pose = sceneCameraAt(scene, c, findAnimation(scene.animation, o.animation), time.value_or(o.time));
    } else if (o.eye || o.target || o.up) {
        if (o.eye) pose.eye = *o.eye;
        if (o.target) pose.target = *o.target;
        if (o.up) pose.up = *o.up;
    }
    if (o.fov) pose.fovDegrees = float(*o.fov);
    return pose;
}

nlohmann::json configJson(const FrameOptions& o, const CameraPose& pose) {
    auto v3 = [](glm::dvec3 v) { return nlohmann::json::array({v.x, v.y, v.z}); };
    nlohmann::json config = {{"device", o.device},
            {"width", o.width},
            {"height", o.height},
            {"camera", {{"eye", v3(pose.eye)}, {"target", v3(pose.target)}, {"up", v3(pose.up)}, {"fov", pose.fovDegrees},
                        {"projection", pose.orthographic ? "orthographic" : "perspective"}}},
            {"stats", o.settings.stats},
            {"spp", 1},
            {"time", o.time},
            {"animation", o.animation},
            {"environment", o.environment},
            {"bvh_build", o.settings.traversal == Traversal::Driver ? "driver" : o.settings.tree == TreeKind::Sah || o.settings.tree == TreeKind::Sbvh ? "cpu"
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
