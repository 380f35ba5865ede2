// canopy info (stub: being written)
#include "commands.h"
#include "engine/core/error.h"
namespace canopy::cli {
int runInfo(int, char**) { throw Error("info: not implemented yet"); }
}
