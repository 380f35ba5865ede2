#include "passes.h"
#include "core/scope_exit.h"

namespace canopy {

const ComputeProgram& programVariant(const VulkanContext& ctx, ProgramVariants& v, const std::vector<uint32_t>& specs) {
    auto it = v.made.find(specs);
    if (it == v.made.end()) it = v.made.emplace(specs, createProgram(ctx, v.shader, v.pushSize, v.localSize, specs)).first;
    return it->second;
}

std::vector<uint32_t> ShadeVariant::constants() const {
    auto b = [](bool x) { return x ? 1u : 0u; };
    return {b(textures), b(vertexColors), b(normals), b(reflection), b(transmission), b(emissive), lightCount,
            b(normalTextures), b(occlusion), uint32_t(environment), b(emissiveLights), shadowsPerSlot,
            b(specular), b(clearcoat), b(volume), b(blend), shadows};
}

std::vector<uint32_t> ResolveVariant::constants() const { return {uint32_t(toneMap), linearImage ? 1u : 0u}; }

FramePrograms createFramePrograms(const VulkanContext& ctx) {
    using namespace gpu;
    FramePrograms p;
    OnFailure release([&] { destroyFramePrograms(ctx, p); });
    p.raygen = createProgram(ctx, "raygen", sizeof(RaygenArgs), kWorkgroupSize);
    p.traverseStack = ProgramVariants{"traverse_stack", sizeof(TraverseArgs), kWorkgroupSize, {}};
    p.shade = ProgramVariants{"shade", sizeof(ShadeArgs), kWorkgroupSize, {}};
    p.resolve = ProgramVariants{"resolve", sizeof(ResolveArgs), kWorkgroupSize, {}};
    p.animate = createProgram(ctx, "animate", sizeof(AnimateArgs), kWorkgroupSize);
    p.animateTriangles = createProgram(ctx, "animate_triangles", sizeof(AnimateTrianglesArgs), kWorkgroupSize);
    p.liveDispatch = createProgram(ctx, "live_dispatch", sizeof(LiveDispatchArgs), kWorkgroupSize);
    p.accumulate = createProgram(ctx, "accumulate", sizeof(AccumulateArgs), kWorkgroupSize);
    return p;
}

void destroyFramePrograms(const VulkanContext& ctx, FramePrograms& p) {
    destroyProgram(ctx, p.raygen);
    destroyProgram(ctx, p.animate);
    destroyProgram(ctx, p.animateTriangles);
    destroyProgram(ctx, p.liveDispatch);
    destroyProgram(ctx, p.accumulate);
    for (ProgramVariants* v : {&p.traverseStack, &p.shade, &p.resolve}) {
        for (auto& [specs, program] : v->made) destroyProgram(ctx, program);
        v->made.clear();
    }
}

} // namespace canopy
