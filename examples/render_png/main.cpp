// render_png SCENE.gltf OUT.png [WIDTH HEIGHT]: one frame through the engine's session, as
// `canopy render SCENE -o OUT.png` renders it by default (the scene's first perspective camera,
// else a framing of the whole scene).
#include <cstdio>
#include <string>
#include "engine/core/error.h"
#include "engine/frame/camera.h"
#include "engine/frame/session.h"
#include "engine/image/image.h"

int main(int argc, char** argv) {
    if (argc != 3 && argc != 5) {
        std::fprintf(stderr, "usage: render_png SCENE.gltf OUT.png [WIDTH HEIGHT]\n");
        return 2;
    }
    try {
        canopy::Scene scene = canopy::loadScene(argv[1]);
        canopy::SessionOptions options;
        if (argc == 5) options.width = uint32_t(std::stoul(argv[3])), options.height = uint32_t(std::stoul(argv[4]));
        options.animation = scene.animated ? 0 : -1; // the first animation, at time 0
        canopy::CameraPose pose = canopy::defaultFraming(scene);
        for (const canopy::SceneCamera& c : scene.cameras)
            if (!c.orthographic) {
                pose = canopy::poseFromSceneCamera(c);
                break;
            }
        canopy::FrameSession session(options, scene);
        session.render(canopy::cameraToGpu(pose, options.width, options.height), canopy::FrameSettings{});
        canopy::writePng(argv[2], canopy::readFrameImage(session.ctx, session.targets));
    } catch (const std::exception& e) {
        std::fprintf(stderr, "render_png: %s\n", e.what());
        return 1;
    }
    return 0;
}
