// The frame's passes: each has one GLSL file under shaders/ and one C++ file here with the same
// name. A pass owns its programs (variants by specialization constant) and records itself with
// its debug label and timestamp pair.
#pragma once
#include <map>
#include <vector>
#include "core/compute_program.h"
#include "core/gpu_buffer.h"
#include "core/pass_timer.h"
#include "image/tonemap.h"
#include "scene/environment_map.h"
#include "shaders/shared/animate_args.h"
#include "shaders/shared/pass_args.h"

namespace canopy {

/// One shader's variants by specialization constants, each made on first use (a scene only ever
/// pays for the variants its features select).
struct ProgramVariants {
    std::string shader;
    uint32_t pushSize = 0, localSize = 0;
    std::map<std::vector<uint32_t>, ComputeProgram> made;
};
const ComputeProgram& programVariant(const VulkanContext& ctx, ProgramVariants& variants,
                                     const std::vector<uint32_t>& specConstants);

/// What a scene's shade pass compiles in (shade.comp's specialization constants 1..12).
struct ShadeVariant {
    bool textures = false, vertexColors = false, normals = false, reflection = false, transmission = false,
         emissive = false;
    uint32_t lightCount = 1;
    bool normalTextures = false, occlusion = false; ///< constants 8 and 9 (after lightCount: older indices stay)
    EnvironmentKind environment = EnvironmentKind::Sky; ///< constant 10: the sampled environment (none: no ray, black misses)
    bool emissiveLights = false;  ///< constant 11: sample the emissive triangles
    uint32_t shadowsPerSlot = 1;  ///< constant 12: lights + the sampled rays (GpuScene::shadowsPerSlot)
    bool specular = false, clearcoat = false, volume = false, blend = false; ///< constants 13..16 (material layers, BLEND)
    uint32_t shadows = 0; ///< constant 17: the shadow fold (0 plain, 1 transmittance, 2 opaque: surface.glsl's unblockedShadow)
    /// The ray stack stores rays (the refraction or BLEND continuation waits while the reflection goes first).
    bool stack() const { return transmission || blend; }
    std::vector<uint32_t> constants() const;
};

/// What the resolve pass compiles in (resolve.comp's specialization constants 1..2): the tone
/// mapping operator (clamp runs none) and the linear image's write.
struct ResolveVariant {
    ToneMap toneMap = ToneMap::KhrNeutral;
    bool linearImage = false;
    std::vector<uint32_t> constants() const;
};

struct FramePrograms {
    ComputeProgram raygen;
    ProgramVariants traverseStack;   ///< traverse_stack: ANY_HIT, STATS, TRIANGLE_FLAGS
    ProgramVariants shade;           ///< shade: ShadeVariant
    ProgramVariants resolve;         ///< resolve: ResolveVariant
    ComputeProgram animate, animateTriangles; ///< animate.comp, animate_triangles.comp
    ComputeProgram liveDispatch;     ///< live_dispatch.comp: the ray stack's next grids
    ComputeProgram accumulate;       ///< accumulate.comp: a sample's radiance into the pixels' sums
};

FramePrograms createFramePrograms(const VulkanContext& ctx);
void destroyFramePrograms(const VulkanContext& ctx, FramePrograms& programs);

/// One pass = debug label + timestamps around one dispatch, then a barrier for the next pass.
template <class Args>
void recordPass(const VulkanContext& ctx, VkCommandBuffer cmd, PassTimer& timer, const char* name,
                const ComputeProgram& program, uint32_t threads, const Args& args, const IndirectGrid& grid = {}) {
    uint32_t pair = beginPass(ctx, cmd, timer, name);
    if (grid.buffer) {
        static_assert(sizeof(Args) <= 128, "push constants beyond the guaranteed 128 bytes");
        dispatchIndirect(cmd, program, grid.buffer, grid.offset, &args, sizeof(Args));
    } else {
        dispatch(cmd, program, threads, args);
    }
    endPass(ctx, cmd, timer, pair);
    computeBarrier(cmd);
}

void recordRaygen(const VulkanContext& ctx, VkCommandBuffer cmd, PassTimer& timer, const FramePrograms& p,
                  const gpu::RaygenArgs& args);
void recordTraverseStack(const VulkanContext& ctx, VkCommandBuffer cmd, PassTimer& timer, FramePrograms& p,
                         bool anyHit, const gpu::TraverseArgs& args, bool countVisits, bool triangleFlags,
                         const IndirectGrid& grid = {});
void recordShade(const VulkanContext& ctx, VkCommandBuffer cmd, PassTimer& timer, FramePrograms& p,
                 const ShadeVariant& variant, const gpu::ShadeArgs& args, const IndirectGrid& grid = {});
/// live_dispatch: iteration + 1's grids of the ray stack from the live count of `iteration`.
void recordLiveDispatch(const VulkanContext& ctx, VkCommandBuffer cmd, PassTimer& timer, const FramePrograms& p,
                        const gpu::LiveDispatchArgs& args);
/// animate: the dynamic vertices (morph, skin or node matrix), then their triangles written over
/// the scene's (one timestamp pair around both kernels).
void recordAnimatePass(const VulkanContext& ctx, VkCommandBuffer cmd, PassTimer& timer, const FramePrograms& p,
                       const gpu::AnimateArgs& vertices, const gpu::AnimateTrianglesArgs& triangles);
/// accumulate: one sample's slots (their last shadows folded in) written or added to the pixels' sums.
void recordAccumulate(const VulkanContext& ctx, VkCommandBuffer cmd, PassTimer& timer, const FramePrograms& p,
                      const gpu::AccumulateArgs& args);
void recordResolve(const VulkanContext& ctx, VkCommandBuffer cmd, PassTimer& timer, FramePrograms& p,
                   const ResolveVariant& variant, const gpu::ResolveArgs& args);

} // namespace canopy
