// Options shared by every subcommand that renders (render and bench now; view and record later):
// device, size, camera, tunables. Parsed once, validated with errors that name the option.
#pragma once
#include <optional>
#include <set>
#include <string>
#include <nlohmann/json.hpp>
#include "args.h"
#include "engine/frame/camera.h"
#include "engine/frame/frame.h"
#include "engine/frame/session.h"
#include "engine/reference/cpu_lbvh.h"
#include "engine/scene/scene.h"

namespace canopy::cli {


struct FrameOptions {
    std::string device = "auto";
    bool validate = false;
    bool rayTracing = false;  ///< enable the driver's ray tracing even where this run's traversal is not driver (bench sweeps)
    uint32_t width = 512, height = 512;
    std::optional<int> camera;                        ///< --camera N
    bool cameraFit = false;                           ///< --camera fit: the whole scene over the clip (camera_fit.h)
    std::optional<glm::dvec3> eye, target, up;        ///< world units, in double
    std::optional<double> fov;
    double time = 0.0;                                ///< --time SECONDS: the animation's time (finite, >= 0)
    std::string animation;                            ///< --animation N|NAME as given ("": the first); resolveAnimation
    reference::LbvhOptions lbvh;                      ///< --morton-bits, --leaf-bits, --max-leaf-size
    /// --environment sky|none|FILE.hdr (engine/scene/environment_map.h: setEnvironment), applied to
    /// the scene by applyEnvironment after it is loaded.
    std::string environment = "sky";
    FrameSettings settings;                           ///< what renderFrame takes: --traversal, --treelet-*,
                                                      ///< --batch, --ray-hash, --zorder, --ambient, --stats
};

/// The value options every rendering subcommand takes (long names, without "--").
std::set<std::string> frameValueOptions();
std::set<std::string> frameFlags();
/// Every frame option of `args`; settings.stats is on where the subcommand was given --stats.
FrameOptions parseFrameOptions(const Args& args);

const char* traversalName(Traversal t);

/// --time SECONDS: a finite number >= 0, 0 without the option.
double parseTime(const Args& args);

/// The animation a frame of `scene` plays (an index into scene.animation.animations): the first
/// without --animation (-1 where the scene has none), else findAnimation's pick; an unknown one is
/// an error naming the option and listing the scene's animations, and --animation on a scene whose
/// triangles never move (Scene::animated false) is an error too.
int resolveAnimation(const std::string& spec, const Scene& scene);

/// The scene lit as --environment says (the map read here: a missing or unreadable file is an
/// error naming it).
void applyEnvironment(const FrameOptions& options, Scene& scene);

/// The engine session's options for these frame options and `scene` (its animation resolved);
/// `context` carries what a window needs, its device and validation come from `options`.
SessionOptions sessionOptions(const FrameOptions& options, const Scene& scene, ContextOptions context = {});

/// The glTF camera a frame looks through: --camera N, else (without --camera fit or
/// --eye/--target/--up) the scene's first perspective camera; -1: none (the pose comes from the
/// options or the framing).
int sceneCameraOf(const FrameOptions& options, const Scene& scene);

/// Scene camera `camera` at `time` of animation `animation` (its node's pose, composed in double).
CameraPose sceneCameraAt(const Scene& scene, int camera, int animation, double time);

/// The camera of a frame: --camera fit (the whole scene over the playing animation's clip:
/// fitFraming), the glTF camera sceneCameraOf picks at `time` (default --time: an animated camera
/// follows its node), else --eye/--target (missing parts from the default), else the framing that
/// shows the whole scene. World units.
CameraPose resolveCamera(const FrameOptions& options, const Scene& scene, std::optional<double> time = {});

/// Every option that shaped the frame, for the stats' "config".
nlohmann::json configJson(const FrameOptions& options, const CameraPose& pose);

} // namespace canopy::cli
