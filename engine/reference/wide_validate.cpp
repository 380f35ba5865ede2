// Validity checker, comparison and statistics of the 8-wide compressed BVH (wide_bvh.h; Ylitie,
// Karras & Laine 2017). The box checks dequantize exactly as traverse_wide.comp does, so a tree
// that passes them cannot lose a hit in the traversal for want of a box.
#include "wide_bvh.h"

#include <algorithm>
#include <sstream>

namespace canopy::reference {
namespace {

using gpu::kInvalid;

struct Box {
    glm::vec3 lo{3.0e38f}, hi{-3.0e38f};
    void add(glm::vec3 v) {
        lo = {v.x < lo.x ? v.x : lo.x, v.y < lo.y ? v.y : lo.y, v.z < lo.z ? v.z : lo.z};
        hi = {v.x > hi.x ? v.x : hi.x, v.y > hi.y ? v.y : hi.y, v.z > hi.z ? v.z : hi.z};
    }
    void add(const Box& b) { add(b.lo); add(b.hi); }
};

uint32_t byteOf(uint32_t word, uint32_t i) { return (word >> (8 * i)) & 0xFFu; }
uint32_t metaOf(const gpu::WideNode& n, uint32_t s) { return byteOf(n.meta[s / 4], s % 4); }
uint32_t qOf(const glm::uvec4& q, bool high, uint32_t s) { return byteOf(q[(high ? 2 : 0) + s / 4], s % 4); }
bool isInner(uint32_t meta) { return (meta & 0x18u) == 0x18u; }
uint32_t leafCount(uint32_t meta) { return meta >> 5 == 1 ? 1 : meta >> 5 == 3 ? 2 : meta >> 5 == 7 ? 3 : 0; }

std::string str(glm::vec3 v) {
    std::ostringstream s;
    s << "(" << v.x << "," << v.y << "," << v.z << ")";
    return s.str();
}

class Checker {
public:
    Checker(const WideBvh& w, const std::vector<gpu::Triangle>& t) : w_(w), tris_(t) {}

    std::string run() {
        if (tris_.empty()) {
            if (w_.root != kInvalid) return "no triangles but the root is " + std::to_string(w_.root);
            return w_.nodes.empty() && w_.triangles.empty() ? "" : "no triangles but the arrays are not empty";
        }
        if (w_.root != 0) return "root is " + std::to_string(w_.root) + ", expected 0";
        if (w_.nodes.empty()) return "no nodes for " + std::to_string(tris_.size()) + " triangles";
        if (w_.triangles.size() != tris_.size())
            return "the tree holds " + std::to_string(w_.triangles.size()) + " triangles, the scene " +
                   std::to_string(tris_.size());
        nodeSeen_.assign(w_.nodes.size(), 0);
        slotSeen_.assign(w_.triangles.size(), 0);
        primSeen_.assign(tris_.size(), 0);
        Box root;
        nodeSeen_[0] = 1;
        if (std::string e = node(0, 1, root); !e.empty()) return e;
        for (size_t i = 0; i < w_.nodes.size(); ++i)
            if (!nodeSeen_[i]) return "node " + std::to_string(i) + " is not reachable from the root";
        for (size_t i = 0; i < slotSeen_.size(); ++i)
            if (!slotSeen_[i]) return "triangle slot " + std::to_string(i) + " is in no leaf";
        if (depth_ != w_.depth) return "depth is " + std::to_string(w_.depth) + ", the tree has " + std::to_string(depth_);
        return "";
    }

private:
    // Checks node `index` at `level` and returns its subtree's true bounds in `bounds`.
    std::string node(uint32_t index, uint32_t level, Box& bounds) {
        depth_ = std::max(depth_, level);
        const gpu::WideNode& n = w_.nodes[index];
        auto where = [index](uint32_t s) { return "node " + std::to_string(index) + " slot " + std::to_string(s); };
        const uint32_t exps[3] = {n.exponents & 0xFFu, (n.exponents >> 8) & 0xFFu, (n.exponents >> 16) & 0xFFu};
        for (uint32_t e : exps)
            if (e == 0 || e == 255) return "node " + std::to_string(index) + " has exponent byte " + std::to_string(e);
        const uint32_t imask = n.exponents >> 24;
        uint32_t inner = 0, children = 0, nextOffset = 0;
        for (uint32_t s = 0; s < 8; ++s) {
            const uint32_t meta = metaOf(n, s);
            if (meta == 0) {
                if (imask & (1u << s)) return where(s) + " is empty but marked internal";
                continue;
            }
            ++children;
            Box sub;
            if (isInner(meta)) {
                if (meta != (gpu::kWideInnerMeta | (24u + s))) return where(s) + " has internal meta " + std::to_string(meta);
                if (!(imask & (1u << s))) return where(s) + " is internal but not in the mask";
                const uint64_t child = uint64_t(n.childBase) + inner++;
                if (child >= w_.nodes.size()) return where(s) + " child node " + std::to_string(child) + " is out of range";
                if (nodeSeen_[child]++) return where(s) + " child node " + std::to_string(child) + " is reached twice";
                if (std::string e = node(uint32_t(child), level + 1, sub); !e.empty()) return e;
            } else {
                if (imask & (1u << s)) return where(s) + " is a leaf but marked internal";
                const uint32_t count = leafCount(meta), offset = meta & 31u;
                if (count == 0) return where(s) + " has leaf meta " + std::to_string(meta) + " (no unary count)";
                if (offset != nextOffset) return where(s) + " leaf offset " + std::to_string(offset) + ", expected " + std::to_string(nextOffset);
                nextOffset += count;
                if (nextOffset > 24) return where(s) + " leaf runs past the node's 24 triangles";
                for (uint32_t t = 0; t < count; ++t) {
                    const uint64_t at = uint64_t(n.triangleBase) + offset + t;
                    if (at >= w_.triangles.size()) return where(s) + " triangle " + std::to_string(at) + " is out of range";
                    if (slotSeen_[at]++) return "triangle slot " + std::to_string(at) + " is in two leaves";
                    const gpu::WideTriangle& wt = w_.triangles[at];
                    if (wt.prim >= tris_.size()) return "triangle slot " + std::to_string(at) + " has prim " + std::to_string(wt.prim);
                    if (primSeen_[wt.prim]++) return "triangle " + std::to_string(wt.prim) + " is stored twice";
                    const gpu::Triangle& st = tris_[wt.prim];
                    if (!(wt.v0 == st.v0 && wt.v1 == st.v1 && wt.v2 == st.v2) || wt.flags != st.flags)
                        return "triangle slot " + std::to_string(at) + " differs from scene triangle " + std::to_string(wt.prim);
                    sub.add(wt.v0);
                    sub.add(wt.v1);
                    sub.add(wt.v2);
                }
            }
            // The child's box as the traversal dequantizes it must contain the subtree.
            const glm::uvec4* q[3] = {&n.qx, &n.qy, &n.qz};
            for (int k = 0; k < 3; ++k) {
                const float lo = wideDequantize(n.origin[k], qOf(*q[k], false, s), exps[k]);
                const float hi = wideDequantize(n.origin[k], qOf(*q[k], true, s), exps[k]);
                if (!(lo <= sub.lo[k] && hi >= sub.hi[k]))
                    return where(s) + " box axis " + std::to_string(k) + " [" + std::to_string(lo) + ", " +
                           std::to_string(hi) + "] does not contain its subtree " + str(sub.lo) + " .. " + str(sub.hi);
            }
            bounds.add(sub);
        }
        if (children == 0) return "node " + std::to_string(index) + " has no children";
        if (uint32_t(__builtin_popcount(imask)) != inner) return "node " + std::to_string(index) + " mask disagrees with its metas";
        return "";
    }

