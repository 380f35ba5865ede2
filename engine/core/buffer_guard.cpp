#include "buffer_guard.h"
#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <deque>
#include <map>
#include <mutex>
#include <vector>
#include "error.h"
#include "vk_context.h"

namespace canopy {
namespace {

constexpr unsigned char kPattern = 0xA7;
constexpr VkDeviceSize kGuardBytes = 4096;
constexpr VkDeviceSize kQuarantineBytes = 4u << 20; // freed memory kept for checking, oldest freed first
// Larger buffers are checked and freed at once: filling and checking them costs more than the
// small control, queue and count buffers whose stale addresses are the likely strays.
constexpr VkDeviceSize kQuarantineLargest = 1u << 20;

struct Guarded {
    VkDevice device;
    unsigned char* base;
    VkDeviceSize from, to; // the pattern's range in the allocation
    std::string name;
};

struct Registry {
    std::mutex mutex;
    std::map<VkDeviceMemory, Guarded> live;
    std::deque<std::pair<VkDeviceMemory, Guarded>> freed;
    VkDeviceSize freedBytes = 0;
    std::string pending; // found while freeing (which must not throw): reported by the next check
};

Registry& registry() {
    static Registry r;
    return r;
}

// The first changed byte of [from, to), or -1: memcmp against a block of the pattern, then bytes.
long long changedAt(const Guarded& g) {
    static const std::vector<unsigned char> block(kGuardBytes, kPattern);
    for (VkDeviceSize at = g.from; at < g.to; at += kGuardBytes) {
        size_t n = size_t(std::min(kGuardBytes, g.to - at));
        if (std::memcmp(g.base + at, block.data(), n) == 0) continue;
        for (size_t i = 0; i < n; ++i)
            if (g.base[at + i] != kPattern) return (long long)(at + i);
    }
    return -1;
}

std::string describe(const Guarded& g, long long at, bool freed) {
    return freed ? "buffer '" + g.name + "' was written by the GPU after it was destroyed (byte " + std::to_string(at) + ")"
                 : "buffer '" + g.name + "' (" + std::to_string(g.from) + " bytes) was written past its end by the GPU (byte " +
                       std::to_string(at) + ")";
}

} // namespace

bool bufferGuardsOn() {
    // On with CANOPY_BUFFER_GUARD=1, and with CANOPY_VALIDATION=1 (as every test runs) unless
    // CANOPY_BUFFER_GUARD=0.
    static const bool on = [] {
        const char* guard = std::getenv("CANOPY_BUFFER_GUARD");
        const char* validation = std::getenv("CANOPY_VALIDATION");
        if (guard) return std::strcmp(guard, "1") == 0;
        return validation && std::strcmp(validation, "1") == 0;
    }();
    return on;
}

VkDeviceSize bufferGuardBytes() { return bufferGuardsOn() ? kGuardBytes : 0; }

void guardBuffer(const VulkanContext& ctx, VkDeviceMemory memory, void* mapped, VkDeviceSize size,
                 VkDeviceSize allocated, const std::string& name) {
    if (!bufferGuardsOn() || !mapped) return;
    Guarded g{ctx.device, static_cast<unsigned char*>(mapped), size, allocated, name};
    std::memset(g.base + g.from, kPattern, size_t(g.to - g.from));
    std::lock_guard lock(registry().mutex);
    registry().live[memory] = std::move(g);
}

bool quarantineBuffer(VkDeviceMemory memory) {
    if (!bufferGuardsOn()) return false;
    Registry& r = registry();
    std::lock_guard lock(r.mutex);
    auto it = r.live.find(memory);
    if (it == r.live.end()) return false;
    Guarded g = std::move(it->second);
    r.live.erase(it);
    if (long long at = changedAt(g); at >= 0 && r.pending.empty()) r.pending = describe(g, at, false);
    if (g.to > kQuarantineLargest) return false; // the caller frees it
    g.from = 0;
    std::memset(g.base, kPattern, size_t(g.to));
    r.freedBytes += g.to;
    r.freed.emplace_back(memory, std::move(g));
    while (r.freedBytes > kQuarantineBytes && !r.freed.empty()) {
        auto& [m, old] = r.freed.front();
        if (long long at = changedAt(old); at >= 0 && r.pending.empty()) r.pending = describe(old, at, true);
        r.freedBytes -= old.to;
        vkFreeMemory(old.device, m, nullptr);
        r.freed.pop_front();
    }
    return true;
}

void checkBufferGuards(const VulkanContext& ctx, const char* after) {
    if (!bufferGuardsOn()) return;
    Registry& r = registry();
    std::lock_guard lock(r.mutex);
    if (!r.pending.empty()) {
        std::string what = r.pending + " (found before " + after + ")";
        r.pending.clear();
        throw Error(what);
    }
    for (auto& [m, g] : r.live)
        if (g.device == ctx.device)
            if (long long at = changedAt(g); at >= 0) {
                std::string what = describe(g, at, false) + " (found after " + after + ")";
                std::memset(g.base + g.from, kPattern, size_t(g.to - g.from)); // reported once
                throw Error(what);
            }
    for (auto& [m, g] : r.freed)
        if (g.device == ctx.device)
            if (long long at = changedAt(g); at >= 0) {
                std::string what = describe(g, at, true) + " (found after " + after + ")";
                std::memset(g.base, kPattern, size_t(g.to));
                throw Error(what);
            }
}

void releaseBufferGuards(const VulkanContext& ctx) {
    if (!bufferGuardsOn()) return;
    Registry& r = registry();
    std::lock_guard lock(r.mutex);
    for (auto it = r.freed.begin(); it != r.freed.end();) {
        if (it->second.device == ctx.device) {
            r.freedBytes -= it->second.to;
            vkFreeMemory(ctx.device, it->first, nullptr);
            it = r.freed.erase(it);
        } else {
            ++it;
        }
    }
    for (auto it = r.live.begin(); it != r.live.end();)
        it = it->second.device == ctx.device ? r.live.erase(it) : std::next(it);
}

} // namespace canopy
