// Ray/triangle and ray/box tests shared by every traversal.
// Triangle: Woop, Benthin & Wald 2013, "Watertight Ray/Triangle Intersection" (JCGT 2(1)):
// shear into ray space, 2D edge functions marked precise, double-precision recomputation when an
// edge function is exactly zero. Box: slab test with the far distance scaled by 1 + 2*gamma(3)
// (Ize 2013, "Robust BVH Ray Traversal") and a safe reciprocal, since Vulkan lets drivers assume
// there is no inf or NaN.

const float kFarScale = 1.0 + 2.0 * (3.0 * 5.9604645e-8) / (1.0 - 3.0 * 5.9604645e-8);

// Per-ray constants of the watertight test.
struct RaySetup {
    vec3 origin;
    vec3 invDir;     // safe reciprocal for the slab test
    ivec3 k;         // kx, ky, kz: kz the dominant axis
    vec3 shear;      // Sx, Sy, Sz
    bool leaves;     // the ray leaves a surface (tmin is -0.0, gpu_layout.h's Ray)
};

vec3 safeReciprocal(vec3 d) {
    const float tiny = 1e-20;
    vec3 s = vec3(d.x < 0.0 ? -tiny : tiny, d.y < 0.0 ? -tiny : tiny, d.z < 0.0 ? -tiny : tiny);
    vec3 safe = mix(d, s, lessThan(abs(d), vec3(tiny)));
    return 1.0 / safe;
}

// A ray whose tmin is -0.0 leaves a surface (secondary and shadow rays, shade.comp).
bool leavesSurface(float tmin) { return floatBitsToUint(tmin) == 0x80000000u; }

RaySetup setupRay(vec3 origin, vec3 dir, float tmin) {
    RaySetup s;
    s.leaves = leavesSurface(tmin);
    s.origin = origin;
    s.invDir = safeReciprocal(dir);
    vec3 a = abs(dir);
    int kz = a.x > a.y ? (a.x > a.z ? 0 : 2) : (a.y > a.z ? 1 : 2);
    int kx = kz == 2 ? 0 : kz + 1;
    int ky = kx == 2 ? 0 : kx + 1;
    if (dir[kz] < 0.0) { int t = kx; kx = ky; ky = t; }
    s.k = ivec3(kx, ky, kz);
    float dz = dir[kz]; // |dz| >= |d|/sqrt(3) > 0 for any non-zero direction
    s.shear = vec3(dir[kx] / dz, dir[ky] / dz, 1.0 / dz);
    return s;
}

bool true_hit(float t, float u, float v, out float tHit, out float uHit, out float vHit) {
    tHit = t;
    uHit = u;
    vHit = v;
    return true;
}

// Returns true and (t, u, v) when the ray hits the triangle with tmin < t < tBest.
// u, v are the barycentric weights of v1 and v2.
bool intersectTriangle(RaySetup r, vec3 v0, vec3 v1, vec3 v2, float tmin, float tBest,
                       out float tHit, out float uHit, out float vHit) {
    precise vec3 A = v0 - r.origin;
    precise vec3 B = v1 - r.origin;
    precise vec3 C = v2 - r.origin;
    int kx = r.k.x, ky = r.k.y, kz = r.k.z;
    precise float Ax = A[kx] - r.shear.x * A[kz];
    precise float Ay = A[ky] - r.shear.y * A[kz];
    precise float Bx = B[kx] - r.shear.x * B[kz];
    precise float By = B[ky] - r.shear.y * B[kz];
    precise float Cx = C[kx] - r.shear.x * C[kz];
    precise float Cy = C[ky] - r.shear.y * C[kz];
    precise float U = Cx * By - Cy * Bx;
    precise float V = Ax * Cy - Ay * Cx;
    precise float W = Bx * Ay - By * Ax;
    if (U == 0.0 || V == 0.0 || W == 0.0) {
        // On an edge in float: decide the sign exactly enough in double.
        precise double CxBy = double(Cx) * double(By), CyBx = double(Cy) * double(Bx);
        precise double AxCy = double(Ax) * double(Cy), AyCx = double(Ay) * double(Cx);
        precise double BxAy = double(Bx) * double(Ay), ByAx = double(By) * double(Ax);
        U = float(CxBy - CyBx);
        V = float(AxCy - AyCx);
        W = float(BxAy - ByAx);
    }
    if ((U < 0.0 || V < 0.0 || W < 0.0) && (U > 0.0 || V > 0.0 || W > 0.0)) return false;
    float det = U + V + W;
    if (det == 0.0) return false;
    float Az = r.shear.z * A[kz];
    float Bz = r.shear.z * B[kz];
    float Cz = r.shear.z * C[kz];
    float T = U * Az + V * Bz + W * Cz;
    float rcpDet = 1.0 / det;
    float t = T * rcpDet;
    if (!(t > tmin && t < tBest)) return false;
    if (!r.leaves) return true_hit(t, V * rcpDet, W * rcpDet, tHit, uHit, vHit);
    // For a ray that leaves a surface, a t that float rounding cannot tell from 0 is no hit
    // (Pharr, Jakob & Humphreys, PBRT 3rd ed., 3.9.6): the bound on t's error from the sheared
    // coordinates and edge functions. With the error-bound origin offset of surface.glsl, such a
    // ray never hits the surface it leaves. (Other rays keep every hit: the bound is conservative,
    // 0.06 for a ray 0.016 above a plane 10^4 wide, and a query from there must still see it.)
    float maxZ = max(abs(Az), max(abs(Bz), abs(Cz)));
    float maxX = max(abs(Ax), max(abs(Bx), abs(Cx)));
    float maxY = max(abs(Ay), max(abs(By), abs(Cy)));
    const float g2 = 2.0 * 5.9604645e-8 / (1.0 - 2.0 * 5.9604645e-8);
    const float g3 = 3.0 * 5.9604645e-8 / (1.0 - 3.0 * 5.9604645e-8);
    const float g5 = 5.0 * 5.9604645e-8 / (1.0 - 5.0 * 5.9604645e-8);
    float deltaZ = g3 * maxZ;
    float deltaX = g5 * (maxX + maxZ);
    float deltaY = g5 * (maxY + maxZ);
    float deltaE = 2.0 * (g2 * maxX * maxY + deltaY * maxX + deltaX * maxY);
    float maxE = max(abs(U), max(abs(V), abs(W)));
    float deltaT = 3.0 * (g3 * maxE * maxZ + deltaE * maxZ + deltaZ * maxE) * abs(rcpDet);
    if (t <= deltaT) return false;
    return true_hit(t, V * rcpDet, W * rcpDet, tHit, uHit, vHit);
}

// Conservative slab test against [bmin, bmax] for t in [tmin, tmax]; returns the entry distance.
bool intersectBox(RaySetup r, vec3 bmin, vec3 bmax, float tmin, float tmax, out float tEnter) {
    vec3 t0 = (bmin - r.origin) * r.invDir;
    vec3 t1 = (bmax - r.origin) * r.invDir;
    vec3 tn = min(t0, t1), tf = max(t0, t1);
    float enter = max(max(tn.x, tn.y), max(tn.z, tmin));
    float leave = min(min(tf.x, tf.y), tf.z) * kFarScale;
    tEnter = enter;
    return enter <= min(leave, tmax);
}
