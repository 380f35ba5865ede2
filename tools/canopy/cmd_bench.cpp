// canopy bench SCENE [options]: warm-up frames, then timed frames; the median and spread of every
// pass's GPU time, rays and Mrays/s, BVH statistics; JSON and CSV out. SCENE may be a file or a
// generated scene ("soup:N"). --build-only times the LBVH build alone (the per-frame rebuild).
// The LBVH is built in the first (warm-up) frame and again every frame only for animated scenes;
// --build-only times the build alone. --rays eye|incoherent traces width x height rays of that
// set without shading (the sets of the driver baseline in ../shared/gpu/README.md).
// --sweep NAME=v1,v2,... (repeatable) benchmarks every combination of the listed values of frame
// options as its own run: one JSON record and one CSV row per combination.
// Each whole-frame run also measures its error: the last timed frame's image against the engine's
// most exact image of the same view (bench_error.h), as PSNR, RMSE and FLIP; --error off skips it.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <map>
#include <memory>
#include <set>
#include <sstream>
#include <unistd.h>
#include "bench_error.h"
#include "commands.h"
#include "engine/core/error.h"
#include "engine/frame/bench_rays.h"
#include "engine/frame/bvh_builder.h"
#include "engine/frame/stats_json.h"
#include "engine/frame/zorder.h"
#include "engine/scene/generated_scene.h"
#include "frame_options.h"
#include "output_paths.h"
#include "engine/frame/session.h"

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
void progress(const std::string& what, uint32_t done, uint32_t total) {
    if (!isatty(2)) return;
    const int width = 30;
    int filled = total ? int(width * done / total) : width;
    std::fprintf(stderr, "\r%s [%.*s%*s] %u/%u", what.c_str(), filled, "##############################",
                 width - filled, "", done, total);
    if (done == total) std::fputc('\n', stderr);
}

// ---- Sweeps ------------------------------------------------------------------------------------

/// One --sweep NAME=v1,v2,...: a frame option's long name and its values, in the order given.
struct Sweep {
    std::string name;
    std::vector<std::string> values;
};

using Overrides = std::vector<std::pair<std::string, std::string>>; ///< (option name, value) per swept option

/// One benchmarked combination: the options it overrides and the frame they make.
struct Run {
    Overrides overrides;
    FrameOptions options;
    CameraPose pose;
};

Sweep parseSweep(const std::string& spec) {
    auto eq = spec.find('=');
    if (eq == std::string::npos || eq == 0) throw UsageError("option --sweep: '" + spec + "' is not NAME=v1,v2,...");
    Sweep s{spec.substr(0, eq), {}};
    auto names = frameValueOptions();
    if (!names.count(s.name)) {
        std::string known;
        for (auto& n : names) known += (known.empty() ? "" : ", ") + n;
        std::string hint;
        if (auto near = nearestName(s.name, std::vector<std::string>(names.begin(), names.end())))
            hint = "did you mean " + *near + "? ";
        throw UsageError("option --sweep: '" + s.name + "' is not a frame option (" + hint + "frame options: " + known + ")");
    }
    if (s.name == "eye" || s.name == "target" || s.name == "up")
        throw UsageError("option --sweep: '" + s.name + "' takes X,Y,Z, which a comma-separated list cannot hold");
    std::string list = spec.substr(eq + 1) + ",", value;
    for (char c : list) {
        if (c != ',') {
            value += c;
            continue;
        }
        if (value.empty()) throw UsageError("option --sweep: '" + spec + "' has an empty value");
        s.values.push_back(value);
        value.clear();
    }
    return s;
}

/// argv without its --sweep options (Args keeps one value per option, and --sweep repeats).
std::vector<std::string> takeSweeps(int argc, char** argv, std::vector<Sweep>& sweeps) {
    std::vector<std::string> rest;
    for (int i = 0; i < argc; ++i) {
        std::string a = argv[i];
        std::string spec;
        if (a == "--sweep") {
            if (i + 1 >= argc) throw UsageError("option --sweep: missing value (NAME=v1,v2,...)");
            spec = argv[++i];
        } else if (a.rfind("--sweep=", 0) == 0) {
            spec = a.substr(8);
        } else {
            rest.push_back(a);
            continue;
        }
        sweeps.push_back(parseSweep(spec));
        for (size_t k = 0; k + 1 < sweeps.size(); ++k)
            if (sweeps[k].name == sweeps.back().name)
                throw UsageError("option --sweep: '" + sweeps.back().name + "' is swept twice");
    }
    return rest;
}

