#version 460
// wide_collapse: the binary tree (the GPU's LBVH or an uploaded SAH tree) collapsed into the 8-wide
// compressed BVH of Ylitie, Karras & Laine 2017 (layout: shared/wide_bvh.h), top-down, one level of
// wide nodes per dispatch, one invocation per node. A node's source waits in `tasks` at the node's
// own index; the node gathers up to 8 children by opening the largest box first, gives them slots
// by octant, quantizes their boxes, allocates its internal children (contiguous, atomically) and
// queues them for the next level, and copies its leaves' triangles into the wide triangle array.
// The last workgroup of a level writes the next level's range and grid (no host round trip). With
// `tail`, one workgroup finishes every level left, a level per loop round between barriers.
// The same steps in the same float operations as engine/reference/wide_collapse.cpp (precise: no
// fused multiply-add), so the two trees are equal node for node.
#extension GL_GOOGLE_include_directive : require
#include "shared/compute.glsl"
#include "shared/lbvh_args.h"
#include "shared/wide_bvh.h"

layout(push_constant, scalar) uniform Push { WideCollapseArgs args; };

struct Entry {
    uint a, b;   // binary node a (b == kInvalid), or sorted primitive positions [a, a + b)
    vec3 lo, hi;
};

bool openable(Entry e) { return e.b == kInvalid || e.b > kWideLeafMax; }

float halfArea(Entry e) {
    precise vec3 d = e.hi - e.lo;
    precise float xy = d.x * d.y, yz = d.y * d.z, zx = d.z * d.x;
    precise float a = (xy + yz) + zx;
    return a;
}

// A leaf's range; an internal node's only when both children are leaves whose ranges follow each other.
bool refRange(uint ref, out uint first, out uint count) {
    first = 0u;
    count = 0u;
    if ((ref & kLeafBit) != 0u) {
        BvhLeaf leaf = args.binaryLeaves.v[ref & ~kLeafBit];
        first = leaf.first;
        count = leaf.count;
        return true;
    }
    BvhNode n = args.binaryNodes.v[ref];
    if ((n.left & kLeafBit) == 0u || (n.right & kLeafBit) == 0u) return false;
    BvhLeaf l = args.binaryLeaves.v[n.left & ~kLeafBit], r = args.binaryLeaves.v[n.right & ~kLeafBit];
    if (l.first + l.count != r.first) return false;
    first = l.first;
    count = l.count + r.count;
    return true;
}

// A subtree of at most 3 triangles in consecutive positions becomes one leaf; larger ones stay nodes.
Entry childEntry(uint ref, vec3 lo, vec3 hi) {
    uint first, count;
    if ((ref & kLeafBit) != 0u) {
        refRange(ref, first, count);
        return Entry(first, count, lo, hi);
    }
    BvhNode n = args.binaryNodes.v[ref];
    uint lf, lc, rf, rc;
    if (refRange(n.left, lf, lc) && refRange(n.right, rf, rc) && lf + lc == rf && lc + rc <= kWideLeafMax)
        return Entry(lf, lc + rc, lo, hi);
    return Entry(ref, kInvalid, lo, hi);
}

Entry rangeEntry(uint first, uint count) {
    Triangle t0 = args.triangles.v[args.prims.v[first]];
    Entry e = Entry(first, count, t0.v0, t0.v0);
    for (uint i = first; i < first + count; ++i) {
        Triangle t = args.triangles.v[args.prims.v[i]];
        e.lo = min(e.lo, min(t.v0, min(t.v1, t.v2)));
        e.hi = max(e.hi, max(t.v0, max(t.v1, t.v2)));
    }
    return e;
}

void openEntry(Entry e, out Entry first, out Entry second) {
    if (e.b == kInvalid) {
        BvhNode n = args.binaryNodes.v[e.a];
        first = childEntry(n.left, n.lmin, n.lmax);
        second = childEntry(n.right, n.rmin, n.rmax);
    } else {
        uint h = e.b / 2u;
        first = rangeEntry(e.a, h);
        second = rangeEntry(e.a + h, e.b - h);
    }
}

float powerOfTwo(int e) { return uintBitsToFloat(uint(e + 127) << 23); }

// As the traversal dequantizes a plane: origin + q * 2^e, no fused multiply-add.
float dequantize(float origin, uint q, int e) {
    precise float scaled = float(q) * powerOfTwo(e);
    precise float plane = origin + scaled;
    return plane;
}

// Smallest e with origin + 255 * 2^e >= hi (engine/reference/wide_collapse.cpp's wideExponent).
int wideExponent(float lo, float hi) {
    precise float r = (hi - lo) / 255.0;
    int e = -126;
    if (r > 0.0) {
        int x;
        frexp(r, x);
        e = clamp(x, -126, 127);
    }
    while (e > -126 && dequantize(lo, 255u, e - 1) >= hi) --e;
    while (e < 127 && dequantize(lo, 255u, e) < hi) ++e;
    return e;
}

