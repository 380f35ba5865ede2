#include "stats_json.h"
#include <cctype>
#include "scene/scene_summary.h"

namespace canopy {

nlohmann::json bvhJson(const reference::BvhStats& bvh, uint32_t treelets) {
    using nlohmann::json;
    return {{"nodes", bvh.nodes}, {"leaves", bvh.leaves}, {"max_leaf_size", bvh.maxLeafSize}, {"depth", bvh.depth},
            {"sah_cost", bvh.sahCost}, {"treelets", treelets ? json(treelets) : json(nullptr)}};
}

nlohmann::json statsJson(const VulkanContext& ctx, const Scene& scene, const nlohmann::json& config,
                         const FrameStats& frame, const nlohmann::json& bvh, uint32_t width, uint32_t height) {
    using nlohmann::json;
    json passes = json::array();
    for (auto& p : frame.passes) passes.push_back({{"name", p.name}, {"ms", p.ms}, {"dispatches", p.dispatches}});
    uint64_t total = frame.primaryRays + frame.shadowRays + frame.reflectionRays + frame.refractionRays;
    json j;
    j["device"] = {{"name", ctx.deviceName}, {"driver", ctx.driverName + " " + ctx.driverInfo},
                   {"subgroup_size", ctx.limits.subgroupSize}};
    j["scene"] = {{"path", scene.path},
                  {"triangles", scene.triangles.size()},
                  {"meshes", scene.meshCount},
                  {"materials", scene.materials.empty() ? 0 : scene.materials.size() - 1}, // less the default
                  {"textures", scene.textureCount},
                  {"lights", scene.defaultLight ? 0 : scene.lights.size()},
                  {"animated", scene.animated},
                  {"features", featureNames(scene.features)}};
    j["config"] = config;
    j["frame"] = {{"width", width}, {"height", height}, {"gpu_ms", frame.gpuMs}, {"gpu_span_ms", frame.gpuSpanMs > 0.0 ? nlohmann::json(frame.gpuSpanMs) : nlohmann::json(nullptr)},
                  {"record_ms", frame.recordMs > 0.0 ? nlohmann::json(frame.recordMs) : nlohmann::json(nullptr)}, {"passes", passes}};
    j["rays"] = {{"primary", frame.primaryRays},
                 {"shadow", frame.shadowRays},
                 {"reflection", frame.reflectionRays},
                 {"refraction", frame.refractionRays},
                 {"total", total},
                 {"mrays_per_s", frame.gpuMs > 0.0 ? double(total) / (frame.gpuMs * 1e3) : 0.0}};
    j["bvh"] = bvh;
    // Counters exist only when compiled in (stats on); treelets per ray only for treelets.
    const gpu::TraversalCounters& c = frame.counters;
    bool counted = c.nodeVisits > 0 || c.leafVisits > 0;
    auto perRay = [&](uint32_t n) { return counted && total ? json(double(n) / double(total)) : json(nullptr); };
    j["traversal"] = {{"warp_occupancy", counted && c.leafSlots ? json(double(c.leafVisits) / c.leafSlots) : json(nullptr)},
                      {"nodes_per_ray", perRay(c.nodeVisits)},
                      {"leaves_per_ray", perRay(c.leafVisits)},
                      {"treelets_per_ray", frame.treelets ? perRay(c.treeletVisits) : json(nullptr)},
                      // --treelet-leaf-shuffle on: pooled (ray, triangle) pairs per lane slot of the pool
                      {"leaf_pool_occupancy", c.pooledSlots ? json(double(c.pooledPairs) / c.pooledSlots) : json(nullptr)},
                      {"queue_rounds", frame.treelets ? json(frame.queueRounds) : json(nullptr)}};
    if (frame.treeletCpuMs > 0.0) j["frame"]["treelets_cpu_ms"] = frame.treeletCpuMs;
    if (frame.sahCpuMs > 0.0) j["frame"]["sah_cpu_ms"] = frame.sahCpuMs;
    j["frame"]["shade_iterations"] = frame.shadeIterations;
    j["frame"]["nan_pixels"] = frame.nanPixels;
    j["frame"]["recentres"] = frame.recentres; // the session's re-centrings so far (engine/scene/scene_recentre.h)
    return j;
}

std::string deviceKey(const VulkanContext& ctx) {
    std::string raw = ctx.deviceName + "_" + ctx.driverInfo, key;
    for (char c : raw) {
        if (c == '_' && !key.empty() && key.back() == '-') key.back() = '_';
        else if (std::isalnum((unsigned char)c) || c == '.' || c == '_') key += char(std::tolower((unsigned char)c));
        else if (!key.empty() && key.back() != '-' && key.back() != '_') key += '-';
    }
    while (!key.empty() && key.back() == '-') key.pop_back();
    return key;
}

} // namespace canopy
