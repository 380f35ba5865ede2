// Treelets on the CPU (engine/frame/treelets.h, engine/reference/treelet_traversal.h): the
// partition of the report's III.C (a root every Nth depth, small treelets merged upward) checked
// by its validator and by expectations derived here by hand, and the CPU emulation of the GPU's
// round-by-round bit-trail traversal (Afra & Szirmay-Kalos 2013) checked against the
// double-precision brute-force oracle. No GPU involved.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <functional>
#include <map>
#include <string>

#include "engine/core/error.h"
#include "engine/frame/treelets.h"
#include "engine/reference/brute_force.h"
#include "engine/reference/cpu_lbvh.h"
#include "engine/reference/treelet_traversal.h"
#include "engine/scene/generated_scene.h"
#include "engine/scene/hard_cases.h"
#include "support/ray_sets.h"

using namespace canopy;
namespace ref = canopy::reference;
using test::RayKind;

namespace {

constexpr uint32_t kRoundCap = 100000;
const uint32_t kSharedSizes[] = {32768u, 49152u};
const uint32_t kMinNodes[] = {0u, 1u, 8u, 64u};

gpu::Triangle tri(glm::vec3 a, glm::vec3 b, glm::vec3 c) { return gpu::Triangle{a, 0, b, 0, c, 0}; }

Scene sceneOf(std::vector<gpu::Triangle> tris) {
    Scene s;
    s.triangles = std::move(tris);
    hard::finishScene(s);
    return s;
}

ref::Bvh lbvhOf(const Scene& scene) { return ref::buildLbvh(scene.triangles, ref::LbvhOptions{}); }

/// A BVH of the given topology over one triangle per leaf (leaf i holds triangle i): nodes[k] =
/// {left, right} child references (kLeafBit|leaf or a node index), node 0 the root. Parents and
/// exact boxes are filled in here; the result passes validateBvh.
ref::Bvh handBvh(const std::vector<gpu::Triangle>& tris, const std::vector<std::pair<uint32_t, uint32_t>>& topology) {
    ref::Bvh bvh;
    const uint32_t leafCount = uint32_t(tris.size());
    for (uint32_t i = 0; i < leafCount; ++i) {
        const gpu::Triangle& t = tris[i];
        bvh.leaves.push_back({glm::min(glm::min(t.v0, t.v1), t.v2), i, glm::max(glm::max(t.v0, t.v1), t.v2), 1});
        bvh.primIndices.push_back(i);
        bvh.mortonCodes.push_back(i);
    }
    bvh.leafParent.assign(leafCount, gpu::kInvalid);
    bvh.nodes.assign(topology.size(), gpu::BvhNode{});
    for (auto& n : bvh.nodes) n.parent = gpu::kInvalid;
    for (uint32_t k = 0; k < topology.size(); ++k) {
        bvh.nodes[k].left = topology[k].first;
        bvh.nodes[k].right = topology[k].second;
        for (uint32_t c : {topology[k].first, topology[k].second}) {
            if (c & gpu::kLeafBit) bvh.leafParent[c & ~gpu::kLeafBit] = k;
            else bvh.nodes[c].parent = k;
        }
    }
    std::function<std::pair<glm::vec3, glm::vec3>(uint32_t)> box = [&](uint32_t r) -> std::pair<glm::vec3, glm::vec3> {
        if (r & gpu::kLeafBit) return {bvh.leaves[r & ~gpu::kLeafBit].bmin, bvh.leaves[r & ~gpu::kLeafBit].bmax};
        gpu::BvhNode& n = bvh.nodes[r];
        std::tie(n.lmin, n.lmax) = box(n.left);
        std::tie(n.rmin, n.rmax) = box(n.right);
        return {glm::min(n.lmin, n.rmin), glm::max(n.lmax, n.rmax)};
    };
    bvh.root = topology.empty() ? (leafCount ? gpu::kLeafBit : gpu::kInvalid) : 0u;
    if (!topology.empty()) std::tie(bvh.boundsMin, bvh.boundsMax) = box(0);
    return bvh;
}

/// A caterpillar of `levels` internal nodes: node k has leaf k on the left and node k+1 (leaf
/// `levels` at the bottom) on the right. Leaf i is a triangle in the plane z = i; triangle 0
/// covers (1.5, 1.5), every other one only its bounding box does, so a ray down the z axis at
/// (1.5, 1.5) descends the whole chain before it finds its hit at the very top.
ref::Bvh chainBvh(uint32_t levels, std::vector<gpu::Triangle>& tris) {
    tris.clear();
    for (uint32_t i = 0; i <= levels; ++i) {
        const float z = float(i), far = i == 0 ? 5.0f : 2.0f;
        tris.push_back(tri({-1.0f, -1.0f, z}, {far, -1.0f, z}, {-1.0f, far, z}));
    }
    std::vector<std::pair<uint32_t, uint32_t>> topology;
    for (uint32_t k = 0; k < levels; ++k) topology.push_back({gpu::kLeafBit | k, k + 1 < levels ? k + 1 : (gpu::kLeafBit | levels)});
    return handBvh(tris, topology);
}

/// 4 levels of internal nodes, 16 leaves, numbered so that index order differs from breadth-first
/// order: level 1 = {1, 2}; 1's children (6, 5), 2's (4, 3); level 3: 7..14 under 6, 5, 4, 3.
ref::Bvh perfectBvh(std::vector<gpu::Triangle>& tris) {
    tris.clear();
    for (uint32_t i = 0; i < 16; ++i) {
        const float x = float(i);
        tris.push_back(tri({x, 0.0f, 0.0f}, {x + 0.8f, 0.0f, 0.0f}, {x, 0.8f, 0.1f}));
    }
    std::vector<std::pair<uint32_t, uint32_t>> t(15);
    t[0] = {1, 2};
    t[1] = {6, 5};
    t[2] = {4, 3};
    const uint32_t level2[4] = {6, 5, 4, 3};
    for (uint32_t m = 0; m < 4; ++m) t[level2[m]] = {7 + 2 * m, 8 + 2 * m};
    for (uint32_t m = 0; m < 8; ++m) t[7 + m] = {gpu::kLeafBit | (2 * m), gpu::kLeafBit | (2 * m + 1)};
    return handBvh(tris, t);
}

/// The merge rule as the test reads it: a treelet other than 0 below minNodes must not fit into
/// its parent treelet (which only grew after the merge was refused).
std::string unmergedSmallTreelet(const TreeletLayout& layout, uint32_t minNodes) {
    for (uint32_t id = 1; id < layout.treelets.size(); ++id) {
        const gpu::Treelet& t = layout.treelets[id];
        const gpu::Treelet& p = layout.treelets[t.parentTreelet];
        if (t.nodeCount < minNodes && t.nodeCount + p.nodeCount <= layout.capacity)
            return "treelet " + std::to_string(id) + " of " + std::to_string(t.nodeCount) + " nodes fits its parent of " +
                   std::to_string(p.nodeCount);
    }
    return "";
}

struct NamedScene {
    std::string name;
    Scene scene;
};

std::vector<NamedScene> partitionScenes() {
    std::vector<NamedScene> s;
    s.push_back({"soup:20000", *generatedScene("soup:20000")});
    s.push_back({"shared centroid 1e5", hard::sharedCentroid(100000, glm::vec3(0.25f, -3.0f, 7.0f), 5)});
    s.push_back({"ground plane + tiny object", hard::groundPlaneWithTinyObject(1e4f, 1e-3f)});
    s.push_back({"needles and degenerates", hard::needlesAndDegenerates(5000, 11)});
    s.push_back({"closed sphere", hard::closedSphere(glm::dvec3(148376.0, 1234.0, -223423.0), 2.0, 4)});
    s.push_back({"0 triangles", sceneOf({})});
    s.push_back({"1 triangle", sceneOf({tri({0, 0, 0}, {1, 0, 0}, {0, 1, 0})})});
    s.push_back({"2 triangles", sceneOf({tri({0, 0, 0}, {1, 0, 0}, {0, 1, 0}), tri({5, 0, 0}, {6, 0, 0}, {5, 1, 0})})});
    s.push_back({"2 triangles, one code", sceneOf({tri({0, 0, 0}, {1, 0, 0}, {0, 1, 0}), tri({0, 0, 0}, {1, 0, 0}, {0, 1, 0})})});
    return s;
}

} // namespace