    const WideBvh& w_;
    const std::vector<gpu::Triangle>& tris_;
    std::vector<uint8_t> nodeSeen_, slotSeen_, primSeen_;
    uint32_t depth_ = 0;
};

std::string compareNode(const WideBvh& a, uint32_t ia, const WideBvh& b, uint32_t ib) {
    const gpu::WideNode &x = a.nodes[ia], &y = b.nodes[ib];
    auto where = [&] { return "nodes " + std::to_string(ia) + " / " + std::to_string(ib); };
    if (!(x.origin == y.origin) || x.exponents != y.exponents || x.meta != y.meta || x.qx != y.qx || x.qy != y.qy ||
        x.qz != y.qz)
        return where() + " differ (origin " + str(x.origin) + " / " + str(y.origin) + ")";
    uint32_t inner = 0;
    for (uint32_t s = 0; s < 8; ++s) {
        const uint32_t meta = metaOf(x, s);
        if (meta == 0) continue;
        if (isInner(meta)) {
            if (std::string e = compareNode(a, x.childBase + inner, b, y.childBase + inner); !e.empty()) return e;
            ++inner;
            continue;
        }
        for (uint32_t t = 0; t < leafCount(meta); ++t) {
            const gpu::WideTriangle &p = a.triangles[x.triangleBase + (meta & 31u) + t],
                                    &q = b.triangles[y.triangleBase + (meta & 31u) + t];
            if (p.prim != q.prim) return where() + " slot " + std::to_string(s) + " triangle " + std::to_string(t) +
                                         ": prim " + std::to_string(p.prim) + " / " + std::to_string(q.prim);
        }
    }
    return "";
}

} // namespace

std::string validateWideBvh(const WideBvh& wide, const std::vector<gpu::Triangle>& triangles) {
    return Checker(wide, triangles).run();
}

std::string compareWideBvh(const WideBvh& a, const WideBvh& b) {
    if (a.root != b.root) return "roots differ";
    if (a.nodes.size() != b.nodes.size()) return "node counts differ: " + std::to_string(a.nodes.size()) + " / " + std::to_string(b.nodes.size());
    if (a.triangles.size() != b.triangles.size()) return "triangle counts differ";
    if (a.depth != b.depth) return "depths differ: " + std::to_string(a.depth) + " / " + std::to_string(b.depth);
    if (a.root == kInvalid) return "";
    return compareNode(a, 0, b, 0);
}

WideStats wideStats(const WideBvh& wide) {
    WideStats s;
    s.nodes = uint32_t(wide.nodes.size());
    s.depth = wide.depth;
    uint64_t children = 0, leafTriangles = 0;
    for (const gpu::WideNode& n : wide.nodes)
        for (uint32_t k = 0; k < 8; ++k) {
            const uint32_t meta = metaOf(n, k);
            if (meta == 0) continue;
            ++children;
            if (!isInner(meta)) {
                ++s.leaves;
                leafTriangles += leafCount(meta);
            }
        }
    s.childrenPerNode = s.nodes ? double(children) / s.nodes : 0.0;
    s.trianglesPerLeaf = s.leaves ? double(leafTriangles) / s.leaves : 0.0;
    return s;
}

} // namespace canopy::reference
