#version 460
// traverse_wide: one ray per thread over the 8-wide compressed BVH (Ylitie, Karras & Laine 2017,
// "Efficient Incoherent Ray Traversal on GPUs Through Compressed Wide BVHs", section 4 and
// Algorithm 1; layout shared/wide_bvh.h). The traversal state is a node group (a node's child base
// and a hit mask of its internal children, one bit per slot XOR the ray's octant, so the highest bit
// is the nearest child by the collapse's octant order, with the node's imask in the low byte) and a
// triangle group (a triangle base and a 24-bit mask of the hit leaves' triangles), both in
// registers; the stack (kWideStackSize entries of 8 bytes) holds node groups with children left and
// triangle groups postponed while few lanes of the subgroup have triangles to test (the paper's
// postponing, its threshold 20% of the lanes). Each loop step tests one triangle or visits one node.
// Closest hit, or with ANY_HIT the first hit found.
//
// The child boxes: the paper's decoding, one fused multiply-add per plane in ray space (t = q *
// (2^e / d) + (origin - o) / d, the byte q read as 1 + q/256 without a conversion: unitByte),
// the near and far planes picked per axis by the ray's direction (no min/max per slot), the meta
// bytes of four slots decoded at once into hit bits, an empty half of the node skipped. The test
// is conservative: each axis's near and far constants are widened by a bound on the rounding of
// that form against the exact plane the collapse checked (see `axisSlack`), so a box the exact
// ray enters is never missed. Triangles with intersect.glsl's watertight test and, with
// TRIANGLE_FLAGS, surface.glsl's filter. The step cap and the stack
// bound raise the same error flags as traverse_stack.comp.
#extension GL_GOOGLE_include_directive : require
#extension GL_KHR_shader_subgroup_basic : require
#extension GL_KHR_shader_subgroup_arithmetic : require
#extension GL_KHR_shader_subgroup_ballot : require
#include "shared/compute.glsl"
#include "shared/intersect.glsl"
#include "shared/lbvh_args.h"
#include "shared/wide_bvh.h"
#include "shared/texture_sample.glsl"
#include "shared/surface.glsl"

layout(constant_id = 1) const uint ANY_HIT = 0;
layout(constant_id = 2) const uint STATS = 0;          // count triangle tests and node visits
layout(constant_id = 3) const uint TRIANGLE_FLAGS = 0; // the scene has alpha-masked or single-sided triangles

layout(push_constant, scalar) uniform Push { WideTraverseArgs args; };

uint triangleTests = 0u, nodeVisits = 0u;

// As traverse_stack.comp's countVisits, with triangle tests in the place of leaf visits.
void countVisits() {
    uint lanes = subgroupBallotBitCount(subgroupBallot(true));
    uint sumTests = subgroupAdd(triangleTests), maxTests = subgroupMax(triangleTests), sumNodes = subgroupAdd(nodeVisits);
    if (subgroupElect()) {
        atomicAdd(args.stats.v[0], sumTests);
        atomicAdd(args.stats.v[1], maxTests * lanes);
        atomicAdd(args.stats.v[2], sumNodes);
    }
}

// 1 + q / 256 for byte q = j (0..3) of w: the byte put in the top bits of the mantissa of 1.0, an
// integer shift and mask in the place of an int-to-float conversion (a quarter-rate instruction on
// NVIDIA's GPUs, and the child test needs 48 per node). t = q s + c = fma(1 + q/256, 256 s, c - 256 s).
float unitByte(uint w, uint j) { return uintBitsToFloat(((w >> (8u * j)) << 15 & 0x007F8000u) | 0x3F800000u); }

// The slack of one axis's plane distances. t = fma(1 + q/256, 256 s, c - 256 s) with s = 2^e *
// invDir (exact: a power of two times a float), c = (origin - o) * invDir (two roundings, and
// invDir's own, up to 2.5 ulp in Vulkan), the shifted constant's two roundings and the fma's (or a
// multiply and an add's, where a driver splits it) differs from the exact distance of the plane the
// collapse checked, origin + q * 2^e rounded to float, by less than 11 units of roundoff of |c| and
// 2300 of |s| (taken as 16 of |c| + 512 |s|), plus that plane's own rounding, one unit of
// |origin| (taken as 4 of |origin * invDir|), and an absolute floor for flushed denormals. Widening
// the near and far distances by it keeps the test conservative: at worst a box is entered that
// the exact ray only grazes. (A node more than ~1e18 wide met by a ray with a direction component
// below 1e-20 would overflow s: no scene comes near it.)
float axisSlack(float c, float s, float originTimesInv) {
    const float g16 = 16.0 * 5.9604645e-8 / (1.0 - 16.0 * 5.9604645e-8);
    const float g4 = 4.0 * 5.9604645e-8 / (1.0 - 4.0 * 5.9604645e-8);
    return g16 * (abs(c) + 512.0 * abs(s)) + g4 * abs(originTimesInv) + 1e-30;
}

