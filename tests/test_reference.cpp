// Tests of the CPU reference: the LBVH of Karras 2012 ("Maximizing Parallelism in the Construction
// of BVHs, Octrees, and k-d Trees"), its checker and stats, and the double-precision ray oracles.
// Expectations are derived here independently (hand-computed values, a top-down radix split, a
// median-split SAH reference, an analytic box), never copied from the code under test.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <map>
#include <numeric>
#include <random>

#include "reference/brute_force.h"
#include "reference/cpu_lbvh.h"
#include "reference/cpu_sah.h"

namespace ref = canopy::reference;
namespace gpu = canopy::gpu;
using glm::vec3;

namespace {

gpu::Triangle tri(vec3 a, vec3 b, vec3 c) { return gpu::Triangle{a, 0, b, 0, c, 0}; }
gpu::Triangle point(vec3 p) { return tri(p, p, p); }

// Draws x, y, z in that order (function arguments have no evaluation order).
template <class Dist> vec3 draw3(Dist& dist, std::mt19937& rng) {
    const float x = dist(rng), y = dist(rng);
    return {x, y, dist(rng)};
}

// Small random triangles in [0,1]^3 (size ~ `size`).
std::vector<gpu::Triangle> randomSoup(uint32_t seed, size_t n, float size = 0.05f) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> pos(0.0f, 1.0f), off(-size, size);
    std::vector<gpu::Triangle> tris;
    for (size_t i = 0; i < n; ++i) {
        const vec3 c = draw3(pos, rng);
        const vec3 a = c + draw3(off, rng), b = c + draw3(off, rng);
        tris.push_back(tri(a, b, c + draw3(off, rng)));
    }
    return tris;
}

gpu::Ray ray(vec3 o, vec3 d, float tmin = 0.0f, float tmax = INFINITY) { return gpu::Ray{o, tmin, d, tmax}; }

// Test-side Morton spread by the "magic numbers" method (independent of the loop in the code).
uint64_t spread21(uint64_t x) {
    x &= 0x1fffff;
    x = (x | x << 32) & 0x1f00000000ffffull;
    x = (x | x << 16) & 0x1f0000ff0000ffull;
    x = (x | x << 8) & 0x100f00f00f00f00full;
    x = (x | x << 4) & 0x10c30c30c30c30c3ull;
    x = (x | x << 2) & 0x1249249249249249ull;
    return x;
}

// Augmented key of a leaf as the paper defines it: (key, index) concatenated.
int commonPrefix(const std::vector<uint64_t>& keys, uint32_t leafBits, uint32_t i, uint32_t j) {
    int n = 0;
    for (int b = int(leafBits) - 1; b >= 0; --b, ++n)
        if (((keys[i] >> b) & 1) != ((keys[j] >> b) & 1)) return n;
    for (int b = 31; b >= 0; --b, ++n)
        if (((i >> b) & 1) != ((j >> b) & 1)) return n;
    return n;
}

// Leaf keys as the rule says: the truncated code of each leaf's first primitive.
std::vector<uint64_t> leafKeys(const ref::Bvh& bvh, uint32_t mortonBits, uint32_t leafBits) {
    std::vector<uint64_t> keys;
    for (const auto& l : bvh.leaves) keys.push_back(bvh.mortonCodes[l.first] >> (mortonBits - leafBits));
    return keys;
}

// Top-down binary radix tree over the augmented keys: each range splits where its common prefix
// ends; internal nodes are numbered as in the paper (range [a,b] split at g: children g, g+1).
void expectKarrasTopology(const ref::Bvh& bvh, uint32_t mortonBits, uint32_t leafBits) {
    const auto keys = leafKeys(bvh, mortonBits, leafBits);
    const uint32_t L = uint32_t(keys.size());
    ASSERT_EQ(bvh.nodes.size(), L - 1);
    struct Range { uint32_t node, a, b; };
    std::vector<Range> todo{{0, 0, L - 1}};
    uint32_t checked = 0;
    while (!todo.empty()) {
        const Range r = todo.back(); todo.pop_back();
        const int prefix = commonPrefix(keys, leafBits, r.a, r.b);
        uint32_t g = r.a;
        while (commonPrefix(keys, leafBits, r.a, g + 1) > prefix) ++g;
        for (uint32_t k = g + 1; k <= r.b; ++k) ASSERT_EQ(commonPrefix(keys, leafBits, r.a, k), prefix);
        const uint32_t left = g == r.a ? (gpu::kLeafBit | g) : g;
        const uint32_t right = g + 1 == r.b ? (gpu::kLeafBit | (g + 1)) : g + 1;
        ASSERT_TRUE(bvh.nodes[r.node].left == left && bvh.nodes[r.node].right == right)
            << "node " << r.node << " range [" << r.a << "," << r.b << "]: " << bvh.nodes[r.node].left << "," << bvh.nodes[r.node].right;
        ++checked;
        if (g != r.a) todo.push_back({g, r.a, g});
        if (g + 1 != r.b) todo.push_back({g + 1, g + 1, r.b});
    }
    EXPECT_EQ(checked, L - 1);
}

double area(vec3 lo, vec3 hi) {
    const glm::dvec3 e = glm::dvec3(hi) - glm::dvec3(lo);
    return 2.0 * (e.x * e.y + e.y * e.z + e.z * e.x);
}

struct Bounds {
    vec3 lo{INFINITY}, hi{-INFINITY};
    void add(vec3 p) { lo = glm::min(lo, p); hi = glm::max(hi, p); }
    void add(const gpu::Triangle& t) { add(t.v0); add(t.v1); add(t.v2); }
};

