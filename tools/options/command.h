// One subcommand of `canopy`, as the tool commands (tools/canopy/commands.h) and the viewer's
// `view` (viewer/view_command.h) declare theirs.
#pragma once

namespace canopy::cli {

/// `canopy NAME ...` calls run(argc, argv) (argv[1] is NAME); it returns the process exit code and
/// throws canopy::Error on bad input.
struct Command {
    const char* name;
    const char* usage; ///< the lines of `canopy --help` for it, each ending in '\n'
    int (*run)(int argc, char** argv);
};

} // namespace canopy::cli
