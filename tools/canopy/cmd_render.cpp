// canopy render SCENE -o OUT.png|OUT.hdr|OUT.pfm [options]: one frame, headless. A PNG is the
// displayed image (exposed, tone mapped, sRGB); .hdr and .pfm are the linear radiance before
// exposure and tone mapping (docs/shading.md), which `canopy compare` reads back.
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include "commands.h"
#include "engine/core/error.h"
#include "engine/frame/aov.h"
#include "engine/frame/bvh_builder.h"
#include "engine/frame/frame.h"
#include "engine/frame/stats_json.h"
#include "engine/image/image.h"
#include "engine/image/linear_image.h"
#include "engine/scene/generated_scene.h"
#include "engine/scene/scene_recentre.h"
#include "frame_options.h"
#include "output_paths.h"
#include "engine/frame/session.h"

namespace canopy::cli {

int runRender(int argc, char** argv) {
    Args args(argc, argv, 2, *toolOptions("render"));
    if (args.positional().size() != 1) throw UsageError("expected one SCENE (canopy render SCENE -o OUT.png)");
    auto out = args.get("o");
    if (!out) throw UsageError("missing -o OUT.png|OUT.hdr|OUT.pfm");
    const bool linear = imageFormatFor(*out, "-o") != ImageFormat::Png;
    FrameOptions options = parseFrameOptions(args);
    std::vector<Aov> aovs;
    if (args.has("aov")) {
        try {
            aovs = parseAovList(*args.get("aov"));
        } catch (const Error& e) {
            throw UsageError(e.what());
        }
        if (!args.has("aov-prefix")) throw UsageError("option --aov: needs --aov-prefix PREFIX");
    }
    // Every file this render writes can be written, before the scene is read and the frame made.
    checkWritable(*out, "-o");
    if (auto stats = args.get("stats")) checkWritable(*stats, "--stats");
    for (Aov a : aovs)
        checkWritable(*args.get("aov-prefix") + (a == Aov::Depth ? ".depth.pfm" : a == Aov::Normal ? ".normal.pfm" : ".prim.bin"),
                      "--aov-prefix");

    Scene scene = loadAnyScene(args.positional()[0]);
    applyEnvironment(options, scene);
    for (auto& w : scene.warnings) std::fprintf(stderr, "warning: %s\n", w.c_str());
    CameraPose pose = resolveCamera(options, scene);
    gpu::CameraGpu camera = cameraToGpu(pose, options.width, options.height, scene.origin);

    FrameSession session(sessionOptions(options, scene), scene);
    VulkanContext& ctx = session.ctx;
    FrameSettings settings = options.settings;
    settings.linearImage = linear;
    FrameStats stats = session.render(camera, settings);
    if (linear) writeLinearImage(*out, readFrameLinear(ctx, session.targets));
    else writePng(*out, readFrameImage(ctx, session.targets));
    if (!aovs.empty()) {
        // The normals of the triangles the frame traced: about the session's centre where it re-centred.
        Scene traced;
        if (session.centre() != scene.origin) reexpressTriangles(scene, session.centre(), traced.triangles);
        writeAovs(*args.get("aov-prefix"), aovs, session.centre() != scene.origin ? traced : scene,
                  readPrimaryHits(ctx, session.targets), options.width, options.height);
    }
    if (auto statsPath = args.get("stats")) {
        auto j = statsJson(ctx, scene, configJson(options, pose), stats, session.treeJson(options.settings, stats.treelets),
                           options.width, options.height);
        std::ofstream f(*statsPath);
        if (!(f << j.dump(2) << "\n")) throw Error(*statsPath + ": cannot write");
    }
    std::printf("%s: %ux%u, %zu triangles, %.3f ms GPU on %s\n", out->c_str(), options.width, options.height,
                scene.triangles.size(), stats.gpuMs, ctx.deviceName.c_str());
    return 0;
}

} // namespace canopy::cli
