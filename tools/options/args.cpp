#include "args.h"
#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <sstream>

namespace canopy::cli {

namespace {

// Optimal string alignment distance: Levenshtein plus the swap of two adjacent characters
// ("widht" is one step from "width").
size_t editDistance(const std::string& a, const std::string& b) {
    std::vector<std::vector<size_t>> d(a.size() + 1, std::vector<size_t>(b.size() + 1));
    for (size_t i = 0; i <= a.size(); ++i) d[i][0] = i;
    for (size_t j = 0; j <= b.size(); ++j) d[0][j] = j;
    for (size_t i = 1; i <= a.size(); ++i)
        for (size_t j = 1; j <= b.size(); ++j) {
            size_t cost = a[i - 1] == b[j - 1] ? 0 : 1;
            d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + cost});
            if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1]) d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
        }
    return d[a.size()][b.size()];
}

std::string joined(const std::vector<std::string>& names, const char* last) {
    std::string s;
    for (size_t i = 0; i < names.size(); ++i) s += (i == 0 ? "" : i + 1 == names.size() ? last : ", ") + names[i];
    return s;
}

} // namespace

std::optional<std::string> nearestName(const std::string& given, const std::vector<std::string>& names) {
    std::optional<std::string> best;
    size_t bestDistance = std::max<size_t>(1, std::min<size_t>(3, given.size() / 3)) + 1;
    for (const std::string& n : names) {
        size_t d = editDistance(given, n);
        if (d < bestDistance) {
            bestDistance = d;
            best = n;
        }
    }
    if (best || given.size() < 2) return best;
    std::vector<std::string> prefixed;
    for (const std::string& n : names)
        if (n.rfind(given, 0) == 0) prefixed.push_back(n);
    if (prefixed.size() == 1) return prefixed[0];
    return std::nullopt;
}

void checkOptionValue(const OptionRow& row, const std::string& text) {
    const std::string option = "option " + optionFlag(row.name) + ": ";
    switch (row.kind) {
    case OptionKind::Flag:
    case OptionKind::Text: return;
    case OptionKind::OnOff:
        if (text != "on" && text != "off") throw UsageError(option + "'" + text + "' is not on or off");
        return;
    case OptionKind::Choice:
        if (std::find(row.choices.begin(), row.choices.end(), text) == row.choices.end())
            throw UsageError(option + "'" + text + "' is not " + joined(row.choices, " or "));
        return;
    case OptionKind::Int: {
        errno = 0;
        char* end = nullptr;
        long long x = std::strtoll(text.c_str(), &end, 10);
        if (text.empty() || *end != '\0' || errno != 0) throw UsageError(option + "'" + text + "' is not an integer");
        if (double(x) < row.min || double(x) > row.max)
            throw UsageError(option + text + (std::isinf(row.max) ? " is not " : " is outside ") + row.range);
        return;
    }
    case OptionKind::Real: {
        char* end = nullptr;
        double x = std::strtod(text.c_str(), &end);
        if (text.empty() || *end != '\0' || !std::isfinite(x))
            throw UsageError(option + "'" + text + "' is not a finite number");
        if (std::isinf(row.max) && row.min == 0.0 && !row.minOpen && x < 0.0) throw UsageError(option + text + " is negative");
        if ((row.minOpen ? x <= row.min : x < row.min) || (row.maxOpen ? x >= row.max : x > row.max))
            throw UsageError(option + text + (std::isinf(row.max) ? " is not " : " is not in ") + row.range);
        return;
    }
    }
}

Args::Args(int argc, char** argv, int first, const OptionSections& options) {
    for (const OptionRow* r : allRows(options)) rows_.push_back(*r);
    read(argc, argv, first);
    for (const OptionRow& r : rows_)
        if (auto v = get(r.name)) checkOptionValue(r, *v);
}

