// The subcommands of `canopy`; each returns the process exit code and throws canopy::Error on
// bad input (main prints it as one line and exits 1).
#pragma once

namespace canopy::cli {

int runRender(int argc, char** argv);
int runInfo(int argc, char** argv);
int runCompare(int argc, char** argv);
int runBench(int argc, char** argv);

} // namespace canopy::cli