TEST(TreeletCapacity, FollowsTheSharedMemoryBudget) {
    // 64 B per node + 8 B per leaf, n + 1 leaves for n nodes, 264 B for the kernel.
    EXPECT_EQ(treeletCapacity(32768), 451u);
    EXPECT_EQ(treeletCapacity(49152), 678u);
    EXPECT_EQ(treeletCapacity(272 + 72 * 7), 7u);
    EXPECT_EQ(treeletCapacity(272 + 72 * 7 - 1), 6u);
    EXPECT_EQ(treeletCapacity(100), 0u);
    for (uint32_t bytes : {1024u, 4096u, 16384u, 32768u, 49152u, 65536u}) {
        const uint64_t n = treeletCapacity(bytes);
        EXPECT_LE(64 * n + 8 * (n + 1) + 264, bytes);
        EXPECT_GT(64 * (n + 1) + 8 * (n + 2) + 264, bytes);
    }
    EXPECT_EQ(maxTreeletDepth(32768), 8u);  // 255 <= 451 < 511
    EXPECT_EQ(maxTreeletDepth(49152), 9u);  // 511 <= 678 < 1023
    EXPECT_EQ(maxTreeletDepth(272 + 72 * 7), 3u);
    EXPECT_EQ(maxTreeletDepth(100), 0u);
}

