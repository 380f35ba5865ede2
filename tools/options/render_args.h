// What shaped a frame as `canopy render` arguments: what the viewer prints and copies, so that
// `canopy render` (or record) with them draws exactly what the viewer drew.
#pragma once
#include <string>
#include "engine/frame/camera.h"
#include "frame_options.h"

namespace canopy::cli {

/// "--eye X,Y,Z --target X,Y,Z --up X,Y,Z --fov DEG", each number the shortest text that reads
/// back as the same float (so the render's CameraGpu is the viewer's, bit for bit).
std::string cameraArguments(const CameraPose& pose);

/// The tunables of `settings` and the LBVH options of `options` that differ from their
/// defaults, as options ("--depth 2 --traversal treelet"); empty when all are defaults.
std::string tunableArguments(const FrameSettings& settings, const FrameOptions& options);

} // namespace canopy::cli
