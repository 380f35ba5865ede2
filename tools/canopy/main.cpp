// canopy: the command line. Only wires subcommands together.
#include <cstdio>
#include <cstring>
#include <exception>
#include <string>
#include "commands.h"
#include "engine/core/error.h"

static const char* kUsage =
    "usage: canopy <command> [args]\n"
    "  render  SCENE -o OUT.png [options]   one frame, headless\n"
    "  info    SCENE                        what the scene holds, or what is wrong\n"
    "  bench   SCENE|soup:N [--frames N] [--warmup N] [--json F] [--csv F] [--build-only]\n"
    "          [--sweep NAME=v1,v2,...]... [options]   every combination of the swept options, one run each\n"
    "  compare A.png B.png [--json] [--diff OUT.png] [--tolerance RMSE] [--threshold T]\n"
    "see README.md for every option\n";

int main(int argc, char** argv) {
    if (argc < 2 || !std::strcmp(argv[1], "--help") || !std::strcmp(argv[1], "-h")) {
        std::fputs(kUsage, argc < 2 ? stderr : stdout);
        return argc < 2 ? 2 : 0;
    }
    std::string command = argv[1];
    try {
        if (command == "render") return canopy::cli::runRender(argc, argv);
        if (command == "info") return canopy::cli::runInfo(argc, argv);
        if (command == "compare") return canopy::cli::runCompare(argc, argv);
        if (command == "bench") return canopy::cli::runBench(argc, argv);
        std::fprintf(stderr, "canopy: unknown command '%s'\n%s", command.c_str(), kUsage);
        return 2;
    } catch (const canopy::Error& e) {
        std::fprintf(stderr, "canopy %s: %s\n", command.c_str(), e.what());
        return 1;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "canopy %s: internal error: %s\n", command.c_str(), e.what());
        return 1;
    }
}
