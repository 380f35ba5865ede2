#include "help.h"

namespace canopy::cli {

namespace {

constexpr size_t kSynopsisColumn = 34; // where the help lines start
constexpr size_t kLineWidth = 110;

// `text` in lines of at most kLineWidth, each indented to `column` (the first after `lead`).
std::string wrapped(const std::string& lead, const std::string& text, size_t column) {
    std::string out = lead;
    size_t at = lead.size();
    if (at + 1 > column) {
        out += "\n";
        at = 0;
    }
    out += std::string(column - at, ' ');
    size_t lineLength = column;
    size_t i = 0;
    while (i < text.size()) {
        size_t end = text.find(' ', i);
        if (end == std::string::npos) end = text.size();
        std::string word = text.substr(i, end - i);
        if (lineLength > column && lineLength + 1 + word.size() > kLineWidth) {
            out += "\n" + std::string(column, ' ');
            lineLength = column;
        } else if (lineLength > column) {
            out += " ";
            lineLength += 1;
        }
        out += word;
        lineLength += word.size();
        i = end + 1;
    }
    return out + "\n";
}

std::string escapedBars(const std::string& s) {
    std::string out;
    for (char c : s) out += c == '|' ? std::string("\\|") : std::string(1, c);
    return out;
}

} // namespace

std::string rangeAndDefault(const OptionRow& row) {
    std::string s;
    if (!row.range.empty()) s = "range " + row.range;
    if (!row.defaultText.empty()) s += (s.empty() ? "default " : ", default ") + row.defaultText;
    if (row.required) s += s.empty() ? "required" : ", required";
    if (row.repeatable) s += s.empty() ? "repeatable" : ", repeatable";
    return s;
}

std::string commandHelp(const Command& command) {
    std::string s = std::string("usage: canopy ") + (command.synopsis ? command.synopsis : command.name) + "\n";
    if (command.about) s += command.about;
    if (!command.options) return s;
    for (const OptionSection& section : command.options()) {
        s += "\n" + section.title + ":\n";
        for (const OptionRow& row : section.rows) {
            std::string extra = rangeAndDefault(row);
            s += wrapped("  " + optionSynopsis(row), row.help + (extra.empty() ? "" : " (" + extra + ")"), kSynopsisColumn);
        }
    }
    s += "\n-h, --help: this text. Exit status: 0 done, 1 failed (a file, the scene or the device), 2 a usage error.\n";
    return s;
}

std::string markdownOptions(const OptionSections& sections) {
    std::string s = "| option | meaning |\n|---|---|\n";
    for (const OptionSection& section : sections) {
        if (sections.size() > 1) s += "| **" + escapedBars(section.title) + "** | |\n";
        for (const OptionRow& row : section.rows) {
            std::string extra = rangeAndDefault(row);
            s += "| `" + escapedBars(optionSynopsis(row)) + "` | " + escapedBars(row.help) +
                 (extra.empty() ? "" : " (" + escapedBars(extra) + ")") + " |\n";
        }
    }
    return s;
}

} // namespace canopy::cli
