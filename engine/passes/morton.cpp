// morton: the first pass of the LBVH build (the report's III.B.1; Karras 2012).
#include "morton.h"
#include "core/scope_exit.h"
#include <algorithm>
#include "passes.h"
#include "shaders/shared/morton_args.h"

namespace canopy {

MortonPass createMortonPass(const VulkanContext& ctx) {
    MortonPass p;
    OnFailure release([&] { destroyMortonPass(ctx, p); });
    p.bounds = createProgram(ctx, "morton_bounds", sizeof(gpu::MortonBoundsArgs), gpu::kWorkgroupSize);
    p.codes = createProgram(ctx, "morton", sizeof(gpu::MortonArgs), gpu::kWorkgroupSize);
    p.centroidBounds = createBuffer(ctx, 6 * sizeof(uint32_t), "centroid bounds");
    return p;
}

void destroyMortonPass(const VulkanContext& ctx, MortonPass& p) {
    destroyProgram(ctx, p.bounds);
    destroyProgram(ctx, p.codes);
    destroyBuffer(ctx, p.centroidBounds);
}

void recordMorton(const VulkanContext& ctx, VkCommandBuffer cmd, PassTimer& timer, MortonPass& p,
                  VkDeviceAddress triangles, uint32_t count, uint32_t mortonBits, VkDeviceAddress codes,
                  VkDeviceAddress prims, uint32_t codeBytes) {
    if (codeBytes != 8 && (codeBytes != 4 || mortonBits > 32))
        throw Error("morton: " + std::to_string(codeBytes) + "-byte codes of " + std::to_string(mortonBits) + " bits");
    // Identity of min is all ones, of max zero.
    vkCmdFillBuffer(cmd, p.centroidBounds.buffer, 0, 12, 0xFFFFFFFFu);
    vkCmdFillBuffer(cmd, p.centroidBounds.buffer, 12, 12, 0u);
    computeBarrier(cmd);
    gpu::MortonBoundsArgs b{};
    b.triangles = triangles;
    b.bounds = p.centroidBounds.address;
    b.count = count;
    // A bounded grid (grid-stride loop in the shader): enough invocations to fill any GPU here,
    // few enough that the atomics stay cheap.
    const uint32_t maxThreads = 256u * 1024u;
    recordPass(ctx, cmd, timer, "morton.bounds", p.bounds, std::min(count, maxThreads), b);
    gpu::MortonArgs m{};
    m.triangles = triangles;
    m.bounds = p.centroidBounds.address;
    m.codes = codes;
    m.prims = prims;
    m.count = count;
    m.mortonBits = mortonBits;
    m.narrowCodes = codeBytes == 4 ? 1u : 0u;
    recordPass(ctx, cmd, timer, "morton.codes", p.codes, count, m);
}

} // namespace canopy