// SAH of a top-down median split on the largest centroid axis, leaves of <= maxLeaf.
double medianSplitSah(const std::vector<gpu::Triangle>& tris, size_t maxLeaf) {
    std::vector<uint32_t> idx(tris.size());
    std::iota(idx.begin(), idx.end(), 0u);
    auto centroid = [&](uint32_t i) { return (tris[i].v0 + tris[i].v1 + tris[i].v2) / 3.0f; };
    double sum = 0.0;
    Bounds all; for (const auto& t : tris) all.add(t);
    std::function<void(size_t, size_t)> build = [&](size_t a, size_t b) {
        Bounds box, cb;
        for (size_t i = a; i < b; ++i) { box.add(tris[idx[i]]); cb.add(centroid(idx[i])); }
        if (b - a <= maxLeaf) { sum += area(box.lo, box.hi) * double(b - a); return; }
        sum += area(box.lo, box.hi);
        const vec3 e = cb.hi - cb.lo;
        const int axis = e.x >= e.y && e.x >= e.z ? 0 : (e.y >= e.z ? 1 : 2);
        const size_t m = (a + b) / 2;
        std::nth_element(idx.begin() + long(a), idx.begin() + long(m), idx.begin() + long(b),
                         [&](uint32_t p, uint32_t q) { return centroid(p)[axis] < centroid(q)[axis]; });
        build(a, m);
        build(m, b);
    };
    build(0, tris.size());
    return sum / area(all.lo, all.hi);
}

// SAH of any tree, computed here by walking it.
double walkSah(const ref::Bvh& bvh) {
    double sum = 0.0;
    std::vector<uint32_t> stack{bvh.root};
    while (!stack.empty()) {
        const uint32_t r = stack.back(); stack.pop_back();
        if (r & gpu::kLeafBit) { const auto& l = bvh.leaves[r & ~gpu::kLeafBit]; sum += area(l.bmin, l.bmax) * l.count; continue; }
        const auto& n = bvh.nodes[r];
        sum += area(glm::min(n.lmin, n.rmin), glm::max(n.lmax, n.rmax));
        stack.insert(stack.end(), {n.left, n.right});
    }
    return sum / area(bvh.boundsMin, bvh.boundsMax);
}

uint32_t ceilLog2(uint32_t x) { uint32_t d = 0; while ((1u << d) < x) ++d; return d; }

void expectSameHit(const ref::RefHit& a, const ref::RefHit& b, const char* what, size_t i) {
    ASSERT_EQ(a.prim, b.prim) << what << " ray " << i;
    ASSERT_TRUE(a.prim == gpu::kInvalid || (a.t == b.t && a.u == b.u && a.v == b.v))
        << what << " ray " << i << ": t " << a.t << " vs " << b.t << ", u " << a.u << " vs " << b.u << ", v " << a.v << " vs " << b.v;
}

} // namespace

TEST(Morton, InterleaveMatchesHandComputedCodes) {
    // Bounds [0,1024] on every axis, 10 bits: scale 1, q = floor(c).
    const vec3 lo(0.0f), ext(1024.0f);
    // q = (5, 3, 6) = (101, 011, 110): triplets (x,y,z) per bit k: k0 (1,1,0)=6, k1 (0,1,1)=3, k2 (1,0,1)=5.
    EXPECT_EQ(ref::mortonCode(vec3(5.5f, 3.25f, 6.9f), lo, ext, 30), 6u + (3u << 3) + (5u << 6)); // 350
    EXPECT_EQ(ref::mortonCode(vec3(0.0f), lo, ext, 30), 0u);
    EXPECT_EQ(ref::mortonCode(vec3(1024.0f), lo, ext, 30), (1ull << 30) - 1); // clamped to 1023
    EXPECT_EQ(ref::mortonCode(vec3(512.0f, 512.0f, 1.0f), lo, ext, 30), (1ull << 29) | (1ull << 28) | 1u); // x, y top; z bit 0
    // Quantisation against the bounds: [-1,1] at 10 bits, the midpoint is cell 512.
    EXPECT_EQ(ref::mortonCode(vec3(0.0f, -1.0f, -1.0f), vec3(-1.0f), vec3(2.0f), 30), 1ull << 29);
    // A zero extent (or one below 2^-100) quantises that axis to 0; here qy = 1, qz = 3.
    EXPECT_EQ(ref::mortonCode(vec3(7.0f, 1.0f, 3.0f), lo, vec3(0.0f, 1024.0f, 1024.0f), 30), (1u << 1) | (1u << 0) | (1u << 3));
    EXPECT_EQ(ref::mortonCode(vec3(1e-31f, 1.0f, 3.0f), lo, vec3(2e-31f, 1024.0f, 1024.0f), 30), (1u << 1) | (1u << 0) | (1u << 3));
    // 21 bits per axis: [0, 2^21], top bits land on 62, 61, 60; all-max is 2^63-1.
    const vec3 ext21(2097152.0f);
    EXPECT_EQ(ref::mortonCode(vec3(1048576.0f, 0.0f, 0.0f), lo, ext21, 63), 1ull << 62);
    EXPECT_EQ(ref::mortonCode(vec3(0.0f, 1048576.0f, 1048576.0f), lo, ext21, 63), (1ull << 61) | (1ull << 60));
    EXPECT_EQ(ref::mortonCode(vec3(2097152.0f), lo, ext21, 63), (1ull << 63) - 1);
    EXPECT_EQ(ref::mortonCode(vec3(3.0f, 0.0f, 0.0f), lo, ext21, 63), (1u << 2) | (1u << 5));
}

TEST(Morton, BuildCodesAndOrderFollowTheRules) {
    for (uint32_t bits : {30u, 63u}) {
        const auto tris = randomSoup(7, 3000);
        const uint32_t b = bits / 3;
        std::vector<vec3> c;
        for (const auto& t : tris) c.push_back(((t.v0 + t.v1) + t.v2) * (1.0f / 3.0f));
        Bounds cb; for (const auto& p : c) cb.add(p);
        const vec3 ext = cb.hi - cb.lo;
        std::vector<std::pair<uint64_t, uint32_t>> expected;
        for (uint32_t i = 0; i < tris.size(); ++i) {
            uint64_t code = 0;
            for (int a = 0; a < 3; ++a) {
                const float f = (c[i][a] - cb.lo[a]) * (float(1u << b) / ext[a]);
                const uint64_t q = std::min<uint64_t>(uint64_t(std::floor(f)), (1u << b) - 1);
                code |= spread21(q) << (2 - a);
            }
            expected.push_back({code, i});
        }
        std::stable_sort(expected.begin(), expected.end(), [](auto& x, auto& y) { return x.first < y.first; });
        const auto bvh = ref::buildLbvh(tris, {bits, bits, 4});
        ASSERT_EQ(bvh.mortonCodes.size(), tris.size());
        for (size_t i = 0; i < tris.size(); ++i) {
            ASSERT_EQ(bvh.mortonCodes[i], expected[i].first) << i;
            ASSERT_EQ(bvh.primIndices[i], expected[i].second) << i;
        }
    }
}

