#include "compute_program.h"
#include <filesystem>
#include <fstream>
#include <unistd.h>

namespace canopy {
namespace fs = std::filesystem;

std::string shaderDirectory() {
    if (const char* env = std::getenv("CANOPY_SHADER_DIR"); env && *env) return env;
    std::error_code ec;
    fs::path exe = fs::read_symlink("/proc/self/exe", ec);
    if (!ec) {
        fs::path beside = exe.parent_path() / "shaders";
        if (fs::exists(beside / "raygen.spv")) return beside.string();
    }
    // The build's folder, else where `cmake --install` put them (a program built on the package).
    if (fs::exists(fs::path(CANOPY_SHADER_DIR) / "raygen.spv")) return CANOPY_SHADER_DIR;
    return CANOPY_INSTALLED_SHADER_DIR;
}

static std::vector<uint32_t> readSpirv(const std::string& path) {
    std::ifstream f(path, std::ios::binary | std::ios::ate);
    if (!f) throw Error(path + ": cannot open compiled shader (build the canopy_shaders target, or set CANOPY_SHADER_DIR)");
    auto size = size_t(f.tellg());
    if (size == 0 || size % 4) throw Error(path + ": not a SPIR-V file");
    std::vector<uint32_t> words(size / 4);
    f.seekg(0);
    f.read(reinterpret_cast<char*>(words.data()), std::streamsize(size));
    if (words[0] != 0x07230203u) throw Error(path + ": not a SPIR-V file (bad magic)");
    return words;
}

VkShaderModule createShaderModule(const VulkanContext& ctx, const std::string& name) {
    std::vector<uint32_t> code = readSpirv(shaderDirectory() + "/" + name + ".spv");
    VkShaderModuleCreateInfo moduleInfo{VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO};
    moduleInfo.codeSize = code.size() * 4;
    moduleInfo.pCode = code.data();
    VkShaderModule module = VK_NULL_HANDLE;
    vkCheck(vkCreateShaderModule(ctx.device, &moduleInfo, nullptr, &module), ("shader module " + name).c_str());
    return module;
}

ComputeProgram createProgram(const VulkanContext& ctx, const std::string& name, uint32_t pushSize,
                             uint32_t localSize, const std::vector<uint32_t>& specConstants) {
    if (pushSize > ctx.limits.maxPushConstants)
        throw Error("program '" + name + "': " + std::to_string(pushSize) + " bytes of push constants exceed the device's " +
                    std::to_string(ctx.limits.maxPushConstants));
    if (localSize == 0 || localSize > ctx.limits.maxWorkgroupSize)
        throw Error("program '" + name + "': workgroup size " + std::to_string(localSize) + " exceeds the device's " +
                    std::to_string(ctx.limits.maxWorkgroupSize));
    ComputeProgram p;
    p.name = name;
    p.pushSize = pushSize;
    p.localSize = localSize;
    p.module = createShaderModule(ctx, name);

    VkPushConstantRange range{VK_SHADER_STAGE_COMPUTE_BIT, 0, pushSize};
    VkPipelineLayoutCreateInfo layoutInfo{VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO};
    layoutInfo.pushConstantRangeCount = pushSize ? 1 : 0;
    layoutInfo.pPushConstantRanges = &range;
    vkCheck(vkCreatePipelineLayout(ctx.device, &layoutInfo, nullptr, &p.layout), "vkCreatePipelineLayout");

    std::vector<uint32_t> values{localSize};
    values.insert(values.end(), specConstants.begin(), specConstants.end());
    std::vector<VkSpecializationMapEntry> entries;
    for (uint32_t i = 0; i < values.size(); ++i) entries.push_back({i, i * 4u, 4});
    VkSpecializationInfo spec{uint32_t(entries.size()), entries.data(), values.size() * 4, values.data()};

    VkComputePipelineCreateInfo info{VK_STRUCTURE_TYPE_COMPUTE_PIPELINE_CREATE_INFO};
    info.stage.sType = VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO;
    info.stage.stage = VK_SHADER_STAGE_COMPUTE_BIT;
    info.stage.module = p.module;
    info.stage.pName = "main";
    info.stage.pSpecializationInfo = &spec;
    info.layout = p.layout;
    vkCheck(vkCreateComputePipelines(ctx.device, VK_NULL_HANDLE, 1, &info, nullptr, &p.pipeline),
            ("compute pipeline " + name).c_str());
    checkValidation(ctx);
    return p;
}

void destroyProgram(const VulkanContext& ctx, ComputeProgram& p) {
    if (p.pipeline) vkDestroyPipeline(ctx.device, p.pipeline, nullptr);
    if (p.layout) vkDestroyPipelineLayout(ctx.device, p.layout, nullptr);
    if (p.module) vkDestroyShaderModule(ctx.device, p.module, nullptr);
    p = ComputeProgram{};
}

void dispatchGroups(VkCommandBuffer cmd, const ComputeProgram& p, uint32_t groupsX, uint32_t groupsY,
                    const void* push, uint32_t pushBytes) {
    vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, p.pipeline);
    if (pushBytes) vkCmdPushConstants(cmd, p.layout, VK_SHADER_STAGE_COMPUTE_BIT, 0, pushBytes, push);
    vkCmdDispatch(cmd, groupsX, groupsY, 1);
}

void dispatchIndirect(VkCommandBuffer cmd, const ComputeProgram& p, VkBuffer args, VkDeviceSize offset,
                      const void* push, uint32_t pushBytes) {
    if (pushBytes != p.pushSize)
        throw Error("program '" + p.name + "': push constants of " + std::to_string(pushBytes) + " bytes, pipeline expects " +
                    std::to_string(p.pushSize));
    vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, p.pipeline);
    if (pushBytes) vkCmdPushConstants(cmd, p.layout, VK_SHADER_STAGE_COMPUTE_BIT, 0, pushBytes, push);
    vkCmdDispatchIndirect(cmd, args, offset);
}

} // namespace canopy