/// Every combination of the sweeps' values, the first sweep varying slowest (one empty
/// combination without sweeps).
std::vector<Overrides> combinations(const std::vector<Sweep>& sweeps) {
    std::vector<Overrides> all{{}};
    for (const Sweep& s : sweeps) {
        std::vector<Overrides> next;
        for (const Overrides& o : all)
            for (const std::string& v : s.values) {
                next.push_back(o);
                next.back().push_back({s.name, v});
            }
        all = std::move(next);
    }
    return all;
}

std::string describe(const Overrides& overrides) {
    std::string s;
    for (auto& [name, value] : overrides) s += (s.empty() ? "" : " ") + name + "=" + value;
    return s;
}

/// Reads the command line again with `overrides` after it (a later value of an option wins).
Args argsWith(std::vector<std::string> argv, const Overrides& overrides) {
    for (auto& [name, value] : overrides) argv.push_back("--" + name + "=" + value);
    std::vector<char*> pointers;
    for (std::string& a : argv) pointers.push_back(a.data());
    return Args(int(pointers.size()), pointers.data(), 2, *toolOptions("bench"));
}

/// `e` again with `message`, of its own kind (a usage error stays one).
[[noreturn]] void rethrowAs(const Error& e, const std::string& message) {
    if (dynamic_cast<const UsageError*>(&e)) throw UsageError(message);
    throw Error(message);
}

// ---- One run -----------------------------------------------------------------------------------

struct BenchResult {
    nlohmann::json record; ///< DESIGN.md's stats with medians, plus the spread of each pass
    Spread frame;          ///< of the whole frame's GPU time
    double buildMs = 0.0;
    bool hasError = false; ///< whole frames with --error on
    BenchError error;
};

/// Makes `session` fit `next`: a new session (a new Vulkan context) only where the device
/// changes, a new LBVH builder where the LBVH options change, new targets where the size does.
void fitSession(std::unique_ptr<FrameSession>& session, const FrameOptions* current, const FrameOptions& next,
                const Scene& scene) {
    if (!session || !current || current->device != next.device || current->validate != next.validate) {
        session.reset(); // one context at a time
        session = std::make_unique<FrameSession>(sessionOptions(next, scene), scene);
        return;
    }
    const reference::LbvhOptions &a = current->lbvh, &b = next.lbvh;
    if (a.mortonBits != b.mortonBits || a.leafBits != b.leafBits || a.maxLeafSize != b.maxLeafSize)
        session->replaceBuilder(next.lbvh); // each waits for the device first
    session->resize(next.width, next.height);
}

/// The eye rays of `camera`, in Z-order unless --zorder off (the order raygen makes them).
std::vector<gpu::Ray> zorderedEyeRays(const gpu::CameraGpu& camera, const FrameOptions& options) {
    std::vector<gpu::Ray> rays = eyeRays(camera);
    if (!options.settings.zorder) return rays;
    std::vector<gpu::Ray> ordered(rays.size());
    std::vector<uint32_t> pixelOfRay = zorderPixels(options.width, options.height);
    for (size_t i = 0; i < rays.size(); ++i) ordered[i] = rays[pixelOfRay[i]];
    return ordered;
}

