#include "tunables.h"
#include <charconv>
#include <climits>
#include <cmath>
#include <cstdlib>
#include <type_traits>
#include "core/error.h"

namespace canopy {
namespace {

template <class T>
T fromDouble(double x) {
    if constexpr (std::is_same_v<T, bool>) return x != 0.0;
    else if constexpr (std::is_enum_v<T>) return T(int(x));
    else return T(x);
}

// The getter and setter of one field of Tunables, as captureless lambdas (function pointers).
#define CANOPY_FIELD(field)                                                                      \
    [](const Tunables& v) { return double(v.field); },                                           \
        [](Tunables& v, double x) { v.field = fromDouble<std::remove_cvref_t<decltype(v.field)>>(x); }

Tunable row(const char* name, const char* help, TunableKind kind, double (*get)(const Tunables&),
            void (*set)(Tunables&, double)) {
    Tunable t{name, help, kind};
    t.get = get;
    t.set = set;
    return t;
}

Tunable ranged(Tunable t, double min, double max, bool minOpen = false) {
    t.min = min;
    t.max = max;
    t.minOpen = minOpen;
    return t;
}

std::vector<Tunable> makeTable() {
    using K = TunableKind;
    std::vector<Tunable> t;
    Tunable traversal = row("traversal", "how rays find triangles: the stack traversal, the treelet rounds, the 8-wide BVH "
                            "collapsed from --bvh's tree, the driver's ray tracing", K::Choice, CANOPY_FIELD(settings.traversal));
    traversal.choices = {"stack", "treelet", "wide", "driver"}; // the order of enum class Traversal
    t.push_back(traversal);
    Tunable tree = row("bvh", "the stack and wide traversals' tree: the LBVH built on the GPU, a binned SAH tree built once on the CPU "
                              "(static scenes), PLOC's clustering built on the GPU (as often as the LBVH), the SAH tree with spatial "
                              "splits (SBVH: static scenes, stack traversal), H-PLOC (PLOC's clustering in one GPU dispatch), or "
                              "auto: sbvh for a static scene traced by the stack traversal, sah for the wide one, else lbvh",
                       K::Choice, CANOPY_FIELD(settings.tree));
    tree.choices = {"auto", "lbvh", "sah", "ploc", "sbvh", "hploc"}; // the order of enum class TreeKind
    t.push_back(tree);
    Tunable build = row("driver-build", "the driver's acceleration structure build flag (--traversal driver)", K::Choice,
                        CANOPY_FIELD(settings.driverFastBuild));
    build.choices = {"fast-trace", "fast-build"};
    t.push_back(build);
    t.push_back(ranged(row("treelet-depth", "a treelet root every N levels of the LBVH", K::Int,
                           CANOPY_FIELD(settings.treelet.depth)),
                       1, kMaxTreeletDepth));
    t.push_back(ranged(row("treelet-min", "treelets with fewer internal nodes merge into the one above", K::Int,
                           CANOPY_FIELD(settings.treelet.minNodes)),
                       0, INT_MAX));
    t.push_back(ranged(row("batch", "rays in flight per treelet traversal (without it: every ray of the pass)", K::Int,
                           CANOPY_FIELD(settings.treelet.batch)),
                       1, INT_MAX));
    t.push_back(row("ray-hash", "sort rays by origin and direction within each treelet", K::OnOff,
                    CANOPY_FIELD(settings.treelet.rayHash)));
    t.push_back(row("treelet-persistent", "a fixed grid of workgroups takes the treelet rounds' queues from an atomic cursor, "
                                          "instead of one workgroup per queue", K::OnOff,
                    CANOPY_FIELD(settings.treelet.persistent)));
    t.push_back(row("treelet-fused-queues", "the treelet queues' flags, scan and write in one dispatch (queues.build)",
                    K::OnOff, CANOPY_FIELD(settings.treelet.fusedQueues)));
    t.push_back(row("treelet-leaf-shuffle", "the treelet traversal's subgroups pool the leaf triangles their lanes reached and "
                                            "intersect them with every lane (shuffles), the hits the same", K::OnOff,
                    CANOPY_FIELD(settings.treelet.leafShuffle)));
    t.push_back(row("zorder", "eye rays in Z-order (Morton) pixel order", K::OnOff, CANOPY_FIELD(settings.zorder)));
    t.push_back(ranged(row("depth", "bounces at most (reflection and refraction)", K::Int, CANOPY_FIELD(settings.depth)),
                       0, kMaxDepth));
    t.push_back(ranged(row("ambient", "fraction of the albedo added everywhere (stands in for indirect light)", K::Real,
                           CANOPY_FIELD(settings.ambient)),
                       0.0, 1.0));
    t.push_back(ranged(row("min-weight", "rays and shadow contributions below this weight are never traced", K::Real,
                           CANOPY_FIELD(settings.minWeight)),
                       0.0, 1.0, true));
    t.push_back(ranged(row("spp", "samples per pixel: eye rays at sub-pixel offsets (Sobol sequence), their radiance averaged", K::Int,
                           CANOPY_FIELD(settings.spp)),
                       1, kMaxSamplesPerPixel));
    t.push_back(ranged(row("exposure", "radiance times 2^EV before the tone mapping (EV stops; a .hdr/.pfm image is written without it)",
                           K::Real, CANOPY_FIELD(settings.exposure)),
                       -20.0, 20.0));
    Tunable tonemap = row("tonemap", "linear radiance to the display: clamp, the ACES fit, or Khronos PBR Neutral", K::Choice,
                          CANOPY_FIELD(settings.toneMap));
    tonemap.choices = {"clamp", "aces", "khr-neutral"}; // the order of enum class ToneMap
    t.push_back(tonemap);
    Tunable shadows = row("shadows", "shadow rays through transmissive and BLEND surfaces, attenuated by their colour, or stopped there",
                          K::Choice, CANOPY_FIELD(settings.opaqueShadows));
    shadows.choices = {"transmissive", "opaque"};
    t.push_back(shadows);
    t.push_back(ranged(row("frames-in-flight", "frames the host records ahead of the GPU (viewer, record, bench's host_ms)",
                           K::Int, CANOPY_FIELD(settings.framesInFlight)),
                       1, kMaxFramesInFlight));
    Tunable morton = ranged(row("morton-bits", "Morton code bits of the GPU build (10 or 21 per axis)", K::Int,
                                CANOPY_FIELD(lbvh.mortonBits)),
                            30, 63);
    morton.only = {30, 63};
    morton.live = false;
    t.push_back(morton);
    Tunable leaf = ranged(row("leaf-bits", "leading Morton bits that primitives of one leaf share (at most --morton-bits)",
                              K::Int, CANOPY_FIELD(lbvh.leafBits)),
                          1, 63);
    leaf.defaultFrom = "morton-bits";
    leaf.live = false;
    t.push_back(leaf);
    Tunable size = ranged(row("max-leaf-size", "larger groups of equal truncated codes are split", K::Int,
                              CANOPY_FIELD(lbvh.maxLeafSize)),
                          1, 64);
    size.live = false;
    t.push_back(size);
    return t;
}
#undef CANOPY_FIELD

std::string number(double x, bool asFloat) {
    char buf[40];
    auto r = asFloat ? std::to_chars(buf, buf + sizeof(buf), float(x)) : std::to_chars(buf, buf + sizeof(buf), x);
    return std::string(buf, r.ptr); // the shortest form that parses back to the same value
}

std::string joined(const std::vector<std::string>& names, const char* last) {
    std::string s;
    for (size_t i = 0; i < names.size(); ++i)
        s += (i == 0 ? "" : i + 1 == names.size() ? last : ", ") + names[i];
    return s;
}

std::string bars(const std::vector<std::string>& names) {
    std::string s;
    for (size_t i = 0; i < names.size(); ++i) s += (i ? "|" : "") + names[i];
    return s;
}

} // namespace

const std::vector<Tunable>& tunableTable() {
    static const std::vector<Tunable> table = makeTable();
    return table;
}

const Tunable* findTunable(std::string_view name) {
    for (const Tunable& t : tunableTable())
        if (name == t.name) return &t;
    return nullptr;
}

std::string tunableRange(const Tunable& t) {
    switch (t.kind) {
    case TunableKind::OnOff: return "on|off";
    case TunableKind::Choice: return bars(t.choices);
    case TunableKind::Int:
        if (!t.only.empty()) {
            std::vector<std::string> names;
            for (int v : t.only) names.push_back(std::to_string(v));
            return bars(names);
        }
        if (t.max >= INT_MAX) return ">= " + number(t.min, false);
        return "[" + number(t.min, false) + ", " + number(t.max, false) + "]";
    case TunableKind::Real: return std::string(t.minOpen ? "(" : "[") + number(t.min, false) + ", " + number(t.max, false) + "]";
    }
    return "";
}

void setTunable(const Tunable& t, Tunables& values, const std::string& text) {
    const std::string option = std::string("option --") + t.name + ": ";
    switch (t.kind) {
    case TunableKind::OnOff:
        if (text != "on" && text != "off") throw Error(option + "'" + text + "' is not on or off");
        t.set(values, text == "on" ? 1.0 : 0.0);
        return;
    case TunableKind::Choice:
        for (size_t i = 0; i < t.choices.size(); ++i)
            if (text == t.choices[i]) return t.set(values, double(i));
        throw Error(option + "'" + text + "' is not " + joined(t.choices, " or "));
    case TunableKind::Int: {
        long long x = 0;
        auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), x);
        if (text.empty() || ec != std::errc() || end != text.data() + text.size())
            throw Error(option + "'" + text + "' is not an integer");
        if (!t.only.empty()) {
            bool allowed = false;
            std::vector<std::string> names;
            for (int v : t.only) {
                allowed = allowed || x == v;
                names.push_back(std::to_string(v));
            }
            if (!allowed) throw Error(option + text + " is not " + joined(names, " or "));
        } else if (double(x) < t.min || double(x) > t.max) {
            throw Error(option + text + (t.max >= INT_MAX ? " is less than " + number(t.min, false) : " is outside " + tunableRange(t)));
        }
        t.set(values, double(x));
        return;
    }
    case TunableKind::Real: {
        char* end = nullptr;
        double x = std::strtod(text.c_str(), &end);
        if (text.empty() || *end != '\0' || !std::isfinite(x)) throw Error(option + "'" + text + "' is not a finite number");
        if ((t.minOpen ? x <= t.min : x < t.min) || x > t.max) throw Error(option + text + " is not in " + tunableRange(t));
        t.set(values, x);
        return;
    }
    }
}

