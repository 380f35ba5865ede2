// Options shared by every subcommand that renders (render now; view, record and bench later):
// device, size, camera, tunables. Parsed once, validated with errors that name the option.
#pragma once
#include <optional>
#include <set>
#include <string>
#include <nlohmann/json.hpp>
#include "args.h"
#include "engine/frame/camera.h"
#include "engine/reference/cpu_lbvh.h"
#include "engine/scene/scene.h"

namespace canopy::cli {

struct FrameOptions {
    std::string device = "auto";
    bool validate = false;
    uint32_t width = 512, height = 512;
    std::optional<int> camera;                        ///< --camera N
    std::optional<glm::vec3> eye, target, up;
    std::optional<double> fov;
    std::string traversal = "stack";
    reference::LbvhOptions lbvh;
    float ambient = 0.05f;
};

std::set<std::string> frameValueOptions();
std::set<std::string> frameFlags();
FrameOptions parseFrameOptions(const Args& args);

/// The camera of a frame: --camera N, else --eye/--target (missing parts from the default),
/// else the scene's first perspective camera, else the framing that shows the whole scene.
CameraPose resolveCamera(const FrameOptions& options, const Scene& scene);

/// Every option that shaped the frame, for the stats' "config".
nlohmann::json configJson(const FrameOptions& options, const CameraPose& pose);

} // namespace canopy::cli
