// The viewer's loop: window events -> overlay and camera -> the engine's frame -> presented,
// with screenshots and recording; the window survives resizes, minimising and an out-of-date
// swapchain. A lost device or any other error ends it with one canopy::Error.
#pragma once
#include "view_options.h"

namespace canopy::viewer {

/// Runs until the window closes (or --frames N frames). Throws NoDisplayError without a display.
int runViewer(const ViewOptions& options);

} // namespace canopy::viewer
