// canopy with the viewer: the tool commands (tools/canopy) plus `view`.
#include "commands.h"
#include "view_command.h"

int main(int argc, char** argv) { return canopy::cli::runCanopy(argc, argv, {canopy::viewer::viewCommand()}); }