float estimate(float c, float origin, int e) {
    precise float x = (c - origin) / powerOfTwo(e);
    return x > 255.0 ? 255.0 : x > 0.0 ? x : 0.0;
}

uint quantizeLow(float c, float origin, int e) {
    uint q = uint(floor(estimate(c, origin, e)));
    while (q > 0u && dequantize(origin, q, e) > c) --q;
    while (q < 255u && dequantize(origin, q + 1u, e) <= c) ++q;
    return q;
}

uint quantizeHigh(float c, float origin, int e) {
    uint q = uint(ceil(estimate(c, origin, e)));
    while (q < 255u && dequantize(origin, q, e) < c) ++q;
    while (q > 0u && dequantize(origin, q - 1u, e) >= c) --q;
    return q;
}

void collapseNode(uvec2 task, uint index, uint level) {
    Entry e[8];
    uint n;
    Entry self = Entry(task.x, task.y, vec3(0.0), vec3(0.0));
    if (openable(self)) {
        openEntry(self, e[0], e[1]);
        n = 2u;
    } else {
        e[0] = rangeEntry(self.a, self.b); // the root of a tree that is one small leaf
        n = 1u;
    }
    while (n < 8u) {
        int best = -1;
        float bestArea = -1.0;
        for (uint i = 0u; i < n; ++i) {
            if (!openable(e[i])) continue;
            float a = halfArea(e[i]);
            if (a > bestArea) { bestArea = a; best = int(i); }
        }
        if (best < 0) break;
        Entry c0, c1;
        openEntry(e[best], c0, c1);
        e[best] = c0;
        e[n] = c1;
        ++n;
    }
    vec3 lo = e[0].lo, hi = e[0].hi;
    for (uint i = 1u; i < n; ++i) {
        lo = min(lo, e[i].lo);
        hi = max(hi, e[i].hi);
    }
    // Slot s (bit 2: x < 0, bit 1: y < 0, bit 0: z < 0) holds the child nearest along its diagonal.
    precise vec3 centre = (lo + hi) * 0.5;
    float cost[64];
    for (uint i = 0u; i < n; ++i) {
        precise vec3 c = (e[i].lo + e[i].hi) * 0.5;
        precise vec3 d = c - centre;
        for (uint s = 0u; s < 8u; ++s) {
            float x = (s & 4u) != 0u ? -d.x : d.x, y = (s & 2u) != 0u ? -d.y : d.y, z = (s & 1u) != 0u ? -d.z : d.z;
            precise float k = (x + y) + z;
            cost[i * 8u + s] = k;
        }
    }
    int entryOfSlot[8] = int[8](-1, -1, -1, -1, -1, -1, -1, -1);
    uint assigned = 0u, taken = 0u;
    for (uint round = 0u; round < n; ++round) {
        int bi = -1, bs = -1;
        float bc = 0.0;
        for (uint i = 0u; i < n; ++i) {
            if ((assigned & (1u << i)) != 0u) continue;
            for (uint s = 0u; s < 8u; ++s) {
                if ((taken & (1u << s)) != 0u) continue;
                float c = cost[i * 8u + s];
                if (bi < 0 || c < bc) { bi = int(i); bs = int(s); bc = c; }
            }
        }
        assigned |= 1u << uint(bi);
        taken |= 1u << uint(bs);
        entryOfSlot[bs] = bi;
    }
    uint inner = 0u, leafTriangles = 0u;
    for (uint i = 0u; i < n; ++i) {
        if (openable(e[i])) ++inner;
        else leafTriangles += e[i].b;
    }
    uint childBase = inner > 0u ? atomicAdd(args.header.h.nodeCount, inner) : 0u;
    uint triangleBase = leafTriangles > 0u ? atomicAdd(args.header.h.triangleCount, leafTriangles) : 0u;
    atomicMax(args.header.h.depth, level + 1u);
    // A malformed binary tree could ask for more than the buffers hold: its nodes stay unwritten
    // (the checker and the traversal's guards see it), never a write out of range.
    bool fits = childBase + inner <= args.capacity && triangleBase + leafTriangles <= args.capacity;
    int ex[3];
    for (int k = 0; k < 3; ++k) ex[k] = wideExponent(lo[k], hi[k]);
    uint imask = 0u, nextInner = 0u, offset = 0u;
    uvec2 meta = uvec2(0u);
    uvec4 q[3] = uvec4[3](uvec4(0u), uvec4(0u), uvec4(0u));
    for (uint s = 0u; s < 8u; ++s) {
        int i = entryOfSlot[s];
        if (i < 0) continue;
        Entry c = e[i];
        uint shift = 8u * (s & 3u), word = s >> 2;
        for (int k = 0; k < 3; ++k) {
            q[k][word] |= quantizeLow(c.lo[k], lo[k], ex[k]) << shift;
            q[k][word + 2u] |= quantizeHigh(c.hi[k], lo[k], ex[k]) << shift;
        }
        uint m;
        if (openable(c)) {
            imask |= 1u << s;
            m = kWideInnerMeta | (24u + s);
            if (fits) args.tasks.v[childBase + nextInner] = uvec2(c.a, c.b);
            ++nextInner;
        } else {
            m = (((1u << c.b) - 1u) << 5) | offset;
            for (uint t = 0u; t < c.b && fits; ++t) {
                uint prim = args.prims.v[c.a + t];
                Triangle tri = args.triangles.v[prim];
                args.wideTriangles.v[triangleBase + offset + t] = WideTriangle(tri.v0, prim, tri.v1, tri.flags, tri.v2, 0u);
            }
            offset += c.b;
        }
        meta[word] |= m << shift;
    }
    WideNode w;
    w.origin = lo;
    w.exponents = uint(ex[0] + 127) | uint(ex[1] + 127) << 8 | uint(ex[2] + 127) << 16 | imask << 24;
    w.childBase = childBase;
    w.triangleBase = triangleBase;
    w.meta = meta;
    w.qx = q[0];
    w.qy = q[1];
    w.qz = q[2];
    args.nodes.v[index] = w;
}

