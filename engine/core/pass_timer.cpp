#include "pass_timer.h"
#include <algorithm>
#include "error.h"

namespace canopy {

namespace {
// A frame of the treelet rounds, recorded ahead, times tens of thousands of passes; beyond this
// many a frame is a bug (a loop that records without end).
constexpr uint32_t kMaxPairs = 1u << 20;

VkQueryPool createPool(const VulkanContext& ctx, uint32_t pairs) {
    VkQueryPoolCreateInfo info{VK_STRUCTURE_TYPE_QUERY_POOL_CREATE_INFO};
    info.queryType = VK_QUERY_TYPE_TIMESTAMP;
    info.queryCount = pairs * 2;
    VkQueryPool pool = VK_NULL_HANDLE;
    vkCheck(vkCreateQueryPool(ctx.device, &info, nullptr, &pool), "vkCreateQueryPool");
    return pool;
}
} // namespace

PassTimer createPassTimer(const VulkanContext& ctx, uint32_t maxPasses) {
    PassTimer t;
    t.chunk = std::max(maxPasses, 1u);
    t.capacity = t.chunk;
    t.timestamps = ctx.limits.timestampValidBits > 0;
    if (t.timestamps) t.pools.push_back(createPool(ctx, t.chunk));
    return t;
}

void destroyPassTimer(const VulkanContext& ctx, PassTimer& t) {
    for (VkQueryPool pool : t.pools) vkDestroyQueryPool(ctx.device, pool, nullptr);
    t = PassTimer{};
}

void resetPassTimer(VkCommandBuffer cmd, PassTimer& t) {
    t.used = 0;
    t.names.clear();
    t.dispatches.clear();
    for (VkQueryPool pool : t.pools) vkCmdResetQueryPool(cmd, pool, 0, t.chunk * 2);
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
    std::vector<uint64_t> stamps(size_t(t.used) * 2, 0);
    for (uint32_t first = 0, k = 0; first < t.used && k < t.pools.size(); first += t.chunk, ++k) {
        const uint32_t pairs = std::min(t.chunk, t.used - first);
        vkCheck(vkGetQueryPoolResults(ctx.device, t.pools[k], 0, pairs * 2, pairs * 16, stamps.data() + size_t(first) * 2, 8,
                                      VK_QUERY_RESULT_64_BIT | VK_QUERY_RESULT_WAIT_BIT),
                "vkGetQueryPoolResults");
    }
    for (uint32_t i = 0; i < t.used; ++i) addTo(out, t.names[i], timestampMs(ctx, stamps[2 * i], stamps[2 * i + 1]), t.dispatches[i]);
    return out;
}

double timestampMs(const VulkanContext& ctx, uint64_t begin, uint64_t end) {
    const uint64_t mask = ctx.limits.timestampValidBits >= 64 ? ~0ull : ((1ull << ctx.limits.timestampValidBits) - 1);
    return double((end - begin) & mask) * ctx.limits.timestampPeriodNs * 1e-6;
}

uint32_t beginPass(const VulkanContext& ctx, VkCommandBuffer cmd, PassTimer& t, const std::string& name) {
    if (t.used >= t.capacity) { // one more pool, kept for later frames (reset here before its first use)
        if (t.capacity + t.chunk > kMaxPairs)
            throw Error("pass timer: more than " + std::to_string(kMaxPairs) + " passes in one frame");
        if (t.timestamps) {
            t.pools.push_back(createPool(ctx, t.chunk));
            vkCmdResetQueryPool(cmd, t.pools.back(), 0, t.chunk * 2);
        }
        t.capacity += t.chunk;
    }
    uint32_t pair = t.used++;
    t.names.push_back(name);
    t.dispatches.push_back(0);
    if (ctx.cmdBeginLabel) {
        VkDebugUtilsLabelEXT label{VK_STRUCTURE_TYPE_DEBUG_UTILS_LABEL_EXT};
        label.pLabelName = t.names.back().c_str();
        ctx.cmdBeginLabel(cmd, &label);
    }
    if (t.timestamps) vkCmdWriteTimestamp(cmd, VK_PIPELINE_STAGE_TOP_OF_PIPE_BIT, t.pools[pair / t.chunk], (pair % t.chunk) * 2);
    return pair;
}

void endPass(const VulkanContext& ctx, VkCommandBuffer cmd, PassTimer& t, uint32_t pair, uint32_t dispatchCount) {
    if (t.timestamps) vkCmdWriteTimestamp(cmd, VK_PIPELINE_STAGE_BOTTOM_OF_PIPE_BIT, t.pools[pair / t.chunk], (pair % t.chunk) * 2 + 1);
    t.dispatches[pair] += dispatchCount;
    if (ctx.cmdEndLabel) ctx.cmdEndLabel(cmd);
}

std::vector<PassTime> readPassTimes(const VulkanContext& ctx, const PassTimer& t) {
    return readPairs(ctx, t);
}

} // namespace canopy
