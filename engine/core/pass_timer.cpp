#include "pass_timer.h"
#include "error.h"

namespace canopy {

PassTimer createPassTimer(const VulkanContext& ctx, uint32_t maxPasses) {
    PassTimer t;
    t.capacity = maxPasses;
    t.timestamps = ctx.limits.timestampValidBits > 0;
    if (!t.timestamps) return t;
    VkQueryPoolCreateInfo info{VK_STRUCTURE_TYPE_QUERY_POOL_CREATE_INFO};
    info.queryType = VK_QUERY_TYPE_TIMESTAMP;
    info.queryCount = maxPasses * 2;
    vkCheck(vkCreateQueryPool(ctx.device, &info, nullptr, &t.pool), "vkCreateQueryPool");
    return t;
}

void destroyPassTimer(const VulkanContext& ctx, PassTimer& t) {
    if (t.pool) vkDestroyQueryPool(ctx.device, t.pool, nullptr);
    t = PassTimer{};
}

void resetPassTimer(VkCommandBuffer cmd, PassTimer& t) {
    t.used = 0;
    t.names.clear();
    t.dispatches.clear();
    t.folded.clear();
    if (t.pool) vkCmdResetQueryPool(cmd, t.pool, 0, t.capacity * 2);
}

static void addTo(std::vector<PassTime>& out, const std::string& name, double ms, uint32_t dispatches) {
    for (auto& e : out)
        if (e.name == name) {
            e.ms += ms;
            e.dispatches += dispatches;
            return;
        }
    out.push_back({name, ms, dispatches});
}

static std::vector<PassTime> readPairs(const VulkanContext& ctx, const PassTimer& t) {
    std::vector<PassTime> out;
    std::vector<uint64_t> stamps(t.used * 2, 0);
    if (t.pool && t.used)
        vkCheck(vkGetQueryPoolResults(ctx.device, t.pool, 0, t.used * 2, stamps.size() * 8, stamps.data(), 8,
                                      VK_QUERY_RESULT_64_BIT | VK_QUERY_RESULT_WAIT_BIT),
                "vkGetQueryPoolResults");
    for (uint32_t i = 0; i < t.used; ++i) addTo(out, t.names[i], timestampMs(ctx, stamps[2 * i], stamps[2 * i + 1]), t.dispatches[i]);
    return out;
}

double timestampMs(const VulkanContext& ctx, uint64_t begin, uint64_t end) {
    const uint64_t mask = ctx.limits.timestampValidBits >= 64 ? ~0ull : ((1ull << ctx.limits.timestampValidBits) - 1);
    return double((end - begin) & mask) * ctx.limits.timestampPeriodNs * 1e-6;
}

void foldPassTimes(const VulkanContext& ctx, VkCommandBuffer cmd, PassTimer& t) {
    for (const PassTime& p : readPairs(ctx, t)) addTo(t.folded, p.name, p.ms, p.dispatches);
    if (t.pool && t.used) vkCmdResetQueryPool(cmd, t.pool, 0, t.used * 2);
    t.used = 0;
    t.names.clear();
    t.dispatches.clear();
}

uint32_t beginPass(const VulkanContext& ctx, VkCommandBuffer cmd, PassTimer& t, const std::string& name) {
    if (t.used >= t.capacity) throw Error("pass timer: more than " + std::to_string(t.capacity) + " passes in one frame");
    uint32_t pair = t.used++;
    t.names.push_back(name);
    t.dispatches.push_back(0);
    if (ctx.cmdBeginLabel) {
        VkDebugUtilsLabelEXT label{VK_STRUCTURE_TYPE_DEBUG_UTILS_LABEL_EXT};
        label.pLabelName = t.names.back().c_str();
        ctx.cmdBeginLabel(cmd, &label);
    }
    if (t.pool) vkCmdWriteTimestamp(cmd, VK_PIPELINE_STAGE_TOP_OF_PIPE_BIT, t.pool, pair * 2);
    return pair;
}

void endPass(const VulkanContext& ctx, VkCommandBuffer cmd, PassTimer& t, uint32_t pair, uint32_t dispatchCount) {
    if (t.pool) vkCmdWriteTimestamp(cmd, VK_PIPELINE_STAGE_BOTTOM_OF_PIPE_BIT, t.pool, pair * 2 + 1);
    t.dispatches[pair] += dispatchCount;
    if (ctx.cmdEndLabel) ctx.cmdEndLabel(cmd);
}

std::vector<PassTime> readPassTimes(const VulkanContext& ctx, const PassTimer& t) {
    std::vector<PassTime> out = t.folded;
    for (const PassTime& p : readPairs(ctx, t)) addTo(out, p.name, p.ms, p.dispatches);
    return out;
}

} // namespace canopy