// As dispatch() in engine/core/compute_program.h: beyond 65535 groups the grid folds into Y.
void writeLevel(uint level, uint begin, uint end) {
    uint groups = (end - begin + args.localSize - 1u) / args.localSize;
    uint y = max((groups + 65534u) / 65535u, 1u);
    args.levels.v[level].begin = begin;
    args.levels.v[level].end = end;
    args.levels.v[level].gridX = (groups + y - 1u) / y;
    args.levels.v[level].gridY = groups == 0u ? 0u : y;
    args.levels.v[level].gridZ = 1u;
}

shared uint sEnd;
shared uint sLast;

// The root's task, on level 0 (one invocation): node 0 of the binary tree, or its only leaf.
bool rootTask(out uvec2 task) {
    uint root = args.binaryHeader.h.root;
    if (root == kInvalid) {
        args.header.h.root = kInvalid;
        return false;
    }
    args.header.h.root = 0u;
    args.header.h.nodeCount = 1u;
    if ((root & kLeafBit) != 0u) {
        BvhLeaf leaf = args.binaryLeaves.v[root & ~kLeafBit];
        task = uvec2(leaf.first, leaf.count);
    } else {
        task = uvec2(root, kInvalid);
    }
    return true;
}

void main() {
    uint lid = gl_LocalInvocationID.x;
    if (args.tail != 0u) {
        // One workgroup: every level from args.level on, a level per round.
        uint level = args.level;
        uint begin = args.levels.v[level].begin, end = args.levels.v[level].end;
        // Nothing left: the levels before ran out (a level of no workgroup writes no next level,
        // whose range stays the cleared [0, 0)).
        if (begin >= end) return;
        for (;;) {
            for (uint i = begin + lid; i < end; i += gl_WorkGroupSize.x) collapseNode(args.tasks.v[i], i, level);
            memoryBarrierBuffer();
            barrier();
            if (lid == 0u) sEnd = atomicAdd(args.header.h.nodeCount, 0u);
            barrier();
            uint next = sEnd;
            if (next == end) break;
            begin = end;
            end = next;
            ++level;
            barrier();
        }
        return;
    }
    uint level = args.level;
    uint begin = 0u, end = 1u;
    if (level == 0u) {
        uvec2 task;
        if (threadIndex() == 0u && rootTask(task)) collapseNode(task, 0u, 0u);
    } else {
        begin = args.levels.v[level].begin;
        end = args.levels.v[level].end;
        uint i = begin + threadIndex();
        if (i < end) collapseNode(args.tasks.v[i], i, level);
    }
    // The last workgroup of the level writes the next one's range and grid.
    memoryBarrierBuffer();
    barrier();
    if (lid == 0u) {
        uint groups = level == 0u ? 1u : args.levels.v[level].gridX * args.levels.v[level].gridY;
        sLast = atomicAdd(args.levels.v[level].doneGroups, 1u) + 1u == groups ? 1u : 0u;
        if (sLast != 0u) {
            memoryBarrierBuffer();
            uint next = atomicAdd(args.header.h.nodeCount, 0u);
            writeLevel(level + 1u, level == 0u ? min(next, 1u) : end, next);
        }
    }
}
