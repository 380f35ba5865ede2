#include "args.h"
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <sstream>
#include "engine/core/error.h"

namespace canopy::cli {

Args::Args(int argc, char** argv, int first, const std::set<std::string>& valueOptions,
           const std::set<std::string>& flags) {
    for (int i = first; i < argc; ++i) {
        std::string a = argv[i];
        if (a.size() > 2 && a.rfind("--", 0) == 0) {
            std::string name = a.substr(2), value;
            bool inlineValue = false;
            if (auto eq = name.find('='); eq != std::string::npos) {
                value = name.substr(eq + 1);
                name = name.substr(0, eq);
                inlineValue = true;
            }
            if (flags.count(name)) {
                if (inlineValue) throw Error("option --" + name + ": takes no value");
                flags_.insert(name);
            } else if (valueOptions.count(name)) {
                if (!inlineValue) {
                    if (i + 1 >= argc) throw Error("option --" + name + ": missing value");
                    value = argv[++i];
                }
                values_[name] = value;
            } else {
                throw Error("unknown option --" + name);
            }
        } else if (a == "-o") {
            if (i + 1 >= argc) throw Error("option -o: missing value");
            values_["o"] = argv[++i];
        } else if (a.size() > 1 && a[0] == '-' && !(std::isdigit((unsigned char)a[1]) || a[1] == '.')) {
            throw Error("unknown option " + a);
        } else {
            positional_.push_back(a);
        }
    }
}

bool Args::has(const std::string& name) const { return flags_.count(name) || values_.count(name); }

std::optional<std::string> Args::get(const std::string& name) const {
    auto it = values_.find(name);
    if (it == values_.end()) return std::nullopt;
    return it->second;
}

std::string Args::getOr(const std::string& name, const std::string& fallback) const {
    auto v = get(name);
    return v ? *v : fallback;
}

static std::string optName(const std::string& name) { return name == "o" ? "-o" : "--" + name; }

int Args::getInt(const std::string& name, int fallback, int minValue, int maxValue) const {
    auto v = get(name);
    if (!v) return fallback;
    errno = 0;
    char* end = nullptr;
    long x = std::strtol(v->c_str(), &end, 10);
    if (v->empty() || *end != '\0' || errno != 0)
        throw Error("option " + optName(name) + ": '" + *v + "' is not an integer");
    if (x < minValue || x > maxValue)
        throw Error("option " + optName(name) + ": " + *v + " is outside [" + std::to_string(minValue) + ", " +
                    std::to_string(maxValue) + "]");
    return int(x);
}

double Args::getDouble(const std::string& name, double fallback) const {
    auto v = get(name);
    if (!v) return fallback;
    char* end = nullptr;
    double x = std::strtod(v->c_str(), &end);
    if (v->empty() || *end != '\0' || !std::isfinite(x))
        throw Error("option " + optName(name) + ": '" + *v + "' is not a finite number");
    return x;
}

std::optional<glm::dvec3> Args::getVec3(const std::string& name) const {
    auto v = get(name);
    if (!v) return std::nullopt;
    glm::dvec3 r;
    std::stringstream ss(*v);
    std::string part;
    int n = 0;
    while (std::getline(ss, part, ',')) {
        char* end = nullptr;
        double x = std::strtod(part.c_str(), &end);
        if (n >= 3 || part.empty() || *end != '\0' || !std::isfinite(x))
            throw Error("option " + optName(name) + ": '" + *v + "' is not X,Y,Z");
        r[n++] = x;
    }
    if (n != 3) throw Error("option " + optName(name) + ": '" + *v + "' is not X,Y,Z");
    return r;
}

bool Args::getOnOff(const std::string& name, bool fallback) const {
    auto v = get(name);
    if (!v) return fallback;
    if (*v == "on") return true;
    if (*v == "off") return false;
    throw Error("option " + optName(name) + ": '" + *v + "' is not on or off");
}

} // namespace canopy::cli
