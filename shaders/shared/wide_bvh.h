// The 8-wide compressed BVH (Ylitie, Karras & Laine 2017, "Efficient Incoherent Ray Traversal on
// GPUs Through Compressed Wide BVHs", HPG): its 80-byte nodes with child boxes quantized to 8 bits
// per plane against the node's origin and power-of-two scales, its triangles in leaf order, and
// the push constants of the collapse (wide_collapse.comp) and the traversal (traverse_wide.comp).
// Shared by C++ and GLSL. Why 8 wide and not 4: the stack traversal's time goes to node fetches
// and the dependent loads behind them (docs/benchmarks.md); 8 children per 80 bytes cut both the
// nodes a ray visits (~1/3 of the binary tree's levels) and the bytes per child box (10 against
// 32), and the paper's octant-ordered node groups need no per-child sort. Leaves of at most 3
// triangles are the layout's own limit (3 bits of unary count per child, 24 triangles per node);
// larger binary leaves are split by the collapse.
#ifndef CANOPY_WIDE_BVH_H
#define CANOPY_WIDE_BVH_H
#include "gpu_layout.h"

#ifdef __cplusplus
namespace canopy::gpu {
#endif

CANOPY_CONST uint kWideArity = 8u;
CANOPY_CONST uint kWideLeafMax = 3u;        // triangles of one leaf child
CANOPY_CONST uint kWideInnerMeta = 0x20u;   // meta of an internal child: 0b001 << 5 | (24 + slot)
CANOPY_CONST uint kWideMaxLevels = 96u;     // level dispatches the collapse may record (then its tail loops on)

// One node, 80 bytes, read as five 16-byte words by the traversal.
//  origin, exponents: child box plane = origin + q * 2^(e - 127), q one byte; e per axis, one byte
//    each in bits 0..23 of `exponents`, bits 24..31 the internal-child mask (bit s: slot s is a node).
//  childBase: the first internal child; the internal children lie contiguously in slot order.
//  triangleBase: the first triangle of the leaf children; meta's low 5 bits offset from it.
//  meta: one byte per slot: 0 empty; kWideInnerMeta | (24 + s) internal; unary(count) << 5 | offset
//    a leaf of count (1..3) triangles.
//  qlo / qhi per axis: x, y, z words; word 0 slots 0..3 (slot 0 in the low byte), word 1 slots 4..7,
//    word 2 and 3 the same for the upper planes.
struct WideNode {
    vec3 origin; uint exponents;
    uint childBase; uint triangleBase; uvec2 meta;
    uvec4 qx;
    uvec4 qy;
    uvec4 qz;
};

// A triangle in leaf order: its vertices and, for the hit, the scene's flattened triangle index
// (prim) and the flags the traversal checks (Triangle.flags). 48 bytes
struct WideTriangle {
    vec3 v0; uint prim;
    vec3 v1; uint flags;
    vec3 v2; uint pad;
};

// What the collapse wrote, on the GPU. 16 bytes
struct WideHeader {
    uint nodeCount;      // nodes allocated (the root is node 0)
    uint triangleCount;  // triangles written (the scene's count when valid)
    uint depth;          // levels of nodes (1: the root alone)
    uint root;           // 0, or kInvalid for an empty tree
};

// One level of the collapse: its nodes [begin, end) and the grid of its dispatch, which the last
// workgroup of the level before writes. 32 bytes
struct WideLevel {
    uint begin; uint end; uint doneGroups; uint pad0;
    uint gridX; uint gridY; uint gridZ; uint pad1;
};

#ifndef __cplusplus
layout(buffer_reference, scalar, buffer_reference_align = 4) buffer WideNodeBuffer { WideNode v[]; };
layout(buffer_reference, scalar, buffer_reference_align = 4) buffer WideTriangleBuffer { WideTriangle v[]; };
layout(buffer_reference, scalar, buffer_reference_align = 4) coherent buffer WideHeaderBuffer { WideHeader h; };
layout(buffer_reference, scalar, buffer_reference_align = 4) coherent buffer WideLevelBuffer { WideLevel v[]; };
// A node's source while it waits for its level: (binary node, kInvalid), or a range of sorted
// primitive positions (first, count) with count > kWideLeafMax (a large binary leaf cut in halves).
layout(buffer_reference, scalar, buffer_reference_align = 8) coherent buffer WideTaskBuffer { uvec2 v[]; };
#endif

// wide_collapse: one invocation per node of `level`: the binary node's descendants gathered
// greedily (the largest box opened first) into up to 8 children, ordered by octant, quantized; the
// internal children queued for the next level, the leaves' triangles copied in leaf order.
struct WideCollapseArgs {
    CANOPY_REF(NodeBuffer) binaryNodes;
    CANOPY_REF(LeafBuffer) binaryLeaves;
    CANOPY_REF(UintBuffer) prims;             // sorted position -> triangle
    CANOPY_REF(TriangleBuffer) triangles;     // the scene's, flattened order
    CANOPY_REF(LbvhHeaderBuffer) binaryHeader;// the binary root (never read on the CPU)
    CANOPY_REF(WideNodeBuffer) nodes;
    CANOPY_REF(WideTriangleBuffer) wideTriangles;
    CANOPY_REF(WideTaskBuffer) tasks;         // one per node
    CANOPY_REF(WideHeaderBuffer) header;
    CANOPY_REF(WideLevelBuffer) levels;       // kWideMaxLevels + 1
    uint level;
    uint tail;                                // 1: one workgroup finishes every level from `level` on
    uint capacity;                            // nodes and triangles the buffers hold
    uint localSize;
};

// traverse_wide: closest hit or any hit per ray (as TraverseArgs, over the wide tree).
struct WideTraverseArgs {
    CANOPY_REF(RayBuffer) rays;
    CANOPY_REF(HitBuffer) hits;
    CANOPY_REF(WideNodeBuffer) nodes;
    CANOPY_REF(WideTriangleBuffer) triangles;
    CANOPY_REF(CounterBuffer) counters;
    CANOPY_REF(WideHeaderBuffer) header;      // the root comes from the GPU collapse
    CANOPY_REF(UintBuffer) stats;             // with STATS: triangle tests, their slots, node visits
    CANOPY_REF(SceneRefsBuffer) scene;        // with TRIANGLE_FLAGS: what the alpha test reads
    CANOPY_REF(UintBuffer) rayIds;
    CANOPY_REF(UintBuffer) liveCount;
    uint rayCount;
    uint stepCap;
    uint raysPerId;
    uint pad;
};

#ifdef __cplusplus
static_assert(sizeof(WideNode) == 80, "WideNode layout");
static_assert(sizeof(WideTriangle) == 48, "WideTriangle layout");
static_assert(sizeof(WideHeader) == 16, "WideHeader layout");
static_assert(sizeof(WideLevel) == 32, "WideLevel layout");
static_assert(sizeof(WideCollapseArgs) == 96, "WideCollapseArgs layout");
static_assert(sizeof(WideTraverseArgs) == 96, "WideTraverseArgs layout");
} // namespace canopy::gpu
#endif
#endif