/// `references`: where the error's references come from (null: --error off).
BenchResult benchOne(FrameSession& session, const Scene& scene, const Run& run, uint32_t frames, uint32_t warmup,
                     bool buildOnly, const std::string& raySet, const std::string& label, ReferenceCache* references) {
    VulkanContext& ctx = session.ctx;
    FrameOptions options = run.options;
    // --build-only times the GPU's build: the LBVH (--bvh auto's SAH tree is built once on the CPU),
    // and with --traversal wide the collapse (of the SAH tree too: the build then records it alone).
    if (buildOnly && options.settings.tree == TreeKind::Sah && options.settings.traversal != Traversal::Wide)
        throw UsageError("--build-only times the GPU's build; --bvh sah is built once on the CPU");
    if (buildOnly && options.settings.tree == TreeKind::Sbvh)
        throw UsageError("--build-only times the GPU's build; --bvh sbvh is built once on the CPU");
    if (buildOnly && options.settings.tree == TreeKind::Auto) options.settings.tree = TreeKind::Lbvh;
    if (session.moving) { // each run starts at its own --time and --animation (both may be swept)
        session.time = options.time;
        session.animationIndex = resolveAnimation(options.animation, scene);
    }
    gpu::CameraGpu camera = cameraToGpu(run.pose, options.width, options.height, scene.origin);
    // --rays eye|incoherent: width x height rays traced without shading (the driver baseline's sets).
    std::vector<gpu::Ray> rays;
    if (raySet == "eye") rays = zorderedEyeRays(camera, options);
    if (raySet == "incoherent")
        rays = incoherentRays(scene.boundsMin, scene.boundsMax, options.width * options.height, 12345u);
    if (raySet == "diffuse") { // one bounce from each eye hit, found by the stack traversal over the LBVH
        FrameSettings eyeSettings = options.settings;
        eyeSettings.traversal = Traversal::Stack;
        eyeSettings.tree = TreeKind::Lbvh;
        eyeSettings.stats = false;
        const std::vector<gpu::Ray> eye = zorderedEyeRays(camera, options);
        const std::vector<gpu::Hit> hits = session.traceHits(eye, eyeSettings);
        const auto triangles = readbackVector<gpu::Triangle>(ctx, session.scene.triangles, session.scene.triangleCount);
        rays = diffuseRays(eye, hits, triangles, 12345u);
        if (rays.empty()) throw Error("--rays diffuse: no eye ray hits the scene, so there is no bounce to trace");
    }
    auto oneFrame = [&](const FrameSettings& settings) {
        if (rays.empty()) return session.render(camera, settings);
        return session.trace(rays, settings);
    };
    std::map<std::string, std::vector<double>> passMs;
    std::vector<std::string> order;
    std::vector<double> totalMs, wallMs, spanMs, recordMs;
    FrameStats last;
    const double startTime = session.time;
    for (uint32_t i = 0; i < warmup + frames; ++i) {
        FrameStats stats;
        // An animated scene moves on by 1/60 s a frame, as it would in the viewer.
        if (session.animated) session.time = startTime + double(i) / 60.0;
        auto wallStart = std::chrono::steady_clock::now();
        if (buildOnly) {
            VkCommandBuffer cmd = beginCommands(ctx);
            resetPassTimer(cmd, session.renderer.timer);
            session.recordBuild(cmd, options.settings);
            submitAndWait(ctx, cmd);
            stats.passes = readPassTimes(ctx, session.renderer.timer);
            for (auto& p : stats.passes) stats.gpuMs += p.ms;
        } else {
            stats = oneFrame(options.settings);
        }
        progress(label, i + 1, warmup + frames);
        if (i < warmup) continue;
        for (auto& p : stats.passes) {
            if (!passMs.count(p.name)) order.push_back(p.name);
            passMs[p.name].push_back(p.ms);
        }
        totalMs.push_back(stats.gpuMs);
        spanMs.push_back(stats.gpuSpanMs);
        recordMs.push_back(stats.recordMs);
        wallMs.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - wallStart).count());
        last = stats;
    }

    // Steady state (whole frames): the same frames again with frames in flight, the host posing and
    // recording frame k+1 while the GPU runs frame k; host time per frame over them all.
    double hostMs = -1.0;
    if (!buildOnly && rays.empty()) {
        auto steadyStart = std::chrono::steady_clock::now();
        for (uint32_t i = 0; i < frames; ++i) {
            if (session.animated) session.time = startTime + double(warmup + i) / 60.0;
            session.submit(camera, options.settings);
        }
        session.drain();
        session.finished(); // timed above: these are the same frames
        hostMs = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - steadyStart).count() /
                 std::max(frames, 1u);
        if (session.animated) session.time = startTime + double(warmup + frames - 1) / 60.0;
    }

    // The error is that of the last timed frame's image (whole frames only: ray sets make none).
    const bool measureError = references && !buildOnly && rays.empty();
    Image8 image;
    const double imageTime = session.time;
    if (measureError) image = readFrameImage(ctx, session.targets);

    BenchResult result;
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
    result.frame = spreadOf(totalMs);
    median.gpuMs = result.frame.median;
    median.gpuSpanMs = spreadOf(spanMs).median;
    median.recordMs = spreadOf(recordMs).median;
    if (buildOnly) median.primaryRays = median.shadowRays = 0;
    if (!buildOnly) {
        // The traversal counters slow the traversal, so they come from one more, untimed frame.
        FrameSettings counted = options.settings;
        counted.stats = true;
        FrameStats c = oneFrame(counted);
        median.counters = c.counters;
        median.queueRounds = c.queueRounds;
        median.treelets = c.treelets;
    }
    nlohmann::json config = configJson(options, run.pose);
    config["frames"] = frames;
    config["warmup"] = warmup;
    config["build_only"] = buildOnly;
    config["rays"] = raySet;
    config["error"] = references != nullptr; // --error on|off (measured for whole frames only)
    config["sweep"] = nlohmann::json::object();
    for (auto& [name, value] : run.overrides) config["sweep"][name] = value;
    result.record = statsJson(ctx, scene, config, median, session.treeJson(options.settings, median.treelets), options.width,
                              options.height);
    result.record["frame"]["spread"] = spread;
    result.record["frame"]["gpu_ms_spread"] = {{"median", result.frame.median}, {"min", result.frame.min},
                                               {"max", result.frame.max}, {"p25", result.frame.p25},
                                               {"p75", result.frame.p75}};
    for (auto& p : median.passes)
        if (p.name.rfind("morton", 0) == 0 || p.name.rfind("sort", 0) == 0 || p.name.rfind("leaves", 0) == 0 ||
            p.name == "hierarchy" || p.name == "bounds" || p.name.rfind("as_", 0) == 0)
            result.buildMs += p.ms;
    result.record["frame"]["build_ms"] = result.buildMs;
    // Host time per frame, submissions and waits included (the treelet rounds wait on the GPU
    // once per round; GPU timestamps do not see those gaps). wall_ms: one frame alone, from
    // recording to its results (latency); host_ms: per frame in steady state, frames in flight
    // (whole frames only).
    result.record["frame"]["wall_ms"] = spreadOf(wallMs).median;
    result.record["frame"]["host_ms"] = hostMs >= 0.0 ? nlohmann::json(hostMs) : nlohmann::json(nullptr);
    result.record["error"] = nullptr;
    if (measureError) {
        const ReferenceCache::Entry& reference = references->get(session, options, run.pose, imageTime);
        result.error = imageError(reference.image, image);
        result.hasError = true;
        result.record["error"] = {{"reference", reference.config},
                                  {"psnr", result.error.psnr},
                                  {"rmse", result.error.rmse},
                                  {"flip", result.error.flip}};
    }
    return result;
}

