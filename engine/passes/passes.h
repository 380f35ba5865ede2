// The frame's passes: each has one GLSL file under shaders/ and one C++ file here with the same
// name. A pass owns its programs (variants by specialization constant) and records itself with
// its debug label and timestamp pair.
#pragma once
#include "core/compute_program.h"
#include "core/gpu_buffer.h"
#include "core/pass_timer.h"
#include "shaders/shared/pass_args.h"

namespace canopy {

struct FramePrograms {
    ComputeProgram raygen;
    ComputeProgram traverseClosest;   ///< traverse_stack, ANY_HIT = 0
    ComputeProgram traverseAny;       ///< traverse_stack, ANY_HIT = 1
    ComputeProgram traverseClosestStats, traverseAnyStats; ///< the same with STATS = 1 (visit counters)
    ComputeProgram shade;
    ComputeProgram resolve;
};

FramePrograms createFramePrograms(const VulkanContext& ctx);
void destroyFramePrograms(const VulkanContext& ctx, FramePrograms& programs);

/// One pass = debug label + timestamps around one dispatch, then a barrier for the next pass.
template <class Args>
void recordPass(const VulkanContext& ctx, VkCommandBuffer cmd, PassTimer& timer, const char* name,
                const ComputeProgram& program, uint32_t threads, const Args& args) {
    uint32_t pair = beginPass(ctx, cmd, timer, name);
    dispatch(cmd, program, threads, args);
    endPass(ctx, cmd, timer, pair);
    computeBarrier(cmd);
}

void recordRaygen(const VulkanContext& ctx, VkCommandBuffer cmd, PassTimer& timer, const FramePrograms& p,
                  const gpu::RaygenArgs& args);
void recordTraverseStack(const VulkanContext& ctx, VkCommandBuffer cmd, PassTimer& timer, const FramePrograms& p,
                         bool anyHit, const gpu::TraverseArgs& args, bool countVisits = false);
void recordShade(const VulkanContext& ctx, VkCommandBuffer cmd, PassTimer& timer, const FramePrograms& p,
                 const gpu::ShadeArgs& args);
void recordResolve(const VulkanContext& ctx, VkCommandBuffer cmd, PassTimer& timer, const FramePrograms& p,
                   const gpu::ResolveArgs& args);

} // namespace canopy
