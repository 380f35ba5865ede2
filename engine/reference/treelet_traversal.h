// CPU emulation of the GPU treelet traversal (shaders/traverse_treelet.comp): bulk-synchronous
// rounds in which every unfinished ray visits the treelet its TraversalState names, walks it with
// the stackless bit trail of Afra & Szirmay-Kalos ("Stackless Multi-BVH Traversal for CPU,
// MIC and GPU Ray Tracing", CGF 33(1), 2014), and either finishes or leaves a state for the next
// round.
// The same state machine as the GPU's, so that tests check the algorithm apart from the GPU and
// count its rounds. The state machine is written out at the top of treelet_traversal.cpp.
#pragma once
#include <cstdint>
#include <vector>
#include "frame/treelets.h"

namespace canopy::reference {

struct TreeletTraceResult {
    std::vector<gpu::Hit> hits;            ///< per ray; a miss is {kBig, kInvalid, 0, 0} as on the GPU
    uint32_t rounds = 0;                   ///< rounds in which at least one ray visited a treelet
    uint64_t treeletVisits = 0;            ///< ray-treelet visits over all rounds
    uint64_t nodeVisits = 0;               ///< inner nodes whose two child boxes were tested
    uint64_t leafVisits = 0;               ///< leaves whose triangles were intersected
    std::vector<uint32_t> raysPerRound;    ///< rays that visited a treelet in each round
};

/// Traces `rays` through the treelet layout of a tree over `triangles` (`primIndices` is the
/// tree's sorted primitive array, which the leaf tables index). anyHit: stop at the first hit.
/// Rays with !(tmax >= tmin) miss without a visit. Throws canopy::Error when rays are still
/// unfinished after roundCap rounds.
TreeletTraceResult traceTreeletsCpu(const TreeletLayout& layout, const std::vector<uint32_t>& primIndices,
                                    const std::vector<gpu::Triangle>& triangles, const std::vector<gpu::Ray>& rays,
                                    bool anyHit, uint32_t roundCap);

} // namespace canopy::reference
