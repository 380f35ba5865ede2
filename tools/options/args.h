// A small command-line reader shared by every subcommand: positional arguments, `--name value`
// options and `--flag` switches. Unknown or malformed options are errors naming the option.
#pragma once
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>
#include <glm/glm.hpp>

namespace canopy::cli {

class Args {
public:
    /// valueOptions take one value each ("--width 512"); flags take none ("--json").
    Args(int argc, char** argv, int first, const std::set<std::string>& valueOptions,
         const std::set<std::string>& flags);

    const std::vector<std::string>& positional() const { return positional_; }
    bool has(const std::string& name) const;
    std::optional<std::string> get(const std::string& name) const;
    std::string getOr(const std::string& name, const std::string& fallback) const;
    int getInt(const std::string& name, int fallback, int minValue, int maxValue) const;
    double getDouble(const std::string& name, double fallback) const;
    std::optional<glm::dvec3> getVec3(const std::string& name) const; ///< "X,Y,Z", in double (world positions far from the origin)
    bool getOnOff(const std::string& name, bool fallback) const;      ///< "on" | "off"

private:
    std::vector<std::string> positional_;
    std::map<std::string, std::string> values_;
    std::set<std::string> flags_;
};

} // namespace canopy::cli