void trace(uint index) {
    Ray ray = loadRay(args.rays, index);
    Hit best = Hit(ray.tmax, kInvalid, 0.0, 0.0);
    if (args.header.h.root == kInvalid || !(ray.tmax >= ray.tmin)) {
        storeHit(args.hits, index, Hit(kBig, kInvalid, 0.0, 0.0));
        return;
    }
    RaySetup rs = setupRay(ray.origin, ray.dir, ray.tmin);
    // Which of a slot's planes the ray meets first, per axis: the upper one where invDir < 0; the
    // same signs give the ray's octant.
    bvec3 negative = lessThan(rs.invDir, vec3(0.0));
    uint octant = (negative.x ? 4u : 0u) | (negative.y ? 2u : 0u) | (negative.z ? 1u : 0u);
    uint octantInv = 7u - octant;
    uint octantInv4 = octantInv * 0x01010101u;
    uint stackLimit = args.stackLimit == 0u ? kWideStackSize : min(args.stackLimit, kWideStackSize);

    uvec2 stack[kWideStackSize];
    uint sp = 0u;
    uvec2 nodeGroup = uvec2(0u, 0x80000000u); // the root: node 0, one hit bit
    uvec2 triGroup = uvec2(0u);
    uint steps = 0u;
    // Nodes (80 bytes) and triangles (48) in 16-byte words: whole-word loads (buffers.glsl).
    Words16 words = Words16(uint64_t(args.nodes));
    Words16 triangleWords = Words16(uint64_t(args.triangles));
    for (;;) {
        if (++steps > args.stepCap) {
            atomicOr(args.counters.c.errorFlags, kErrorStepCap);
            break;
        }
        // Postponing (the paper's section 4): while a node group waits too and fewer than a fifth
        // of the subgroup's lanes have triangles to test, the triangle group goes to the stack,
        // only into its lowest third (so at most kWideStackSize / 3 entries are triangle groups).
        uint lanes = subgroupBallotBitCount(subgroupBallot(true));
        uint testing = subgroupBallotBitCount(subgroupBallot(triGroup.y != 0u));
        if (triGroup.y != 0u && nodeGroup.y > 0x00FFFFFFu && 5u * testing < lanes && sp < stackLimit / 3u) {
            stack[sp++] = triGroup;
            triGroup.y = 0u;
        }
        if (triGroup.y != 0u) {
            uint bit = uint(findMSB(triGroup.y));
            triGroup.y &= ~(1u << bit);
            uint at = triGroup.x + bit;
            ++triangleTests;
            uvec4 t0 = triangleWords.v[3u * at], t1 = triangleWords.v[3u * at + 1u], t2 = triangleWords.v[3u * at + 2u];
            WideTriangle tri = WideTriangle(uintBitsToFloat(t0.xyz), t0.w, uintBitsToFloat(t1.xyz), t1.w,
                                            uintBitsToFloat(t2.xyz), t2.w);
            float t, u, v;
            if (intersectTriangle(rs, tri.v0, tri.v1, tri.v2, ray.tmin, best.t, t, u, v)) {
                // Shadow rays (any hit) cross transmissive surfaces, attenuated (surface.glsl).
                if (TRIANGLE_FLAGS != 0u && tri.flags != 0u &&
                    !(ANY_HIT != 0u ? acceptShadowHit(args.scene, args.scene.s.triangles.v[tri.prim], tri.prim, ray.dir, u, v, best)
                                    : acceptFlaggedHit(args.scene, args.scene.s.triangles.v[tri.prim], tri.prim, ray.dir, u, v)))
                    continue;
                best = Hit(t, tri.prim, u, v);
                if (ANY_HIT != 0u) break;
            }
            continue;
        }
        if (nodeGroup.y > 0x00FFFFFFu) {
            uint bit = uint(findMSB(nodeGroup.y));
            uint slot = (bit - 24u) ^ octantInv;
            uint node = nodeGroup.x + bitCount(nodeGroup.y & ((1u << slot) - 1u)); // internal children before it
            nodeGroup.y &= ~(1u << bit);
            if (nodeGroup.y > 0x00FFFFFFu) {
                if (sp >= stackLimit) {
                    atomicOr(args.counters.c.errorFlags, kErrorStackOverflow);
                    break;
                }
                stack[sp++] = nodeGroup;
            }
            ++nodeVisits;
            uvec4 w0 = words.v[5u * node], w1 = words.v[5u * node + 1u];
            uvec4 wx = words.v[5u * node + 2u], wy = words.v[5u * node + 3u], wz = words.v[5u * node + 4u];
            vec3 origin = uintBitsToFloat(w0.xyz);
            // Per axis: t = q s + c, s = 2^e / d, c = (origin - o) / d, the near constant lowered
            // and the far one raised by the axis's slack, then shifted for unitByte's 1 + q/256.
            vec3 s = vec3(uintBitsToFloat((w0.w & 0xFFu) << 23), uintBitsToFloat(((w0.w >> 8) & 0xFFu) << 23),
                          uintBitsToFloat(((w0.w >> 16) & 0xFFu) << 23)) * rs.invDir;
            vec3 originInv = origin * rs.invDir;
            vec3 c = (origin - rs.origin) * rs.invDir;
            vec3 slack = vec3(axisSlack(c.x, s.x, originInv.x), axisSlack(c.y, s.y, originInv.y), axisSlack(c.z, s.z, originInv.z));
            vec3 s256 = s * 256.0;
            vec3 cNear = (c - slack) - s256, cFar = (c + slack) - s256;
            uint hits = 0u;
            for (uint h = 0u; h < 2u; ++h) {
                uint meta4 = w1[2u + h];
                if (meta4 == 0u) continue; // four empty slots
                // Four slots at once: an internal child (meta 0b001 11sss) gives its octant bit
                // 24 + (slot ^ octantInv), a leaf its unary triangle count at its offset.
                uint inner4 = (meta4 & (meta4 << 1)) & 0x10101010u;
                uint innerBytes4 = (inner4 >> 4) * 0xFFu;
                uint bitIndex4 = (meta4 ^ (octantInv4 & innerBytes4)) & 0x1F1F1F1Fu;
                uint childBits4 = (meta4 >> 5) & 0x07070707u;
                uint nearX = negative.x ? wx[2u + h] : wx[h], farX = negative.x ? wx[h] : wx[2u + h];
                uint nearY = negative.y ? wy[2u + h] : wy[h], farY = negative.y ? wy[h] : wy[2u + h];
                uint nearZ = negative.z ? wz[2u + h] : wz[h], farZ = negative.z ? wz[h] : wz[2u + h];
                for (uint j = 0u; j < 4u; ++j) {
                    float enter = max(max(fma(unitByte(nearX, j), s256.x, cNear.x), fma(unitByte(nearY, j), s256.y, cNear.y)),
                                      max(fma(unitByte(nearZ, j), s256.z, cNear.z), ray.tmin));
                    float leave = min(min(fma(unitByte(farX, j), s256.x, cFar.x), fma(unitByte(farY, j), s256.y, cFar.y)),
                                      min(fma(unitByte(farZ, j), s256.z, cFar.z), best.t));
                    if (enter <= leave)
                        hits |= bitfieldExtract(childBits4, int(8u * j), 8) << bitfieldExtract(bitIndex4, int(8u * j), 8);
                }
            }
            nodeGroup = uvec2(w1.x, (hits & 0xFF000000u) | (w0.w >> 24));
            triGroup = uvec2(w1.y, hits & 0x00FFFFFFu);
            continue;
        }
        if (sp == 0u) break;
        uvec2 popped = stack[--sp];
        if (popped.y > 0x00FFFFFFu) nodeGroup = popped;
        else triGroup = popped;
    }
    if (best.prim == kInvalid) best.t = kBig;
    storeHit(args.hits, index, best);
}

void main() {
    uint i = threadIndex();
    uint count = uint64_t(args.liveCount) != 0ul ? args.liveCount.v[0] * args.raysPerId : args.rayCount;
    if (i >= count) return;
    uint index = uint64_t(args.rayIds) != 0ul ? args.rayIds.v[i / args.raysPerId] * args.raysPerId + i % args.raysPerId : i;
    trace(index);
    if (STATS != 0u) countVisits();
}
