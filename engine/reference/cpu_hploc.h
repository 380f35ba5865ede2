// CPU oracle of the GPU H-PLOC build (C. Benthin, D. Meister, J. Barczak, R. Mehalwal, J. Tsakok,
// A. Kensler, "H-PLOC: Hierarchical Parallel Locally-Ordered Clustering for Bounding Volume
// Hierarchy Construction", HPG 2024), built exactly as shaders/hploc.comp does: the LBVH's Morton
// order and leaves, the same climb, the same PLOC iterations (cpu_ploc.h) inside each range, the
// same node numbering. The GPU tree must equal this one bit for bit (tests/test_hploc.cpp).
#pragma once
#include <cstdint>
#include <vector>
#include "cpu_lbvh.h"

namespace canopy::reference {

struct HplocBuildInfo {
    uint32_t merges = 0;       ///< ranges whose cluster lists were clustered (root included)
    uint32_t iterations = 0;   ///< PLOC iterations over all merges
    uint32_t maxList = 0;      ///< the longest cluster list a merge started from (<= kHplocCapacity)
    uint32_t turns = 0;        ///< climb steps of the longest climb: the GPU pass's rounds
};

/// The H-PLOC tree over the leaves of the LBVH `leavesOf` built with `options` (its nodes are
/// replaced; leaves, primIndices and codes kept). radius >= 1 (the GPU's is gpu::kHplocRadius).
Bvh hplocOverLeaves(Bvh leavesOf, const LbvhOptions& options, uint32_t radius, HplocBuildInfo* info = nullptr);

/// The H-PLOC tree of the triangles over the LBVH's leaves (options: Morton bits, leaf bits, leaf size).
Bvh buildHploc(const std::vector<gpu::Triangle>& triangles, const LbvhOptions& options, uint32_t radius,
               HplocBuildInfo* info = nullptr);

} // namespace canopy::reference
