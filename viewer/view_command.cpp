#include "view_command.h"
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <unistd.h>
#include "args.h"
#include "view_option_table.h"
#include "viewer_app.h"
#include "window.h"

namespace canopy::viewer {
namespace fs = std::filesystem;

static const char* kViewUsage = "  view    [SCENE] [options]                the realtime viewer\n";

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
    ViewOptions options;
    try {
        options = parseViewOptions(argc, argv, defaultScene());
    } catch (const cli::UsageError&) {
        throw;
    } catch (const Error& e) { // every check of parseViewOptions is one of the command line
        throw cli::UsageError(e.what());
    }
    try {
        return runViewer(options);
    } catch (const NoDisplayError& e) {
        // Exit 3: scripts (tools/run_default.sh) fall back to a headless render.
        std::fprintf(stderr, "canopy view: %s\n", e.what());
        return 3;
    }
}

// `canopy view --help` (tools/options/help.h) lists the rows of view_option_table.cpp.
cli::Command viewCommand() {
    return {"view", kViewUsage, runView, &viewOptionSections, "view [SCENE] [options]",
            "The realtime viewer (default scene assets/cornell_box.gltf): the engine's frame in a GLFW window with the\n"
            "Dear ImGui overlay. Keys: README.md, The viewer. Without a display: one line and exit status 3.\n"};
}

} // namespace canopy::viewer