TEST(TreeletPartition, ValidOnEveryScene) {
    for (const NamedScene& ns : partitionScenes()) {
        const ref::Bvh bvh = lbvhOf(ns.scene);
        ASSERT_EQ(ref::validateBvh(bvh, ns.scene.triangles), "") << ns.name;
        for (uint32_t bytes : kSharedSizes) {
            for (uint32_t depth = 1; depth <= maxTreeletDepth(bytes); ++depth) {
                uint32_t unmerged = 0;
                for (uint32_t minNodes : kMinNodes) {
                    const TreeletOptions options{depth, minNodes, bytes};
                    const TreeletLayout layout = buildTreelets(bvh, options);
                    const std::string what = ns.name + " depth " + std::to_string(depth) + " min " + std::to_string(minNodes) +
                                             " shared " + std::to_string(bytes);
                    ASSERT_EQ(validateTreelets(layout, bvh, options), "") << what;
                    // The budget, checked here directly.
                    for (const gpu::Treelet& t : layout.treelets) {
                        ASSERT_LE(t.nodeCount, treeletCapacity(bytes)) << what;
                        ASSERT_LE(64u * t.nodeCount + 8u * t.leafCount + 264u, bytes) << what;
                    }
                    ASSERT_LE(64u * layout.maxNodeCount + 8u * layout.maxLeafCount + 264u, bytes) << what;
                    ASSERT_EQ(unmergedSmallTreelet(layout, minNodes), "") << what;
                    // One treelet per internal node when every depth is a root and nothing merges.
                    if (depth == 1 && minNodes == 0 && !bvh.nodes.empty()) {
                        ASSERT_EQ(layout.treelets.size(), bvh.nodes.size()) << what;
                    }
                    // Merging only ever removes treelets: never more than without it. (Not
                    // monotone in minNodes, though: a merge that a larger minNodes allows can fill
                    // a parent treelet so that smaller siblings no longer fit into it; the shared
                    // centroid scene at depth 8 has 3489 treelets with minNodes 8, 3504 with 64.)
                    if (minNodes == 0) unmerged = uint32_t(layout.treelets.size());
                    ASSERT_LE(layout.treelets.size(), unmerged) << what;
                }
            }
        }
    }
}

TEST(TreeletPartition, SpecialTrees) {
    const TreeletOptions options{4, 8, 32768};
    const TreeletLayout empty = buildTreelets(lbvhOf(sceneOf({})), options);
    EXPECT_TRUE(empty.treelets.empty() && empty.nodes.empty() && empty.leaves.empty());
    const ref::Bvh one = lbvhOf(sceneOf({tri({0, 0, 0}, {1, 0, 0}, {0, 1, 0})}));
    ASSERT_EQ(one.root, gpu::kLeafBit);
    const TreeletLayout single = buildTreelets(one, options);
    ASSERT_EQ(single.treelets.size(), 1u);
    EXPECT_EQ(single.treelets[0].nodeCount, 0u);
    EXPECT_EQ(single.treelets[0].leafCount, 1u);
    EXPECT_EQ(single.treelets[0].parentTreelet, gpu::kInvalid);
    EXPECT_EQ(single.leaves[0].first, 0u);
    EXPECT_EQ(single.leaves[0].count, 1u);
}

