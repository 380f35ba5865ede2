// canopy without the viewer (-DCANOPY_BUILD_VIEWER=OFF): the tool commands alone. The viewer's
// build has its own main (viewer/main.cpp) that adds `view`.
#include "commands.h"

int main(int argc, char** argv) { return canopy::cli::runCanopy(argc, argv, {}); }
