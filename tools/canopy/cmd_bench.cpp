// canopy bench SCENE [options]: warm-up frames, then timed frames; the median and spread of every
// pass's GPU time, rays and Mrays/s, BVH statistics; JSON and CSV out. SCENE may be a file or a
// generated scene ("soup:N"). --build-only times the LBVH build alone (the per-frame rebuild).
// Every timed frame rebuilds the LBVH, as an animated scene does.
#include <algorithm>
#include <cstdio>
#include <fstream>
#include <map>
#include <unistd.h>
#include "commands.h"
#include "engine/core/error.h"
#include "engine/frame/bvh_builder.h"
#include "engine/frame/stats_json.h"
#include "engine/scene/generated_scene.h"
#include "frame_options.h"
#include "frame_session.h"

namespace canopy::cli {
namespace {

struct Spread {
    double median = 0, min = 0, max = 0, p25 = 0, p75 = 0;
};

Spread spreadOf(std::vector<double> v) {
    Spread s;
    if (v.empty()) return s;
    std::sort(v.begin(), v.end());
    auto at = [&](double q) { return v[size_t(q * double(v.size() - 1) + 0.5)]; };
    s.median = at(0.5), s.min = v.front(), s.max = v.back(), s.p25 = at(0.25), s.p75 = at(0.75);
    return s;
}

// A progress bar on the terminal only (not in logs and pipes).
void progress(const char* what, uint32_t done, uint32_t total) {
    if (!isatty(2)) return;
    const int width = 30;
    int filled = total ? int(width * done / total) : width;
    std::fprintf(stderr, "\r%s [%.*s%*s] %u/%u", what, filled, "##############################", width - filled, "",
                 done, total);
    if (done == total) std::fputc('\n', stderr);
}

} // namespace

int runBench(int argc, char** argv) {
    auto valueOptions = frameValueOptions();
    valueOptions.insert({"json", "csv", "frames", "warmup"});
    auto flags = frameFlags();
    flags.insert("build-only");
    Args args(argc, argv, 2, valueOptions, flags);
    if (args.positional().size() != 1) throw Error("bench: expected one SCENE (a file or soup:N)");
    FrameOptions options = parseFrameOptions(args);
    uint32_t frames = uint32_t(args.getInt("frames", 20, 1, 100000));
    uint32_t warmup = uint32_t(args.getInt("warmup", 3, 0, 100000));
    bool buildOnly = args.has("build-only");

    Scene scene = loadAnyScene(args.positional()[0]);
    CameraPose pose = resolveCamera(options, scene);
    gpu::CameraGpu camera = cameraToGpu(pose, options.width, options.height);
    FrameSession session(options, scene);
    VulkanContext& ctx = session.ctx;

    std::map<std::string, std::vector<double>> passMs;
    std::vector<std::string> order;
    std::vector<double> totalMs;
    FrameStats last;
    for (uint32_t i = 0; i < warmup + frames; ++i) {
        FrameStats stats;
        if (buildOnly) {
            VkCommandBuffer cmd = beginCommands(ctx);
            resetPassTimer(cmd, session.renderer.timer);
            session.recordBuild(cmd);
            submitAndWait(ctx, cmd);
            stats.passes = readPassTimes(ctx, session.renderer.timer);
            for (auto& p : stats.passes) stats.gpuMs += p.ms;
        } else {
            stats = session.renderWithRebuild(camera, FrameSettings{options.ambient});
        }
        progress("bench", i + 1, warmup + frames);
        if (i < warmup) continue;
        for (auto& p : stats.passes) {
            if (!passMs.count(p.name)) order.push_back(p.name);
            passMs[p.name].push_back(p.ms);
        }
        totalMs.push_back(stats.gpuMs);
        last = stats;
    }

    // The record: DESIGN.md's stats with medians, plus the spread of each pass.
    FrameStats median = last;
    median.passes.clear();
    nlohmann::json spread = nlohmann::json::object();
    for (auto& name : order) {
        Spread s = spreadOf(passMs[name]);
        median.passes.push_back({name, s.median, 1});
        spread[name] = {{"median", s.median}, {"min", s.min}, {"max", s.max}, {"p25", s.p25}, {"p75", s.p75}};
    }
    for (auto& p : last.passes)
        for (auto& m : median.passes)
            if (m.name == p.name) m.dispatches = p.dispatches;
    median.gpuMs = spreadOf(totalMs).median;
    if (buildOnly) median.primaryRays = median.shadowRays = 0;
    reference::Bvh bvh = readbackBuiltBvh(ctx, session.builder, session.scene.triangleCount);
    nlohmann::json config = configJson(options, pose);
    config["frames"] = frames;
    config["warmup"] = warmup;
    config["build_only"] = buildOnly;
    nlohmann::json record = statsJson(ctx, scene, config, median, reference::bvhStats(bvh), options.width, options.height);
    record["frame"]["spread"] = spread;
    double buildMs = 0.0;
    for (auto& p : median.passes)
        if (p.name.rfind("morton", 0) == 0 || p.name.rfind("sort", 0) == 0 || p.name.rfind("leaves", 0) == 0 ||
            p.name == "hierarchy" || p.name == "bounds")
            buildMs += p.ms;
    record["frame"]["build_ms"] = buildMs;

    if (auto path = args.get("json")) {
        std::ofstream f(*path);
        if (!(f << nlohmann::json::array({record}).dump(2) << "\n")) throw Error(*path + ": cannot write");
    }
    if (auto path = args.get("csv")) {
        std::ofstream f(*path);
        f << "scene,triangles,device,pass,median_ms,min_ms,max_ms,p25_ms,p75_ms\n";
        for (auto& name : order) {
            Spread s = spreadOf(passMs[name]);
            f << scene.path << "," << scene.triangles.size() << ",\"" << ctx.deviceName << "\"," << name << ","
              << s.median << "," << s.min << "," << s.max << "," << s.p25 << "," << s.p75 << "\n";
        }
        if (!f) throw Error(*path + ": cannot write");
    }
    std::printf("%s: %zu triangles on %s, median of %u frames\n", scene.path.c_str(), scene.triangles.size(),
                ctx.deviceName.c_str(), frames);
    for (auto& p : median.passes) std::printf("  %-18s %9.4f ms\n", p.name.c_str(), p.ms);
    std::printf("  %-18s %9.4f ms\n  %-18s %9.4f ms\n", "build", buildMs, "frame", median.gpuMs);
    return 0;
}

} // namespace canopy::cli