TEST(TreeletPartition, HandComputedPerfectTree) {
    std::vector<gpu::Triangle> tris;
    const ref::Bvh bvh = perfectBvh(tris);
    ASSERT_EQ(ref::validateBvh(bvh, tris), "");
    const uint32_t bytes = 272 + 72 * 7; // capacity 7

    // No merging: depth-2 roots 6, 5, 4, 3 (met in that order in treelet 0's preorder) = ids 1..4.
    TreeletOptions options{2, 0, bytes};
    TreeletLayout layout = buildTreelets(bvh, options);
    ASSERT_EQ(validateTreelets(layout, bvh, options), "");
    ASSERT_EQ(layout.treelets.size(), 5u);
    const uint32_t roots[5] = {0, 6, 5, 4, 3};
    for (uint32_t id = 0; id < 5; ++id) {
        EXPECT_EQ(layout.treelets[id].rootNode, roots[id]) << id;
        EXPECT_EQ(layout.treelets[id].nodeCount, 3u) << id;
        EXPECT_EQ(layout.treelets[id].leafCount, id == 0 ? 0u : 4u) << id;
        EXPECT_EQ(layout.treelets[id].rootDepth, id == 0 ? 0u : 2u) << id;
    }
    EXPECT_EQ(layout.bvhDepth, 4u);
    // Treelet 0 = nodes 0, 1, 2; node 1's children are treelets 1 and 2, node 2's are 3 and 4.
    EXPECT_EQ(layout.nodes[1].left, gpu::kChildTreelet | 1u);
    EXPECT_EQ(layout.nodes[1].right, gpu::kChildTreelet | 2u);
    EXPECT_EQ(layout.nodes[2].left, gpu::kChildTreelet | 3u);
    EXPECT_EQ(layout.nodes[2].right, gpu::kChildTreelet | 4u);
    EXPECT_EQ(layout.treelets[4].parentNode, 2u);

    // minNodes 4: roots 3, 4, 5, 6 (index order at equal depth) each of 3 nodes. 3 merges into
    // treelet 0 (3 + 3 <= 7); then 4 would make 9 > 7, and so would 5 and 6: they stay.
    options.minNodes = 4;
    layout = buildTreelets(bvh, options);
    ASSERT_EQ(validateTreelets(layout, bvh, options), "");
    ASSERT_EQ(layout.treelets.size(), 4u);
    const uint32_t mergedRoots[4] = {0, 6, 5, 4};
    for (uint32_t id = 0; id < 4; ++id) EXPECT_EQ(layout.treelets[id].rootNode, mergedRoots[id]) << id;
    const gpu::Treelet& t0 = layout.treelets[0];
    ASSERT_EQ(t0.nodeCount, 6u);
    const uint32_t preorder[6] = {0, 1, 2, 3, 13, 14};
    for (uint32_t k = 0; k < 6; ++k) EXPECT_EQ(layout.nodes[k].globalNode, preorder[k]) << k;
    EXPECT_EQ(layout.nodes[2].right, gpu::kChildInner | 3u);
    EXPECT_EQ(layout.nodes[3].parent, 2u);
    ASSERT_EQ(t0.leafCount, 4u);
    for (uint32_t k = 0; k < 4; ++k) EXPECT_EQ(layout.leaves[k].first, 12u + k) << k;
    EXPECT_EQ(layout.nodes[4].left, gpu::kChildLeaf | 0u);
    EXPECT_EQ(layout.nodes[5].right, gpu::kChildLeaf | 3u);
    EXPECT_EQ(layout.treeletOfNode[13], 0u);
    EXPECT_EQ(layout.treeletOfNode[8], 1u);

    // With room for everything, everything merges into one treelet.
    options = {2, 4, 32768};
    layout = buildTreelets(bvh, options);
    ASSERT_EQ(validateTreelets(layout, bvh, options), "");
    EXPECT_EQ(layout.treelets.size(), 1u);
    EXPECT_EQ(layout.maxNodeCount, 15u);
    EXPECT_EQ(layout.maxLeafCount, 16u);
}

