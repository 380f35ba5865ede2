#version 460
// traverse_wide: one ray per thread over the 8-wide compressed BVH (Ylitie, Karras & Laine 2017,
// "Efficient Incoherent Ray Traversal on GPUs Through Compressed Wide BVHs", Algorithm 1; layout
// shared/wide_bvh.h). The traversal state is a node group (a node's child base and a hit mask of
// its internal children, one bit per slot XOR the ray's octant, so the highest bit is the nearest
// child by the collapse's octant order) and a triangle group (a triangle base and a 24-bit mask of
// the hit leaves' triangles); the stack holds node groups with children left. Each loop step tests
// one triangle or visits one node. Closest hit, or with ANY_HIT the first hit found. Child boxes
// are dequantized (no fused multiply-add, as the collapse checked them) and tested with the stack
// traversal's conservative slab test; triangles with intersect.glsl's watertight test and, with
// TRIANGLE_FLAGS, surface.glsl's filter. The step cap and the stack bound raise the same error
// flags as traverse_stack.comp.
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

float dequantize(float origin, uint q, float scale) {
    precise float scaled = float(q) * scale;
    precise float plane = origin + scaled;
    return plane;
}

void trace(uint index) {
    Ray ray = loadRay(args.rays, index);
    Hit best = Hit(ray.tmax, kInvalid, 0.0, 0.0);
    if (args.header.h.root == kInvalid || !(ray.tmax >= ray.tmin)) {
        storeHit(args.hits, index, Hit(kBig, kInvalid, 0.0, 0.0));
        return;
    }
    RaySetup rs = setupRay(ray.origin, ray.dir, ray.tmin);
    uint octant = (ray.dir.x < 0.0 ? 4u : 0u) | (ray.dir.y < 0.0 ? 2u : 0u) | (ray.dir.z < 0.0 ? 1u : 0u);
    uint octantInv = 7u - octant;

    uvec2 stack[kStackSize];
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
                if (sp >= kStackSize) {
                    atomicOr(args.counters.c.errorFlags, kErrorStackOverflow);
                    break;
                }
                stack[sp++] = nodeGroup;
            }
            ++nodeVisits;
            uvec4 w0 = words.v[5u * node], w1 = words.v[5u * node + 1u];
            uvec4 wx = words.v[5u * node + 2u], wy = words.v[5u * node + 3u], wz = words.v[5u * node + 4u];
            vec3 origin = uintBitsToFloat(w0.xyz);
            vec3 scale = vec3(uintBitsToFloat((w0.w & 0xFFu) << 23), uintBitsToFloat(((w0.w >> 8) & 0xFFu) << 23),
                              uintBitsToFloat(((w0.w >> 16) & 0xFFu) << 23));
            uint hits = 0u;
            for (uint s = 0u; s < 8u; ++s) {
                uint shift = 8u * (s & 3u), word = s >> 2;
                uint meta = (w1[2u + word] >> shift) & 0xFFu;
                if (meta == 0u) continue;
                vec3 lo = vec3(dequantize(origin.x, (wx[word] >> shift) & 0xFFu, scale.x),
                               dequantize(origin.y, (wy[word] >> shift) & 0xFFu, scale.y),
                               dequantize(origin.z, (wz[word] >> shift) & 0xFFu, scale.z));
                vec3 hi = vec3(dequantize(origin.x, (wx[word + 2u] >> shift) & 0xFFu, scale.x),
                               dequantize(origin.y, (wy[word + 2u] >> shift) & 0xFFu, scale.y),
                               dequantize(origin.z, (wz[word + 2u] >> shift) & 0xFFu, scale.z));
                float tEnter;
                if (!intersectBox(rs, lo, hi, ray.tmin, best.t, tEnter)) continue;
                if ((meta & 0x18u) == 0x18u) hits |= 1u << (24u + (s ^ octantInv)); // internal: its octant bit
                else hits |= (meta >> 5) << (meta & 31u);                          // leaf: its triangles
            }
            nodeGroup = uvec2(w1.x, (hits & 0xFF000000u) | (w0.w >> 24));
            triGroup = uvec2(w1.y, hits & 0x00FFFFFFu);
            continue;
        }
        if (sp == 0u) break;
        nodeGroup = stack[--sp];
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
