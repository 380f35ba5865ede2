// canopy render (stub: being written)
#include "commands.h"
#include "engine/core/error.h"
namespace canopy::cli {
int runRender(int, char**) { throw Error("render: not implemented yet"); }
}