// ---- Output ------------------------------------------------------------------------------------

std::string csvField(const std::string& s) {
    if (s.find_first_of(",\"\n") == std::string::npos) return s;
    std::string q = "\"";
    for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
    return q + "\"";
}

double mraysPerSecond(const nlohmann::json& record) {
    const auto& m = record["rays"]["mrays_per_s"];
    return m.is_number() ? m.get<double>() : 0.0;
}

/// A number of the record, or "" where it is null (not measured).
std::string csvNumber(const nlohmann::json& v) {
    if (!v.is_number()) return "";
    if (v.is_number_integer()) return v.dump();
    std::ostringstream s;
    s.precision(8);
    s << v.get<double>();
    return s.str();
}

/// One row per run: the swept options, the scene, the frame's spread, build time and Mrays/s,
/// then the median of every pass (empty where a run has no such pass), then the host's time per
/// frame, all rays, the warp occupancy and the error (empty where not measured).
void writeCsv(const std::string& path, const std::vector<Sweep>& sweeps, const std::vector<Run>& runs,
              const std::vector<BenchResult>& results, const Scene& scene) {
    std::vector<std::string> passes;
    for (auto& r : results)
        for (auto& p : r.record["frame"]["passes"])
            if (std::find(passes.begin(), passes.end(), p["name"].get<std::string>()) == passes.end())
                passes.push_back(p["name"]);
    std::ofstream f(path);
    // A swept --device is the option as given; the "device" column is the name of the device it picked.
    for (auto& s : sweeps) f << csvField(s.name == "device" ? "device_option" : s.name) << ",";
    f << "scene,triangles,device,median_ms,min_ms,max_ms,p25_ms,p75_ms,build_ms,mrays_per_s";
    for (auto& p : passes) f << "," << csvField(p + "_ms");
    f << ",wall_ms,host_ms,rays_total,warp_occupancy,psnr,rmse,flip\n";
    for (size_t i = 0; i < runs.size(); ++i) {
        const BenchResult& r = results[i];
        for (auto& [name, value] : runs[i].overrides) f << csvField(value) << ",";
        f << csvField(scene.path) << "," << scene.triangles.size() << ","
          << csvField(r.record["device"]["name"].get<std::string>()) << "," << r.frame.median << "," << r.frame.min
          << "," << r.frame.max << "," << r.frame.p25 << "," << r.frame.p75 << "," << r.buildMs << ","
          << mraysPerSecond(r.record);
        for (auto& name : passes) {
            f << ",";
            for (auto& p : r.record["frame"]["passes"])
                if (p["name"] == name) f << p["ms"].get<double>();
        }
        const nlohmann::json& e = r.record["error"];
        f << "," << csvNumber(r.record["frame"]["wall_ms"]) << "," << csvNumber(r.record["frame"]["host_ms"]) << ","
          << csvNumber(r.record["rays"]["total"]) << ","
          << csvNumber(r.record["traversal"]["warp_occupancy"]);
        for (const char* k : {"psnr", "rmse", "flip"}) f << "," << (e.is_object() ? csvNumber(e[k]) : "");
        f << "\n";
    }
    if (!f) throw Error(path + ": cannot write");
}

