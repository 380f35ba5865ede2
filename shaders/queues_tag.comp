#version 460
// queues_tag: the first step of each round of the treelet traversal's work queues (the report's
// III.D, steps 1-2): tag every ray with the treelet it visits next and, with --ray-hash on, a
// hash of its origin and direction below the treelet id (bits in shared/treelet_args.h), so
// that the sort groups rays by treelet and, within a treelet, by where they come from and go.
#extension GL_GOOGLE_include_directive : require
#include "shared/compute.glsl"
#include "shared/intersect.glsl"
#include "shared/lbvh_args.h"
#include "shared/treelet_args.h"

layout(push_constant, scalar) uniform Push { QueuesTagArgs args; };

uint quantise2(float x, float lo, float hi) {
    float f = hi > lo ? (x - lo) / (hi - lo) : 0.0;
    return uint(clamp(f * 4.0, 0.0, 3.0));
}

uint rayHash(Ray ray) {
    LbvhHeader h = args.header.h;
    vec3 d = ray.dir / max(length(ray.dir), 1e-30);
    uint dx = quantise2(d.x, -1.0, 1.0), dy = quantise2(d.y, -1.0, 1.0), dz = quantise2(d.z, -1.0, 1.0);
    uint ox = quantise2(ray.origin.x, h.boundsMin.x, h.boundsMax.x);
    uint oy = quantise2(ray.origin.y, h.boundsMin.y, h.boundsMax.y);
    uint oz = quantise2(ray.origin.z, h.boundsMin.z, h.boundsMax.z);
    return (dx << 10) | (dy << 8) | (dz << 6) | (ox << 4) | (oy << 2) | oz;
}

// Entry i of the first round's list: ray batchOffset + i of the pass, or with liveIds that entry
// of the ray stack's live slots (slot * raysPerId + k: a slot's shadow rays, one per light).
uint firstRay(uint i) {
    uint e = args.batchOffset + i;
    return uint64_t(args.liveIds) != 0ul ? args.liveIds.v[e / args.raysPerId] * args.raysPerId + e % args.raysPerId : e;
}

void main() {
    uint i = threadIndex();
    if (i >= args.control.c.count) return; // queues_round set the list's length and this grid
    uint ray = args.firstRound != 0u ? firstRay(i) : args.rayList.v[i];
    TraversalState s;
    if (args.firstRound != 0u) {
        Ray r = args.rays.v[ray];
        bool live = r.tmax >= r.tmin && args.doneTreelet > 0u;
        s = TraversalState(live ? 0u : kTreeletDone, kInvalid, kInvalid, 0u, uvec2(0u));
        args.states.v[ray] = s;
        args.hits.v[ray] = Hit(live ? r.tmax : kBig, kInvalid, 0.0, 0.0);
    } else {
        s = args.states.v[ray];
    }
    uint64_t key;
    if (s.treelet == kTreeletDone) {
        key = uint64_t(args.doneTreelet) << args.hashBits;
    } else {
        key = uint64_t(s.treelet) << args.hashBits;
        if (args.hashBits != 0u) key |= uint64_t(rayHash(args.rays.v[ray]));
    }
    args.keys.v[i] = key;
    args.values.v[i] = ray;
}
