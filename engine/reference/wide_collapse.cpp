// The CPU collapse of a binary tree into the 8-wide compressed BVH (Ylitie, Karras & Laine 2017),
// step for step as shaders/wide_collapse.comp: the same greedy opening, slot order and
// quantization, in the same float operations (no fused multiply-add on either side: the shader
// marks them precise), so that the two trees are equal node for node (compareWideBvh).
#include "wide_bvh.h"

#include <algorithm>
#include <cmath>
#include <cstring>

namespace canopy::reference {
namespace {

using gpu::kInvalid;
using gpu::kLeafBit;
using gpu::kWideLeafMax;

float fmin2(float a, float b) { return b < a ? b : a; }
float fmax2(float a, float b) { return b > a ? b : a; }

float powerOfTwo(int e) { // 2^e for e in [-126, 127], as the shader builds it from its bits
    const uint32_t bits = uint32_t(e + 127) << 23;
    float f;
    std::memcpy(&f, &bits, 4);
    return f;
}

// A child while its node is gathered: binary node a (b == kInvalid), or primitive positions
// [a, a + b) of the binary tree's sorted array.
struct Entry {
    uint32_t a = 0, b = kInvalid;
    glm::vec3 lo{0.0f}, hi{0.0f};
};

bool openable(const Entry& e) { return e.b == kInvalid || e.b > kWideLeafMax; }

float halfArea(const Entry& e) {
    const float dx = e.hi.x - e.lo.x, dy = e.hi.y - e.lo.y, dz = e.hi.z - e.lo.z;
    const float xy = dx * dy, yz = dy * dz, zx = dz * dx;
    return (xy + yz) + zx;
}

class Collapse {
public:
    Collapse(const Bvh& bvh, const std::vector<gpu::Triangle>& tris) : bvh_(bvh), tris_(tris) {}

    WideBvh run() {
        WideBvh out;
        if (bvh_.root == kInvalid) return out;
        std::vector<uint32_t> taskA{0}, taskB{kInvalid};
        if (bvh_.root & kLeafBit) {
            const gpu::BvhLeaf& leaf = bvh_.leaves[bvh_.root & ~kLeafBit];
            taskA[0] = leaf.first;
            taskB[0] = leaf.count;
        }
        out.root = 0;
        out.nodes.resize(1);
        out.triangles.resize(tris_.size());
        uint32_t begin = 0, end = 1;
        while (begin < end) {
            ++out.depth;
            for (uint32_t i = begin; i < end; ++i) node(out, taskA, taskB, i);
            begin = end;
            end = uint32_t(out.nodes.size());
        }
        out.triangles.resize(triangleCount_);
        return out;
    }

private:
    // A leaf's range; an internal node's only when both children are leaves whose ranges follow
    // each other.
    bool refRange(uint32_t ref, uint32_t& first, uint32_t& count) const {
        if (ref & kLeafBit) {
            const gpu::BvhLeaf& leaf = bvh_.leaves[ref & ~kLeafBit];
            first = leaf.first;
            count = leaf.count;
            return true;
        }
        const gpu::BvhNode& n = bvh_.nodes[ref];
        if (!(n.left & kLeafBit) || !(n.right & kLeafBit)) return false;
        const gpu::BvhLeaf &l = bvh_.leaves[n.left & ~kLeafBit], &r = bvh_.leaves[n.right & ~kLeafBit];
        if (l.first + l.count != r.first) return false;
        first = l.first;
        count = l.count + r.count;
        return true;
    }
    // A child: a subtree of at most 3 triangles in consecutive positions becomes one leaf (every such
    // subtree is at most two levels deep), anything larger stays a node.
    Entry child(uint32_t ref, glm::vec3 lo, glm::vec3 hi) const {
        uint32_t first = 0, count = 0;
        if (ref & kLeafBit) {
            refRange(ref, first, count);
            return {first, count, lo, hi};
        }
        const gpu::BvhNode& n = bvh_.nodes[ref];
        uint32_t lf = 0, lc = 0, rf = 0, rc = 0;
        if (refRange(n.left, lf, lc) && refRange(n.right, rf, rc) && lf + lc == rf && lc + rc <= kWideLeafMax)
            return {lf, lc + rc, lo, hi};
        return {ref, kInvalid, lo, hi};
    }
    Entry range(uint32_t first, uint32_t count) const {
        Entry e{first, count, tris_[bvh_.primIndices[first]].v0, tris_[bvh_.primIndices[first]].v0};
        for (uint32_t i = first; i < first + count; ++i) {
            const gpu::Triangle& t = tris_[bvh_.primIndices[i]];
            for (const glm::vec3& v : {t.v0, t.v1, t.v2}) {
                e.lo = {fmin2(e.lo.x, v.x), fmin2(e.lo.y, v.y), fmin2(e.lo.z, v.z)};
                e.hi = {fmax2(e.hi.x, v.x), fmax2(e.hi.y, v.y), fmax2(e.hi.z, v.z)};
            }
        }
        return e;
    }
    void open(const Entry& e, Entry& first, Entry& second) const {
        if (e.b == kInvalid) {
            const gpu::BvhNode& n = bvh_.nodes[e.a];
            first = child(n.left, n.lmin, n.lmax);
            second = child(n.right, n.rmin, n.rmax);
        } else {
            const uint32_t h = e.b / 2;
            first = range(e.a, h);
            second = range(e.a + h, e.b - h);
        }
    }

