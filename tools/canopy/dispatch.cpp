// The `canopy` program: usage, dispatch to a subcommand, errors as one line.
#include <cstdio>
#include <cstring>
#include <exception>
#include <string>
#include "commands.h"
#include "engine/core/error.h"

namespace canopy::cli {

std::vector<Command> toolCommands() {
    return {
        {"render", "  render  SCENE -o OUT.png|OUT.hdr|OUT.pfm [options]   one frame, headless (.hdr, .pfm: linear)\n",
         runRender},
        {"record", "  record  SCENE --frames N [--fps F] [--accumulate on|off] -o DIR/|OUT.mp4 [options]\n"
                   "          frames at time k/fps: DIR/frame_00000.png ... or a video through ffmpeg\n"
                   "          (a static scene accumulates: frame k holds k + 1 frames' samples)\n",
         runRecord},
        {"info", "  info    SCENE                        what the scene holds, or what is wrong\n", runInfo},
        {"bench", "  bench   SCENE|soup:N [--frames N] [--warmup N] [--json F] [--csv F] [--build-only]\n"
                  "          [--sweep NAME=v1,v2,...]... [--error on|off] [options]   every combination of the swept\n"
                  "          options, one run each, with its error against the most exact render (PSNR, RMSE, FLIP)\n",
         runBench},
        {"compare", "  compare A.png B.png [--json] [--diff OUT.png] [--tolerance RMSE] [--threshold T]   RMSE, PSNR, FLIP\n"
                    "          (A.hdr B.hdr, .pfm: the relative error of linear images)\n",
         runCompare},
    };
}

static std::string usage(const std::vector<Command>& commands) {
    std::string s = "usage: canopy <command> [args]\n";
    for (const Command& c : commands) s += c.usage;
    return s + "see README.md for every option\n";
}

int runCanopy(int argc, char** argv, const std::vector<Command>& extra) {
    std::vector<Command> commands = extra;
    for (const Command& c : toolCommands()) commands.push_back(c);
    if (argc < 2 || !std::strcmp(argv[1], "--help") || !std::strcmp(argv[1], "-h")) {
        std::fputs(usage(commands).c_str(), argc < 2 ? stderr : stdout);
        return argc < 2 ? 2 : 0;
    }
    std::string name = argv[1];
    const Command* command = nullptr;
    for (const Command& c : commands)
        if (name == c.name) command = &c;
    if (!command) {
        if (name == "view") {
            std::fprintf(stderr, "canopy view: this canopy was built without the viewer "
                                 "(configure with -DCANOPY_BUILD_VIEWER=ON; needs libglfw3-dev and libimgui-dev)\n");
            return 1;
        }
        std::fprintf(stderr, "canopy: unknown command '%s'\n%s", name.c_str(), usage(commands).c_str());
        return 2;
    }
    try {
        return command->run(argc, argv);
    } catch (const canopy::Error& e) {
        std::fprintf(stderr, "canopy %s: %s\n", name.c_str(), e.what());
        return 1;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "canopy %s: internal error: %s\n", name.c_str(), e.what());
        return 1;
    }
}

} // namespace canopy::cli
