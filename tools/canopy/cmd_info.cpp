// canopy info SCENE [--animation N|NAME] [--time SECONDS]: what the scene holds (and with the
// options, the bounds of that pose) (stdout), its warnings (stderr, one per line), or
// what is wrong with it (a canopy::Error, printed by main).
#include <cstdio>
#include "args.h"
#include "commands.h"
#include "frame_options.h"
#include "engine/core/error.h"
#include "engine/scene/generated_scene.h"
#include "engine/scene/scene.h"
#include "engine/scene/scene_summary.h"

namespace canopy::cli {

int runInfo(int argc, char** argv) {
    Args args(argc, argv, 2, *toolOptions("info"));
    const auto& pos = args.positional();
    if (pos.empty()) throw UsageError("missing SCENE (canopy info SCENE [--animation N|NAME] [--time T])");
    if (pos.size() > 1) throw UsageError("unexpected argument '" + pos[1] + "' (canopy info SCENE)");
    const double time = parseTime(args);
    const std::string animation = args.getOr("animation", "");
    if (args.has("animation") && animation.empty()) throw UsageError("option --animation: empty value (a number or a name)");
    Scene scene = loadAnyScene(pos[0]);
    for (const auto& w : scene.warnings) std::fprintf(stderr, "%s\n", w.c_str());
    // With --time or --animation, also the bounds of that pose (the CPU reference of the animate pass).
    std::string pose;
    if (args.has("time") || args.has("animation")) pose = describePose(scene, resolveAnimation(animation, scene), time);
    std::fputs((describeScene(scene) + pose).c_str(), stdout);
    return 0;
}

} // namespace canopy::cli
