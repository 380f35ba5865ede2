// The options of `canopy view`: the viewer's own rows (window, overlay, scripted frames and the
// test hooks), then the frame options of every rendering command. parseViewOptions reads exactly
// these and `canopy view --help` lists them (tools/options/option_table.h).
#pragma once
#include "option_table.h"

namespace canopy::viewer {

const cli::OptionSections& viewOptionSections();

} // namespace canopy::viewer
