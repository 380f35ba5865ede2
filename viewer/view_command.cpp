#include "view_command.h"
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <unistd.h>
#include "viewer_app.h"
#include "window.h"

namespace canopy::viewer {
namespace fs = std::filesystem;

static const char* kViewUsage =
    "  view    [SCENE] [options] [--frames N] [--screenshot OUT.png]   the realtime viewer\n"
    "          [--overlay on|off] [--counters on|off] [--play on|off] [--vsync on|off] [--render-scale 1|0.5|0.25] [--record DIR/ [--fps F]]\n"
    "          [--accumulate on|off] [--panels on|off] [--camera-mode orbit|fly]\n";

/// assets/cornell_box.gltf of the working folder, else of the repository the binary was built in
/// (build/canopy -> ../assets).
static std::string defaultScene() {
    if (fs::exists("assets/cornell_box.gltf")) return "assets/cornell_box.gltf";
    std::error_code ec;
    fs::path exe = fs::read_symlink("/proc/self/exe", ec);
    if (!ec)
        for (fs::path dir = exe.parent_path(); !dir.empty() && dir != dir.root_path(); dir = dir.parent_path())
            if (fs::exists(dir / "assets/cornell_box.gltf")) return (dir / "assets/cornell_box.gltf").string();
    return "";
}

static int runView(int argc, char** argv) {
    for (int i = 2; i < argc; ++i)
        if (!std::strcmp(argv[i], "--help") || !std::strcmp(argv[i], "-h")) {
            std::printf("usage: canopy view [SCENE] [options]\n%sthe render options of `canopy render` apply; see README.md\n",
                        kViewUsage);
            return 0;
        }
    ViewOptions options = parseViewOptions(argc, argv, defaultScene());
    try {
        return runViewer(options);
    } catch (const NoDisplayError& e) {
        // Exit 3: scripts (tools/run_default.sh) fall back to a headless render.
        std::fprintf(stderr, "canopy view: %s\n", e.what());
        return 3;
    }
}

cli::Command viewCommand() { return {"view", kViewUsage, runView}; }

} // namespace canopy::viewer
