// Two BVHs (engine/reference/cpu_lbvh.h's layout) equal to the bit: the GPU builders' trees
// against their CPU oracles.
#pragma once
#include <string>
#include "engine/reference/cpu_lbvh.h"

namespace canopy::test {

/// Same primitive order, root, leaves (ranges and boxes), nodes (children, parents, boxes),
/// leaf parents and scene bounds; boxes compare with == (the sign of a zero bound is unspecified,
/// cpu_lbvh.cpp rule 7). Fails the test naming `what` and the first leaf or node that differs.
void expectSameBvh(const reference::Bvh& gpu, const reference::Bvh& cpu, const std::string& what);

} // namespace canopy::test
