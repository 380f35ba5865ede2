#include "option_table.h"
#include <charconv>
#include <cmath>
#include <limits>
#include "engine/frame/tunables.h"

namespace canopy::cli {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

std::string number(double x) {
    char buf[40];
    auto r = std::to_chars(buf, buf + sizeof(buf), x); // the shortest form that reads back
    return std::string(buf, r.ptr);
}

std::string bars(const std::vector<std::string>& names) {
    std::string s;
    for (size_t i = 0; i < names.size(); ++i) s += (i ? "|" : "") + names[i];
    return s;
}

std::string rangeText(double min, double max, bool minOpen, bool maxOpen) {
    if (std::isinf(max)) return (minOpen ? "> " : ">= ") + number(min);
    return std::string(minOpen ? "(" : "[") + number(min) + ", " + number(max) + (maxOpen ? ")" : "]");
}

// A row of engine/frame/tunables.h as an option: Args keeps its text and parseFrameOptions
// checks it through setTunable (one set of messages for the CLI, the viewer and --sweep).
OptionRow tunableRow(const Tunable& t) {
    OptionRow r;
    r.name = t.name;
    r.kind = OptionKind::Text;
    r.help = t.help;
    const Tunables defaults;
    switch (t.kind) {
    case TunableKind::Choice:
    case TunableKind::OnOff: r.value = tunableRange(t); break;
    case TunableKind::Int:
        if (!t.only.empty()) r.value = tunableRange(t);
        else {
            r.value = "N";
            r.range = tunableRange(t);
        }
        break;
    case TunableKind::Real:
        r.value = "X";
        r.range = tunableRange(t);
        break;
    }
    if (t.defaultFrom) {
        r.defaultText = std::string("--") + t.defaultFrom;
    } else {
        // A default outside the row's range means "unset" (--batch: every ray of the pass; the
        // help line says so): no default is printed.
        double d = tunableDefault(t, defaults);
        bool inRange = t.kind == TunableKind::Choice || t.kind == TunableKind::OnOff || !t.only.empty() ||
                       (d >= t.min && d <= t.max && !(t.minOpen && d == t.min));
        if (inRange) r.defaultText = tunableText(t, defaults);
    }
    return r;
}

std::vector<OptionRow> animationRows() {
    return {realOption("time", "T", "animation time in seconds", 0.0, kInf, 0.0),
            textOption("animation", "N|NAME", "which of the scene's animations plays (`canopy info` lists them)",
                       "the first")};
}

OptionSections makeFrameSections() {
    OptionSections s;
    s.push_back({"device and image",
                 {textOption("device", "auto|gpu|lavapipe|N",
                             "auto: a GPU (discrete first) if there is one, else lavapipe; gpu: a GPU or an error; "
                             "lavapipe (or cpu): the CPU device; N: Vulkan device N",
                             "auto"),
                  intOption("width", "W", "image width in pixels (view: the window's)", 1, 16384, 512),
                  intOption("height", "H", "image height in pixels (view: the window's)", 1, 16384, 512),
                  flagOption("validate", "the Vulkan validation layer (also CANOPY_VALIDATION=1); any message is an error")}});
    s.push_back({"camera (without these: the scene's first perspective camera, else the framing of the whole scene)",
                 {[] { // text: parseFrameOptions reads it (a camera may be named by more than its number)
                      OptionRow r = textOption("camera", "N|fit",
                                               "the scene's glTF camera N (N in [0, 1048576]); fit: the whole scene over "
                                               "the animation clip (engine/frame/camera_fit.h)");
                      return r;
                  }(),
                  textOption("eye", "X,Y,Z", "the eye, in scene units (DESIGN.md's camera model)"),
                  textOption("target", "X,Y,Z", "the point the camera looks at"),
                  textOption("up", "X,Y,Z", "the up direction (re-orthogonalised)", "0,1,0"),
                  realOption("fov", "DEG", "vertical field of view in degrees", 0.0, 180.0, std::nullopt, true, true)}});
    s.back().rows.back().defaultText = "the camera's, else 45";
    s.push_back({"animation", animationRows()});
    s.push_back({"light",
                 {textOption("environment", "sky|none|FILE.hdr",
                             "the light from outside the scene, also seen in the background, reflections and "
                             "refractions: sky an analytic gradient (with the default sun where the scene has no "
                             "light); none the scene's own lights alone (black background, no environment ray); "
                             "FILE.hdr an equirectangular Radiance HDR, importance sampled (docs/shading.md, "
                             "\"Sampled lights\")",
                             "sky")}});
    OptionSection tunables{"tunables (engine/frame/tunables.h; the viewer's overlay sets them too)", {}};
    for (const Tunable& t : tunableTable()) tunables.rows.push_back(tunableRow(t));
    s.push_back(std::move(tunables));
    return s;
}

OptionSections withFrame(OptionSections own) {
    for (const OptionSection& f : frameSections()) own.push_back(f);
    return own;
}

struct ToolTable {
    std::string command;
    OptionSections own, all;
};

std::vector<ToolTable> makeToolTables() {
    std::vector<ToolTable> t;
    OptionSections render = {
        {"render options",
         {[] {
              OptionRow o = textOption("o", "OUT.png|OUT.hdr|OUT.pfm",
                                       "the image: .png the displayed one (exposed, tone mapped, 8-bit sRGB); .hdr "
                                       "(Radiance RGBE) or .pfm the linear radiance before exposure and tone mapping");
              o.required = true;
              return o;
          }(),
          textOption("stats", "FILE.json", "DESIGN.md's stats object (the traversal counters compiled in)"),
          textOption("aov", "depth,normal,prim", "write these of the primary hits as PREFIX.depth.pfm, PREFIX.normal.pfm, "
                                                 "PREFIX.prim.bin (README: Outputs)"),
          textOption("aov-prefix", "PREFIX", "where --aov writes (needed with --aov)")}}};
    t.push_back({"render", render, withFrame(render)});

    OptionSections record = {
        {"record options",
         {[] {
              OptionRow o = textOption("o", "DIR/|OUT.mp4",
                                       "a folder of frame_00000.png ..., or a video through ffmpeg (.mp4, .mkv, .webm, "
                                       ".mov, .avi, .gif)");
              o.required = true;
              return o;
          }(),
          [] {
              OptionRow o = intOption("frames", "N", "frames to write: frame k at time T + k/fps", 1, 1000000, std::nullopt);
              o.required = true;
              return o;
          }(),
          realOption("fps", "F", "frames per second of animation time", 0.0, 1000.0, 30.0, true),
          onOffOption("accumulate", "a static scene adds each frame's samples to the frames before", true)}}};
    t.push_back({"record", record, withFrame(record)});

    OptionSections bench = {
        {"bench options",
         {intOption("frames", "N", "timed frames per run", 1, 100000, 20),
          intOption("warmup", "N", "frames before the timed ones", 0, 100000, 3),
          textOption("json", "FILE", "one JSON document: an array of one record per run"),
          textOption("jsonl", "FILE", "JSON lines: one record per run and line"),
          textOption("csv", "FILE", "one row per run (README: the columns)"),
          [] {
              OptionRow o = textOption("sweep", "NAME=v1,v2,...",
                                       "bench every combination of these values of a frame option (repeatable; not "
                                       "eye, target or up)");
              o.repeatable = true;
              return o;
          }(),
          choiceOption("rays", "whole frames, or width x height rays of a set traced without shading (diffuse: one "
                               "cosine bounce from each eye hit)",
                       {"frame", "eye", "incoherent", "diffuse"}, "frame"),
          onOffOption("error", "each whole-frame run's error against the most exact render (PSNR, RMSE, FLIP)", true),
          realOption("reference-flip", "F",
                     "the error's reference doubles its samples until a doubling changes FLIP by under F", 0.0, 1.0,
                     0.001, true, true),
          intOption("reference-spp", "N", "the reference's samples per pixel, fixed (0: converged, --reference-flip)", 0,
                    4096, 0),
          intOption("reference-max-spp", "N",
                    "the converging reference's most samples per pixel (its last rung: the largest power of two up "
                    "to N)",
                    2, 65536, 4096),
          flagOption("build-only", "time the GPU's LBVH build alone")}}};
    t.push_back({"bench", bench, withFrame(bench)});

    OptionSections compare = {
        {"compare options",
         {flagOption("json", "the metrics as one JSON object"),
          textOption("diff", "OUT.png", "write the difference image (|A-B| x4; linear: the relative difference x10)"),
          realOption("tolerance", "RMSE", "exit 1 when the RMSE (linear: the relative RMSE) exceeds it", 0.0, kInf,
                     std::nullopt),
          [] {
              OptionRow o = realOption("threshold", "T", "a pixel differing by more than T counts as over", 0.0, kInf,
                                       std::nullopt);
              o.defaultText = "2/255 (display images), 0.01 (relative, linear images)";
              return o;
          }()}}};
    t.push_back({"compare", compare, compare});

    OptionSections info = {{"info options", animationRows()}};
    info[0].rows[0].help = "with --time or --animation, also the bounds of that pose";
    t.push_back({"info", info, info});
    return t;
}

const std::vector<ToolTable>& toolTables() {
    static const std::vector<ToolTable> tables = makeToolTables();
    return tables;
}

} // namespace