void checkTunables(const Tunables& v) {
    if (v.lbvh.leafBits > v.lbvh.mortonBits)
        throw Error("option --leaf-bits: " + std::to_string(v.lbvh.leafBits) + " is outside [1, " +
                    std::to_string(v.lbvh.mortonBits) + "] (at most --morton-bits)");
    if ((v.settings.tree == TreeKind::Sah || clusteredTree(v.settings.tree)) && v.settings.traversal != Traversal::Stack &&
        v.settings.traversal != Traversal::Wide)
        throw Error(std::string("option --bvh: ") + treeName(v.settings.tree) +
                    " is traced by --traversal stack or wide only (the treelets are cut from the LBVH, the driver builds its own)");
    if (v.settings.tree == TreeKind::Sbvh && v.settings.traversal != Traversal::Stack)
        throw Error("option --bvh: sbvh is traced by --traversal stack only (its leaves share triangles, which the wide "
                    "collapse stores once each; the treelets are cut from the LBVH, the driver builds its own)");
}

double tunableDefault(const Tunable& t, const Tunables& values) {
    if (t.defaultFrom) return findTunable(t.defaultFrom)->get(values);
    return t.get(Tunables{});
}

std::string tunableText(const Tunable& t, const Tunables& values) {
    double x = t.get(values);
    switch (t.kind) {
    case TunableKind::OnOff: return x != 0.0 ? "on" : "off";
    case TunableKind::Choice: return t.choices.at(size_t(x));
    case TunableKind::Int: return number(x, false);
    case TunableKind::Real: return number(x, true);
    }
    return "";
}

nlohmann::json tunableJson(const Tunable& t, const Tunables& values) {
    double x = t.get(values);
    switch (t.kind) {
    case TunableKind::OnOff: return x != 0.0;
    case TunableKind::Choice: return t.choices.at(size_t(x));
    case TunableKind::Int: return (long long)x;
    case TunableKind::Real: return float(x);
    }
    return nullptr;
}

} // namespace canopy