TEST(Lbvh, RandomSoupsAreValidAndFollowKarras) {
    for (uint32_t seed = 1; seed <= 4; ++seed)
        for (size_t n : {1, 2, 3, 17, 500, 5000})
            for (const ref::LbvhOptions o : {ref::LbvhOptions{30, 30, 4}, ref::LbvhOptions{63, 63, 1},
                                             ref::LbvhOptions{63, 12, 8}, ref::LbvhOptions{30, 6, 3}}) {
                if (n == 5000 && seed > 2) continue;
                const auto tris = randomSoup(seed, n);
                const auto bvh = ref::buildLbvh(tris, o);
                SCOPED_TRACE(testing::Message() << seed << " " << n << " " << o.mortonBits << "/" << o.leafBits << "/" << o.maxLeafSize);
                ASSERT_EQ(ref::validateBvh(bvh, tris), "");
                EXPECT_LE(ref::bvhStats(bvh).maxLeafSize, o.maxLeafSize);
                if (bvh.leaves.size() > 1) expectKarrasTopology(bvh, o.mortonBits, o.leafBits);
            }
}

TEST(Lbvh, EmptyOneAndTwoTriangles) {
    const auto empty = ref::buildLbvh({}, {});
    EXPECT_EQ(empty.root, gpu::kInvalid);
    EXPECT_TRUE(empty.nodes.empty() && empty.leaves.empty() && empty.primIndices.empty() && empty.leafParent.empty());
    EXPECT_EQ(ref::validateBvh(empty, {}), "");
    const auto es = ref::bvhStats(empty); EXPECT_TRUE(es.nodes + es.leaves + es.depth + es.maxLeafSize == 0 && es.sahCost == 0.0);
    EXPECT_EQ(ref::closestHitBvh(empty, {}, ray(vec3(0), vec3(1, 0, 0))).prim, gpu::kInvalid);

    const std::vector<gpu::Triangle> one{tri(vec3(0, 0, 0), vec3(1, 0, 0), vec3(0, 2, -1))};
    const auto b1 = ref::buildLbvh(one, {});
    EXPECT_EQ(b1.root, gpu::kLeafBit | 0u);
    EXPECT_TRUE(b1.nodes.empty() && b1.leaves.size() == 1 && b1.leafParent == std::vector<uint32_t>{gpu::kInvalid});
    EXPECT_TRUE(b1.boundsMin == vec3(0, 0, -1) && b1.boundsMax == vec3(1, 2, 0));
    EXPECT_EQ(ref::validateBvh(b1, one), "");
    EXPECT_EQ(ref::bvhStats(b1).depth, 0u);
    EXPECT_DOUBLE_EQ(ref::bvhStats(b1).sahCost, 1.0);
    EXPECT_EQ(ref::closestHitBvh(b1, one, ray(vec3(0.1f, 0.1f, 5), vec3(0, 0, -1))).prim, 0u);

    // Triangle 1 sits at lower x: it sorts first and becomes the left leaf.
    const std::vector<gpu::Triangle> two{tri(vec3(10, 0, 0), vec3(11, 0, 0), vec3(10, 1, 0)),
                                         tri(vec3(0, 0, 0), vec3(1, 0, 0), vec3(0, 1, 0))};
    const auto b2 = ref::buildLbvh(two, {});
    ASSERT_EQ(ref::validateBvh(b2, two), "");
    ASSERT_EQ(b2.nodes.size(), 1u);
    EXPECT_EQ(b2.root, 0u);
    EXPECT_EQ(b2.primIndices, (std::vector<uint32_t>{1, 0}));
    EXPECT_TRUE(b2.nodes[0].left == (gpu::kLeafBit | 0u) && b2.nodes[0].right == (gpu::kLeafBit | 1u));
    EXPECT_EQ(b2.nodes[0].parent, gpu::kInvalid);
    EXPECT_EQ(b2.leafParent, (std::vector<uint32_t>{0, 0}));
    EXPECT_TRUE(b2.nodes[0].lmin == vec3(0, 0, 0) && b2.nodes[0].lmax == vec3(1, 1, 0));
    EXPECT_TRUE(b2.nodes[0].rmin == vec3(10, 0, 0) && b2.nodes[0].rmax == vec3(11, 1, 0));
    // Stats by hand: leaf areas 2*(1*1) each, root box [0,11]x[0,1]x{0} area 22: (22+2+2)/22.
    const auto s2 = ref::bvhStats(b2);
    EXPECT_EQ(s2.nodes, 1u); EXPECT_EQ(s2.leaves, 2u); EXPECT_EQ(s2.depth, 1u); EXPECT_EQ(s2.maxLeafSize, 1u);
    EXPECT_DOUBLE_EQ(s2.sahCost, 26.0 / 22.0);

    // Two identical triangles share a code: one leaf of two.
    const std::vector<gpu::Triangle> same{two[0], two[0]}; const auto bs = ref::buildLbvh(same, {});
    EXPECT_EQ(bs.root, gpu::kLeafBit | 0u);
    EXPECT_TRUE(bs.leaves.size() == 1 && bs.leaves[0].count == 2);
    EXPECT_EQ(ref::validateBvh(bs, same), "");
}

TEST(Lbvh, DuplicatesChunkAndBalance) {
    // 1000 identical triangles: one run of equal keys, cut into chunks from its start; the index
    // bits of delta make a radix tree over 0..L-1, whose depth is ceil(log2 L).
    const std::vector<gpu::Triangle> tris(1000, tri(vec3(1, 2, 3), vec3(2, 2, 3), vec3(1, 4, 3)));
    for (uint32_t maxLeaf : {1u, 4u, 7u}) {
        const auto bvh = ref::buildLbvh(tris, {63, 63, maxLeaf});
        ASSERT_EQ(ref::validateBvh(bvh, tris), "");
        const uint32_t L = (1000 + maxLeaf - 1) / maxLeaf;
        ASSERT_EQ(bvh.leaves.size(), L);
        for (uint32_t k = 0; k + 1 < L; ++k) EXPECT_EQ(bvh.leaves[k].count, maxLeaf);
        EXPECT_EQ(bvh.leaves.back().count, 1000 - maxLeaf * (L - 1));
        for (uint32_t i = 0; i < 1000; ++i) ASSERT_EQ(bvh.primIndices[i], i);
        EXPECT_EQ(ref::bvhStats(bvh).depth, ceilLog2(L));
        expectKarrasTopology(bvh, 63, 63);
    }
}