TEST(TreeletPartition, MergingLeavesNoMergeableSmallTreelet) {
    // Depth 2 makes candidate treelets of at most 3 nodes: with minNodes 8 every one of them is
    // small, so without working merges most would remain.
    const Scene scene = *generatedScene("soup:20000");
    const ref::Bvh bvh = lbvhOf(scene);
    const TreeletOptions unmerged{2, 0, 32768}, merged{2, 8, 32768};
    const TreeletLayout a = buildTreelets(bvh, unmerged), b = buildTreelets(bvh, merged);
    EXPECT_NE(unmergedSmallTreelet(a, 8), "");
    EXPECT_EQ(unmergedSmallTreelet(b, 8), "");
    EXPECT_LT(b.treelets.size(), a.treelets.size() / 4);
    // The validator catches a layout that should have merged.
    EXPECT_NE(validateTreelets(a, bvh, merged), "");
    // And a broken link.
    TreeletLayout broken = b;
    broken.nodes[1].parent = 5;
    EXPECT_NE(validateTreelets(broken, bvh, merged), "");
    broken = b;
    std::swap(broken.leaves[0], broken.leaves[1]);
    EXPECT_NE(validateTreelets(broken, bvh, merged), "");
}

TEST(TreeletPartition, Errors) {
    const ref::Bvh bvh = lbvhOf(*generatedScene("soup:100"));
    for (uint32_t depth : {0u, 9u}) {
        try {
            buildTreelets(bvh, TreeletOptions{depth, 8, 32768});
            ADD_FAILURE() << "depth " << depth << " accepted";
        } catch (const Error& e) {
            EXPECT_NE(std::string(e.what()).find("--treelet-depth"), std::string::npos) << e.what();
            EXPECT_NE(std::string(e.what()).find("1..8"), std::string::npos) << e.what();
        }
    }
    EXPECT_NO_THROW(buildTreelets(bvh, TreeletOptions{9, 8, 49152}));
    EXPECT_THROW(buildTreelets(bvh, TreeletOptions{10, 8, 49152}), Error);
    EXPECT_NO_THROW(buildTreelets(bvh, TreeletOptions{1, 0, 32768}));

    // 64 levels of internal nodes fit the trail, 65 do not.
    std::vector<gpu::Triangle> tris;
    const ref::Bvh deep = chainBvh(65, tris);
    ASSERT_EQ(ref::validateBvh(deep, tris), "");
    try {
        buildTreelets(deep, TreeletOptions{4, 8, 32768});
        ADD_FAILURE() << "65 levels accepted";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("65"), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("--traversal stack"), std::string::npos) << e.what();
    }
    const ref::Bvh deepest = chainBvh(64, tris);
    const TreeletLayout layout = buildTreelets(deepest, TreeletOptions{4, 8, 32768});
    EXPECT_EQ(layout.bvhDepth, 64u);
    EXPECT_EQ(validateTreelets(layout, deepest, TreeletOptions{4, 8, 32768}), "");

    // A read-back BVH that is no tree (a GPU build gone wrong) is refused with a message: a cycle
    // made the walk from the root grow its node list until std::bad_alloc; a node with two
    // parents (and the subtree it displaced, reached by none) indexed past the arrays.
    uint32_t n = 0;
    while (gpu::kLeafBit & bvh.nodes[n].left) ++n;
    const uint32_t child = bvh.nodes[n].left;
    ref::Bvh cycle = bvh;
    cycle.nodes[child].right = n;
    ref::Bvh shared = bvh;
    shared.nodes[n].right = child;
    for (const ref::Bvh* broken : {&cycle, &shared}) {
        try {
            buildTreelets(*broken, TreeletOptions{4, 8, 32768});
            ADD_FAILURE() << "a BVH that is no tree accepted";
        } catch (const Error& e) {
            EXPECT_NE(std::string(e.what()).find("not a tree"), std::string::npos) << e.what();
        }
    }
}

