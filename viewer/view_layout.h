// Where the window's parts go, in framebuffer pixels: the stats strip across the top, the full
// panels docked at the right below it, and the render area (the picture) in the rest. The frame
// targets are sized to the render area, so the overlay never covers the picture.
#pragma once
#include <cstdint>
#include <string>

namespace canopy::viewer {

struct Rect {
    int x = 0, y = 0, width = 0, height = 0;
    bool empty() const { return width <= 0 || height <= 0; }
};

struct ViewLayout {
    Rect strip, panel, render; ///< empty where not shown
};

/// `overlay`: the strip (stripHeight pixels high); `panels` (with the overlay): the panels,
/// panelWidth wide but never more than half the window. The render area keeps at least 1 x 1.
ViewLayout layoutWindow(uint32_t width, uint32_t height, bool overlay, bool panels, int stripHeight, int panelWidth);

/// What a file dropped on the window (or picked from the recent files) is, by its extension.
enum class FileKind { Scene, Environment, Other };
FileKind fileKindOf(const std::string& path);
/// The one line for a file the viewer cannot open: "FILE: not a glTF file (...)".
std::string notAScene(const std::string& path);

} // namespace canopy::viewer