TEST(Lbvh, DuplicateRunsAmongDistinctKeys) {
    // Runs of equal full-width keys next to keys that differ only in their last bits: 16 cells
    // (0, 0, z) of the [0,1024]^3 grid (codes = z's bits spread, long shared prefixes), each 24
    // times with scattered indices. The index tie-break must rank below every real key bit (the
    // leafBits offset in delta); if it did not, a run's index split would rank above the split
    // between neighbouring cells and the tree would differ from the radix tree.
    std::vector<gpu::Triangle> tris{point(vec3(0.0f)), point(vec3(1024.0f))};
    for (int copy = 0; copy < 24; ++copy)
        for (int z = 0; z < 16; ++z) tris.push_back(point(vec3(0.5f, 0.5f, float(z) + 0.5f)));
    for (const auto& o : {ref::LbvhOptions{30, 30, 1}, ref::LbvhOptions{30, 30, 3}, ref::LbvhOptions{63, 63, 2}}) {
        const auto bvh = ref::buildLbvh(tris, o);
        ASSERT_EQ(ref::validateBvh(bvh, tris), "");
        expectKarrasTopology(bvh, o.mortonBits, o.leafBits);
    }
}

TEST(Lbvh, AllCentroidsEqual) {
    // 1e5 different triangles around one centroid: (C+a) + (C-a) + C is exact for these dyadic
    // values, so every centroid is the same float and every code is 0.
    std::mt19937 rng(3); std::uniform_int_distribution<int> k(-1000, 1000);
    const vec3 C(4.0f, -2.0f, 8.0f);
    std::vector<gpu::Triangle> tris;
    for (int i = 0; i < 100000; ++i) { const vec3 a = draw3(k, rng) / 1024.0f; tris.push_back(tri(C + a, C - a, C)); }
    const auto bvh = ref::buildLbvh(tris, {30, 30, 4});
    ASSERT_EQ(ref::validateBvh(bvh, tris), "");
    EXPECT_EQ(std::count(bvh.mortonCodes.begin(), bvh.mortonCodes.end(), 0u), 100000);
    EXPECT_EQ(bvh.leaves.size(), 25000u);
    EXPECT_EQ(ref::bvhStats(bvh).depth, ceilLog2(25000));
    expectKarrasTopology(bvh, 30, 30);
}

TEST(Lbvh, DegenerateTrianglesBuildAndNeverHit) {
    auto tris = randomSoup(11, 800);
    std::mt19937 rng(5); std::uniform_real_distribution<float> u(0.0f, 1.0f);
    std::vector<gpu::Triangle> degenerate;
    for (int i = 0; i < 300; ++i) {
        const vec3 p = draw3(u, rng), q = draw3(u, rng); // a point, a repeated vertex, an exact axis line
        degenerate.push_back(i % 3 == 0 ? point(p) : i % 3 == 1 ? tri(p, q, p) : tri(p, p + vec3(q.x, 0, 0), p + vec3(2 * q.x, 0, 0)));
    }
    tris.insert(tris.end(), degenerate.begin(), degenerate.end());
    EXPECT_EQ(ref::validateBvh(ref::buildLbvh(tris, {}), tris), "");
    // Only degenerate triangles: rays straight through their points never hit.
    const auto dbvh = ref::buildLbvh(degenerate, {});
    ASSERT_EQ(ref::validateBvh(dbvh, degenerate), "");
    for (const auto& t : degenerate) {
        const gpu::Ray r = ray(t.v0 - vec3(0, 0, 1), vec3(0, 0, 1));
        EXPECT_EQ(ref::closestHit(degenerate, r, 1e-3).prim, gpu::kInvalid);
        EXPECT_EQ(ref::closestHitBvh(dbvh, degenerate, r, 1e-3).prim, gpu::kInvalid);
    }
    // A single line triangle: zero-area scene box, cost defined as the triangle count.
    const std::vector<gpu::Triangle> line{tri(vec3(0), vec3(1, 0, 0), vec3(2, 0, 0))};
    EXPECT_EQ(ref::bvhStats(ref::buildLbvh(line, {})).sahCost, 1.0);
}

