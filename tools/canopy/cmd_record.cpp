// canopy record SCENE --frames N [--fps F] [--accumulate on|off] -o DIR/|OUT.mp4 [options]: frames
// at fixed steps of animation time (frame k at k / fps, after --time T where given), deterministic:
// frame k is what `canopy render --time k/fps` draws. A static scene (its camera is still: record
// has no camera path) accumulates instead, unless --accumulate off: frame k adds its --spp S samples
// to the frames before, and is what `canopy render --spp (k+1)*S` draws (to 4096 samples, then
// the same image); an animated scene's frames each stand alone (FrameSession restarts the sum
// whenever the time moves).
#include <chrono>
#include <cstdio>
#include <filesystem>
#include "render_args.h"
#include "commands.h"
#include "engine/core/error.h"
#include "engine/frame/frame.h"
#include "engine/scene/generated_scene.h"
#include "frame_options.h"
#include "engine/frame/session.h"
#include "frame_sink.h"
#include "progress_bar.h"

namespace canopy::cli {

int runRecord(int argc, char** argv) {
    Args args(argc, argv, 2, *toolOptions("record"));
    if (args.positional().size() != 1)
        throw UsageError("expected one SCENE (canopy record SCENE --frames N [--fps F] -o DIR/|OUT.mp4)");
    auto out = args.get("o");
    if (!out) throw UsageError("missing -o DIR/ or -o OUT.mp4");
    if (!args.has("frames")) throw UsageError("missing --frames N");
    if (!isVideoPath(*out) && out->back() != '/' && !std::filesystem::path(*out).extension().empty() &&
        !std::filesystem::is_directory(*out)) // what openFrameSink refuses, as a usage error
        throw UsageError("-o " + *out + ": neither a folder (DIR/) nor a video (.mp4, .mkv, .webm, .mov, .avi, .gif)");
    const uint32_t frames = uint32_t(args.integer("frames"));
    const double fps = args.number("fps");
    FrameOptions options = parseFrameOptions(args);
    const bool accumulate = args.on("accumulate");

    Scene scene = loadAnyScene(args.positional()[0]);
    applyEnvironment(options, scene);
    for (auto& w : scene.warnings) std::fprintf(stderr, "warning: %s\n", w.c_str());
    CameraPose pose = resolveCamera(options, scene);
    gpu::CameraGpu camera = cameraToGpu(pose, options.width, options.height, scene.origin);
    // A glTF camera on an animated node is followed: each frame's camera at its own time.
    const int sceneCamera = sceneCameraOf(options, scene);
    const bool follow = sceneCamera >= 0 && scene.cameras[size_t(sceneCamera)].animated;
    FrameSink sink = openFrameSink(*out, options.width, options.height, fps); // before the GPU work: fail early

    auto start = std::chrono::steady_clock::now();
    uint32_t samples = 0; // per pixel in the last frame
    try {
        FrameSession session(sessionOptions(options, scene), scene);
        session.accumulate = accumulate;
        ProgressBar progress(frames, "record");
        // Frames in flight: the host poses and records frame k + 1 while the GPU runs frame k,
        // and writes each frame's image (its own copy) once that frame is collected.
        uint32_t written = 0;
        auto write = [&] {
            for (const FrameStats& f : session.finished()) {
                samples = f.samples;
                writeFrame(sink, *f.image);
                progress.update(++written);
            }
        };
        for (uint32_t k = 0; k < frames; ++k) {
            // Frame k at animation time k / fps (after --time T where given: T + k / fps); a
            // static scene is the same at every time.
            session.time = options.time + double(k) / fps;
            if (follow) camera = cameraToGpu(resolveCamera(options, scene, session.time), options.width, options.height, scene.origin);
            session.submit(camera, options.settings, true);
            write();
        }
        session.drain();
        write();
        progress.finish();
        closeFrameSink(sink);
    } catch (...) {
        abandonFrameSink(sink);
        throw;
    }
    double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::printf("%s: %u frames of %ux%u at %g fps (t = %g to %g s), %s %s, %u samples per pixel in the last, in %.1f s\n",
                sink.path.c_str(), frames, options.width, options.height, fps, options.time,
                options.time + double(frames - 1) / fps, args.positional()[0].c_str(), cameraArguments(pose).c_str(), samples,
                seconds);
    return 0;
}

} // namespace canopy::cli
