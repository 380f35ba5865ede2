// `canopy view`, the command the viewer layer adds to the canopy program.
#pragma once
#include "commands.h"

namespace canopy::viewer {

cli::Command viewCommand();

} // namespace canopy::viewer
