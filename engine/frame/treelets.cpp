// Treelet partition of the LBVH and its checker (the rules are in treelets.h).
#include "treelets.h"

#include <algorithm>
#include <sstream>

#include "core/error.h"

namespace canopy {
namespace {

using gpu::kInvalid;
using gpu::kLeafBit;

bool isLeafRef(uint32_t ref) { return (ref & kLeafBit) != 0; }

/// Depth of every internal node (root 0), by a walk from the root; nodes not reached stay kInvalid.
std::vector<uint32_t> nodeDepths(const reference::Bvh& bvh, uint32_t& levels) {
    std::vector<uint32_t> depth(bvh.nodes.size(), kInvalid);
    levels = 0;
    if (bvh.nodes.empty() || bvh.root != 0) return depth;
    std::vector<uint32_t> stack{0};
    depth[0] = 0;
    while (!stack.empty()) {
        const uint32_t n = stack.back();
        stack.pop_back();
        levels = std::max(levels, depth[n] + 1);
        for (uint32_t c : {bvh.nodes[n].left, bvh.nodes[n].right}) {
            if (isLeafRef(c) || c >= bvh.nodes.size() || depth[c] != kInvalid) continue;
            depth[c] = depth[n] + 1;
            stack.push_back(c);
        }
    }
    return depth;
}

/// Empty when the BVH's internal nodes form one tree below node 0: every child reference in
/// range, every node and leaf named by one parent at most, every node reached from the root.
/// Else what is wrong: a read-back tree that is a DAG or has a cycle would make the walks below
/// follow it without end (treeletRoots' order list growing until std::bad_alloc), and a node
/// not reached would index past the arrays.
std::string treeProblem(const reference::Bvh& bvh, const std::vector<uint32_t>& depth) {
    const size_t count = bvh.nodes.size();
    std::vector<uint8_t> named(count, 0), leafNamed(bvh.leaves.size(), 0);
    for (uint32_t n = 0; n < count; ++n) {
        for (uint32_t c : {bvh.nodes[n].left, bvh.nodes[n].right}) {
            if (isLeafRef(c)) {
                const uint32_t leaf = c & ~kLeafBit;
                if (leaf >= leafNamed.size())
                    return "node " + std::to_string(n) + " names leaf " + std::to_string(leaf) + " of " +
                           std::to_string(leafNamed.size());
                if (leafNamed[leaf]++)
                    return "leaf " + std::to_string(leaf) + " has two parents (node " + std::to_string(n) + " the second)";
                continue;
            }
            if (c >= count) return "node " + std::to_string(n) + " names node " + std::to_string(c) + " of " + std::to_string(count);
            if (c == 0) return "node " + std::to_string(n) + " names the root as its child (a cycle)";
            if (named[c]++) return "node " + std::to_string(c) + " has two parents (node " + std::to_string(n) + " the second)";
        }
    }
    for (uint32_t n = 0; n < count; ++n)
        if (depth[n] == kInvalid) return "node " + std::to_string(n) + " is not reached from the root";
    return "";
}

/// Candidate roots of rule 1 merged by rule 2: the final treelet root of every internal node.
std::vector<uint32_t> treeletRoots(const reference::Bvh& bvh, const std::vector<uint32_t>& depth,
                                   const TreeletOptions& options, uint32_t capacity) {
    const uint32_t count = uint32_t(bvh.nodes.size());
    // Nearest ancestor-or-self candidate root, top down (parents before children).
    std::vector<uint32_t> candidate(count, kInvalid), order{0};
    order.reserve(count);
    for (size_t i = 0; i < order.size(); ++i) {
        if (order.size() > count) throw Error("treelets: the BVH's internal nodes are not a tree (a cycle?)");
        const uint32_t n = order[i];
        candidate[n] = depth[n] % options.depth == 0 ? n : candidate[bvh.nodes[n].parent];
        for (uint32_t c : {bvh.nodes[n].left, bvh.nodes[n].right})
            if (!isLeafRef(c)) order.push_back(c);
    }
    std::vector<uint32_t> size(count, 0), roots;
    for (uint32_t n = 0; n < count; ++n) {
        size[candidate[n]]++;
        if (candidate[n] == n) roots.push_back(n);
    }
    std::sort(roots.begin(), roots.end(), [&](uint32_t a, uint32_t b) {
        return depth[a] != depth[b] ? depth[a] > depth[b] : a < b;
    });
    // mergedInto[r]: the candidate root whose treelet took r's in (r itself while it stands alone).
    std::vector<uint32_t> mergedInto(count, kInvalid);
    for (uint32_t r : roots) mergedInto[r] = r;
    auto find = [&](uint32_t r) {
        while (mergedInto[r] != r) r = mergedInto[r];
        return r;
    };
    for (uint32_t r : roots) {
        if (r == 0 || size[r] >= options.minNodes) continue;
        const uint32_t above = find(candidate[bvh.nodes[r].parent]);
        if (size[r] + size[above] > capacity) continue;
        size[above] += size[r];
        mergedInto[r] = above;
    }
    std::vector<uint32_t> root(count);
    for (uint32_t n = 0; n < count; ++n) root[n] = find(candidate[n]);
    return root;
}

/// Writes one treelet (rule 3 and 4): its nodes in preorder, its leaf table, and the ids of the
/// treelets below it (appended to `pending` in the order met).
struct TreeletWriter {
    const reference::Bvh& bvh;
    const std::vector<uint32_t>& rootOf; // final treelet root per internal node
    TreeletLayout& layout;
    std::vector<uint32_t>& pending;      // LBVH root node of each treelet id, in id order

