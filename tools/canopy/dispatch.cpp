// The `canopy` program: help, version, dispatch to a subcommand, errors as one line (exit 2 for
// a usage error, 1 for any other).
#include <cstdio>
#include <cstring>
#include <exception>
#include <string>
#include "args.h"
#include "commands.h"
#include "engine/core/error.h"
#include "help.h"
#include "version.h"

namespace canopy::cli {

namespace {

const OptionSections& renderOptions() { return *toolOptions("render"); }
const OptionSections& recordOptions() { return *toolOptions("record"); }
const OptionSections& infoOptions() { return *toolOptions("info"); }
const OptionSections& benchOptions() { return *toolOptions("bench"); }
const OptionSections& compareOptions() { return *toolOptions("compare"); }

const char* kExitStatus = "exit status: 0 done; 1 failed (a file that cannot be read or written, a malformed scene, "
                          "an option the scene or the device cannot honour); 2 a usage error (unknown command or "
                          "option, a missing or malformed argument, a value outside its range); 3 canopy view "
                          "without a display\n";

std::string topHelp(const std::vector<Command>& commands) {
    std::string s = "usage: canopy COMMAND [ARGUMENTS] [options]\n\ncommands:\n";
    for (const Command& c : commands) s += c.usage;
    s += "\n  canopy help [COMMAND]   this text, or every option of COMMAND with its range and default\n"
         "                          (also canopy COMMAND --help)\n"
         "  canopy --version        the version\n\n";
    return s + kExitStatus;
}

std::vector<std::string> commandNames(const std::vector<Command>& commands) {
    std::vector<std::string> names{"help"};
    for (const Command& c : commands) names.push_back(c.name);
    return names;
}

const Command* findCommand(const std::vector<Command>& commands, const std::string& name) {
    for (const Command& c : commands)
        if (name == c.name) return &c;
    return nullptr;
}

// One line for an unknown command, with the nearest one; exit 2.
int unknownCommand(const std::vector<Command>& commands, const std::string& name) {
    std::string hint;
    if (auto near = nearestName(name, commandNames(commands))) hint = " (did you mean '" + *near + "'?)";
    std::fprintf(stderr, "canopy: unknown command '%s'%s; `canopy help` lists the commands\n", name.c_str(), hint.c_str());
    return 2;
}

int noViewer() {
    std::fprintf(stderr, "canopy view: this canopy was built without the viewer "
                         "(configure with -DCANOPY_BUILD_VIEWER=ON; needs libglfw3-dev and libimgui-dev)\n");
    return 1;
}

// `canopy help --markdown NAME`: the option table of the README for NAME ("frame": the options of
// every rendering command; a command: its own, without those).
int markdown(const std::vector<Command>& commands, const std::string& name) {
    if (name == "frame") {
        std::fputs(markdownOptions(frameSections()).c_str(), stdout);
        return 0;
    }
    const Command* c = findCommand(commands, name);
    if (!c || !c->options) return unknownCommand(commands, name);
    OptionSections own;
    for (const OptionSection& s : c->options()) {
        bool frame = false;
        for (const OptionSection& f : frameSections()) frame = frame || f.title == s.title;
        if (!frame) own.push_back(s);
    }
    std::fputs(markdownOptions(own).c_str(), stdout);
    return 0;
}

int help(const std::vector<Command>& commands, int argc, char** argv) {
    if (argc < 3) {
        std::fputs(topHelp(commands).c_str(), stdout);
        return 0;
    }
    std::string name = argv[2];
    if (name == "--markdown") {
        if (argc != 4) {
            std::fprintf(stderr, "canopy help: --markdown takes one name (a command, or frame)\n");
            return 2;
        }
        return markdown(commands, argv[3]);
    }
    if (name == "help") {
        std::fputs(topHelp(commands).c_str(), stdout);
        return 0;
    }
    const Command* c = findCommand(commands, name);
    if (!c) return name == "view" ? noViewer() : unknownCommand(commands, name);
    std::fputs(commandHelp(*c).c_str(), stdout);
    return 0;
}

} // namespace

std::vector<Command> toolCommands() {
    return {
        {"render", "  render  SCENE -o OUT.png|OUT.hdr|OUT.pfm [options]   one frame, headless (.hdr, .pfm: linear)\n",
         runRender, &renderOptions, "render SCENE -o OUT.png|OUT.hdr|OUT.pfm [options]",
         "One frame, headless. The image format is the extension's: .png the displayed image, .hdr (Radiance\n"
         "RGBE) or .pfm the linear radiance; the output paths are checked before the render.\n"},
        {"record", "  record  SCENE --frames N [--fps F] -o DIR/|OUT.mp4 [options]   frame k at time k/fps\n",
         runRecord, &recordOptions, "record SCENE --frames N [--fps F] [--accumulate on|off] -o DIR/|OUT.mp4 [options]",
         "Frame k at animation time T + k/fps (T: --time), each what `canopy render --time T+k/fps` draws; a static\n"
         "scene accumulates instead (frame k holds k + 1 frames' samples). DIR/frame_00000.png ..., or a video\n"
         "through ffmpeg ($CANOPY_FFMPEG names another binary).\n"},
        {"info", "  info    SCENE                            what the scene holds, or what is wrong\n", runInfo,
         &infoOptions, "info SCENE [--animation N|NAME] [--time T]",
         "What the scene holds (stdout) and its warnings (stderr), or one line saying what is wrong with it.\n"
         "SCENE is a .gltf/.glb file or a generated scene: soup:N (N random triangles), skinned:N (about N\n"
         "skinned triangles, animated), city:N (exactly N triangles of procedural buildings; README).\n"},
        {"bench", "  bench   SCENE|soup:N [--sweep NAME=v1,v2,...]... [options]   GPU times, rays, error per run\n",
         runBench, &benchOptions, "bench SCENE|soup:N|skinned:N|city:N [--sweep NAME=v1,v2,...]... [options]",
         "Warm-up frames, then timed frames: the median and spread of every pass's GPU time, rays, BVH statistics\n"
         "and the error against the most exact render, for every combination of the swept options.\n"},
        {"compare", "  compare A B [--json] [--diff D.png] [--tolerance RMSE]   two .png, .hdr or .pfm images\n",
         runCompare, &compareOptions, "compare A B [options]   (A and B: two .png, or two linear .hdr/.pfm)",
         "Display images (.png): RMSE, PSNR and FLIP (LDR-FLIP at 67 pixels per degree). Linear images (.hdr,\n"
         ".pfm, also Canopy's depth (+inf misses) and normal AOVs): the relative error.\n"},
    };
}

int runCanopy(int argc, char** argv, const std::vector<Command>& extra) {
    std::vector<Command> commands = extra;
    for (const Command& c : toolCommands()) commands.push_back(c);
    if (argc < 2) {
        std::fputs(topHelp(commands).c_str(), stderr);
        return 2;
    }
    std::string name = argv[1];
    if (name == "--help" || name == "-h" || name == "help") return help(commands, argc, argv);
    if (name == "--version" || name == "version") {
        std::printf("%s\n", versionLine().c_str());
        return 0;
    }
    const Command* command = findCommand(commands, name);
    if (!command) return name == "view" ? noViewer() : unknownCommand(commands, name);
    for (int i = 2; i < argc; ++i)
        if (!std::strcmp(argv[i], "--help") || !std::strcmp(argv[i], "-h")) {
            std::fputs(commandHelp(*command).c_str(), stdout);
            return 0;
        }
    try {
        return command->run(argc, argv);
    } catch (const UsageError& e) {
        std::fprintf(stderr, "canopy %s: %s (see --help)\n", name.c_str(), e.what());
        return 2;
    } catch (const canopy::Error& e) {
        std::fprintf(stderr, "canopy %s: %s\n", name.c_str(), e.what());
        return 1;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "canopy %s: internal error: %s\n", name.c_str(), e.what());
        return 1;
    }
}

} // namespace canopy::cli
