// Validity checker and quality statistics of a reference (or GPU read-back) BVH in the Karras 2012
// layout ("Maximizing Parallelism in the Construction of BVHs, Octrees, and k-d Trees").
// The checks are exact: our builds store exact float unions, so every stored child box must equal
// the true bounds of that child's subtree, not merely contain them.
#include "cpu_lbvh.h"

#include <algorithm>
#include <sstream>

namespace canopy::reference {
namespace {

struct Box {
    glm::vec3 lo, hi;
};

float fmin2(float a, float b) { return b < a ? b : a; }
float fmax2(float a, float b) { return b > a ? b : a; }

Box unite(const Box& a, const Box& b) {
    return {{fmin2(a.lo.x, b.lo.x), fmin2(a.lo.y, b.lo.y), fmin2(a.lo.z, b.lo.z)},
            {fmax2(a.hi.x, b.hi.x), fmax2(a.hi.y, b.hi.y), fmax2(a.hi.z, b.hi.z)}};
}

Box triangleBox(const gpu::Triangle& t) {
    return unite(unite({t.v0, t.v0}, {t.v1, t.v1}), {t.v2, t.v2});
}

bool contains(const Box& outer, const Box& inner) {
    return outer.lo.x <= inner.lo.x && outer.lo.y <= inner.lo.y && outer.lo.z <= inner.lo.z &&
           outer.hi.x >= inner.hi.x && outer.hi.y >= inner.hi.y && outer.hi.z >= inner.hi.z;
}

// float ==, so +0 and -0 compare equal (rule 7 of cpu_lbvh.cpp) and NaN never does.
bool equal(const Box& a, const Box& b) { return a.lo == b.lo && a.hi == b.hi; }

double surfaceArea(glm::vec3 lo, glm::vec3 hi) {
    const double dx = double(hi.x) - lo.x, dy = double(hi.y) - lo.y, dz = double(hi.z) - lo.z;
    return 2.0 * (dx * dy + dy * dz + dz * dx);
}

std::string str(const Box& b) {
    std::ostringstream s;
    s << "[(" << b.lo.x << "," << b.lo.y << "," << b.lo.z << ") .. (" << b.hi.x << "," << b.hi.y << "," << b.hi.z << ")]";
    return s.str();
}

std::string refName(uint32_t ref) {
    return (ref & gpu::kLeafBit) ? "leaf " + std::to_string(ref & ~gpu::kLeafBit) : "node " + std::to_string(ref);
}

// Checks the arrays' sizes and the primitive side: primIndices a permutation, codes sorted, leaf
// ranges partitioning [0, N) in order, leaf boxes equal to their triangles' bounds.
// (codes sorted only where the tree has codes)
std::string checkSplitLeaves(const Bvh& bvh, const std::vector<gpu::Triangle>& tris, std::vector<Box>& leafBoxes);

std::string checkLeaves(const Bvh& bvh, const std::vector<gpu::Triangle>& tris, std::vector<Box>& leafBoxes) {
    const size_t n = tris.size();
    auto sizeError = [](const char* what, size_t got, size_t expected) {
        return std::string(what) + " has " + std::to_string(got) + " entries, expected " + std::to_string(expected);
    };
    if (bvh.primIndices.size() != n) return sizeError("primIndices", bvh.primIndices.size(), n);
    // Morton codes where the tree has them (an LBVH); a SAH tree (cpu_sah.h) has none.
    const bool coded = !bvh.mortonCodes.empty();
    if (coded && bvh.mortonCodes.size() != n) return sizeError("mortonCodes", bvh.mortonCodes.size(), n);
    std::vector<uint8_t> seen(n, 0);
    for (size_t i = 0; i < n; ++i) {
        const uint32_t p = bvh.primIndices[i];
        if (p >= n) return "primIndices[" + std::to_string(i) + "] = " + std::to_string(p) + " is out of range";
        if (seen[p]++) return "triangle " + std::to_string(p) + " appears twice in primIndices";
        if (coded && i > 0 && (bvh.mortonCodes[i - 1] > bvh.mortonCodes[i] ||
                      (bvh.mortonCodes[i - 1] == bvh.mortonCodes[i] && bvh.primIndices[i - 1] > p)))
            return "sorted position " + std::to_string(i) + " breaks the (code, index) order";
    }
    const size_t numLeaves = bvh.leaves.size();
    if (numLeaves == 0) return "no leaves for " + std::to_string(n) + " triangles";
    if (bvh.nodes.size() != numLeaves - 1) return sizeError("nodes", bvh.nodes.size(), numLeaves - 1);
    if (bvh.leafParent.size() != numLeaves) return sizeError("leafParent", bvh.leafParent.size(), numLeaves);

    uint64_t next = 0;
    leafBoxes.resize(numLeaves);
    for (size_t k = 0; k < numLeaves; ++k) {
        const gpu::BvhLeaf& leaf = bvh.leaves[k];
        auto name = [k] { return "leaf " + std::to_string(k); }; // built only on failure
        if (leaf.count == 0) return name() + " is empty";
        if (leaf.first != next) return name() + " starts at " + std::to_string(leaf.first) + ", expected " + std::to_string(next);
        next += leaf.count;
        if (next > n) return name() + " runs past the end of primIndices";
        Box actual = triangleBox(tris[bvh.primIndices[leaf.first]]);
        for (uint32_t i = leaf.first + 1; i < leaf.first + leaf.count; ++i)
            actual = unite(actual, triangleBox(tris[bvh.primIndices[i]]));
        const Box stored{leaf.bmin, leaf.bmax};
        if (!contains(stored, actual)) return name() + " box " + str(stored) + " does not contain its triangles " + str(actual);
        if (!equal(stored, actual)) return name() + " box " + str(stored) + " is not the exact bounds of its triangles " + str(actual);
        leafBoxes[k] = actual;
    }
    if (next != n) return "leaves cover " + std::to_string(next) + " of " + std::to_string(n) + " sorted positions";
    return "";
}

// The leaves of a tree with split references (the SBVH): leaf ranges partitioning primIndices in
// order, a triangle at most once per leaf and a shadow-transmit one in one leaf only, each leaf box within
// the hull of its triangles' boxes and meeting each of them, and every triangle covered by its
// leaves' boxes: the hull of (leaf box meet triangle box) over its leaves is exactly its box, and its
// vertices and 45 barycentric sample points each lie in one of them (to 1e-6 of the coordinates'
// magnitude, the rounding of the clipped parts' bounds).
std::string checkSplitLeaves(const Bvh& bvh, const std::vector<gpu::Triangle>& tris, std::vector<Box>& leafBoxes) {
    const size_t n = tris.size(), refs = bvh.primIndices.size();
    if (refs < n) return "primIndices has " + std::to_string(refs) + " entries, fewer than the " + std::to_string(n) + " triangles";
    if (!bvh.mortonCodes.empty()) return "a tree with split references has Morton codes";
    const size_t numLeaves = bvh.leaves.size();
    if (numLeaves == 0) return "no leaves for " + std::to_string(n) + " triangles";
    if (bvh.nodes.size() != numLeaves - 1)
        return "nodes has " + std::to_string(bvh.nodes.size()) + " entries, expected " + std::to_string(numLeaves - 1);
    if (bvh.leafParent.size() != numLeaves) return "leafParent has the wrong size";
    std::vector<std::vector<uint32_t>> leavesOf(n);
    uint64_t next = 0;
    leafBoxes.resize(numLeaves);
    for (size_t k = 0; k < numLeaves; ++k) {
        const gpu::BvhLeaf& leaf = bvh.leaves[k];
        auto name = [k] { return "leaf " + std::to_string(k); };
        if (leaf.count == 0) return name() + " is empty";
        if (leaf.first != next) return name() + " starts at " + std::to_string(leaf.first) + ", expected " + std::to_string(next);
        next += leaf.count;
        if (next > refs) return name() + " runs past the end of primIndices";
        const Box stored{leaf.bmin, leaf.bmax};
        Box hull{};
        for (uint32_t i = leaf.first; i < leaf.first + leaf.count; ++i) {
            const uint32_t p = bvh.primIndices[i];
            if (p >= n) return "primIndices[" + std::to_string(i) + "] = " + std::to_string(p) + " is out of range";
            if (!leavesOf[p].empty() && leavesOf[p].back() == k) return name() + " holds triangle " + std::to_string(p) + " twice";
            leavesOf[p].push_back(uint32_t(k));
            const Box t = triangleBox(tris[p]);
            hull = i == leaf.first ? t : unite(hull, t);
            const Box meet{glm::max(stored.lo, t.lo), glm::min(stored.hi, t.hi)};
            if (!(meet.lo.x <= meet.hi.x && meet.lo.y <= meet.hi.y && meet.lo.z <= meet.hi.z))
                return name() + " box " + str(stored) + " misses its triangle " + std::to_string(p) + " " + str(t);
        }
        if (!contains(hull, stored)) return name() + " box " + str(stored) + " is not within its triangles' bounds " + str(hull);
        leafBoxes[k] = stored;
    }
    if (next != refs) return "leaves cover " + std::to_string(next) + " of " + std::to_string(refs) + " references";
    for (size_t p = 0; p < n; ++p) {
        const std::vector<uint32_t>& in = leavesOf[p];
        auto name = [p] { return "triangle " + std::to_string(p); };
        if (in.empty()) return name() + " is in no leaf";
        if ((tris[p].flags & gpu::kTriangleShadowTransmit) != 0u && in.size() > 1)
            return name() + " is shadow-transmit and in " + std::to_string(in.size()) + " leaves";
        const Box t = triangleBox(tris[p]);
        Box hull{};
        for (size_t j = 0; j < in.size(); ++j) {
            const Box meet{glm::max(leafBoxes[in[j]].lo, t.lo), glm::min(leafBoxes[in[j]].hi, t.hi)};
            hull = j == 0 ? meet : unite(hull, meet);
        }
        if (!equal(hull, t)) return name() + " box " + str(t) + " is not covered by its leaves' boxes " + str(hull);
        const glm::dvec3 a(tris[p].v0), b(tris[p].v1), c(tris[p].v2);
        const double scale = std::max({glm::length(a), glm::length(b), glm::length(c), 1e-30});
        const double tol = 1e-6 * scale;
        constexpr int kSteps = 8;
        for (int i = 0; i <= kSteps; ++i)
            for (int j = 0; i + j <= kSteps; ++j) {
                const double u = double(i) / kSteps, v = double(j) / kSteps;
                const glm::dvec3 q = a * (1.0 - u - v) + b * u + c * v;
                bool covered = false;
                for (uint32_t k : in) {
                    const Box& l = leafBoxes[k];
                    covered = covered || (q.x >= l.lo.x - tol && q.y >= l.lo.y - tol && q.z >= l.lo.z - tol &&
                                          q.x <= l.hi.x + tol && q.y <= l.hi.y + tol && q.z <= l.hi.z + tol);
                }
                if (!covered)
                    return name() + " point (" + std::to_string(q.x) + "," + std::to_string(q.y) + "," + std::to_string(q.z) +
                           ") is in none of its " + std::to_string(in.size()) + " leaves' boxes";
            }
    }
    return "";
}

// Walks from the root: every child reference in range, reached once, its parent link pointing
// back. Fills the pre-order of internal nodes.
std::string checkLinks(const Bvh& bvh, std::vector<uint32_t>& preorder) {
    const size_t numLeaves = bvh.leaves.size(), numNodes = bvh.nodes.size();
    if (numLeaves == 1) {
        if (bvh.root != (gpu::kLeafBit | 0u)) return "a single leaf but root is " + refName(bvh.root);
        if (bvh.leafParent[0] != gpu::kInvalid) return "the only leaf has parent " + std::to_string(bvh.leafParent[0]);
        return "";
    }
    if (bvh.root != 0) return "root is " + refName(bvh.root) + ", expected node 0";
    if (bvh.nodes[0].parent != gpu::kInvalid) return "root has parent " + std::to_string(bvh.nodes[0].parent);
    std::vector<uint8_t> nodeSeen(numNodes, 0), leafSeen(numLeaves, 0);
    nodeSeen[0] = 1;
    std::vector<uint32_t> stack{0};
    while (!stack.empty()) {
        const uint32_t node = stack.back();
        stack.pop_back();
        preorder.push_back(node);
        for (const uint32_t child : {bvh.nodes[node].left, bvh.nodes[node].right}) {
            auto where = [node, child] { return "node " + std::to_string(node) + " child " + refName(child); };
            if (child & gpu::kLeafBit) {
                const uint32_t k = child & ~gpu::kLeafBit;
                if (k >= numLeaves) return where() + " is out of range";
                if (leafSeen[k]++) return where() + " is reached twice";
                if (bvh.leafParent[k] != node) return where() + " has parent " + std::to_string(bvh.leafParent[k]);
            } else {
                if (child >= numNodes) return where() + " is out of range";
                if (nodeSeen[child]++) return where() + " is reached twice (a cycle or a shared child)";
                if (bvh.nodes[child].parent != node) return where() + " has parent " + std::to_string(bvh.nodes[child].parent);
                stack.push_back(child);
            }
        }
    }
    for (size_t i = 0; i < numNodes; ++i) if (!nodeSeen[i]) return "node " + std::to_string(i) + " is not reachable from the root";
    for (size_t k = 0; k < numLeaves; ++k) if (!leafSeen[k]) return "leaf " + std::to_string(k) + " is not reachable from the root";
    return "";
}

} // namespace

std::string validateBvh(const Bvh& bvh, const std::vector<gpu::Triangle>& triangles, bool splitReferences) {
    if (triangles.empty()) {
        if (bvh.root != gpu::kInvalid) return "no triangles but root is " + refName(bvh.root);
        if (!bvh.nodes.empty() || !bvh.leaves.empty() || !bvh.primIndices.empty() || !bvh.mortonCodes.empty() ||
            !bvh.leafParent.empty())
            return "no triangles but the arrays are not empty";
        return "";
    }
    std::vector<Box> leafBoxes;
    if (std::string e = splitReferences ? checkSplitLeaves(bvh, triangles, leafBoxes) : checkLeaves(bvh, triangles, leafBoxes);
        !e.empty())
        return e;
    std::vector<uint32_t> preorder;
    if (std::string e = checkLinks(bvh, preorder); !e.empty()) return e;

    // Bottom-up (reverse pre-order): true subtree bounds against the boxes stored in the parents.
    Box rootBox = leafBoxes[0];
    if (!bvh.nodes.empty()) {
        std::vector<Box> nodeBoxes(bvh.nodes.size());
        for (auto it = preorder.rbegin(); it != preorder.rend(); ++it) {
            const gpu::BvhNode& n = bvh.nodes[*it];
            const Box left = (n.left & gpu::kLeafBit) ? leafBoxes[n.left & ~gpu::kLeafBit] : nodeBoxes[n.left];
            const Box right = (n.right & gpu::kLeafBit) ? leafBoxes[n.right & ~gpu::kLeafBit] : nodeBoxes[n.right];
            auto name = [node = *it] { return "node " + std::to_string(node); };
            const Box storedL{n.lmin, n.lmax}, storedR{n.rmin, n.rmax};
            if (!contains(storedL, left)) return name() + " left box " + str(storedL) + " does not contain " + str(left);
            if (!contains(storedR, right)) return name() + " right box " + str(storedR) + " does not contain " + str(right);
            if (!equal(storedL, left)) return name() + " left box " + str(storedL) + " is not the exact bounds " + str(left);
            if (!equal(storedR, right)) return name() + " right box " + str(storedR) + " is not the exact bounds " + str(right);
            nodeBoxes[*it] = unite(left, right);
        }
        rootBox = nodeBoxes[0];
    }
    Box scene = triangleBox(triangles[0]);
    for (const gpu::Triangle& t : triangles) scene = unite(scene, triangleBox(t));
    if (!equal(rootBox, scene)) return "root bounds " + str(rootBox) + " differ from the scene bounds " + str(scene);
    const Box stored{bvh.boundsMin, bvh.boundsMax};
    if (!equal(stored, scene)) return "boundsMin/Max " + str(stored) + " differ from the scene bounds " + str(scene);
    return "";
}

// SAH with Ct = Ci = 1: (sum of internal node areas + sum of leaf area * count) / root area.
// A scene box of zero area (every triangle on one line or point) has no meaningful hit
// probability ratio; its cost is defined as the triangle count (one ray tests everything).
BvhStats bvhStats(const Bvh& bvh) {
    BvhStats s;
    s.nodes = uint32_t(bvh.nodes.size());
    s.leaves = uint32_t(bvh.leaves.size());
    uint64_t prims = 0;
    double leafArea = 0.0, nodeArea = 0.0;
    for (const gpu::BvhLeaf& l : bvh.leaves) {
        s.maxLeafSize = std::max(s.maxLeafSize, l.count);
        prims += l.count;
        leafArea += surfaceArea(l.bmin, l.bmax) * l.count;
    }
    for (const gpu::BvhNode& n : bvh.nodes) {
        const Box b = unite({n.lmin, n.lmax}, {n.rmin, n.rmax});
        nodeArea += surfaceArea(b.lo, b.hi);
    }
    if (bvh.root == gpu::kInvalid) return s;

    // Depth in edges; the step cap keeps a corrupted (cyclic) tree from hanging the caller.
    std::vector<std::pair<uint32_t, uint32_t>> stack{{bvh.root, 0u}};
    size_t steps = 0;
    const size_t maxSteps = bvh.nodes.size() + bvh.leaves.size();
    while (!stack.empty() && steps++ < maxSteps) {
        const auto [ref, depth] = stack.back();
        stack.pop_back();
        s.depth = std::max(s.depth, depth);
        if (ref & gpu::kLeafBit || ref >= bvh.nodes.size()) continue;
        stack.push_back({bvh.nodes[ref].left, depth + 1});
        stack.push_back({bvh.nodes[ref].right, depth + 1});
    }
    const double rootArea = surfaceArea(bvh.boundsMin, bvh.boundsMax);
    s.sahCost = rootArea > 0.0 ? (nodeArea + leafArea) / rootArea : double(prims);
    return s;
}

} // namespace canopy::reference