    uint32_t childWord(uint32_t ref, uint32_t id, uint32_t parentLocal) {
        if (isLeafRef(ref)) {
            const gpu::Treelet& t = layout.treelets[id];
            const gpu::BvhLeaf& leaf = bvh.leaves[ref & ~kLeafBit];
            layout.leaves.push_back({leaf.first, leaf.count});
            return gpu::kChildLeaf | (uint32_t(layout.leaves.size()) - 1 - t.leafBase);
        }
        if (rootOf[ref] == ref) {
            const uint32_t child = uint32_t(pending.size());
            pending.push_back(ref);
            gpu::Treelet next{};
            next.parentTreelet = id;
            next.parentNode = parentLocal;
            next.rootNode = ref;
            layout.treelets.push_back(next);
            return gpu::kChildTreelet | child;
        }
        return gpu::kChildInner | visit(ref, id, parentLocal);
    }

    uint32_t visit(uint32_t node, uint32_t id, uint32_t parentLocal) {
        const gpu::Treelet& t = layout.treelets[id];
        const uint32_t local = uint32_t(layout.nodes.size()) - t.nodeBase;
        const gpu::BvhNode& n = bvh.nodes[node];
        layout.treeletOfNode[node] = id;
        layout.nodes.push_back({n.lmin, 0, n.lmax, 0, n.rmin, parentLocal, n.rmax, node});
        const uint32_t left = childWord(n.left, id, local);
        const uint32_t right = childWord(n.right, id, local);
        gpu::TreeletNode& out = layout.nodes[layout.treelets[id].nodeBase + local];
        out.left = left;
        out.right = right;
        return local;
    }
};

} // namespace

uint32_t treeletCapacity(uint32_t sharedBytes) {
    const uint32_t fixed = kTreeletKernelSharedBytes + uint32_t(sizeof(gpu::TreeletLeaf)); // the (n+1)th leaf
    const uint32_t perNode = uint32_t(sizeof(gpu::TreeletNode) + sizeof(gpu::TreeletLeaf));
    return sharedBytes < fixed ? 0u : (sharedBytes - fixed) / perNode;
}

uint32_t maxTreeletDepth(uint32_t sharedBytes) {
    const uint64_t capacity = treeletCapacity(sharedBytes);
    uint32_t n = 0;
    while (n < 31 && (uint64_t(1) << (n + 1)) - 1 <= capacity) ++n;
    return n;
}

TreeletLayout buildTreelets(const reference::Bvh& bvh, const TreeletOptions& options) {
    const uint32_t maxDepth = maxTreeletDepth(options.sharedBytes);
    if (options.depth < 1 || options.depth > maxDepth)
        throw Error("option --treelet-depth: " + std::to_string(options.depth) + " is outside 1.." +
                    std::to_string(maxDepth) + ", the most that " + std::to_string(options.sharedBytes) +
                    " bytes of shared memory per workgroup on this device hold");
    TreeletLayout layout;
    layout.capacity = treeletCapacity(options.sharedBytes);
    if (bvh.root == kInvalid) return layout;
    if (bvh.root == kLeafBit) { // one leaf, no internal node
        const gpu::BvhLeaf& leaf = bvh.leaves.at(0);
        layout.treelets.push_back({0, 0, 0, 1, kInvalid, kInvalid, bvh.root, 0});
        layout.leaves.push_back({leaf.first, leaf.count});
        layout.maxLeafCount = 1;
        return layout;
    }
    if (bvh.root != 0 || bvh.nodes.empty()) throw Error("treelets: the BVH's root is neither node 0 nor a single leaf");

    const std::vector<uint32_t> depth = nodeDepths(bvh, layout.bvhDepth);
    if (layout.bvhDepth > kMaxTrailLevels)
        throw Error("treelets: the BVH has " + std::to_string(layout.bvhDepth) +
                    " levels of internal nodes, more than the " + std::to_string(kMaxTrailLevels) +
                    " that the treelet traversal's bit trail holds; use --traversal stack");
    if (const std::string problem = treeProblem(bvh, depth); !problem.empty())
        throw Error("treelets: the BVH is not a tree: " + problem);
    const std::vector<uint32_t> rootOf = treeletRoots(bvh, depth, options, layout.capacity);
    if (bvh.nodes.size() > gpu::kChildIndexMask) throw Error("treelets: more internal nodes than a child word can name");

    layout.treeletOfNode.assign(bvh.nodes.size(), kInvalid);
    std::vector<uint32_t> pending{0};
    layout.treelets.push_back({0, 0, 0, 0, kInvalid, kInvalid, 0, 0});
    TreeletWriter writer{bvh, rootOf, layout, pending};
    for (uint32_t id = 0; id < pending.size(); ++id) { // breadth first: ids are handed out as met
        gpu::Treelet& t = layout.treelets[id];
        t.nodeBase = uint32_t(layout.nodes.size());
        t.leafBase = uint32_t(layout.leaves.size());
        t.rootDepth = depth[pending[id]];
        writer.visit(pending[id], id, kInvalid);
        gpu::Treelet& done = layout.treelets[id]; // (the vector may have grown)
        done.nodeCount = uint32_t(layout.nodes.size()) - done.nodeBase;
        done.leafCount = uint32_t(layout.leaves.size()) - done.leafBase;
        layout.maxNodeCount = std::max(layout.maxNodeCount, done.nodeCount);
        layout.maxLeafCount = std::max(layout.maxLeafCount, done.leafCount);
    }
    return layout;
}

// Returns the message of the first failed check from validateTreelets.
#define CANOPY_CHECK(cond, message)                                                                  \
    do {                                                                                             \
        if (!(cond)) {                                                                               \
            std::ostringstream check_;                                                               \
            check_ << message;                                                                       \
            return check_.str();                                                                     \
        }                                                                                            \
    } while (0)

std::string validateTreelets(const TreeletLayout& layout, const reference::Bvh& bvh, const TreeletOptions& options) {
    const uint32_t capacity = treeletCapacity(options.sharedBytes);
    CANOPY_CHECK(options.depth >= 1, "treelet depth 0");
    CANOPY_CHECK(layout.capacity == capacity, "capacity " << layout.capacity << ", expected " << capacity);
    const uint32_t nodeCount = uint32_t(bvh.nodes.size()), leafCount = uint32_t(bvh.leaves.size());
    const uint32_t treeletCount = uint32_t(layout.treelets.size());
    if (bvh.root == kInvalid) {
        CANOPY_CHECK(layout.treelets.empty() && layout.nodes.empty() && layout.leaves.empty() && layout.treeletOfNode.empty(),
                     "an empty BVH must give an empty layout");
        return "";
    }
    if (bvh.root == kLeafBit) {
        CANOPY_CHECK(treeletCount == 1 && layout.nodes.empty() && layout.leaves.size() == 1 && layout.treeletOfNode.empty(),
                     "a one-leaf BVH must give one treelet of 0 nodes and 1 leaf");
        const gpu::Treelet& t = layout.treelets[0];
        CANOPY_CHECK(t.nodeBase == 0 && t.nodeCount == 0 && t.leafBase == 0 && t.leafCount == 1 &&
                         t.parentTreelet == kInvalid && t.parentNode == kInvalid && t.rootDepth == 0,
                     "the one-leaf treelet's fields are wrong");
        CANOPY_CHECK(layout.leaves[0].first == bvh.leaves[0].first && layout.leaves[0].count == bvh.leaves[0].count,
                     "the one-leaf treelet's leaf differs from the BVH's leaf");
        CANOPY_CHECK(layout.maxNodeCount == 0 && layout.maxLeafCount == 1 && layout.bvhDepth == 0,
                     "maxNodeCount/maxLeafCount/bvhDepth of a one-leaf layout");
        return "";
    }
    CANOPY_CHECK(bvh.root == 0 && nodeCount > 0, "BVH root " << bvh.root << " is not node 0");
    uint32_t levels = 0;
    const std::vector<uint32_t> depth = nodeDepths(bvh, levels);
    CANOPY_CHECK(levels <= kMaxTrailLevels, "the BVH has " << levels << " levels, more than the trail holds");
    CANOPY_CHECK(layout.bvhDepth == levels, "bvhDepth " << layout.bvhDepth << ", expected " << levels);
    CANOPY_CHECK(layout.treeletOfNode.size() == nodeCount, "treeletOfNode has " << layout.treeletOfNode.size()
                                                                                << " entries for " << nodeCount << " nodes");
    CANOPY_CHECK(treeletCount > 0, "no treelet for a non-empty BVH");

    std::vector<uint8_t> nodeSeen(nodeCount, 0), leafSeen(leafCount, 0);
    uint32_t nodeCursor = 0, leafCursor = 0, nextChildId = 1, maxNodes = 0, maxLeaves = 0;
    std::vector<uint32_t> preorder;
    for (uint32_t id = 0; id < treeletCount; ++id) {
        const gpu::Treelet& t = layout.treelets[id];
        // Storage: contiguous, in treelet order.
        CANOPY_CHECK(t.nodeBase == nodeCursor && t.leafBase == leafCursor,
                     "treelet " << id << " is not stored right after treelet " << id - 1);
        CANOPY_CHECK(t.nodeCount >= 1 && t.nodeCount <= capacity,
                     "treelet " << id << " has " << t.nodeCount << " nodes (capacity " << capacity << ")");
        CANOPY_CHECK(uint64_t(t.nodeBase) + t.nodeCount <= layout.nodes.size() &&
                         uint64_t(t.leafBase) + t.leafCount <= layout.leaves.size(),
                     "treelet " << id << " reaches past the node or leaf array");
        const uint64_t bytes = 64ull * t.nodeCount + 8ull * t.leafCount + kTreeletKernelSharedBytes;
        CANOPY_CHECK(bytes <= options.sharedBytes,
                     "treelet " << id << " needs " << bytes << " bytes of shared memory, more than " << options.sharedBytes);
        CANOPY_CHECK(t.leafCount <= t.nodeCount + 1, "treelet " << id << " has more leaves than a binary subtree can");
        nodeCursor += t.nodeCount;
        leafCursor += t.leafCount;
        maxNodes = std::max(maxNodes, t.nodeCount);
        maxLeaves = std::max(maxLeaves, t.leafCount);
        const gpu::TreeletNode* nodes = layout.nodes.data() + t.nodeBase;

        // Root and links to the parent treelet.
        CANOPY_CHECK(t.rootNode < nodeCount && nodes[0].globalNode == t.rootNode,
                     "treelet " << id << ": local node 0 is not its root node " << t.rootNode);
        CANOPY_CHECK(t.rootDepth == depth[t.rootNode], "treelet " << id << ": rootDepth " << t.rootDepth
                                                                      << ", the root is at depth " << depth[t.rootNode]);
        CANOPY_CHECK(t.rootDepth % options.depth == 0,
                     "treelet " << id << ": its root's depth " << t.rootDepth << " is not a multiple of " << options.depth);
        CANOPY_CHECK(nodes[0].parent == kInvalid, "treelet " << id << ": local node 0 has a parent");
        if (id == 0) {
            CANOPY_CHECK(t.rootNode == 0 && t.parentTreelet == kInvalid && t.parentNode == kInvalid,
                         "treelet 0 must hold the LBVH root and have no parent");
        } else {
            CANOPY_CHECK(t.parentTreelet < id, "treelet " << id << ": parent treelet " << t.parentTreelet
                                                           << " does not come before it");
            const gpu::Treelet& p = layout.treelets[t.parentTreelet];
            CANOPY_CHECK(t.parentNode < p.nodeCount, "treelet " << id << ": parentNode " << t.parentNode << " out of range");
            const gpu::TreeletNode& pn = layout.nodes[p.nodeBase + t.parentNode];
            CANOPY_CHECK(pn.left == (gpu::kChildTreelet | id) || pn.right == (gpu::kChildTreelet | id),
                         "treelet " << id << ": its parent node does not name it as a child");
            CANOPY_CHECK(bvh.nodes[t.rootNode].parent == pn.globalNode,
                         "treelet " << id << ": parentNode is not the LBVH parent of its root");
        }

        // Walk the treelet in preorder from local 0 by its child words: the walk must meet local
        // nodes 0, 1, 2, ... in order, leaves 0, 1, 2, ... in order, and child treelets with the
        // next breadth-first ids.
        preorder.assign(1, 0);
        uint32_t expectNode = 0, expectLeaf = 0;
        while (!preorder.empty()) {
            const uint32_t local = preorder.back();
            preorder.pop_back();
            CANOPY_CHECK(local == expectNode, "treelet " << id << ": local node " << local << " met where the preorder has "
                                                         << expectNode);
            ++expectNode;
            const gpu::TreeletNode& n = nodes[local];
            CANOPY_CHECK(n.globalNode < nodeCount, "treelet " << id << " node " << local << ": globalNode out of range");
            CANOPY_CHECK(!nodeSeen[n.globalNode], "LBVH node " << n.globalNode << " is in two treelets (or twice in one)");
            nodeSeen[n.globalNode] = 1;
            CANOPY_CHECK(layout.treeletOfNode[n.globalNode] == id,
                         "treeletOfNode[" << n.globalNode << "] is " << layout.treeletOfNode[n.globalNode] << ", the node is in "
                                          << id);
            const gpu::BvhNode& g = bvh.nodes[n.globalNode];
            CANOPY_CHECK(n.lmin == g.lmin && n.lmax == g.lmax && n.rmin == g.rmin && n.rmax == g.rmax,
                         "treelet " << id << " node " << local << ": boxes differ from LBVH node " << n.globalNode);
            if (local != 0) {
                CANOPY_CHECK(n.parent < local, "treelet " << id << " node " << local << ": parent " << n.parent
                                                          << " does not come before it");
                const gpu::TreeletNode& p = nodes[n.parent];
                CANOPY_CHECK(p.left == (gpu::kChildInner | local) || p.right == (gpu::kChildInner | local),
                             "treelet " << id << " node " << local << ": its parent does not name it");
                CANOPY_CHECK(g.parent == p.globalNode, "treelet " << id << " node " << local
                                                                  << ": parent differs from the LBVH's");
            }
            // Children in the order of the preorder: left first (pushed last).
            const uint32_t words[2] = {n.left, n.right}, refs[2] = {g.left, g.right};
            uint32_t innerChildren[2], inner = 0;
            for (int side = 0; side < 2; ++side) {
                const uint32_t w = words[side], ref = refs[side], index = w & gpu::kChildIndexMask;
                const char* name = side == 0 ? "left" : "right";
                const uint32_t kind = w & gpu::kChildKindMask;
                if (isLeafRef(ref)) {
                    const uint32_t leaf = ref & ~kLeafBit;
                    CANOPY_CHECK(leaf < leafCount, "LBVH node " << n.globalNode << " names leaf " << leaf << ", past the leaves");
                    CANOPY_CHECK(kind == gpu::kChildLeaf, "treelet " << id << " node " << local << ": " << name
                                                                     << " child is LBVH leaf " << leaf << ", word " << w);
                    CANOPY_CHECK(index < t.leafCount, "treelet " << id << " node " << local << ": leaf index " << index
                                                                 << " past the table");
                    const gpu::TreeletLeaf& entry = layout.leaves[t.leafBase + index];
                    CANOPY_CHECK(entry.first == bvh.leaves[leaf].first && entry.count == bvh.leaves[leaf].count,
                                 "treelet " << id << " leaf " << index << " is not LBVH leaf " << leaf);
                    CANOPY_CHECK(!leafSeen[leaf], "LBVH leaf " << leaf << " is in two leaf tables (or twice in one)");
                    leafSeen[leaf] = 1;
                    continue;
                }
                CANOPY_CHECK(ref < nodeCount, "LBVH node " << n.globalNode << " has a bad child");
                if (kind == gpu::kChildInner) {
                    CANOPY_CHECK(index < t.nodeCount && nodes[index].globalNode == ref,
                                 "treelet " << id << " node " << local << ": " << name << " word " << w
                                            << " does not name LBVH node " << ref);
                    innerChildren[inner++] = index;
                } else {
                    CANOPY_CHECK(kind == gpu::kChildTreelet, "treelet " << id << " node " << local << ": " << name
                                                                        << " word " << w << " has a bad kind");
                    CANOPY_CHECK(index < treeletCount && layout.treelets[index].rootNode == ref,
                                 "treelet " << id << " node " << local << ": " << name << " word names treelet " << index
                                            << ", which is not rooted at LBVH node " << ref);
                    CANOPY_CHECK(layout.treelets[index].parentTreelet == id && layout.treelets[index].parentNode == local,
                                 "treelet " << index << ": parent link does not point back at treelet " << id << " node "
                                            << local);
                }
            }
            for (uint32_t k = inner; k-- > 0;) preorder.push_back(innerChildren[k]);
        }
        CANOPY_CHECK(expectNode == t.nodeCount, "treelet " << id << ": " << t.nodeCount - expectNode
                                                           << " nodes not reachable from its root");

        // Leaf tables and child treelets in the order met by a recursive preorder (left subtree,
        // then the right child word).
        struct Frame {
            uint32_t local;
            int side;
        };
        std::vector<Frame> walk{{0, 0}};
        while (!walk.empty()) {
            Frame& f = walk.back();
            if (f.side == 2) { walk.pop_back(); continue; }
            const uint32_t w = f.side == 0 ? nodes[f.local].left : nodes[f.local].right;
            ++f.side;
            const uint32_t kind = w & gpu::kChildKindMask, index = w & gpu::kChildIndexMask;
            if (kind == gpu::kChildInner) walk.push_back({index, 0});
            else if (kind == gpu::kChildLeaf) {
                CANOPY_CHECK(index == expectLeaf, "treelet " << id << ": leaf " << index << " met where the preorder has "
                                                             << expectLeaf);
                ++expectLeaf;
            } else {
                CANOPY_CHECK(index == nextChildId, "treelet " << index << " met in treelet " << id
                                                             << "'s preorder where breadth-first order has " << nextChildId);
                ++nextChildId;
            }
        }
        CANOPY_CHECK(expectLeaf == t.leafCount, "treelet " << id << ": " << t.leafCount - expectLeaf << " leaves never named");
    }
    CANOPY_CHECK(nextChildId == treeletCount, treeletCount - nextChildId << " treelets are no treelet's child");
    CANOPY_CHECK(nodeCursor == layout.nodes.size() && leafCursor == layout.leaves.size(),
                 "the node or leaf array holds entries of no treelet");
    for (uint32_t n = 0; n < nodeCount; ++n) CANOPY_CHECK(nodeSeen[n], "LBVH node " << n << " is in no treelet");
    for (uint32_t l = 0; l < leafCount; ++l) CANOPY_CHECK(leafSeen[l], "LBVH leaf " << l << " is in no leaf table");
    CANOPY_CHECK(layout.maxNodeCount == maxNodes && layout.maxLeafCount == maxLeaves,
                 "maxNodeCount/maxLeafCount " << layout.maxNodeCount << "/" << layout.maxLeafCount << ", expected "
                                              << maxNodes << "/" << maxLeaves);
    const uint64_t sharedArrays = 64ull * maxNodes + 8ull * maxLeaves + kTreeletKernelSharedBytes;
    CANOPY_CHECK(sharedArrays <= options.sharedBytes, "shared arrays sized by maxNodeCount and maxLeafCount need "
                                                          << sharedArrays << " bytes, more than " << options.sharedBytes);

    // Merging. A treelet's count is final once its root has been processed (only treelets one
    // level deeper merge into it, and they come first), and counts only grow, so a treelet that
    // stayed below minNodes was refused when its parent treelet was no larger than it is now:
    // implied is count + the final parent treelet's count > capacity. (Whether a treelet should
    // not have merged cannot be told from the result: its parent was smaller back then.)
    for (uint32_t id = 1; id < treeletCount; ++id) {
        const gpu::Treelet& t = layout.treelets[id];
        const gpu::Treelet& p = layout.treelets[t.parentTreelet];
        CANOPY_CHECK(t.nodeCount >= options.minNodes || t.nodeCount + p.nodeCount > capacity,
                     "treelet " << id << " has " << t.nodeCount << " nodes (< minNodes " << options.minNodes
                                << ") yet fits into its parent treelet " << t.parentTreelet << " of " << p.nodeCount
                                << " (capacity " << capacity << "): it should have been merged");
    }
    return "";
}

#undef CANOPY_CHECK

} // namespace canopy