TEST(TreeletEmulation, SixtyFourLevelTrailAndExactRounds) {
    std::vector<gpu::Triangle> tris;
    const ref::Bvh bvh = chainBvh(64, tris);
    // Down the z axis at (1.5, 1.5): all 65 leaf boxes are hit, only triangle 0 (the root's left
    // leaf, pending at bit 63 of the trail all the way down) is.
    const std::vector<gpu::Ray> rays = {gpu::Ray{{1.5f, 1.5f, 70.0f}, 0.0f, {0.0f, 0.0f, -1.0f}, 1e30f},
                                        gpu::Ray{{0.2f, 0.2f, 70.0f}, 0.0f, {0.0f, 0.0f, -1.0f}, 1e30f},
                                        gpu::Ray{{1.5f, 1.5f, -1.0f}, 0.0f, {0.0f, 0.0f, 1.0f}, 1e30f}};
    struct Case {
        TreeletOptions options;
        uint32_t treelets, rounds;
    };
    // Depth N, nothing merged: 64/N treelets in a chain; the first ray goes down through all of
    // them and back up: 2 * 64/N - 1 rounds, the most any layout of that many treelets can take.
    // Everything merged: one treelet, one round.
    for (const Case& c : {Case{{1, 0, 32768}, 64, 127}, Case{{4, 0, 32768}, 16, 31}, Case{{8, 0, 32768}, 8, 15},
                          Case{{8, 64, 32768}, 1, 1}}) {
        const TreeletLayout layout = buildTreelets(bvh, c.options);
        ASSERT_EQ(validateTreelets(layout, bvh, c.options), "");
        ASSERT_EQ(layout.treelets.size(), c.treelets);
        for (bool anyHit : {false, true}) {
            const ref::TreeletTraceResult r = ref::traceTreeletsCpu(layout, bvh.primIndices, tris, rays, anyHit, kRoundCap);
            EXPECT_EQ(r.hits[0].prim, 0u) << c.treelets;
            EXPECT_FLOAT_EQ(r.hits[0].t, 70.0f);
            EXPECT_EQ(r.hits[1].prim, 64u);
            EXPECT_FLOAT_EQ(r.hits[1].t, 6.0f);
            EXPECT_EQ(r.hits[2].prim, 0u);
            EXPECT_FLOAT_EQ(r.hits[2].t, 1.0f);
            EXPECT_EQ(r.rounds, c.rounds) << c.treelets;
            ASSERT_EQ(r.raysPerRound.size(), c.rounds);
            EXPECT_EQ(r.raysPerRound[0], 3u);
        }
        EXPECT_THROW(ref::traceTreeletsCpu(layout, bvh.primIndices, tris, rays, false, c.rounds - 1), Error);
    }
}

TEST(TreeletEmulation, SpecialCases) {
    const gpu::Ray down{{0.2f, 0.2f, 1.0f}, 0.0f, {0.0f, 0.0f, -1.0f}, 1e30f};
    gpu::Ray inactive = down;
    inactive.tmax = -1.0f;
    // Empty: every ray misses, no round.
    {
        const ref::Bvh bvh = lbvhOf(sceneOf({}));
        const TreeletLayout layout = buildTreelets(bvh, {});
        const auto r = ref::traceTreeletsCpu(layout, bvh.primIndices, {}, {down}, false, 1);
        EXPECT_EQ(r.hits[0].prim, gpu::kInvalid);
        EXPECT_EQ(r.hits[0].t, 3.0e38f);
        EXPECT_EQ(r.rounds, 0u);
    }
    // One leaf: one round; an inactive ray misses without one.
    const Scene one = sceneOf({tri({0, 0, 0}, {1, 0, 0}, {0, 1, 0})});
    const ref::Bvh bvh = lbvhOf(one);
    const TreeletLayout layout = buildTreelets(bvh, {});
    auto r = ref::traceTreeletsCpu(layout, bvh.primIndices, one.triangles, {down, inactive}, false, 1);
    EXPECT_EQ(r.hits[0].prim, 0u);
    EXPECT_FLOAT_EQ(r.hits[0].t, 1.0f);
    EXPECT_EQ(r.hits[1].prim, gpu::kInvalid);
    EXPECT_EQ(r.rounds, 1u);
    EXPECT_EQ(r.treeletVisits, 1u);
    r = ref::traceTreeletsCpu(layout, bvh.primIndices, one.triangles, {inactive}, true, 1);
    EXPECT_EQ(r.rounds, 0u);
    EXPECT_EQ(r.hits[0].t, 3.0e38f);
}

