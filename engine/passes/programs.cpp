#include "passes.h"

namespace canopy {

FramePrograms createFramePrograms(const VulkanContext& ctx) {
    using namespace gpu;
    FramePrograms p;
    p.raygen = createProgram(ctx, "raygen", sizeof(RaygenArgs), kWorkgroupSize);
    p.traverseClosest = createProgram(ctx, "traverse_stack", sizeof(TraverseArgs), kWorkgroupSize, {0u});
    p.traverseAny = createProgram(ctx, "traverse_stack", sizeof(TraverseArgs), kWorkgroupSize, {1u});
    p.traverseClosestStats = createProgram(ctx, "traverse_stack", sizeof(TraverseArgs), kWorkgroupSize, {0u, 1u});
    p.traverseAnyStats = createProgram(ctx, "traverse_stack", sizeof(TraverseArgs), kWorkgroupSize, {1u, 1u});
    p.shade = createProgram(ctx, "shade", sizeof(ShadeArgs), kWorkgroupSize);
    p.resolve = createProgram(ctx, "resolve", sizeof(ResolveArgs), kWorkgroupSize);
    return p;
}

void destroyFramePrograms(const VulkanContext& ctx, FramePrograms& p) {
    for (ComputeProgram* program : {&p.raygen, &p.traverseClosest, &p.traverseAny, &p.traverseClosestStats,
                                    &p.traverseAnyStats, &p.shade, &p.resolve})
        destroyProgram(ctx, *program);
}

} // namespace canopy