OptionRow flagOption(std::string name, std::string help) {
    OptionRow r;
    r.name = std::move(name);
    r.kind = OptionKind::Flag;
    r.help = std::move(help);
    return r;
}

OptionRow textOption(std::string name, std::string value, std::string help, std::string defaultText) {
    OptionRow r;
    r.name = std::move(name);
    r.kind = OptionKind::Text;
    r.value = std::move(value);
    r.help = std::move(help);
    r.defaultText = std::move(defaultText);
    return r;
}

OptionRow intOption(std::string name, std::string value, std::string help, double min, double max,
                    std::optional<double> defaultValue) {
    OptionRow r = textOption(std::move(name), std::move(value), std::move(help));
    r.kind = OptionKind::Int;
    r.min = min;
    r.max = max;
    r.range = rangeText(min, max, false, false);
    r.defaultValue = defaultValue;
    if (defaultValue) r.defaultText = number(*defaultValue);
    return r;
}

OptionRow realOption(std::string name, std::string value, std::string help, double min, double max,
                     std::optional<double> defaultValue, bool minOpen, bool maxOpen) {
    OptionRow r = textOption(std::move(name), std::move(value), std::move(help));
    r.kind = OptionKind::Real;
    r.min = min;
    r.max = max;
    r.minOpen = minOpen;
    r.maxOpen = maxOpen;
    r.range = rangeText(min, max, minOpen, maxOpen);
    r.defaultValue = defaultValue;
    if (defaultValue) r.defaultText = number(*defaultValue);
    return r;
}

