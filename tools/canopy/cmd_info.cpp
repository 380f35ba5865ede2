// canopy info SCENE: what the scene holds (stdout), its warnings (stderr, one per line), or
// what is wrong with it (a canopy::Error, printed by main).
#include <cstdio>
#include "args.h"
#include "commands.h"
#include "engine/core/error.h"
#include "engine/scene/scene.h"
#include "engine/scene/scene_summary.h"

namespace canopy::cli {

int runInfo(int argc, char** argv) {
    Args args(argc, argv, 2, {}, {});
    const auto& pos = args.positional();
    if (pos.empty()) throw Error("missing scene argument (usage: canopy info SCENE)");
    if (pos.size() > 1) throw Error("unexpected argument '" + pos[1] + "' (usage: canopy info SCENE)");
    Scene scene = loadScene(pos[0]);
    for (const auto& w : scene.warnings) std::fprintf(stderr, "%s\n", w.c_str());
    std::fputs(describeScene(scene).c_str(), stdout);
    return 0;
}

} // namespace canopy::cli
