// The subcommands of `canopy`; each returns the process exit code and throws canopy::Error on
// bad input (runCanopy prints it as one line and exits 1).
#pragma once
#include <vector>
#include "command.h"

namespace canopy::cli {

int runRender(int argc, char** argv);
int runRecord(int argc, char** argv);
int runInfo(int argc, char** argv);
int runCompare(int argc, char** argv);
int runBench(int argc, char** argv);

/// The commands of this layer: render, record, info, compare, bench.
std::vector<Command> toolCommands();

/// The whole `canopy` program: the tool commands plus `extra` (the viewer layer adds `view`; a
/// build without it answers `canopy view` with one line saying so). Errors are one line, exit 1.
int runCanopy(int argc, char** argv, const std::vector<Command>& extra);

} // namespace canopy::cli
