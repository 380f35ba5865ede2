// The CPU reference's settings (engine/reference/cpu_render.h) of a GPU frame's: what a test
// renders on both sides to compare them.
#pragma once
#include "engine/frame/frame.h"
#include "engine/reference/cpu_render.h"

namespace canopy::test {

/// Every field of FrameSettings that the CPU reference models (depth, min weight, ambient,
/// exposure, tone map, opaque shadows, samples per pixel). The rest say how the GPU gets the
/// image, not what it is (traversal, tree, treelets, the driver's build flag, Z-order, counters,
/// frames in flight, the linear image), and CpuRenderSettings' reflection and transmission stay
/// unset: the reference picks them from the scene's features as the frame does.
/// test_shading_gpu's ReferenceSettings test fails when either struct gains a field.
reference::CpuRenderSettings cpuSettings(const FrameSettings& s);

} // namespace canopy::test
