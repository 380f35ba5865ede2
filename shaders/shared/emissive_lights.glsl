// Emissive triangles as lights (docs/shading.md, "Sampled lights"): a triangle chosen by its power
// (the CDF of engine/scene/emissive_lights.cpp) with r.z, a point uniform on it with r.xy (the
// random numbers' best-stratified pair, owen_sobol.h), a shadow ray that ends just
// short of it. Needs light_sampling.h, surface.glsl (offsetOrigin, materialTexture) and SceneRefs.

// The first triangle whose cdf is above x.
uint searchEmissive(SceneRefs refs, float x) {
    uint lo = 0u, hi = refs.emissiveCount - 1u;
    while (lo < hi) {
        uint mid = (lo + hi) >> 1u;
        if (refs.emissiveTriangles.v[mid].cdf > x) hi = mid;
        else lo = mid + 1u;
    }
    return lo;
}

// The sampled emissive point seen from p (normals ns, ng on the ray's side; up: the shadow rays'
// origin): false where it faces away; else the shadow ray toward it and f = Le x cos_surface x
// cos_light / (pi x dist^2 x pdf_area), so that an unblocked ray adds weight * kd * f. The light's
// area is its current one (pdf_area = probability / area), so animated lights stay unbiased.
// textures: the emissive texture at the point (level 0).
bool sampleEmissive(SceneRefs refs, vec4 r, vec3 p, vec3 ns, vec3 ng, vec3 up, bool textures, out Ray ray, out vec3 f) {
    f = vec3(0.0);
    ray = Ray(vec3(0.0), 0.0, vec3(0.0, 0.0, 1.0), -1.0);
    EmissiveTriangle e = refs.emissiveTriangles.v[searchEmissive(refs, r.z)];
    Triangle lt = refs.triangles.v[e.prim];
    vec2 b = uniformTriangleUv(r.xy);
    vec3 q = lt.v0 * (1.0 - b.x - b.y) + lt.v1 * b.x + lt.v2 * b.y;
    vec3 c = cross(lt.v1 - lt.v0, lt.v2 - lt.v0);
    float len = length(c);
    vec3 nl = c / len;
    vec3 w = q - p;
    float d2 = dot(w, w);
    vec3 l = w / sqrt(d2);
    float cosS = dot(ns, l), cosL = -dot(nl, l);
    if ((lt.flags & kTriangleCullBack) == 0u) cosL = abs(cosL); // two-sided emission, as hits see it
    if (!(cosS > 0.0) || !(dot(ng, l) > 0.0) || !(cosL > 0.0) || !(len > 0.0) || !(d2 > 0.0)) return false;
    Material m = refs.materials.v[lt.material];
    vec3 le = m.emissive;
    if (textures && m.emissiveTexture.texture >= 0)
        le *= materialTexture(refs, m.emissiveTexture, e.prim, b.x, b.y, 0.0, 1.0, 0.0, true).rgb;
    // The ray ends just short of q (kLightRayEnd of its length): a traversal's float hit on the
    // light itself, an error relative to the distance that grows at grazing angles, must not block it.
    vec3 toQ = q - up;
    float tq = length(toQ);
    ray = Ray(up, -0.0, toQ / tq, tq * kLightRayEnd);
    f = le * (cosS * cosL * (0.5 * len) / (kSamplingPi * d2 * e.probability));
    return true;
}
