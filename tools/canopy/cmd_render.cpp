// canopy render SCENE -o OUT.png [options]: one frame, headless.
#include <chrono>
#include <cstdio>
#include <fstream>
#include "commands.h"
#include "engine/core/error.h"
#include "engine/core/scope_exit.h"
#include "engine/frame/aov.h"
#include "engine/frame/bvh_builder.h"
#include "engine/frame/frame.h"
#include "engine/frame/stats_json.h"
#include "engine/image/image.h"
#include "engine/scene/generated_scene.h"
#include "frame_options.h"

namespace canopy::cli {

int runRender(int argc, char** argv) {
    auto valueOptions = frameValueOptions();
    valueOptions.insert({"stats", "aov", "aov-prefix"});
    Args args(argc, argv, 2, valueOptions, frameFlags());
    if (args.positional().size() != 1) throw Error("render: expected one SCENE (canopy render SCENE -o OUT.png)");
    auto out = args.get("o");
    if (!out) throw Error("render: missing -o OUT.png");
    FrameOptions options = parseFrameOptions(args);
    std::vector<Aov> aovs;
    if (args.has("aov")) {
        aovs = parseAovList(*args.get("aov"));
        if (!args.has("aov-prefix")) throw Error("option --aov: needs --aov-prefix PREFIX");
    }

    Scene scene = loadAnyScene(args.positional()[0]);
    for (auto& w : scene.warnings) std::fprintf(stderr, "warning: %s\n", w.c_str());
    CameraPose pose = resolveCamera(options, scene);
    gpu::CameraGpu camera = cameraToGpu(pose, options.width, options.height);

    ContextOptions contextOptions;
    contextOptions.device = options.device;
    contextOptions.validation = options.validate;
    VulkanContext ctx = createContext(contextOptions);
    ScopeExit closeContext([&] { destroyContext(ctx); });
    Renderer renderer = createRenderer(ctx);
    ScopeExit closeRenderer([&] { destroyRenderer(ctx, renderer); });
    GpuScene gpuScene = createGpuScene(ctx, scene);
    ScopeExit closeScene([&] { destroyGpuScene(ctx, gpuScene); });
    BvhBuilder builder = createBvhBuilder(ctx, gpuScene.triangleCount, options.lbvh);
    ScopeExit closeBuilder([&] { destroyBvhBuilder(ctx, builder); });
    FrameTargets targets = createFrameTargets(ctx, options.width, options.height, gpuScene.lightCount);
    ScopeExit closeTargets([&] { destroyFrameTargets(ctx, targets); });

    // The frame builds its LBVH on the GPU, then traces it.
    FrameStats stats = renderFrame(ctx, renderer, gpuScene, viewOf(builder), targets, camera,
                                   FrameSettings{options.ambient}, [&](VkCommandBuffer cmd) {
                                       recordBvhBuild(ctx, cmd, renderer.timer, builder, gpuScene.triangles.address,
                                                      gpuScene.triangleCount);
                                   });
    writePng(*out, readFrameImage(ctx, targets));
    if (!aovs.empty())
        writeAovs(*args.get("aov-prefix"), aovs, scene, readPrimaryHits(ctx, targets), options.width, options.height);
    if (auto statsPath = args.get("stats")) {
        reference::Bvh bvh = readbackBuiltBvh(ctx, builder, gpuScene.triangleCount);
        auto j = statsJson(ctx, scene, configJson(options, pose), stats, reference::bvhStats(bvh), options.width,
                           options.height);
        std::ofstream f(*statsPath);
        if (!(f << j.dump(2) << "\n")) throw Error(*statsPath + ": cannot write");
    }
    std::printf("%s: %ux%u, %zu triangles, %.3f ms GPU on %s\n", out->c_str(), options.width, options.height,
                scene.triangles.size(), stats.gpuMs, ctx.deviceName.c_str());
    return 0;
}

} // namespace canopy::cli
