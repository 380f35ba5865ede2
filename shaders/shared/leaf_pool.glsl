// Leaf intersections rebalanced across a subgroup (--treelet-leaf-shuffle on; the future work of
// the treelet report, seed/realtime-gpu-raytracing.md, after the while-while traversal of Aila &
// Laine, "Understanding the Efficiency of Ray Traversal on GPUs", HPG 2009: there the lanes with a
// leaf intersect its triangles one after another while the others wait). Here every lane with a
// leaf publishes it, and the subgroup's (ray, triangle) pairs are laid end to end: lane i's pairs
// are entries [end_i - count_i, end_i) of the pool (an inclusive scan of the leaf sizes). Each
// round, every lane takes one entry, finds the lane that owns it by a binary search over the
// scan (shuffles), fetches that lane's ray by shuffles, and intersects; the owner then reads its
// pairs' results back (shuffles), in leaf order, and applies them exactly as the one-lane loop
// would: a closest hit replaces the best only where strictly nearer (so, at equal t, the first
// triangle of the leaf wins, as without the pool), an any-hit stops at the first blocker in leaf
// order, and each transmissive surface before it attenuates the shadow ray once, in that order.
// The hits are therefore the one-lane loop's, bit for bit.
//
// Requires: every invocation of the subgroup active (the caller checks subgroupIsFull() and
// otherwise takes the one-lane loop); the includer enables GL_KHR_shader_subgroup_shuffle,
// _ballot and _arithmetic, includes intersect.glsl and surface.glsl, and declares the
// specialization constants ANY_HIT and TRIANGLE_FLAGS before it includes this file.

bool subgroupIsFull() { return subgroupBallotBitCount(subgroupBallot(true)) == gl_SubgroupSize; }

// hasLeaf: this lane has the leaf (first, count) of the primitive array to intersect with its ray
// (rs, dir, tmin) against best. found: an any-hit ray's leaf blocked it (for closest hit: some
// triangle was nearer). pairs, rounds: this lane's pool entries intersected, and the rounds it
// took part in (each round has one entry per lane).
void poolLeafTriangles(bool hasLeaf, uvec2 leaf, RaySetup rs, vec3 dir, float tmin, inout Hit best, out bool found,
                       UintBuffer prims, TriangleBuffer triangles, SceneRefsBuffer scene, inout uint pairs,
                       inout uint rounds) {
    const uint lanes = gl_SubgroupSize, lane = gl_SubgroupInvocationID; // lanes: a power of two
    uint count = hasLeaf ? leaf.y : 0u;
    uint end = subgroupInclusiveAdd(count);
    uint first = end - count;
    uint total = subgroupShuffle(end, lanes - 1u);
    uint most = subgroupMax(count);
    uint axes = uint(rs.k.x) | (uint(rs.k.y) << 2) | (uint(rs.k.z) << 4) | (rs.leaves ? 64u : 0u);
    found = false;
    for (uint base = 0u; base < total; base += lanes) {
        uint entry = base + lane;
        // The owner: the first lane whose end is past the entry (ends never decrease).
        uint owner = 0u;
        for (uint step = lanes >> 1; step > 0u; step >>= 1)
            if (subgroupShuffle(end, owner + step - 1u) <= entry) owner += step;
        uint ownerFirst = subgroupShuffle(first, owner);
        uint ownerLeaf = subgroupShuffle(leaf.x, owner);
        RaySetup r;
        r.origin = subgroupShuffle(rs.origin, owner);
        r.invDir = vec3(0.0); // the triangle test does not read it
        r.shear = subgroupShuffle(rs.shear, owner);
        uint a = subgroupShuffle(axes, owner);
        r.k = ivec3(int(a & 3u), int((a >> 2) & 3u), int((a >> 4) & 3u));
        r.leaves = (a & 64u) != 0u;
        float rmin = subgroupShuffle(tmin, owner), rbest = subgroupShuffle(best.t, owner);
        vec3 rdir = TRIANGLE_FLAGS != 0u ? subgroupShuffle(dir, owner) : vec3(0.0);

        // kind: 0 no hit, 1 a hit (closest) or a blocker (any), 2 a transmissive surface (any).
        uint prim = 0u, kind = 0u;
        float t = 0.0, u = 0.0, v = 0.0;
        vec3 tau = vec3(1.0);
        if (entry < total) {
            ++pairs;
            prim = prims.v[ownerLeaf + entry - ownerFirst];
            Triangle tri = triangles.v[prim];
            if (intersectTriangle(r, tri.v0, tri.v1, tri.v2, rmin, rbest, t, u, v)) {
                kind = 1u;
                if (TRIANGLE_FLAGS != 0u && tri.flags != 0u) {
                    if (ANY_HIT != 0u) {
                        uint shadow = shadowHitKind(scene, tri, prim, rdir, u, v, tau);
                        kind = shadow == kShadowBlocks ? 1u : shadow == kShadowTransmits ? 2u : 0u;
                    } else if (!acceptFlaggedHit(scene, tri, prim, rdir, u, v)) {
                        kind = 0u;
                    }
                }
            }
        }
        ++rounds;

        // Back to the owners: pair j of a leaf is entry first + j, intersected by lane first + j - base.
        for (uint j = 0u; j < most; ++j) {
            uint e = first + j;
            uint src = (e - base) & (lanes - 1u);
            uint kj = subgroupShuffle(kind, src);
            float tj = subgroupShuffle(t, src), uj = subgroupShuffle(u, src), vj = subgroupShuffle(v, src);
            uint pj = subgroupShuffle(prim, src);
            vec3 tauj = ANY_HIT != 0u && TRIANGLE_FLAGS != 0u ? subgroupShuffle(tau, src) : vec3(1.0);
            bool mine = j < count && e >= base && e < base + lanes;
            if (mine && !(ANY_HIT != 0u && found)) { // no continue: the shuffles stay in uniform flow
                if (kj == 2u) {
                    attenuateShadow(best, tauj);
                } else if (kj == 1u && (ANY_HIT != 0u || tj < best.t)) {
                    best = Hit(tj, pj, uj, vj);
                    found = true;
                }
            }
        }
    }
}
