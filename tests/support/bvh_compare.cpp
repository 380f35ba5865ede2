#include "support/bvh_compare.h"
#include <gtest/gtest.h>

namespace canopy::test {

void expectSameBvh(const reference::Bvh& g, const reference::Bvh& c, const std::string& what) {
    ASSERT_EQ(g.primIndices, c.primIndices) << what;
    ASSERT_EQ(g.root, c.root) << what;
    ASSERT_EQ(g.leaves.size(), c.leaves.size()) << what;
    ASSERT_EQ(g.nodes.size(), c.nodes.size()) << what;
    for (size_t i = 0; i < c.leaves.size(); ++i) {
        ASSERT_EQ(g.leaves[i].first, c.leaves[i].first) << what << " leaf " << i;
        ASSERT_EQ(g.leaves[i].count, c.leaves[i].count) << what << " leaf " << i;
        ASSERT_TRUE(g.leaves[i].bmin == c.leaves[i].bmin && g.leaves[i].bmax == c.leaves[i].bmax) << what << " leaf " << i;
    }
    for (size_t i = 0; i < c.nodes.size(); ++i) {
        const gpu::BvhNode &a = g.nodes[i], &b = c.nodes[i];
        ASSERT_TRUE(a.left == b.left && a.right == b.right && a.parent == b.parent)
            << what << " node " << i << ": gpu " << a.left << "/" << a.right << "/" << a.parent << ", cpu " << b.left << "/"
            << b.right << "/" << b.parent;
        // Boxes compare with == (the sign of a zero bound is unspecified, cpu_lbvh.cpp rule 7).
        ASSERT_TRUE(a.lmin == b.lmin && a.lmax == b.lmax && a.rmin == b.rmin && a.rmax == b.rmax) << what << " node " << i;
    }
    EXPECT_EQ(g.leafParent, c.leafParent) << what;
    EXPECT_TRUE(g.boundsMin == c.boundsMin && g.boundsMax == c.boundsMax) << what;
}

} // namespace canopy::test
