#include "support/reference_settings.h"

namespace canopy::test {

reference::CpuRenderSettings cpuSettings(const FrameSettings& s) {
    reference::CpuRenderSettings c;
    c.depth = s.depth;
    c.minWeight = s.minWeight;
    c.ambient = s.ambient;
    c.exposure = s.exposure;
    c.toneMap = s.toneMap;
    c.opaqueShadows = s.opaqueShadows;
    c.spp = s.spp;
    return c;
}

} // namespace canopy::test
