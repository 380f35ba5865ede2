// The overlay, drawn with Dear ImGui between beginOverlayFrame and endOverlayFrame, beside the
// picture (view_layout.h): a one-line stats strip across the top (fps, GPU time, rays/s, samples
// accumulated, the camera mode, the last message) and, on demand, the full panels docked at the
// right: the scene and recent files, frame and per-pass times with their history, the camera,
// tunables, animation, traversal counters, the BVH, output, and the key map.
#pragma once
#include "view_layout.h"
#include "view_state.h"

namespace canopy::viewer {

/// The strip's height and the panels' width in framebuffer pixels for the overlay's font.
int overlayStripHeight();
int overlayPanelWidth();

/// Draws the strip into layout.strip and, when not empty, the panels into layout.panel.
void drawOverlay(ViewControls& controls, const ViewReadout& readout, const StatsHistory& history, const ViewLayout& layout);

} // namespace canopy::viewer
