// The frame's tunables, one row each (the GPU-driven frame issue's option table): the long option
// name, what it does, its range or its choices, and the field it sets. The CLI's parsing and its
// errors (tools/options/frame_options.cpp), the stats' "config" JSON, the argv round trip
// (tunableArguments: the viewer's P key, screenshots, camera_path.txt), --sweep and the viewer's
// tunables panel all read this table: adding a tunable is a row here and the code that uses it.
#pragma once
#include <string>
#include <string_view>
#include <vector>
#include <nlohmann/json.hpp>
#include "frame.h"
#include "reference/cpu_lbvh.h"

namespace canopy {

/// Everything the table sets: the frame's settings and the GPU build's options.
struct Tunables {
    FrameSettings settings;
    reference::LbvhOptions lbvh;
};

enum class TunableKind {
    Int,    ///< an integer in [min, max] (or one of `only`)
    Real,   ///< a finite number in [min, max], or (min, max] with minOpen
    OnOff,  ///< on | off
    Choice, ///< one of `choices`; the value is its index
};

struct Tunable {
    const char* name;  ///< --name; the config JSON key is the name with '_' for '-'
    const char* help;  ///< one line for --help and the overlay's tooltip
    TunableKind kind;
    double min = 0.0, max = 0.0;
    bool minOpen = false;
    std::vector<int> only;            ///< Int: the only values accepted (empty: the range)
    std::vector<std::string> choices; ///< Choice
    double (*get)(const Tunables&) = nullptr;
    void (*set)(Tunables&, double) = nullptr;
    /// Without the option, the value of this other tunable (leaf-bits follows morton-bits).
    const char* defaultFrom = nullptr;
    /// The viewer changes it while it runs (the LBVH options need a new builder: not live).
    bool live = true;
};

/// The rows, in the order of --help and the overlay.
const std::vector<Tunable>& tunableTable();
/// The row named `name`, or nullptr.
const Tunable* findTunable(std::string_view name);

/// Parses `text` as the value of `t` into `values`. Throws canopy::Error naming the option and the
/// value ("option --depth: 9 is outside [0, 8]").
void setTunable(const Tunable& t, Tunables& values, const std::string& text);
/// Rules between rows (--leaf-bits at most --morton-bits), after every row is set.
void checkTunables(const Tunables& values);
/// The value as the command line writes it (parsed back by setTunable to the same value).
std::string tunableText(const Tunable& t, const Tunables& values);
/// The value for the stats' "config": a number, a bool (on/off) or a name (choices).
nlohmann::json tunableJson(const Tunable& t, const Tunables& values);
/// The row's default (its value in Tunables{}, or the value of its defaultFrom row in `values`).
double tunableDefault(const Tunable& t, const Tunables& values);
/// "[0, 8]", "(0, 1]", "on|off", "stack|treelet|driver", "30|63": the accepted values.
std::string tunableRange(const Tunable& t);

} // namespace canopy
