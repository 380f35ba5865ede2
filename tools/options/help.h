// `canopy COMMAND --help` and the README's option tables, written from a command's option table
// (option_table.h), so that help, parsing and the README list the same options.
#pragma once
#include <string>
#include "command.h"

namespace canopy::cli {

/// The usage line, what the command does, then every section of its options: each option's
/// synopsis, help line, range and default.
std::string commandHelp(const Command& command);

/// One Markdown table (| option | meaning |) of `sections`, one row per option, a section's title
/// as a bold row where there are several: the README's tables (tools/readme_options.sh).
std::string markdownOptions(const OptionSections& sections);

/// "range [1, 16384], default 512" (either part where the row has it; "" for neither).
std::string rangeAndDefault(const OptionRow& row);

} // namespace canopy::cli
