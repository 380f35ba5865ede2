// `canopy view`, the command the viewer layer adds to the canopy program.
#pragma once
#include "command.h"

namespace canopy::viewer {

cli::Command viewCommand();

} // namespace canopy::viewer
