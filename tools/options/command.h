// One subcommand of `canopy`, as the tool commands (tools/canopy/commands.h) and the viewer's
// `view` (viewer/view_command.h) declare theirs.
#pragma once
#include "option_table.h"

namespace canopy::cli {

/// `canopy NAME ...` calls run(argc, argv) (argv[1] is NAME); it returns the process exit code and
/// throws canopy::Error on bad input (UsageError: exit 2).
struct Command {
    const char* name;
    const char* usage; ///< the lines of `canopy help` for it, each ending in '\n'
    int (*run)(int argc, char** argv);
    /// Every option it takes (the rows its Args reads), for `canopy NAME --help`.
    const OptionSections& (*options)() = nullptr;
    const char* synopsis = nullptr; ///< its help's usage line, after "usage: canopy "
    const char* about = nullptr;    ///< what it does: its help's lines under the usage, each ending in '\n'
};

} // namespace canopy::cli
