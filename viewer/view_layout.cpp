#include "view_layout.h"
#include <algorithm>
#include <cctype>
#include <filesystem>

namespace canopy::viewer {

ViewLayout layoutWindow(uint32_t width, uint32_t height, bool overlay, bool panels, int stripHeight, int panelWidth) {
    const int w = int(width), h = int(height);
    ViewLayout l;
    l.render = {0, 0, w, h};
    if (!overlay) return l;
    int strip = std::clamp(stripHeight, 0, std::max(h - 1, 0));
    l.strip = {0, 0, w, strip};
    l.render = {0, strip, w, h - strip};
    if (panels) {
        int pw = std::clamp(panelWidth, 0, w / 2);
        l.panel = {w - pw, strip, pw, h - strip};
        l.render.width = w - pw;
    }
    l.render.width = std::max(l.render.width, 1);
    l.render.height = std::max(l.render.height, 1);
    return l;
}

FileKind fileKindOf(const std::string& path) {
    if (path.rfind("soup:", 0) == 0 || path.rfind("skinned:", 0) == 0 || path.rfind("city:", 0) == 0) return FileKind::Scene; // generated scenes
    std::string ext = std::filesystem::path(path).extension().string();
    for (char& c : ext) c = char(std::tolower((unsigned char)c));
    if (ext == ".gltf" || ext == ".glb") return FileKind::Scene;
    if (ext == ".hdr") return FileKind::Environment;
    return FileKind::Other;
}

std::string notAScene(const std::string& path) {
    return path + ": not a glTF file (the viewer opens .gltf and .glb scenes)";
}

} // namespace canopy::viewer
