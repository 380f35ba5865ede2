// The overlay's panel, drawn with Dear ImGui between beginOverlayFrame and endOverlayFrame:
// frame and pass times with their history, rays, traversal counters, the BVH, the device; the
// tunables, animation, camera and output controls.
#pragma once
#include "view_state.h"

namespace canopy::viewer {

/// The panel's rectangle in framebuffer pixels (for tests: where the overlay is drawn).
struct PanelRect {
    int x = 0, y = 0, width = 0, height = 0;
};

PanelRect drawOverlayPanel(ViewControls& controls, const ViewReadout& readout, const StatsHistory& history);

} // namespace canopy::viewer
