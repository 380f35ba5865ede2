// A small command-line reader shared by every subcommand: positional arguments, `--name value`
// options and `--flag` switches, as a command's option table (option_table.h) declares them. An
// unknown option (with the nearest known one as a suggestion) or a value of the wrong kind or
// outside its row's range is a UsageError naming the option.
#pragma once
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>
#include <glm/glm.hpp>
#include "engine/core/error.h"
#include "option_table.h"

namespace canopy::cli {

/// The command line itself is wrong (unknown command or option, a missing or malformed argument,
/// a value outside its range, an output format Canopy cannot write): `canopy` exits 2 for it,
/// 1 for every other Error.
struct UsageError : Error {
    explicit UsageError(const std::string& message) : Error(message) {}
};

class Args {
public:
    /// Reads argv[first..] against every row of `options`; values of Int, Real, OnOff and Choice
    /// rows are checked here.
    Args(int argc, char** argv, int first, const OptionSections& options);
    /// valueOptions take one value each ("--width 512"); flags take none ("--json"). Unchecked text.
    Args(int argc, char** argv, int first, const std::set<std::string>& valueOptions,
         const std::set<std::string>& flags);

    const std::vector<std::string>& positional() const { return positional_; }
    bool has(const std::string& name) const;
    std::optional<std::string> get(const std::string& name) const;
    std::string getOr(const std::string& name, const std::string& fallback) const;

    /// The value of an Int/Real/OnOff row (checked when read), else the row's default.
    double number(const std::string& name) const;
    int integer(const std::string& name) const { return int(number(name)); }
    bool on(const std::string& name) const { return number(name) != 0.0; }

    int getInt(const std::string& name, int fallback, int minValue, int maxValue) const;
    double getDouble(const std::string& name, double fallback) const;
    std::optional<glm::dvec3> getVec3(const std::string& name) const; ///< "X,Y,Z", in double (world positions far from the origin)
    bool getOnOff(const std::string& name, bool fallback) const;      ///< "on" | "off"

private:
    void read(int argc, char** argv, int first);
    std::vector<std::string> positional_;
    std::map<std::string, std::string> values_;
    std::set<std::string> flags_;
    std::vector<OptionRow> rows_;
};

/// The row's check of one value (the messages of Args).
void checkOptionValue(const OptionRow& row, const std::string& text);

/// The nearest of `names` to `given` by edit distance (adjacent transpositions count one), or a
/// name that `given` is the only prefix of; nullopt where none is near enough to be a typo.
std::optional<std::string> nearestName(const std::string& given, const std::vector<std::string>& names);

} // namespace canopy::cli