namespace {

struct TraceConfig {
    uint32_t depth, minNodes;
};

/// Closest and any hit of the emulation against the oracle for every ray kind and configuration;
/// also: the hits and the node and leaf visits are the same whatever the partition (the walk is
/// the same, only cut into rounds differently).
void expectTreeletsMatchOracle(const std::string& name, const Scene& scene, uint32_t raysPerKind) {
    const ref::Bvh bvh = lbvhOf(scene);
    const RayKind kinds[] = {RayKind::Eye, RayKind::Random, RayKind::Inside, RayKind::AxisParallel};
    const char* kindNames[] = {"eye", "random", "inside", "axis"};
    const TraceConfig configs[] = {{1, 0}, {1, 8}, {3, 0}, {3, 8}, {8, 0}, {8, 64}};
    for (int k = 0; k < 4; ++k) {
        const std::vector<gpu::Ray> rays = test::makeRays(scene, kinds[k], raysPerKind, 1000u + uint32_t(k));
        std::vector<gpu::Hit> firstHits, firstAny;
        uint64_t firstNodes = 0, firstLeaves = 0;
        for (const TraceConfig& c : configs) {
            const TreeletOptions options{c.depth, c.minNodes, 32768};
            const TreeletLayout layout = buildTreelets(bvh, options);
            ASSERT_EQ(validateTreelets(layout, bvh, options), "");
            // A ray enters each treelet once from above and once more from each child treelet:
            // at most 2 T - 1 visits (the cap throws beyond it).
            const uint32_t cap = 2 * uint32_t(layout.treelets.size()) - 1;
            const auto closest = ref::traceTreeletsCpu(layout, bvh.primIndices, scene.triangles, rays, false, cap);
            const auto any = ref::traceTreeletsCpu(layout, bvh.primIndices, scene.triangles, rays, true, cap);
            const std::string what = name + " " + kindNames[k] + " depth " + std::to_string(c.depth) + " min " +
                                     std::to_string(c.minNodes);
            std::printf("[treelets] %-28s %-6s depth %u min %2u: %6zu treelets, %5u rounds, %6.2f treelet visits, "
                        "%7.2f nodes, %6.2f leaves per ray (any hit: %5u rounds, %6.2f visits)\n",
                        name.c_str(), kindNames[k], c.depth, c.minNodes, layout.treelets.size(), closest.rounds,
                        double(closest.treeletVisits) / rays.size(), double(closest.nodeVisits) / rays.size(),
                        double(closest.leafVisits) / rays.size(), any.rounds, double(any.treeletVisits) / rays.size());
            const test::HitComparison cc = test::compareWithOracle(scene, rays, closest.hits, true);
            EXPECT_EQ(cc.mismatches, 0u) << what << ": " << cc.firstMismatch;
            EXPECT_GT(cc.hits, rays.size() / 20) << what;
            const test::HitComparison ca = test::compareWithOracle(scene, rays, any.hits, false);
            EXPECT_EQ(ca.mismatches, 0u) << what << " (any hit): " << ca.firstMismatch;
            if (firstHits.empty()) {
                firstHits = closest.hits;
                firstAny = any.hits;
                firstNodes = closest.nodeVisits;
                firstLeaves = closest.leafVisits;
                continue;
            }
            size_t differ = 0, differAny = 0;
            for (size_t i = 0; i < rays.size(); ++i) {
                const gpu::Hit &a = closest.hits[i], &b = firstHits[i];
                differ += a.prim != b.prim || a.t != b.t || a.u != b.u || a.v != b.v;
                differAny += (any.hits[i].prim == gpu::kInvalid) != (firstAny[i].prim == gpu::kInvalid);
            }
            EXPECT_EQ(differ, 0u) << what << ": closest hits depend on the partition";
            EXPECT_EQ(differAny, 0u) << what << ": any hits depend on the partition";
            EXPECT_EQ(closest.nodeVisits, firstNodes) << what;
            EXPECT_EQ(closest.leafVisits, firstLeaves) << what;
        }
    }
}

double secondsSince(std::chrono::steady_clock::time_point t0) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

} // namespace