TEST(Lbvh, LeafBitsGroupByTruncatedKey) {
    // Two corner points fix the centroid bounds to [0,1024]^3 (scale 1 at 10 bits). leafBits 3
    // keeps each axis' top bit: key = (x>=512)<<2 | (y>=512)<<1 | (z>=512).
    const std::vector<vec3> p{{0, 0, 0}, {1024, 1024, 1024}, {10.5f, 20.5f, 30.5f}, {100.5f, 5.5f, 200.5f},
                              {500.5f, 500.5f, 500.5f}, {0.5f, 0.5f, 0.5f}, {300.5f, 1.5f, 2.5f},
                              {600.5f, 10.5f, 700.5f}, {1000.5f, 100.5f, 512.5f}, {5.5f, 600.5f, 600.5f}, {900.5f, 900.5f, 900.5f}};
    std::vector<gpu::Triangle> tris; for (const vec3& c : p) tris.push_back(point(c));
    auto octant = [&](uint32_t i) { return (p[i].x >= 512) * 4 + (p[i].y >= 512) * 2 + (p[i].z >= 512); };
    auto code = [&](uint32_t i) {
        const glm::uvec3 q = glm::min(glm::uvec3(glm::floor(p[i])), glm::uvec3(1023));
        return (spread21(q.x) << 2) | (spread21(q.y) << 1) | spread21(q.z);
    };
    const auto bvh = ref::buildLbvh(tris, {30, 3, 3}); // expected: per octant, (code, index) order, chunks of 3
    ASSERT_EQ(ref::validateBvh(bvh, tris), "");
    std::map<uint32_t, std::vector<uint32_t>> groups;
    for (uint32_t i = 0; i < p.size(); ++i) groups[octant(i)].push_back(i);
    std::vector<std::vector<uint32_t>> expected;
    for (auto& [key, members] : groups) {
        std::stable_sort(members.begin(), members.end(), [&](uint32_t a, uint32_t b) { return code(a) < code(b); });
        for (size_t s = 0; s < members.size(); s += 3)
            expected.emplace_back(members.begin() + long(s), members.begin() + long(std::min(s + 3, members.size())));
    }
    ASSERT_EQ(expected.size(), 5u); // octant 0: 6 -> 3+3, octant 3: 1, octant 5: 2, octant 7: 2
    ASSERT_EQ(bvh.leaves.size(), 5u);
    for (size_t k = 0; k < expected.size(); ++k) {
        const auto& l = bvh.leaves[k];
        const std::vector<uint32_t> got(bvh.primIndices.begin() + l.first, bvh.primIndices.begin() + l.first + l.count);
        EXPECT_EQ(got, expected[k]) << "leaf " << k;
    }
    expectKarrasTopology(bvh, 30, 3);
    // Full 30-bit keys: only points 0 and 5 share a cell (0,0,0), so 10 leaves.
    const auto full = ref::buildLbvh(tris, {30, 30, 3});
    ASSERT_EQ(full.leaves.size(), 10u);
    EXPECT_TRUE(full.leaves[0].count == 2 && full.primIndices[0] == 0 && full.primIndices[1] == 5);
    // leafBits is clamped to [1, mortonBits]: 0 behaves as 1, 99 as 30.
    EXPECT_EQ(ref::buildLbvh(tris, {30, 0, 3}).leaves.size(), ref::buildLbvh(tris, {30, 1, 3}).leaves.size());
    EXPECT_EQ(ref::buildLbvh(tris, {30, 99, 3}).leaves.size(), 10u);
}

TEST(Lbvh, SahIsCloseToAMedianSplit) {
    // A build with a broken delta or code can still be valid but far worse; a median split with
    // the same leaf size is a simple, independent yardstick. Measured here: 0.96-1.05 of it
    // (a build that ignores the codes, index order only, gives ~27x).
    for (uint32_t seed : {21u, 22u, 23u}) {
        const auto tris = randomSoup(seed, 4000, 0.02f);
        const double median1 = medianSplitSah(tris, 1), median4 = medianSplitSah(tris, 4);
        for (const ref::LbvhOptions o : {ref::LbvhOptions{30, 30, 1}, {63, 63, 1}, {63, 9, 1}, {30, 9, 4}}) {
            const auto bvh = ref::buildLbvh(tris, o);
            const double sah = ref::bvhStats(bvh).sahCost;
            const double median = o.maxLeafSize == 1 ? median1 : median4;
            EXPECT_NEAR(sah, walkSah(bvh), 1e-9 * sah);
            EXPECT_LT(sah, 1.25 * median) << "seed " << seed << " bits " << o.mortonBits << "/" << o.leafBits << " median " << median;
            EXPECT_GT(sah, 0.5 * median);
        }
    }
}

TEST(Lbvh, HugeGroundPlaneWithTinyObject) {
    std::vector<gpu::Triangle> tris{tri(vec3(-1e4f, 0, -1e4f), vec3(1e4f, 0, -1e4f), vec3(1e4f, 0, 1e4f)),
                                    tri(vec3(-1e4f, 0, -1e4f), vec3(1e4f, 0, 1e4f), vec3(-1e4f, 0, 1e4f))};
    for (auto t : randomSoup(9, 500, 0.01f)) {
        for (vec3* v : {&t.v0, &t.v1, &t.v2}) *v = *v * 0.1f + vec3(3.0f, 0.02f, -2.0f);
        tris.push_back(t);
    }
    std::mt19937 rng(4); std::uniform_real_distribution<float> u(-1.0f, 1.0f);
    uint32_t leaves[2] = {0, 0};
    for (uint32_t bits : {30u, 63u}) {
        const auto bvh = ref::buildLbvh(tris, {bits, bits, 4});
        ASSERT_EQ(ref::validateBvh(bvh, tris), "") << bits;
        leaves[bits == 63] = ref::bvhStats(bvh).leaves;
        for (int i = 0; i < 2000; ++i) {
            const vec3 o = vec3(3.05f, 1.0f, -1.95f) + draw3(u, rng);
            const vec3 target = vec3(3.05f, 0.07f, -1.95f) + 0.05f * draw3(u, rng);
            const gpu::Ray r = ray(o, target - o);
            ASSERT_NO_FATAL_FAILURE(expectSameHit(ref::closestHitBvh(bvh, tris, r), ref::closestHit(tris, r), "ground", size_t(i)));
        }
    }
    // 30-bit cells are ~20 units wide in x and z: the 0.1-unit object shares a few cells and its
    // triangles group into leaves; 63-bit cells (~0.01) separate almost all of them.
    EXPECT_LT(leaves[0], leaves[1]);
    EXPECT_GE(leaves[1], 450u);
}