    void node(WideBvh& out, std::vector<uint32_t>& taskA, std::vector<uint32_t>& taskB, uint32_t index) {
        Entry e[8];
        uint32_t n = 0;
        const Entry self{taskA[index], taskB[index]};
        if (openable(self)) {
            open(self, e[0], e[1]);
            n = 2;
        } else {
            e[0] = range(self.a, self.b); // the root of a tree that is one small leaf
            n = 1;
        }
        // Open the largest openable child while a slot is free.
        while (n < 8) {
            int best = -1;
            float bestArea = -1.0f;
            for (uint32_t i = 0; i < n; ++i) {
                if (!openable(e[i])) continue;
                const float a = halfArea(e[i]);
                if (a > bestArea) { bestArea = a; best = int(i); }
            }
            if (best < 0) break;
            Entry c0, c1;
            open(e[best], c0, c1);
            e[best] = c0;
            e[n++] = c1;
        }
        glm::vec3 lo = e[0].lo, hi = e[0].hi;
        for (uint32_t i = 1; i < n; ++i) {
            lo = {fmin2(lo.x, e[i].lo.x), fmin2(lo.y, e[i].lo.y), fmin2(lo.z, e[i].lo.z)};
            hi = {fmax2(hi.x, e[i].hi.x), fmax2(hi.y, e[i].hi.y), fmax2(hi.z, e[i].hi.z)};
        }
        // Slots by octant: slot s (bit 2: x < 0, bit 1: y < 0, bit 0: z < 0) holds the child
        // nearest along s's diagonal, chosen greedily by the smallest cost left.
        const glm::vec3 centre = (lo + hi) * 0.5f;
        float cost[8][8];
        for (uint32_t i = 0; i < n; ++i) {
            const glm::vec3 c = (e[i].lo + e[i].hi) * 0.5f;
            const glm::vec3 d = c - centre;
            for (uint32_t s = 0; s < 8; ++s) {
                const float x = (s & 4u) ? -d.x : d.x, y = (s & 2u) ? -d.y : d.y, z = (s & 1u) ? -d.z : d.z;
                cost[i][s] = (x + y) + z;
            }
        }
        int entryOfSlot[8] = {-1, -1, -1, -1, -1, -1, -1, -1};
        uint32_t assigned = 0, slotsTaken = 0;
        for (uint32_t round = 0; round < n; ++round) {
            int bi = -1, bs = -1;
            float bc = 0.0f;
            for (uint32_t i = 0; i < n; ++i) {
                if (assigned & (1u << i)) continue;
                for (uint32_t s = 0; s < 8; ++s) {
                    if (slotsTaken & (1u << s)) continue;
                    if (bi < 0 || cost[i][s] < bc) { bi = int(i); bs = int(s); bc = cost[i][s]; }
                }
            }
            assigned |= 1u << bi;
            slotsTaken |= 1u << bs;
            entryOfSlot[bs] = bi;
        }
        // Children: internal ones contiguous from childBase, leaves' triangles from triangleBase.
        uint32_t inner = 0, leafTriangles = 0;
        for (uint32_t i = 0; i < n; ++i) {
            if (openable(e[i])) ++inner;
            else leafTriangles += e[i].b;
        }
        gpu::WideNode w{};
        w.childBase = uint32_t(out.nodes.size());
        w.triangleBase = triangleCount_;
        out.nodes.resize(out.nodes.size() + inner);
        taskA.resize(out.nodes.size());
        taskB.resize(out.nodes.size());
        triangleCount_ += leafTriangles;
        uint32_t exps[3];
        for (int k = 0; k < 3; ++k) exps[k] = wideExponent(lo[k], hi[k]);
        w.origin = lo;
        uint32_t imask = 0, nextInner = 0, offset = 0;
        uint32_t meta[8] = {}, qlo[3][8] = {}, qhi[3][8] = {};
        for (uint32_t s = 0; s < 8; ++s) {
            const int i = entryOfSlot[s];
            if (i < 0) continue;
            const Entry& c = e[i];
            for (int k = 0; k < 3; ++k) {
                qlo[k][s] = quantizeLow(c.lo[k], lo[k], exps[k]);
                qhi[k][s] = quantizeHigh(c.hi[k], lo[k], exps[k]);
            }
            if (openable(c)) {
                imask |= 1u << s;
                meta[s] = gpu::kWideInnerMeta | (24u + s);
                taskA[w.childBase + nextInner] = c.a;
                taskB[w.childBase + nextInner] = c.b;
                ++nextInner;
            } else {
                meta[s] = (((1u << c.b) - 1u) << 5) | offset;
                for (uint32_t t = 0; t < c.b; ++t) {
                    const uint32_t prim = bvh_.primIndices[c.a + t];
                    const gpu::Triangle& tri = tris_[prim];
                    out.triangles[w.triangleBase + offset + t] = {tri.v0, prim, tri.v1, tri.flags, tri.v2, 0u};
                }
                offset += c.b;
            }
        }
        w.exponents = exps[0] | exps[1] << 8 | exps[2] << 16 | imask << 24;
        auto pack = [](const uint32_t* bytes) { return bytes[0] | bytes[1] << 8 | bytes[2] << 16 | bytes[3] << 24; };
        w.meta = {pack(meta), pack(meta + 4)};
        glm::uvec4* q[3] = {&w.qx, &w.qy, &w.qz};
        for (int k = 0; k < 3; ++k) *q[k] = {pack(qlo[k]), pack(qlo[k] + 4), pack(qhi[k]), pack(qhi[k] + 4)};
        out.nodes[index] = w;
    }

public:
    // Smallest e (biased, 1..254) with origin + 255 * 2^e >= hi as the traversal computes it.
    static uint32_t wideExponent(float lo, float hi) {
        const float r = (hi - lo) / 255.0f;
        int e = -126;
        if (r > 0.0f) {
            int x = 0;
            std::frexp(r, &x); // r = m * 2^x, m in [0.5, 1): 2^x >= r
            e = std::clamp(x, -126, 127);
        }
        while (e > -126 && wideDequantize(lo, 255, uint32_t(e - 1 + 127)) >= hi) --e;
        while (e < 127 && wideDequantize(lo, 255, uint32_t(e + 127)) < hi) ++e;
        return uint32_t(e + 127);
    }
    static float estimate(float c, float origin, uint32_t exp) {
        const float x = (c - origin) / powerOfTwo(int(exp) - 127);
        return x > 255.0f ? 255.0f : x > 0.0f ? x : 0.0f; // NaN-free input assumed; x < 0 cannot be
    }
    // Largest q with dequantize(q) <= c.
    static uint32_t quantizeLow(float c, float origin, uint32_t exp) {
        uint32_t q = uint32_t(std::floor(estimate(c, origin, exp)));
        while (q > 0 && wideDequantize(origin, q, exp) > c) --q;
        while (q < 255 && wideDequantize(origin, q + 1, exp) <= c) ++q;
        return q;
    }
    // Smallest q with dequantize(q) >= c.
    static uint32_t quantizeHigh(float c, float origin, uint32_t exp) {
        uint32_t q = uint32_t(std::ceil(estimate(c, origin, exp)));
        while (q < 255 && wideDequantize(origin, q, exp) < c) ++q;
        while (q > 0 && wideDequantize(origin, q - 1, exp) >= c) --q;
        return q;
    }

private:
    const Bvh& bvh_;
    const std::vector<gpu::Triangle>& tris_;
    uint32_t triangleCount_ = 0;
};

} // namespace

float wideDequantize(float origin, uint32_t q, uint32_t biasedExponent) {
    volatile float scaled = float(q) * powerOfTwo(int(biasedExponent) - 127); // exact: q < 2^8
    return origin + scaled;
}

WideBvh collapseWide(const Bvh& binary, const std::vector<gpu::Triangle>& triangles) {
    return Collapse(binary, triangles).run();
}

} // namespace canopy::reference
