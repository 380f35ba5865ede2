// What the CPU SAH builders share (cpu_sah.cpp's binned SAH, cpu_sbvh.cpp's spatial splits): the
// box they bin and measure, and how a finished child (an internal node or a leaf reference) is
// linked into its parent with its box.
#pragma once
#include <cstdint>
#include <limits>
#include <glm/glm.hpp>
#include "cpu_lbvh.h"

namespace canopy::reference::sah {

struct Box {
    glm::vec3 lo{std::numeric_limits<float>::max()}, hi{-std::numeric_limits<float>::max()};
    void grow(const Box& b) {
        lo = glm::min(lo, b.lo);
        hi = glm::max(hi, b.hi);
    }
    void grow(glm::vec3 p) {
        lo = glm::min(lo, p);
        hi = glm::max(hi, p);
    }
    /// Empty on any axis (an intersection of two boxes may be empty on y or z alone).
    bool empty() const { return !(lo.x <= hi.x && lo.y <= hi.y && lo.z <= hi.z); }
    float area() const {
        if (empty()) return 0.0f;
        glm::vec3 d = hi - lo;
        return 2.0f * (d.x * d.y + d.y * d.z + d.z * d.x);
    }
    glm::vec3 centre() const { return (lo + hi) * 0.5f; }
};

/// Links child `ref` with its box to `parent` (its left or right child); without a parent the
/// child is the root and its box the tree's bounds.
inline void linkChild(Bvh& bvh, uint32_t parent, bool left, uint32_t ref, const Box& box) {
    if (parent == gpu::kInvalid) {
        bvh.root = ref;
        bvh.boundsMin = box.lo;
        bvh.boundsMax = box.hi;
        return;
    }
    gpu::BvhNode& p = bvh.nodes[parent];
    if (left) {
        p.left = ref;
        p.lmin = box.lo;
        p.lmax = box.hi;
    } else {
        p.right = ref;
        p.rmin = box.lo;
        p.rmax = box.hi;
    }
}

} // namespace canopy::reference::sah