void printRun(const BenchResult& r) {
    for (auto& p : r.record["frame"]["passes"])
        std::printf("  %-18s %9.4f ms\n", p["name"].get<std::string>().c_str(), p["ms"].get<double>());
    std::printf("  %-18s %9.4f ms\n  %-18s %9.4f ms\n", "build", r.buildMs, "frame", r.frame.median);
    if (r.hasError)
        std::printf("  %-18s psnr %.2f dB  rmse %.6f  flip %.4f\n", "error", r.error.psnr, r.error.rmse, r.error.flip);
}

/// One line per combination: the swept values, then GPU, build and Mrays/s.
void printSweepTable(const std::vector<Sweep>& sweeps, const std::vector<Run>& runs,
                     const std::vector<BenchResult>& results) {
    std::vector<int> widths;
    for (auto& s : sweeps) {
        size_t w = s.name.size();
        for (auto& v : s.values) w = std::max(w, v.size());
        widths.push_back(int(w));
    }
    std::printf(" ");
    for (size_t k = 0; k < sweeps.size(); ++k) std::printf(" %-*s", widths[k], sweeps[k].name.c_str());
    bool errors = false;
    for (auto& r : results) errors = errors || r.hasError;
    std::printf(" %10s %10s %10s", "gpu ms", "build ms", "Mrays/s");
    if (errors) std::printf(" %9s %9s %7s", "psnr dB", "rmse", "flip");
    std::printf("\n");
    for (size_t i = 0; i < runs.size(); ++i) {
        std::printf(" ");
        for (size_t k = 0; k < sweeps.size(); ++k)
            std::printf(" %-*s", widths[k], runs[i].overrides[k].second.c_str());
        std::printf(" %10.4f %10.4f %10.2f", results[i].frame.median, results[i].buildMs,
                    mraysPerSecond(results[i].record));
        const BenchResult& r = results[i];
        if (r.hasError) std::printf(" %9.2f %9.6f %7.4f", r.error.psnr, r.error.rmse, r.error.flip);
        std::printf("\n");
    }
}

} // namespace