TEST(Validate, CatchesBrokenTrees) {
    const auto tris = randomSoup(31, 300);
    const auto good = ref::buildLbvh(tris, {30, 30, 2});
    ASSERT_EQ(ref::validateBvh(good, tris), "");
    const uint32_t inner = good.nodes[0].left & gpu::kLeafBit ? good.nodes[0].right : good.nodes[0].left;
    ASSERT_TRUE(good.nodes.size() >= 3 && !(inner & gpu::kLeafBit));
    const std::vector<std::pair<const char*, std::function<void(ref::Bvh&)>>> breaks{
        {"duplicate prim", [](ref::Bvh& b) { b.primIndices[1] = b.primIndices[0]; }},
        {"leaf overlaps next", [](ref::Bvh& b) { b.leaves[0].count += 1; }},
        {"empty leaf", [](ref::Bvh& b) { b.leaves[0].count = 0; }},
        {"code order", [](ref::Bvh& b) { std::swap(b.mortonCodes[0], b.mortonCodes.back()); }},
        {"child box too big", [](ref::Bvh& b) { b.nodes[3].lmin.x -= 1.0f; }},
        {"child box too small", [](ref::Bvh& b) { b.nodes[3].rmax.y = b.nodes[3].rmin.y; }},
        {"leaf box shrunk", [](ref::Bvh& b) { b.leaves[5].bmax.z -= 0.001f; }},
        {"shared child", [](ref::Bvh& b) { b.nodes[0].right = b.nodes[0].left; }},
        {"cycle", [inner](ref::Bvh& b) { (b.nodes[inner].left & gpu::kLeafBit ? b.nodes[inner].right : b.nodes[inner].left) = 0; }},
        {"node parent", [inner](ref::Bvh& b) { b.nodes[inner].parent = inner; }},
        {"leaf parent", [](ref::Bvh& b) { b.leafParent[2] ^= 1; }},
        {"root parent", [](ref::Bvh& b) { b.nodes[0].parent = 1; }},
        {"out of range", [](ref::Bvh& b) { b.nodes[1].left = gpu::kLeafBit | uint32_t(b.leaves.size()); }},
        {"scene bounds", [](ref::Bvh& b) { b.boundsMax.x += 1.0f; }},
        {"missing node", [](ref::Bvh& b) { b.nodes.pop_back(); }},
        {"NaN box", [](ref::Bvh& b) { b.nodes[2].lmin.x = NAN; }},
    };
    for (const auto& [name, mutate] : breaks) { ref::Bvh bad = good; mutate(bad); EXPECT_NE(ref::validateBvh(bad, tris), "") << name; }
    EXPECT_NE(ref::validateBvh(good, randomSoup(32, 300)), "") << "other triangles";
}

TEST(Rays, SingleTriangleByHand) {
    const auto t = tri(vec3(0, 0, 0), vec3(1, 0, 0), vec3(0, 1, 0));
    ref::RefHit h;
    ASSERT_TRUE(ref::intersectTriangle(t, ray(vec3(0.25f, 0.5f, 2), vec3(0, 0, -1)), 0.0, h));
    EXPECT_DOUBLE_EQ(h.t, 2.0); EXPECT_DOUBLE_EQ(h.u, 0.25); EXPECT_DOUBLE_EQ(h.v, 0.5);
    EXPECT_TRUE(ref::intersectTriangle(t, ray(vec3(0.25f, 0.5f, 2), vec3(0, 0, -4)), 0.0, h) && h.t == 0.5); // t in units of dir
    ASSERT_TRUE(ref::intersectTriangle(t, ray(vec3(0.5f, 0.25f, -3), vec3(0, 0, 1)), 0.0, h)); // back side
    EXPECT_DOUBLE_EQ(h.t, 3.0); EXPECT_DOUBLE_EQ(h.u, 0.5); EXPECT_DOUBLE_EQ(h.v, 0.25);
    // Slanted: from (0,0,1) towards (0.2,0.3,0) hits at t = 1 with (u, v) = (0.2, 0.3).
    ASSERT_TRUE(ref::intersectTriangle(t, ray(vec3(0, 0, 1), vec3(0.2f, 0.3f, -1)), 0.0, h));
    EXPECT_NEAR(h.t, 1.0, 1e-15); EXPECT_NEAR(h.u, double(0.2f), 1e-15); EXPECT_NEAR(h.v, double(0.3f), 1e-15);
    // t interval (tmin, tmax]: t == tmax hits, t == tmin does not.
    EXPECT_TRUE(ref::intersectTriangle(t, ray(vec3(0.25f, 0.5f, 2), vec3(0, 0, -1), 0.0f, 2.0f), 0.0, h));
    EXPECT_FALSE(ref::intersectTriangle(t, ray(vec3(0.25f, 0.5f, 2), vec3(0, 0, -1), 2.0f, 5.0f), 0.0, h));
    EXPECT_FALSE(ref::intersectTriangle(t, ray(vec3(0.25f, 0.5f, 2), vec3(0, 0, -1), 0.0f, 1.5f), 0.0, h));
    EXPECT_FALSE(ref::intersectTriangle(t, ray(vec3(0.25f, 0.5f, 2), vec3(0, 0, 1)), 0.0, h)); // behind
    EXPECT_FALSE(ref::intersectTriangle(t, ray(vec3(0.25f, 0.5f, 2), vec3(1, 0, 0)), 0.0, h)); // parallel
    EXPECT_FALSE(ref::intersectTriangle(t, ray(vec3(0.25f, 0.5f, 2), vec3(0, 0, 0)), 0.0, h)); // no direction
    // Margins at the edge v = 0 (point (0.5, -0.001)) and u + v = 1 (point (0.6, 0.4005)).
    const auto below = ray(vec3(0.5f, -0.001f, 1), vec3(0, 0, -1)), inside = ray(vec3(0.5f, 0.005f, 1), vec3(0, 0, -1));
    const auto diag = ray(vec3(0.6f, 0.4005f, 1), vec3(0, 0, -1));
    EXPECT_FALSE(ref::intersectTriangle(t, below, 0.0, h));
    EXPECT_TRUE(ref::intersectTriangle(t, below, 0.01, h) && std::abs(h.v + 0.001) < 1e-9);
    EXPECT_TRUE(ref::intersectTriangle(t, inside, 0.0, h));
    EXPECT_FALSE(ref::intersectTriangle(t, inside, -0.01, h));
    EXPECT_FALSE(ref::intersectTriangle(t, diag, 0.0, h));
    EXPECT_TRUE(ref::intersectTriangle(t, diag, 0.001, h));
    // Degenerate triangles never hit, even straight through them with a margin.
    EXPECT_FALSE(ref::intersectTriangle(tri(vec3(0), vec3(1, 0, 0), vec3(2, 0, 0)), ray(vec3(0.5f, 0, 1), vec3(0, 0, -1)), 0.1, h));
    EXPECT_FALSE(ref::intersectTriangle(point(vec3(0)), ray(vec3(0, 0, 1), vec3(0, 0, -1)), 0.1, h));
}

