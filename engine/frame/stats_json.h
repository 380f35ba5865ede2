// The stats object of DESIGN.md ("--stats FILE.json" and each record of bench --json).
// Fields the engine does not measure yet are null, never invented.
#pragma once
#include <nlohmann/json.hpp>
#include "core/vk_context.h"
#include "frame.h"
#include "reference/cpu_lbvh.h"
#include "scene/scene.h"

namespace canopy {

/// DESIGN.md's stats; `bvh` is bvhJson's (the tree the frame traced).
nlohmann::json statsJson(const VulkanContext& ctx, const Scene& scene, const nlohmann::json& config,
                         const FrameStats& frame, const nlohmann::json& bvh, uint32_t width, uint32_t height);

/// Device and driver as one key for regression references, e.g. "llvmpipe-llvm-15.0.6-256-bits_mesa-22.3.6".
/// The "bvh" object of the stats: Canopy's LBVH, with the treelet count where it was cut into treelets.
nlohmann::json bvhJson(const reference::BvhStats& bvh, uint32_t treelets);

std::string deviceKey(const VulkanContext& ctx);

} // namespace canopy
