// Secondary-ray origins: Wächter & Binder 2019, "A Fast and Robust Method for Avoiding
// Self-Intersection" (Ray Tracing Gems, ch. 6). The hit point is moved along the normal by a
// fixed number of ulps in integer space, which scales with the magnitude of each coordinate;
// near the origin, where ulps vanish, a small absolute offset takes over. Never a fixed epsilon
// in scene units.
vec3 offsetRayOrigin(vec3 p, vec3 n) {
    const float originRange = 1.0 / 32.0;
    const float floatScale = 1.0 / 65536.0;
    const float intScale = 256.0;
    ivec3 ofi = ivec3(intScale * n);
    vec3 pi = vec3(intBitsToFloat(floatBitsToInt(p.x) + (p.x < 0.0 ? -ofi.x : ofi.x)),
                   intBitsToFloat(floatBitsToInt(p.y) + (p.y < 0.0 ? -ofi.y : ofi.y)),
                   intBitsToFloat(floatBitsToInt(p.z) + (p.z < 0.0 ? -ofi.z : ofi.z)));
    return vec3(abs(p.x) < originRange ? p.x + floatScale * n.x : pi.x,
                abs(p.y) < originRange ? p.y + floatScale * n.y : pi.y,
                abs(p.z) < originRange ? p.z + floatScale * n.z : pi.z);
}
