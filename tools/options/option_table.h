// The one table of every command's options: name, value, help line, default and range. Parsing
// (Args reads a command's rows: what it accepts, how it checks a value and the default it falls
// back to), `canopy COMMAND --help`, the did-you-mean of an unknown option and the README's option
// tables (`canopy help --markdown`, checked by tests/test_cli_help.cpp) are all generated from it.
// Adding an option is one row here (or, for a frame tunable, one row of engine/frame/tunables.cpp)
// and the code that reads its value.
#pragma once
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace canopy::cli {

enum class OptionKind {
    Flag,   ///< --name, no value
    Text,   ///< any text (its checks live where it is read)
    Int,    ///< an integer in [min, max]
    Real,   ///< a finite number in [min, max] ((min, max] with minOpen)
    OnOff,  ///< on | off
    Choice, ///< one of `choices`
};

struct OptionRow {
    std::string name;  ///< the long name without "--"; "o" is -o
    OptionKind kind = OptionKind::Text;
    std::string value; ///< the value's name in help ("W", "FILE.json"); Choice/OnOff: the choices
    std::string help;  ///< one line
    std::string defaultText;  ///< as help prints it; "" where there is none
    std::string range;        ///< as help prints it ("[1, 16384]"); "" where the value says it
    double min = 0.0, max = 0.0; ///< Int/Real; max = infinity: no upper bound
    bool minOpen = false, maxOpen = false;
    std::optional<double> defaultValue; ///< Int/Real/OnOff (1 = on): what Args returns without it
    std::vector<std::string> choices;   ///< Choice
    bool required = false;
    bool repeatable = false;
};

/// One titled group of rows in a command's help ("render options", "camera", "tunables").
struct OptionSection {
    std::string title;
    std::vector<OptionRow> rows;
};
using OptionSections = std::vector<OptionSection>;

// Rows, by kind. A default of nullopt prints no default (its help line says what happens).
OptionRow flagOption(std::string name, std::string help);
OptionRow textOption(std::string name, std::string value, std::string help, std::string defaultText = "");
OptionRow intOption(std::string name, std::string value, std::string help, double min, double max,
                    std::optional<double> defaultValue);
OptionRow realOption(std::string name, std::string value, std::string help, double min, double max,
                     std::optional<double> defaultValue, bool minOpen = false, bool maxOpen = false);
OptionRow onOffOption(std::string name, std::string help, bool defaultValue);
OptionRow choiceOption(std::string name, std::string help, std::vector<std::string> choices, std::string defaultChoice);

/// "--name" ("-o" for o).
std::string optionFlag(const std::string& name);
/// "--width W", "--zorder on|off", "--validate".
std::string optionSynopsis(const OptionRow& row);

/// The options of every command that renders a frame (render, record, bench, view): device and
/// size, camera, animation, then one row per tunable of engine/frame/tunables.h.
const OptionSections& frameSections();
/// The options of one tool command (render, record, bench, compare, info): its own sections, then
/// the frame sections where it renders. nullptr for another name.
const OptionSections* toolOptions(std::string_view command);
/// A command's own sections alone (without the frame sections).
const OptionSections* ownToolOptions(std::string_view command);

/// Every row of `sections`, in order.
std::vector<const OptionRow*> allRows(const OptionSections& sections);
const OptionRow* findRow(const OptionSections& sections, std::string_view name);

} // namespace canopy::cli
