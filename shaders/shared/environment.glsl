// The environment's light (docs/shading.md, "Sampled lights"): the default sky, an analytic
// gradient sampled by the cosine about the shading normal, or an equirectangular map
// (--environment FILE.hdr) sampled by its luminance x sin(theta): a texel by the rows' CDF and then
// its row's, a point uniform in the texel (PBRT v3, 14.2.4, "Infinite Area Lights"; the CDFs are
// built by engine/scene/environment_map.cpp). Needs light_sampling.h and SceneRefs.

CANOPY_CONST uint kEnvironmentSky = 1u; // shade's ENVIRONMENT: 0 none, 1 the sky, 2 the map
CANOPY_CONST uint kEnvironmentMap = 2u;

// The default sky: mix((0.28, 0.30, 0.34), (0.52, 0.62, 0.78), clamp(d.y * 0.5 + 0.5, 0, 1)).
vec3 skyGradient(vec3 dir) {
    float up = clamp(dir.y * 0.5 + 0.5, 0.0, 1.0);
    return mix(vec3(0.28, 0.30, 0.34), vec3(0.52, 0.62, 0.78), up);
}

// What a ray that leaves the scene in direction dir sees: the sky, or the map's texel (nearest).
vec3 environmentRadiance(SceneRefs refs, uint kind, vec3 dir) {
    if (kind == kEnvironmentSky) return skyGradient(dir);
    vec2 uv = equirectUv(dir);
    uint w = refs.environmentWidth, h = refs.environmentHeight;
    uint x = min(uint(max(uv.x * float(w), 0.0)), w - 1u), y = min(uint(max(uv.y * float(h), 0.0)), h - 1u);
    return refs.environment.v[y * w + x];
}

// The first of n CDF entries (from `base` on) above x (the last entry is 1, so one is).
uint searchCdf(FloatBuffer cdf, uint base, uint n, float x) {
    uint lo = 0u, hi = n - 1u;
    while (lo < hi) {
        uint mid = (lo + hi) >> 1u;
        if (cdf.v[base + mid] > x) hi = mid;
        else lo = mid + 1u;
    }
    return lo;
}

// One sampled direction toward the environment from a surface with normals ns, ng (unit, on the
// ray's side): false where it is below either; else f, the radiance x cos / (pi x pdf), so that an
// unblocked ray adds weight * kd * occlusion * f.
bool sampleEnvironment(SceneRefs refs, uint kind, vec4 r, vec3 ns, vec3 ng, out vec3 dir, out vec3 f) {
    f = vec3(0.0);
    if (kind == kEnvironmentSky) {
        dir = cosineHemisphere(r.xy, ns); // pdf cos / pi: f is the radiance itself
        f = skyGradient(dir);
        return dot(ns, dir) > 0.0 && dot(ng, dir) > 0.0;
    }
    uint w = refs.environmentWidth, h = refs.environmentHeight;
    uint row = searchCdf(refs.environmentRows, 0u, h, r.x);
    uint col = searchCdf(refs.environmentTexels, row * w, w, r.y);
    float pRow = refs.environmentRows.v[row] - (row > 0u ? refs.environmentRows.v[row - 1u] : 0.0);
    float pCol = refs.environmentTexels.v[row * w + col] - (col > 0u ? refs.environmentTexels.v[row * w + col - 1u] : 0.0);
    vec4 ds = equirectDirection(vec2((float(col) + r.z) / float(w), (float(row) + r.w) / float(h)));
    dir = ds.xyz;
    // The density in solid angle: the texel's probability x texels / (2 pi^2 sin(theta)).
    float pdf = pRow * pCol * float(w) * float(h) / (2.0 * kSamplingPi * kSamplingPi * ds.w);
    float cosl = dot(ns, dir);
    if (!(cosl > 0.0) || !(dot(ng, dir) > 0.0) || !(ds.w > 0.0) || !(pdf > 0.0)) return false;
    f = refs.environment.v[row * w + col] * (cosl / (kSamplingPi * pdf));
    return true;
}
