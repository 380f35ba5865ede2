// The wide tracer (issue 19, point 3): the 8-wide compressed BVH of Ylitie, Karras & Laine 2017,
// collapsed on the GPU from the binary tree (the session's LBVH, collapsed after every build, or
// the binned SAH tree of a static scene, built once on the CPU, uploaded and collapsed once) and
// traced by traverse_wide.comp. `--traversal wide`, with `--bvh lbvh|sah|ploc|auto` choosing the
// tree it is collapsed from (auto: sah for a static scene, lbvh for an animated one; ploc: the GPU's
// PLOC tree, rebuilt and collapsed as often as the LBVH).
#pragma once
#include <memory>
#include "reference/cpu_sah.h"
#include "tracers.h"

namespace canopy {

struct WideCollapse;

/// The wide tracer over `tree` (Lbvh, Ploc or Sah). Throws canopy::Error for Sah on an animated scene.
std::unique_ptr<Tracer> makeWideTracer(const TracerInputs& inputs, TreeKind tree);

/// The wide tracer's collapse (its GPU buffers, which tests read back) or nullptr: another tracer.
const WideCollapse* wideCollapseOf(Tracer& tracer);
/// Level dispatches the collapse records before its one-workgroup tail (tests: 1 leaves every
/// level below the root to the tail); 0 restores the tracer's own choice. Marks the tree stale.
void setWideCollapseLevels(Tracer& tracer, uint32_t levels);

/// The binned SAH tree the wide tracer collapses (--bvh sah): leaves of at most 3 triangles, the
/// wide layout's own limit, so that the SAH decides them rather than the collapse cutting larger ones.
reference::SahOptions wideSahOptions();

/// The wide traversal's step cap (a step: one node visit or one triangle test): every node and
/// triangle once, and below a driver's shader loop limit (each step up to 10 loop iterations).
uint32_t wideStepCap(const VulkanContext& ctx, uint32_t maxTriangles);

} // namespace canopy
