#include "view_options.h"
#include <cstdio>
#include <cstdlib>
#include "engine/core/error.h"
#include "view_option_table.h"

namespace canopy::viewer {

static ViewOptions::Resize parseResize(const std::string& v) {
    ViewOptions::Resize r;
    char tail = 0;
    if (std::sscanf(v.c_str(), "%u:%ux%u%c", &r.frame, &r.width, &r.height, &tail) != 3 || r.width == 0 ||
        r.height == 0 || r.width > 16384 || r.height > 16384)
        throw Error("option --resize-at: '" + v + "' is not FRAME:WIDTHxHEIGHT (e.g. 3:320x200)");
    return r;
}

static ViewOptions::Fly parseFly(const std::string& v) {
    ViewOptions::Fly f;
    char tail = 0;
    if (std::sscanf(v.c_str(), "%u:%f,%f,%f,%f,%f%c", &f.frame, &f.move.x, &f.move.y, &f.move.z, &f.yawDegrees,
                    &f.pitchDegrees, &tail) != 6)
        throw Error("option --fly-at: '" + v + "' is not FRAME:RIGHT,UP,FORWARD,YAW,PITCH");
    return f;
}

static ViewOptions::Pointer parsePointer(const std::string& option, const std::string& v) {
    ViewOptions::Pointer p;
    char tail = 0;
    bool ok = false;
    if (option == "drag-at") {
        char button[16] = "";
        ok = std::sscanf(v.c_str(), "%u:%15[a-z-],%f,%f,%f,%f%c", &p.frame, button, &p.at.x, &p.at.y, &p.move.x, &p.move.y, &tail) == 6;
        p.button = button;
        ok = ok && (p.button == "left" || p.button == "middle" || p.button == "shift-left" || p.button == "right");
        if (!ok) throw Error("option --drag-at: '" + v + "' is not FRAME:BUTTON,X,Y,DX,DY (BUTTON left, middle, shift-left or right)");
    } else if (option == "wheel-at") {
        ok = std::sscanf(v.c_str(), "%u:%f,%f,%f%c", &p.frame, &p.at.x, &p.at.y, &p.steps, &tail) == 4;
        if (!ok) throw Error("option --wheel-at: '" + v + "' is not FRAME:X,Y,STEPS");
    } else {
        ok = std::sscanf(v.c_str(), "%u:%f,%f%c", &p.frame, &p.at.x, &p.at.y, &tail) == 3;
        if (!ok) throw Error("option --" + option + ": '" + v + "' is not FRAME:X,Y");
    }
    return p;
}

static ViewOptions::Drop parseDrop(const std::string& v) {
    ViewOptions::Drop d;
    size_t colon = v.find(':');
    char* end = nullptr;
    unsigned long frame = colon == std::string::npos ? 0 : std::strtoul(v.substr(0, colon).c_str(), &end, 10);
    if (colon == std::string::npos || colon == 0 || *end != '\0' || colon + 1 >= v.size() || frame > (1u << 30))
        throw Error("option --drop-at: '" + v + "' is not FRAME:PATH");
    d.frame = uint32_t(frame);
    d.path = v.substr(colon + 1);
    return d;
}

ViewOptions parseViewOptions(int argc, char** argv, const std::string& defaultScene) {
    cli::Args args(argc, argv, 2, viewOptionSections()); // the rows of view_option_table.cpp
    ViewOptions o;
    if (args.positional().size() > 1)
        throw cli::UsageError("unexpected argument '" + args.positional()[1] + "' (canopy view [SCENE] [options])");
    o.scene = args.positional().empty() ? defaultScene : args.positional()[0];
    if (o.scene.empty()) throw Error("no SCENE given and no assets/cornell_box.gltf found");
    o.frame = cli::parseFrameOptions(args);
    if (args.has("frames")) o.frames = uint32_t(args.getInt("frames", 1, 1, 1 << 30));
    o.screenshot = args.get("screenshot");
    if (o.screenshot && o.screenshot->empty()) throw Error("option --screenshot: empty path");
    o.overlay = args.getOnOff("overlay", true);
    o.panels = args.getOnOff("panels", false);
    std::string mode = args.getOr("camera-mode", "orbit");
    if (mode != "orbit" && mode != "fly") throw Error("option --camera-mode: '" + mode + "' is not orbit or fly");
    o.fly = mode == "fly";
    o.play = args.getOnOff("play", true);
    o.frame.settings.stats = args.getOnOff("counters", false); // the traversal counters (warp occupancy)
    o.vsync = args.getOnOff("vsync", true);
    o.accumulate = args.getOnOff("accumulate", true);
    o.presentDevice = args.getOr("present-device", "auto");
    if (o.presentDevice != "same" && o.presentDevice != "separate" && o.presentDevice != "auto")
        throw Error("option --present-device: '" + o.presentDevice + "' is not same, separate or auto");
    double scale = args.getDouble("render-scale", 1.0);
    if (scale != 1.0 && scale != 0.5 && scale != 0.25)
        throw Error("option --render-scale: " + *args.get("render-scale") + " is not 1, 0.5 or 0.25");
    o.renderScale = float(scale);
    o.record = args.get("record");
    if (o.record && o.record->empty()) throw Error("option --record: empty path");
    double fps = args.getDouble("fps", 30.0);
    if (!(fps >= 1.0 && fps <= 1000.0)) throw Error("option --fps: " + *args.get("fps") + " is not in [1, 1000]");
    o.recordFps = float(fps);
    if (auto v = args.get("resize-at")) o.resizeAt = parseResize(*v);
    if (auto v = args.get("fly-at")) o.flyAt = parseFly(*v);
    if (auto v = args.get("drag-at")) o.dragAt = parsePointer("drag-at", *v);
    if (auto v = args.get("wheel-at")) o.wheelAt = parsePointer("wheel-at", *v);
    if (auto v = args.get("double-click-at")) o.doubleClickAt = parsePointer("double-click-at", *v);
    if (auto v = args.get("drop-at")) o.dropAt = parseDrop(*v);
    if (args.has("lose-device-at")) o.loseDeviceAt = uint32_t(args.getInt("lose-device-at", 0, 0, 1 << 30));
    return o;
}

} // namespace canopy::viewer