TEST(Rays, ClosestPicksNearestAndLowestIndexOnTies) {
    const auto far = tri(vec3(-1, -1, 0), vec3(1, -1, 0), vec3(0, 1, 0));
    auto near = far;
    for (vec3* v : {&near.v0, &near.v1, &near.v2}) v->z = 1.0f;
    const std::vector<gpu::Triangle> tris{far, near, far, near};
    const auto bvh = ref::buildLbvh(tris, {30, 30, 1});
    const gpu::Ray r = ray(vec3(0, 0, 5), vec3(0, 0, -1));
    const auto h = ref::closestHit(tris, r);
    EXPECT_TRUE(h.prim == 1 && h.t == 4.0);
    ASSERT_NO_FATAL_FAILURE(expectSameHit(ref::closestHitBvh(bvh, tris, r), h, "tie", 0));
    EXPECT_EQ(ref::closestHit(tris, ray(vec3(0, 0, 5), vec3(0, 0, -1), 0.0f, 4.5f)).prim, 1u);
    EXPECT_EQ(ref::closestHit(tris, ray(vec3(0, 0, 5), vec3(0, 0, -1), 4.5f)).prim, 0u);
    EXPECT_FALSE(ref::anyHit(tris, ray(vec3(0, 0, 5), vec3(0, 0, -1), 0.0f, 3.5f)));
    EXPECT_TRUE(ref::anyHit(tris, ray(vec3(0, 0, 5), vec3(0, 0, -1), 0.0f, 4.0f)));
}

TEST(Rays, BvhQueriesEqualBruteForceOnASoup) {
    auto tris = randomSoup(41, 2000);
    for (uint32_t i = 0; i < 60; ++i) { const gpu::Triangle copy = tris[i * 31]; tris.push_back(copy); } // exact t ties
    std::mt19937 rng(42);
    std::uniform_real_distribution<float> u(-0.5f, 1.5f), s(-1.0f, 1.0f), len(0.1f, 2.0f), in(0.0f, 1.0f);
    std::vector<gpu::Ray> rays;
    for (int i = 0; i < 20000; ++i) {
        const vec3 o = draw3(u, rng);
        vec3 d = i % 4 == 3 ? draw3(s, rng) : draw3(in, rng) - o; // most aim into the soup
        if (i % 10 == 0) d[i % 3] = 0.0f;              // axis-parallel planes
        if (i % 30 == 0) d[(i + 1) % 3] = 0.0f;
        if (d == vec3(0)) d.x = 1.0f;
        rays.push_back(ray(o, d, 0.0f, i % 4 == 0 ? len(rng) : INFINITY));
    }
    size_t queries = 0, hits = 0, ties = 0;
    for (const auto& o : {ref::LbvhOptions{30, 30, 4}, ref::LbvhOptions{63, 12, 8}}) {
        const auto bvh = ref::buildLbvh(tris, o);
        ASSERT_EQ(ref::validateBvh(bvh, tris), "");
        for (size_t i = 0; i < rays.size(); ++i) {
            const double margin = i % 5 == 1 ? 1e-3 : i % 5 == 2 ? -1e-3 : 0.0;
            if (margin != 0.0 && i % 2) continue; // margins on a subset keeps the test quick
            const auto brute = ref::closestHit(tris, rays[i], margin);
            ++queries;
            ASSERT_NO_FATAL_FAILURE(expectSameHit(ref::closestHitBvh(bvh, tris, rays[i], margin), brute, "closest", i));
            const bool any = ref::anyHit(tris, rays[i], margin);
            ASSERT_EQ(ref::anyHitBvh(bvh, tris, rays[i], margin), any) << "any ray " << i;
            ASSERT_EQ(brute.prim != gpu::kInvalid, any) << i;
            hits += any;
            if (any) { ASSERT_LT(brute.prim, 2000u) << i; } // a duplicate never wins: its original ties lower
            if (any && brute.prim < 60 * 31 && brute.prim % 31 == 0) { // its duplicate 2000 + prim/31 ties
                ref::RefHit dup;
                ASSERT_TRUE(ref::intersectTriangle(tris[2000 + brute.prim / 31], rays[i], margin, dup) && dup.t == brute.t);
                ++ties;
            }
        }
    }
    EXPECT_GT(hits, queries / 3);
    EXPECT_GT(ties, 20u);
}

TEST(Rays, BvhKeepsHitsOnBoxFacesAndInMargins) {
    // Rays aimed at vertices (box faces and corners) and at points outside an edge or a corner
    // but within the margin (outside the leaf box): brute force hits them, so the padded box tests
    // must not lose them. The margin also absorbs the float rounding of the aim (dir = target - o).
    const auto tris = randomSoup(51, 300);
    const auto bvh = ref::buildLbvh(tris, {30, 30, 1});
    std::mt19937 rng(52); std::uniform_real_distribution<float> u(-1.0f, 2.0f), w(0.2f, 0.6f);
    for (size_t k = 0; k < tris.size(); ++k) {
        const auto& t = tris[k];
        const vec3 e1 = t.v1 - t.v0, e2 = t.v2 - t.v0;
        const std::pair<vec3, double> targets[] = {{t.v0, 1e-3}, {t.v1, 1e-3}, {t.v2, 1e-3},
                                                   {t.v0 - 0.0005f * e1 + w(rng) * e2, 1e-3},
                                                   {t.v0 - 0.0004f * (e1 + e2), 1e-3}, {t.v1 + 0.0004f * (e1 - e2), 1e-3}};
        for (const auto& [target, margin] : targets) {
            const vec3 o = draw3(u, rng);
            const gpu::Ray r = ray(o, target - o);
            const auto brute = ref::closestHit(tris, r, margin);
            ASSERT_NE(brute.prim, gpu::kInvalid) << "triangle " << k << " margin " << margin;
            ASSERT_NO_FATAL_FAILURE(expectSameHit(ref::closestHitBvh(bvh, tris, r, margin), brute, "boundary", k));
            ASSERT_TRUE(ref::anyHitBvh(bvh, tris, r, margin)) << "triangle " << k;
        }
    }
}