Args::Args(int argc, char** argv, int first, const std::set<std::string>& valueOptions,
           const std::set<std::string>& flags) {
    for (const std::string& n : valueOptions) rows_.push_back(textOption(n, "VALUE", ""));
    for (const std::string& n : flags) rows_.push_back(flagOption(n, ""));
    rows_.push_back(textOption("o", "OUT", ""));
    read(argc, argv, first);
}

void Args::read(int argc, char** argv, int first) {
    auto row = [&](const std::string& name) -> const OptionRow* {
        for (const OptionRow& r : rows_)
            if (r.name == name) return &r;
        return nullptr;
    };
    auto unknown = [&](const std::string& shown, const std::string& name) {
        std::vector<std::string> names;
        for (const OptionRow& r : rows_)
            if (r.name != "o") names.push_back(r.name);
        std::string hint;
        if (auto near = nearestName(name, names)) hint = " (did you mean --" + *near + "?)";
        throw UsageError("unknown option " + shown + hint);
    };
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
            const OptionRow* r = name == "o" ? nullptr : row(name);
            if (!r) unknown("--" + name, name);
            if (r->kind == OptionKind::Flag) {
                if (inlineValue) throw UsageError("option --" + name + ": takes no value");
                flags_.insert(name);
            } else {
                if (!inlineValue) {
                    if (i + 1 >= argc) throw UsageError("option --" + name + ": missing value (" + r->value + ")");
                    value = argv[++i];
                }
                values_[name] = value;
            }
        } else if (a == "-o" && row("o")) {
            if (i + 1 >= argc) throw UsageError("option -o: missing value");
            values_["o"] = argv[++i];
        } else if (a.size() > 1 && a[0] == '-' && !(std::isdigit((unsigned char)a[1]) || a[1] == '.')) {
            unknown(a, a.substr(std::min(a.find_first_not_of('-'), a.size())));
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

double Args::number(const std::string& name) const {
    const OptionRow* row = nullptr;
    for (const OptionRow& r : rows_)
        if (r.name == name) row = &r;
    if (!row) throw std::logic_error("Args::number: no option row " + name);
    auto v = get(name);
    if (!v) return row->defaultValue.value_or(0.0);
    checkOptionValue(*row, *v);
    if (row->kind == OptionKind::OnOff) return *v == "on" ? 1.0 : 0.0;
    return std::strtod(v->c_str(), nullptr);
}

int Args::getInt(const std::string& name, int fallback, int minValue, int maxValue) const {
    auto v = get(name);
    if (!v) return fallback;
    errno = 0;
    char* end = nullptr;
    long x = std::strtol(v->c_str(), &end, 10);
    if (v->empty() || *end != '\0' || errno != 0)
        throw UsageError("option " + optionFlag(name) + ": '" + *v + "' is not an integer");
    if (x < minValue || x > maxValue)
        throw UsageError("option " + optionFlag(name) + ": " + *v + " is outside [" + std::to_string(minValue) + ", " +
                         std::to_string(maxValue) + "]");
    return int(x);
}

double Args::getDouble(const std::string& name, double fallback) const {
    auto v = get(name);
    if (!v) return fallback;
    char* end = nullptr;
    double x = std::strtod(v->c_str(), &end);
    if (v->empty() || *end != '\0' || !std::isfinite(x))
        throw UsageError("option " + optionFlag(name) + ": '" + *v + "' is not a finite number");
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
            throw UsageError("option " + optionFlag(name) + ": '" + *v + "' is not X,Y,Z");
        r[n++] = x;
    }
    if (n != 3) throw UsageError("option " + optionFlag(name) + ": '" + *v + "' is not X,Y,Z");
    return r;
}

bool Args::getOnOff(const std::string& name, bool fallback) const {
    auto v = get(name);
    if (!v) return fallback;
    if (*v == "on") return true;
    if (*v == "off") return false;
    throw UsageError("option " + optionFlag(name) + ": '" + *v + "' is not on or off");
}

} // namespace canopy::cli