int runBench(int argc, char** argv) {
    std::vector<Sweep> sweeps;
    std::vector<std::string> argvRest = takeSweeps(argc, argv, sweeps);
    Args args = argsWith(argvRest, {});
    if (args.positional().size() != 1) throw UsageError("expected one SCENE (a file, soup:N or skinned:N)");
    parseFrameOptions(args); // the options' own errors first, before those of a combination
    const uint32_t frames = uint32_t(args.integer("frames"));
    const uint32_t warmup = uint32_t(args.integer("warmup"));
    const bool buildOnly = args.has("build-only");
    const bool measureError = args.on("error");
    const std::string raySet = args.getOr("rays", "frame");
    // The files it writes can be written, before the first run.
    for (const char* option : {"json", "jsonl", "csv"})
        if (auto path = args.get(option)) checkWritable(*path, std::string("--") + option);

    Scene scene = loadAnyScene(args.positional()[0]);
    applyEnvironment(parseFrameOptions(args), scene); // the scene's, not swept
    // Every combination's options and camera are checked before any GPU work. A failing
    // combination is blamed on the first swept value that fails on its own, else on all of it.
    auto prepare = [&](const Overrides& overrides) {
        Run run{overrides, parseFrameOptions(argsWith(argvRest, overrides)), {}};
        run.pose = resolveCamera(run.options, scene);
        return run;
    };
    prepare({}); // an error of the options or the camera as they are, before blaming a sweep
    std::vector<Run> runs;
    for (const Overrides& overrides : combinations(sweeps)) {
        try {
            runs.push_back(prepare(overrides));
        } catch (const Error& e) {
            for (auto& one : overrides) {
                try {
                    prepare(Overrides{one});
                } catch (const Error& alone) {
                    rethrowAs(alone, "option --sweep " + one.first + "=" + one.second + ": " + alone.what());
                }
            }
            rethrowAs(e, "option --sweep " + describe(overrides) + ": " + e.what());
        }
    }

    // One context for the whole sweep: with the driver's ray tracing on where any run traces with it.
    bool anyDriver = false;
    for (const Run& r : runs) anyDriver = anyDriver || r.options.settings.traversal == Traversal::Driver;
    for (Run& r : runs) r.options.rayTracing = anyDriver;
    std::unique_ptr<FrameSession> session;
    std::vector<BenchResult> results;
    // One reference per view for the whole bench (a new device: a new reference); converged unless
    // --reference-spp fixes its samples.
    ReferenceCache references(uint32_t(args.integer("reference-spp")), args.number("reference-flip"),
                              uint32_t(args.integer("reference-max-spp")));
    for (size_t i = 0; i < runs.size(); ++i) {
        fitSession(session, i ? &runs[i - 1].options : nullptr, runs[i].options, scene);
        if (anyDriver) session->requireDriver(); // before any run, not after the first few
        std::string label = "bench";
        if (!sweeps.empty()) label += " " + std::to_string(i + 1) + "/" + std::to_string(runs.size());
        results.push_back(benchOne(*session, scene, runs[i], frames, warmup, buildOnly, raySet, label,
                                   measureError ? &references : nullptr));
    }
    std::string device = session->ctx.deviceName;

    if (auto path = args.get("json")) { // one JSON document: the array of records
        nlohmann::json records = nlohmann::json::array();
        for (auto& r : results) records.push_back(r.record);
        std::ofstream f(*path);
        if (!(f << records.dump(2) << "\n")) throw Error(*path + ": cannot write");
    }
    if (auto path = args.get("jsonl")) { // JSON lines: one record per line
        std::ofstream f(*path);
        for (auto& r : results) f << r.record.dump() << "\n";
        if (!f) throw Error(*path + ": cannot write");
    }
    if (auto path = args.get("csv")) writeCsv(*path, sweeps, runs, results, scene);
    std::printf("%s: %zu triangles on %s, median of %u frames\n", scene.path.c_str(), scene.triangles.size(),
                device.c_str(), frames);
    if (sweeps.empty())
        printRun(results[0]);
    else
        printSweepTable(sweeps, runs, results);
    return 0;
}

} // namespace canopy::cli
