// canopy compare (stub: being written)
#include "commands.h"
#include "engine/core/error.h"
namespace canopy::cli {
int runCompare(int, char**) { throw Error("compare: not implemented yet"); }
}