TEST(TreeletEmulation, MatchesOracleOnSoup) {
    const auto t0 = std::chrono::steady_clock::now();
    expectTreeletsMatchOracle("soup:10000", *generatedScene("soup:10000"), 10000);
    std::printf("[treelets] soup: %.2f s\n", secondsSince(t0));
}

TEST(TreeletEmulation, MatchesOracleOnClosedSphere) {
    const auto t0 = std::chrono::steady_clock::now();
    expectTreeletsMatchOracle("closed sphere", hard::closedSphere(glm::dvec3(10.0, -5.0, 3.0), 2.0, 5), 10000);
    std::printf("[treelets] sphere: %.2f s\n", secondsSince(t0));
}

TEST(TreeletEmulation, MatchesOracleOnGroundPlane) {
    const auto t0 = std::chrono::steady_clock::now();
    expectTreeletsMatchOracle("ground plane + tiny object", hard::groundPlaneWithTinyObject(100.0f, 0.05f), 10000);
    std::printf("[treelets] ground: %.2f s\n", secondsSince(t0));
}

TEST(TreeletEmulation, MatchesOracleOnHandTrees) {
    // The perfect tree with its partitions of the partition test, and the 64-level chain, against
    // brute force on random rays through their bounds.
    std::vector<gpu::Triangle> tris;
    for (int which = 0; which < 2; ++which) {
        const ref::Bvh bvh = which == 0 ? perfectBvh(tris) : chainBvh(64, tris);
        const Scene scene = sceneOf(tris);
        const std::vector<gpu::Ray> rays = test::makeRays(scene, RayKind::Random, 4000, 77u + uint32_t(which));
        for (const TreeletOptions& options : {TreeletOptions{2, 0, 776}, TreeletOptions{2, 4, 776}, TreeletOptions{1, 0, 32768},
                                              TreeletOptions{3, 8, 32768}}) {
            const TreeletLayout layout = buildTreelets(bvh, options);
            ASSERT_EQ(validateTreelets(layout, bvh, options), "");
            for (bool anyHit : {false, true}) {
                const auto r = ref::traceTreeletsCpu(layout, bvh.primIndices, tris, rays, anyHit, kRoundCap);
                const test::HitComparison c = test::compareWithOracle(scene, rays, r.hits, !anyHit);
                EXPECT_EQ(c.mismatches, 0u) << which << " depth " << options.depth << ": " << c.firstMismatch;
                EXPECT_GT(c.hits, 100u);
            }
        }
    }
}

TEST(TreeletStats, TreeletCountsByDepth) {
    // Figures for the notes: treelets per depth (minNodes 0 and 8) on a few scenes.
    std::vector<NamedScene> scenes;
    scenes.push_back({"soup:10000", *generatedScene("soup:10000")});
    scenes.push_back({"soup:100000", *generatedScene("soup:100000")});
    scenes.push_back({"sphere 20480", hard::closedSphere(glm::dvec3(10.0, -5.0, 3.0), 2.0, 5)});
    scenes.push_back({"centroid 1e5", hard::sharedCentroid(100000, glm::vec3(0.25f, -3.0f, 7.0f), 5)});
    for (const NamedScene& ns : scenes) {
        const ref::Bvh bvh = lbvhOf(ns.scene);
        const char* name = ns.name.c_str();
        std::printf("[treelets] %-12s %7zu nodes, %2u levels:", name, bvh.nodes.size(), buildTreelets(bvh, {}).bvhDepth);
        for (uint32_t minNodes : {0u, 8u}) {
            std::printf("  min %u:", minNodes);
            for (uint32_t depth = 1; depth <= 8; ++depth) std::printf(" %zu", buildTreelets(bvh, {depth, minNodes, 32768}).treelets.size());
        }
        std::printf("\n");
    }
}
