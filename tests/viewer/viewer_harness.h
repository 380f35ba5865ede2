// What the viewer tests share (test_viewer and tests/viewer/*.cpp, one binary): the display the
// windows open on, canopy view and render runs, and what they read from the viewer's output.
#pragma once
#include <string>
#include <glm/glm.hpp>
#include "engine/frame/camera.h"
#include "engine/image/image.h"
#include "support/test_support.h"
#include "view_layout.h"

namespace canopy::test {

using viewer::Rect;

/// Sets DISPLAY for the canopy processes the test starts (an Xvfb of this test process, else an
/// existing $DISPLAY) and a recent files list under the build folder; fails the test without a display.
bool useDisplay();

/// The text after "KEY: " on its own line of `out`.
std::string field(const std::string& out, const std::string& key);
/// "X Y W H" after "KEY: " (an empty rectangle where absent).
viewer::Rect rectField(const std::string& out, const std::string& key);
/// "--eye X,Y,Z --target ..." as a pose.
CameraPose poseOfArgs(const std::string& args);
/// "X,Y,Z".
glm::vec3 vec3Of(const std::string& text);

/// `canopy view ARGS`, which must exit 0 without a validation message.
CommandResult view(const std::string& args);
/// `canopy render ARGS -o OUT`, which must exit 0; its image.
Image8 render(const std::string& args, const std::string& out);
/// The rectangle `r` of `image`.
Image8 crop(const Image8& image, const viewer::Rect& r);

/// The viewer after scripted input (`args`): its render area (from the window screenshot) is the
/// headless render of the printed pose, with the samples it accumulated. Returns its output.
CommandResult viewThenRenderThePrintedPose(const std::string& dir, const std::string& scene, const std::string& args);

/// Cornell box's camera (its glTF camera, the viewer's start).
inline const glm::vec3 kCornellEye{278.0f, 273.0f, -800.0f};

} // namespace canopy::test
