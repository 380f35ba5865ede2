// canopy record SCENE --frames N [--fps F] [--accumulate on|off] -o DIR/|OUT.mp4 [options]: frames
// at fixed steps of animation time (frame k at k / fps, after --time T where given), deterministic:
// frame k is what `canopy render --time k/fps` draws. A static scene (its camera is still: record
// has no camera path) accumulates instead, unless --accumulate off: frame k adds its --spp S samples
// to the frames before, and is what `canopy render --spp (k+1)*S` draws (to 4096 samples, then
// the same image); an animated scene's frames each stand alone (FrameSession restarts the sum
// whenever the time moves).
#include <chrono>
#include <cstdio>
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
    auto valueOptions = frameValueOptions();
    valueOptions.insert({"frames", "fps", "accumulate"});
    Args args(argc, argv, 2, valueOptions, frameFlags());
    if (args.positional().size() != 1)
        throw Error("record: expected one SCENE (canopy record SCENE --frames N [--fps F] -o DIR/|OUT.mp4)");
    auto out = args.get("o");
    if (!out) throw Error("record: missing -o DIR/ or -o OUT.mp4");
    if (!args.has("frames")) throw Error("record: missing --frames N");
    uint32_t frames = uint32_t(args.getInt("frames", 1, 1, 1000000));
    double fps = args.getDouble("fps", 30.0);
    if (!(fps > 0.0 && fps <= 1000.0)) throw Error("option --fps: " + *args.get("fps") + " is not in (0, 1000]");
    FrameOptions options = parseFrameOptions(args);
    const bool accumulate = args.getOnOff("accumulate", true);

    Scene scene = loadAnyScene(args.positional()[0]);
    applyEnvironment(options, scene);
    for (auto& w : scene.warnings) std::fprintf(stderr, "warning: %s\n", w.c_str());
    CameraPose pose = resolveCamera(options, scene);
    gpu::CameraGpu camera = cameraToGpu(pose, options.width, options.height);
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