TEST(Rays, InsideAClosedBoxEveryRayHitsItsWall) {
    // Cube [-1,1]^3, 8x8 quads per face. From inside, the exit distance is analytic.
    std::vector<gpu::Triangle> tris;
    const int n = 8;
    for (int axis = 0; axis < 3; ++axis)
        for (float side : {-1.0f, 1.0f})
            for (int i = 0; i < n; ++i)
                for (int j = 0; j < n; ++j) {
                    auto corner = [&](int a, int b) {
                        vec3 p;
                        p[axis] = side, p[(axis + 1) % 3] = -1.0f + 2.0f * float(a) / n;
                        p[(axis + 2) % 3] = -1.0f + 2.0f * float(b) / n;
                        return p;
                    };
                    tris.push_back(tri(corner(i, j), corner(i + 1, j), corner(i + 1, j + 1)));
                    tris.push_back(tri(corner(i, j), corner(i + 1, j + 1), corner(i, j + 1)));
                }
    const auto bvh = ref::buildLbvh(tris, {});
    ASSERT_EQ(ref::validateBvh(bvh, tris), "");
    std::mt19937 rng(8); std::uniform_real_distribution<float> u(-0.9f, 0.9f), s(-1.0f, 1.0f);
    for (int i = 0; i < 5000; ++i) {
        const vec3 o = draw3(u, rng);
        vec3 d = draw3(s, rng);
        if (i % 7 == 0) d[i % 3] = 0.0f;
        if (d == vec3(0)) d.z = 1.0f;
        double expected = INFINITY;
        for (int a = 0; a < 3; ++a)
            if (d[a] != 0.0f) expected = std::min(expected, ((d[a] > 0 ? 1.0 : -1.0) - o[a]) / double(d[a]));
        const gpu::Ray r = ray(o, d);
        for (double margin : {0.0, 1e-9}) {
            const auto brute = ref::closestHit(tris, r, margin);
            ASSERT_NO_FATAL_FAILURE(expectSameHit(ref::closestHitBvh(bvh, tris, r, margin), brute, "box", size_t(i)));
            ASSERT_EQ(ref::anyHitBvh(bvh, tris, r, margin), ref::anyHit(tris, r, margin)) << i;
            if (margin > 0.0) {
                ASSERT_NE(brute.prim, gpu::kInvalid) << "ray " << i << " escaped the closed box";
                EXPECT_NEAR(brute.t, expected, 1e-9 * (1.0 + expected)) << i;
            }
        }
    }
}

// ---- the binned SAH tree (engine/reference/cpu_sah.h) ------------------------------------------

TEST(Sah, RandomSoupsAreValidTreesWithSmallLeaves) {
    for (uint32_t seed = 1; seed <= 3; ++seed)
        for (size_t n : {1, 2, 3, 17, 500, 5000}) {
            const auto tris = randomSoup(seed, n);
            for (uint32_t leaf : {1u, 4u}) {
                const auto bvh = ref::buildBinnedSah(tris, {16, leaf});
                SCOPED_TRACE(testing::Message() << seed << " " << n << " leaf " << leaf);
                ASSERT_EQ(ref::validateBvh(bvh, tris), "");
                EXPECT_LE(ref::bvhStats(bvh).maxLeafSize, leaf);
                EXPECT_NEAR(ref::bvhStats(bvh).sahCost, walkSah(bvh), 1e-9 * ref::bvhStats(bvh).sahCost);
            }
        }
    EXPECT_EQ(ref::buildBinnedSah({}).root, gpu::kInvalid);
}

// The point of the SAH tree: cheaper than the LBVH by its own measure on soups of small and of
// long, thin triangles (the LBVH orders centroids only; slivers span many Morton cells), and
// about as cheap as the median split on an even soup.
TEST(Sah, CheaperThanTheLbvhAndTheMedianSplit) {
    for (uint32_t seed : {21u, 22u}) {
        auto soup = randomSoup(seed, 4000, 0.02f);
        std::vector<gpu::Triangle> slivers = soup;
        std::mt19937 rng(seed);
        std::uniform_real_distribution<float> u(-1.0f, 1.0f);
        for (auto& t : slivers) t.v1 = t.v0 + vec3(u(rng), u(rng), u(rng)) * 0.8f; // one long edge
        for (const auto* tris : {&soup, &slivers}) {
            const double lbvh = ref::bvhStats(ref::buildLbvh(*tris, {30, 30, 4})).sahCost;
            const double sah = ref::bvhStats(ref::buildBinnedSah(*tris, {16, 4})).sahCost;
            EXPECT_LT(sah, 0.95 * lbvh) << "seed " << seed << (tris == &soup ? " soup" : " slivers");
            EXPECT_LT(sah, 1.05 * medianSplitSah(*tris, 4)) << "seed " << seed;
        }
    }
}

TEST(Sah, SameClosestHitsAsBruteForceAndCoincidentCentroidsSplit) {
    const auto tris = randomSoup(41, 2000);
    const auto bvh = ref::buildBinnedSah(tris);
    ASSERT_EQ(ref::validateBvh(bvh, tris), "");
    std::mt19937 rng(5);
    std::uniform_real_distribution<float> u(-1.0f, 1.0f);
    for (int i = 0; i < 3000; ++i) {
        const gpu::Ray r = ray(draw3(u, rng) * 1.5f, draw3(u, rng));
        ASSERT_NO_FATAL_FAILURE(expectSameHit(ref::closestHitBvh(bvh, tris, r), ref::closestHit(tris, r), "sah", size_t(i)));
    }
    // Every centroid the same float: no bin border separates them, the ranges are halved by index.
    std::uniform_int_distribution<int> k(-1000, 1000);
    const vec3 C(4.0f, -2.0f, 8.0f);
    std::vector<gpu::Triangle> same;
    for (int i = 0; i < 20000; ++i) { const vec3 a = draw3(k, rng) / 1024.0f; same.push_back(tri(C + a, C - a, C)); }
    const auto halved = ref::buildBinnedSah(same, {16, 4});
    ASSERT_EQ(ref::validateBvh(halved, same), "");
    EXPECT_GE(halved.leaves.size(), 5000u);  // at most 4 per leaf
    EXPECT_LE(halved.leaves.size(), 10000u); // halving leaves no run of single triangles
    EXPECT_LE(ref::bvhStats(halved).depth, ceilLog2(20000));
}
