// A compute program: one SPIR-V file compiled at build time from shaders/NAME.comp, its
// pipeline, and the push-constant block that carries its buffer addresses and arguments.
// Specialization constant 0 is the workgroup size (local_size_x_id = 0); ids 1.. are the
// program's own variants.
#pragma once
#include <cstdint>
#include <string>
#include <vector>
#include <vulkan/vulkan.h>
#include "error.h"
#include "vk_context.h"

namespace canopy {

struct ComputeProgram {
    std::string name;
    VkShaderModule module = VK_NULL_HANDLE;
    VkPipelineLayout layout = VK_NULL_HANDLE;
    VkPipeline pipeline = VK_NULL_HANDLE;
    uint32_t pushSize = 0;
    uint32_t localSize = 0;
};

/// Where the .spv files are: $CANOPY_SHADER_DIR, else `shaders/` beside the executable, else
/// the build tree's shader folder, else the installed one (share/canopy/shaders).
std::string shaderDirectory();

/// shaders/NAME.spv as a shader module (also the driver ray tracing stages).
VkShaderModule createShaderModule(const VulkanContext& ctx, const std::string& name);

/// Loads shaders/NAME.spv. pushSize must equal the shader's push-constant block (the C++ struct
/// from shaders/shared/ that both sides include); specConstants are ids 1, 2, ... in order.
ComputeProgram createProgram(const VulkanContext& ctx, const std::string& name, uint32_t pushSize,
                             uint32_t localSize, const std::vector<uint32_t>& specConstants = {});
void destroyProgram(const VulkanContext& ctx, ComputeProgram& program);

void dispatchGroups(VkCommandBuffer cmd, const ComputeProgram& program, uint32_t groupsX, uint32_t groupsY,
                    const void* push, uint32_t pushBytes);

/// A workgroup grid that the GPU wrote (VkDispatchIndirectCommand at `offset` of `buffer`); a
/// pass given one dispatches it instead of its thread count.
struct IndirectGrid {
    VkBuffer buffer = VK_NULL_HANDLE;
    VkDeviceSize offset = 0;
};

/// Runs the workgroup grid that the GPU wrote at `offset` of `args` (VkDispatchIndirectCommand).
void dispatchIndirect(VkCommandBuffer cmd, const ComputeProgram& program, VkBuffer args, VkDeviceSize offset,
                      const void* push, uint32_t pushBytes);

/// Runs `threads` invocations (rounded up to whole workgroups; 0 records nothing).
template <class Push>
void dispatch(VkCommandBuffer cmd, const ComputeProgram& program, uint32_t threads, const Push& push) {
    static_assert(sizeof(Push) <= 128, "push constants beyond the guaranteed 128 bytes");
    if (sizeof(Push) != program.pushSize)
        throw Error("program '" + program.name + "': push constants of " + std::to_string(sizeof(Push)) +
                    " bytes, pipeline expects " + std::to_string(program.pushSize));
    if (threads == 0) return;
    // Beyond 65535 groups (the guaranteed maxComputeWorkGroupCount) the grid folds into Y;
    // shaders use threadIndex() from shaders/shared/compute.glsl.
    uint32_t groups = (threads + program.localSize - 1) / program.localSize;
    uint32_t groupsY = (groups + 65534) / 65535;
    uint32_t groupsX = (groups + groupsY - 1) / groupsY;
    dispatchGroups(cmd, program, groupsX, groupsY, &push, sizeof(Push));
}

} // namespace canopy
