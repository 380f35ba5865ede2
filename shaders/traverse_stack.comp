#version 460
// traverse_stack: the baseline traversal, one ray per thread with a per-ray stack over the whole
// BVH (the reference the treelet traversal is checked and timed against). Closest hit, or with
// ANY_HIT the first hit found (shadow rays). Rays with tmax < tmin are inactive and miss. Over
// all rays of a buffer, or over the ray stack's list of live slots (its length read on the GPU).
// TRIANGLE_FLAGS: triangles with flags pass the alpha test and back-face culling (surface.glsl);
// shadow rays (ANY_HIT) cross transmissive ones, attenuated (acceptShadowHit).
#extension GL_GOOGLE_include_directive : require
#extension GL_KHR_shader_subgroup_basic : require
#extension GL_KHR_shader_subgroup_arithmetic : require
#extension GL_KHR_shader_subgroup_ballot : require
#include "shared/compute.glsl"
#include "shared/intersect.glsl"
#include "shared/lbvh_args.h"
#include "shared/texture_sample.glsl"
#include "shared/surface.glsl"

layout(constant_id = 1) const uint ANY_HIT = 0;
layout(constant_id = 2) const uint STATS = 0;   // count node and leaf visits (warp occupancy)
layout(constant_id = 3) const uint TRIANGLE_FLAGS = 0; // the scene has alpha-masked or single-sided triangles

layout(push_constant, scalar) uniform Push { TraverseArgs args; };

void intersectLeaf(RaySetup rs, vec3 dir, uint leafIndex, float tmin, inout Hit best) {
    BvhLeaf leaf = args.leaves.v[leafIndex];
    for (uint i = 0; i < leaf.count; ++i) {
        uint prim = args.prims.v[leaf.first + i];
        Triangle tri = args.triangles.v[prim];
        float t, u, v;
        if (intersectTriangle(rs, tri.v0, tri.v1, tri.v2, tmin, best.t, t, u, v)) {
            if (TRIANGLE_FLAGS != 0u && tri.flags != 0u &&
                !(ANY_HIT != 0 ? acceptShadowHit(args.scene, tri, prim, dir, u, v, best) : acceptFlaggedHit(args.scene, tri, prim, dir, u, v)))
                continue;
            best = Hit(t, prim, u, v);
            if (ANY_HIT != 0) return;
        }
    }
}

uint leafVisits = 0u, nodeVisits = 0u;

// Warp occupancy as DESIGN.md defines it, over this subgroup's lanes that traced a ray.
void countVisits() {
    uint lanes = subgroupBallotBitCount(subgroupBallot(true));
    uint sumLeaves = subgroupAdd(leafVisits), maxLeaves = subgroupMax(leafVisits), sumNodes = subgroupAdd(nodeVisits);
    if (subgroupElect()) {
        atomicAdd(args.stats.v[0], sumLeaves);
        atomicAdd(args.stats.v[1], maxLeaves * lanes);
        atomicAdd(args.stats.v[2], sumNodes);
    }
}

void trace(uint index) {
    Ray ray = loadRay(args.rays, index);
    Hit best = Hit(ray.tmax, kInvalid, 0.0, 0.0);
    uint root = args.header.h.root;
    if (root == kInvalid || !(ray.tmax >= ray.tmin)) {
        storeHit(args.hits, index, Hit(kBig, kInvalid, 0.0, 0.0));
        return;
    }
    RaySetup rs = setupRay(ray.origin, ray.dir, ray.tmin);

    uint stack[kStackSize];
    uint sp = 0;
    uint node = root;
    uint steps = 0;
    for (;;) {
        if (++steps > args.stepCap) {
            atomicOr(args.counters.c.errorFlags, kErrorStepCap);
            break;
        }
        if ((node & kLeafBit) != 0) {
            ++leafVisits;
            intersectLeaf(rs, ray.dir, node & ~kLeafBit, ray.tmin, best);
            if (ANY_HIT != 0 && best.prim != kInvalid) break;
            if (sp == 0) break;
            node = stack[--sp];
            continue;
        }
        BvhNode n = args.nodes.v[node];
        ++nodeVisits;
        float tl, tr;
        bool hitL = intersectBox(rs, n.lmin, n.lmax, ray.tmin, best.t, tl);
        bool hitR = intersectBox(rs, n.rmin, n.rmax, ray.tmin, best.t, tr);
        if (hitL && hitR) {
            // Nearer child first; the farther one waits on the stack.
            uint nearChild = tl <= tr ? n.left : n.right;
            uint farChild = tl <= tr ? n.right : n.left;
            if (sp >= kStackSize) {
                atomicOr(args.counters.c.errorFlags, kErrorStackOverflow);
                break;
            }
            stack[sp++] = farChild;
            node = nearChild;
        } else if (hitL) {
            node = n.left;
        } else if (hitR) {
            node = n.right;
        } else {
            if (sp == 0) break;
            node = stack[--sp];
        }
    }
    if (best.prim == kInvalid) best.t = kBig;
    storeHit(args.hits, index, best);
}

void main() {
    uint i = threadIndex();
    // With rayIds (the ray stack's live slots): the list's length is on the GPU, and entry i
    // stands for raysPerId rays (ray id * raysPerId + k: a slot's shadow rays, one per light).
    uint count = uint64_t(args.liveCount) != 0ul ? args.liveCount.v[0] * args.raysPerId : args.rayCount;
    if (i >= count) return;
    uint index = uint64_t(args.rayIds) != 0ul ? args.rayIds.v[i / args.raysPerId] * args.raysPerId + i % args.raysPerId : i;
    trace(index);
    if (STATS != 0u) countVisits();
}