OptionRow onOffOption(std::string name, std::string help, bool defaultValue) {
    OptionRow r = textOption(std::move(name), "on|off", std::move(help), defaultValue ? "on" : "off");
    r.kind = OptionKind::OnOff;
    r.defaultValue = defaultValue ? 1.0 : 0.0;
    return r;
}

OptionRow choiceOption(std::string name, std::string help, std::vector<std::string> choices, std::string defaultChoice) {
    OptionRow r = textOption(std::move(name), bars(choices), std::move(help), std::move(defaultChoice));
    r.kind = OptionKind::Choice;
    r.choices = std::move(choices);
    return r;
}

std::string optionFlag(const std::string& name) { return name == "o" ? "-o" : "--" + name; }

std::string optionSynopsis(const OptionRow& row) {
    return optionFlag(row.name) + (row.kind == OptionKind::Flag ? "" : " " + row.value);
}

const OptionSections& frameSections() {
    static const OptionSections sections = makeFrameSections();
    return sections;
}

const OptionSections* toolOptions(std::string_view command) {
    for (const ToolTable& t : toolTables())
        if (t.command == command) return &t.all;
    return nullptr;
}

const OptionSections* ownToolOptions(std::string_view command) {
    for (const ToolTable& t : toolTables())
        if (t.command == command) return &t.own;
    return nullptr;
}

std::vector<const OptionRow*> allRows(const OptionSections& sections) {
    std::vector<const OptionRow*> rows;
    for (const OptionSection& s : sections)
        for (const OptionRow& r : s.rows) rows.push_back(&r);
    return rows;
}

const OptionRow* findRow(const OptionSections& sections, std::string_view name) {
    for (const OptionSection& s : sections)
        for (const OptionRow& r : s.rows)
            if (r.name == name) return &r;
    return nullptr;
}

} // namespace canopy::cli
