#version 460
// shade: one thread per ray slot (the report's III.E ray stack, docs/shading.md). Folds in the
// previous iteration's unblocked shadow rays, then at the slot's hit: the normal texture,
// emission, ambient (times the occlusion texture), one shadow ray per light (KHR_lights_punctual
// falloff), one toward a sampled direction of the environment and one toward a sampled point of an
// emissive triangle (each where the scene has it), and the reflection and refraction candidates with their weights. Depth first: the reflection goes next and the refraction waits on
// the stack; with neither (or a miss, which adds the sky) the deepest waiting ray comes back.
// The pixel's sum lives in its slot, so no atomics blend pixels. Specialization constants leave
// out what the scene cannot use. With slotLists, only live slots are shaded: iteration 0 every
// slot, iteration k > 0 those that iteration k - 1 listed (their count on the GPU); each appends
// the slots that have a next ray, one atomic per subgroup (the host never reads the count).
#extension GL_GOOGLE_include_directive : require
#extension GL_KHR_shader_subgroup_basic : require
#extension GL_KHR_shader_subgroup_ballot : require
#extension GL_KHR_shader_subgroup_arithmetic : require
#include "shared/compute.glsl"
#include "shared/intersect.glsl"
#include "shared/texture_sample.glsl"
#include "shared/surface.glsl"
#include "shared/light_sampling.h"
#include "shared/environment.glsl"
#include "shared/emissive_lights.glsl"
#include "shared/material_layers.glsl"

layout(constant_id = 1) const uint TEXTURES = 0;
layout(constant_id = 2) const uint VERTEX_COLORS = 0;
layout(constant_id = 3) const uint NORMALS = 0;
layout(constant_id = 4) const uint REFLECTION = 0;
layout(constant_id = 5) const uint TRANSMISSION = 0;
layout(constant_id = 6) const uint EMISSIVE = 0;
layout(constant_id = 7) const uint LIGHT_COUNT = 1;
layout(constant_id = 8) const uint NORMAL_TEXTURES = 0;
layout(constant_id = 9) const uint OCCLUSION = 0;
layout(constant_id = 10) const uint ENVIRONMENT = 1;     // 0 none, 1 the sky, 2 the map (environment.glsl)
layout(constant_id = 11) const uint EMISSIVE_LIGHTS = 0; // sample the emissive triangles (emissive_lights.glsl)
layout(constant_id = 12) const uint SHADOWS = 1;         // shadow entries per slot: the lights, then the sampled rays
layout(constant_id = 13) const uint SPECULAR = 0;   // KHR_materials_specular (material_layers.glsl)
layout(constant_id = 14) const uint CLEARCOAT = 0;  // KHR_materials_clearcoat
layout(constant_id = 15) const uint VOLUME = 0;     // KHR_materials_volume
layout(constant_id = 16) const uint BLEND = 0;      // alphaMode BLEND: continuation rays
layout(constant_id = 17) const uint SHADOW_FOLD = 0; // shadow folds: 0 plain, 1 transmittance, 2 opaque (surface.glsl's unblockedShadow)

layout(push_constant, scalar) uniform Push { ShadeArgs args; };

const float kPi = 3.14159265358979;
const Ray kInactive = Ray(vec3(0.0), 0.0, vec3(0.0, 0.0, 1.0), -1.0);

float maxOf(vec3 c) { return max(c.r, max(c.g, c.b)); }

// Irradiance at p from the light (unoccluded), the direction to it and its distance.
vec3 lightIrradiance(Light light, vec3 p, out vec3 toLight, out float dist) {
    vec3 irradiance = light.color * light.intensity;
    if (light.type == kLightDirectional) {
        toLight = -normalize(light.direction);
        dist = kBig;
        return irradiance;
    }
    vec3 d = light.position - p;
    float d2 = max(dot(d, d), 1e-30);
    dist = sqrt(d2);
    toLight = d / dist;
    float window = 1.0;
    if (light.range > 0.0) {
        float r = dist / light.range;
        window = clamp(1.0 - r * r * r * r, 0.0, 1.0);
    }
    irradiance *= window / d2;
    if (light.type == kLightSpot) {
        float cd = dot(normalize(light.direction), -toLight);
        float s = clamp((cd - light.outerCos) / max(light.innerCos - light.outerCos, 1e-4), 0.0, 1.0);
        irradiance *= s * s;
    }
    return irradiance;
}

void noShadows(uint slot) {
    for (uint l = 0u; l < SHADOWS; ++l) {
        storeRay(args.shadowRays, slot * SHADOWS + l, kInactive);
        args.shadowContribution.v[slot * SHADOWS + l] = vec3(0.0);
    }
}

// The next ray of the slot from the stack: the deepest waiting one, or none.
bool popPending(uint slot, inout PathState st, out Ray next) {
    if ((TRANSMISSION == 0u && BLEND == 0u) || st.pending == 0u) return false;
    uint level = findMSB(st.pending);
    st.pending &= ~(1u << level);
    PendingRay pr = args.pending.v[level * args.slotCount + slot];
    next = pr.ray;
    st.weight = pr.weight;
    st.coneWidth = pr.coneWidth;
    st.depth = level + 1u;
    return true;
}

// Counts the slots that have a next ray (live[iteration]) and, with slotLists, lists them for the
// next iteration: one atomic per subgroup, each lane at its rank among the subgroup's live lanes.
void listLive(uint slot, bool haveNext) {
    uvec4 ballot = subgroupBallot(haveNext);
    uint n = subgroupBallotBitCount(ballot);
    if (n == 0u) return;
    uint base = 0u;
    if (subgroupElect()) base = atomicAdd(args.live.v[args.iteration], n);
    base = subgroupBroadcastFirst(base);
    if (haveNext && uint64_t(args.slotLists) != 0ul)
        args.slotLists.v[(args.iteration & 1u) * args.slotCount + base + subgroupBallotExclusiveBitCount(ballot)] = slot;
}

// The frame's ray counts: one atomic per subgroup and counter (one per ray made them the pass's
// bottleneck: two million adds to one address).
void countRays(uint shadows, uint reflections, uint refractions) {
    uint s = subgroupAdd(shadows), r = subgroupAdd(reflections), t = subgroupAdd(refractions);
    if (subgroupElect()) {
        if (s > 0u) atomicAdd(args.counters.c.shadowRays, s);
        if (r > 0u) atomicAdd(args.counters.c.reflectionRays, r);
        if (t > 0u) atomicAdd(args.counters.c.refractionRays, t);
    }
}

void main() {
    uint i = threadIndex();
    bool listed = uint64_t(args.slotLists) != 0ul && args.iteration > 0u;
    uint count = listed ? args.live.v[args.iteration - 1u] : args.slotCount;
    if (i >= count) return;
    uint slot = listed ? args.slotLists.v[((args.iteration - 1u) & 1u) * args.slotCount + i] : i;
    // Iteration 0 starts the slot: weight 1, depth 0, nothing summed, nothing waiting.
    // (raygen wrote the slot's pixel and sample.)
    PathState st = args.iteration == 0u
        ? PathState(vec3(1.0), 0u, vec3(0.0), 0u, 0.0, args.states.v[slot].pixel, args.states.v[slot].sampleIndex, 0u)
        : loadState(args.states, slot);
    if (args.foldShadows != 0u)
        for (uint l = 0u; l < SHADOWS; ++l) {
            uint s = slot * SHADOWS + l;
            Hit sh = args.shadowHits.v[s];
            if (sh.prim == kInvalid) st.radiance += unblockedShadow(sh, args.shadowContribution.v[s], SHADOW_FOLD);
        }
    Ray ray = loadRay(args.rays, slot);
    if (!(ray.tmax >= ray.tmin)) { // done on an earlier iteration (never so for a listed slot)
        noShadows(slot);
        storeState(args.states, slot, st);
        if (uint64_t(args.nextRays) != 0ul) storeRay(args.nextRays, slot, kInactive);
        listLive(slot, false);
        return;
    }
    Hit hit = loadHit(args.hits, slot);
    uint shadowsMade = 0u, reflectionsMade = 0u, refractionsMade = 0u;
    SceneRefs refs = args.scene.s;
    bool haveNext = false;
    Ray next = kInactive;
    if (hit.prim == kInvalid) {
        if (ENVIRONMENT != 0u) st.radiance += st.weight * environmentRadiance(refs, ENVIRONMENT, ray.dir);
        noShadows(slot);
    } else {
        Triangle tri = refs.triangles.v[hit.prim];
        Material m = refs.materials.v[tri.material];
        float u = hit.u, v = hit.v, w0 = 1.0 - hit.u - hit.v;
        vec3 p = tri.v0 * w0 + tri.v1 * u + tri.v2 * v;
        vec3 ng = normalize(cross(tri.v1 - tri.v0, tri.v2 - tri.v0));
        vec3 d = ray.dir;
        bool front = dot(ng, d) < 0.0;
        vec3 ns = ng;
        if (NORMALS != 0u) {
            TriangleNormals tn = refs.normals.v[hit.prim];
            vec3 n = tn.a * w0 + tn.b * u + tn.c * v;
            if (dot(n, n) > 0.0) ns = normalize(n);
        }
        float coneWidth = st.coneWidth + args.coneSpread * hit.t;
        float worldArea = TEXTURES != 0u ? triangleArea(tri.v0, tri.v1, tri.v2) : 0.0;
        // The normal texture bends the front side's normal; the flips below turn it with ng.
        if (NORMAL_TEXTURES != 0u && m.normalTexture.texture >= 0) {
            TriangleTangents tt = refs.tangents.v[hit.prim];
            vec4 tangent = tt.a * w0 + tt.b * u + tt.c * v;
            vec3 texel = materialTexture(refs, m.normalTexture, hit.prim, u, v, coneWidth, dot(ng, d), worldArea, false).rgb;
            ns = normalFromTexture(ns, tangent, texel, m.normalScale);
        }
        if (!front) { ng = -ng; ns = -ns; }
        if (dot(ns, -d) <= 0.0) ns = ng;
        float cosi = clamp(dot(-d, ns), 0.0, 1.0);
        // A ray that leaves a volume through its surface lost what it travelled inside.
        if (VOLUME != 0u && !front && hasVolume(m)) st.weight *= volumeTransmittance(m, hit.t);

        float cosGeo = dot(ng, d);
        vec4 base = m.baseColor;
        float metallic = m.metallic, roughness = m.roughness;
        vec3 emissive = m.emissive;
        if (TEXTURES != 0u) {
            base *= materialTexture(refs, m.baseColorTexture, hit.prim, u, v, coneWidth, cosGeo, worldArea, false);
            vec4 mr = materialTexture(refs, m.metallicRoughnessTexture, hit.prim, u, v, coneWidth, cosGeo, worldArea, false);
            roughness *= mr.g;
            metallic *= mr.b;
            if (EMISSIVE != 0u)
                emissive *= materialTexture(refs, m.emissiveTexture, hit.prim, u, v, coneWidth, cosGeo, worldArea, false).rgb;
        }
        if (VERTEX_COLORS != 0u) base *= interpolateColor(refs.colors.v[hit.prim], u, v);
        // BLEND: the surface shades with weight alpha; the rest goes straight on (wc).
        bool blended = BLEND != 0u && m.alphaMode == kAlphaBlend && base.a < 1.0;
        vec3 wc = vec3(0.0);
        if (blended) {
            float alpha = max(base.a, 0.0);
            wc = st.weight * (1.0 - alpha);
            st.weight *= alpha;
        }

        float g = (1.0 - roughness) * (1.0 - roughness);
        float t = TRANSMISSION != 0u ? m.transmission * (1.0 - metallic) : 0.0;
        float f0d = (m.ior - 1.0) / (m.ior + 1.0);
        f0d *= f0d;
        vec3 F0 = mix(vec3(f0d), base.rgb, metallic);
        float c5 = pow(1.0 - cosi, 5.0);
        vec3 Fs = F0 + (1.0 - F0) * c5;
        vec4 specular = vec4(1.0);
        bool specularLayered = SPECULAR != 0u && (m.layers & kLayerSpecular) != 0u;
        if (specularLayered) {
            specular = specularLayer(refs, m, hit.prim, u, v, coneWidth, cosGeo, worldArea);
            Fs = specularFresnel(specular, f0d, base.rgb, metallic, c5);
        }
        // The coat: its mirror ray (wcoat), the layers below it times 1 - its Fresnel.
        vec3 wcoat = vec3(0.0);
        if (CLEARCOAT != 0u && (m.layers & kLayerClearcoat) != 0u) {
            vec2 coat = clearcoatLayer(refs, m, hit.prim, u, v, coneWidth, cosGeo, worldArea);
            float fc = coat.x * (0.04 + 0.96 * c5);
            wcoat = st.weight * (fc * (1.0 - coat.y) * (1.0 - coat.y));
            st.weight *= 1.0 - fc;
        }
        float Fd = 0.0, eta = 1.0, cost = 1.0;
        bool tir = false;
        if (TRANSMISSION != 0u && t > 0.0) {
            eta = front ? 1.0 / m.ior : m.ior;
            float s2 = eta * eta * (1.0 - cosi * cosi);
            if (s2 >= 1.0) {
                tir = true;
                Fd = 1.0;
            } else {
                cost = sqrt(1.0 - s2);
                float rs = (eta * cosi - cost) / (eta * cosi + cost);
                float rp = (eta * cost - cosi) / (eta * cost + cosi);
                Fd = 0.5 * (rs * rs + rp * rp);
            }
        }
        vec3 Fdv = vec3(Fd); // with the specular layer: its weight and colour on the dielectric's reflection
        if (specularLayered && !tir) Fdv = specular.a * min(Fd * specular.rgb, vec3(1.0));
        vec3 kd = (1.0 - t) * (1.0 - g * Fs) * (1.0 - metallic * g) * base.rgb;
        if (EMISSIVE != 0u) st.radiance += st.weight * emissive;
        float occ = 1.0; // the occlusion texture darkens the ambient and environment terms
        if (OCCLUSION != 0u && m.occlusionTexture.texture >= 0) {
            float ao = materialTexture(refs, m.occlusionTexture, hit.prim, u, v, coneWidth, cosGeo, worldArea, false).r;
            occ = 1.0 + m.occlusionStrength * (ao - 1.0);
            st.radiance += st.weight * kd * args.ambient * occ;
        } else {
            st.radiance += st.weight * kd * args.ambient;
        }

        vec3 up = offsetOrigin(tri, u, v, p, ng, 1.0);
        for (uint l = 0u; l < LIGHT_COUNT; ++l) {
            uint s = slot * SHADOWS + l;
            vec3 toLight;
            float dist;
            vec3 irradiance = lightIrradiance(refs.lights.v[l], p, toLight, dist);
            float cosl = dot(ns, toLight);
            vec3 c = st.weight * kd / kPi * irradiance * cosl;
            if (cosl > 0.0 && dot(ng, toLight) > 0.0 && maxOf(c) >= args.minWeight) {
                storeRay(args.shadowRays, s, Ray(up, -0.0, toLight, dist));
                args.shadowContribution.v[s] = c;
                ++shadowsMade;
            } else {
                storeRay(args.shadowRays, s, kInactive);
                args.shadowContribution.v[s] = vec3(0.0);
            }
        }
        // The sampled lights' rays follow the lights' (docs/shading.md, "Sampled lights").
        uint entry = slot * SHADOWS + LIGHT_COUNT;
        if (ENVIRONMENT != 0u) {
            vec4 r = lightRandoms(st.pixel, st.sampleIndex, args.iteration, kStreamEnvironment);
            vec3 dir, f;
            vec3 c = vec3(0.0);
            bool facing = sampleEnvironment(refs, ENVIRONMENT, r, ns, ng, dir, f);
            if (facing) c = st.weight * kd * occ * f;
            bool traced = facing && maxOf(c) >= args.minWeight;
            storeRay(args.shadowRays, entry, traced ? Ray(up, -0.0, dir, kBig) : kInactive);
            args.shadowContribution.v[entry] = traced ? c : vec3(0.0);
            shadowsMade += traced ? 1u : 0u;
            ++entry;
        }
        if (EMISSIVE_LIGHTS != 0u) {
            vec4 r = lightRandoms(st.pixel, st.sampleIndex, args.iteration, kStreamEmissive);
            Ray toLight;
            vec3 f;
            vec3 c = vec3(0.0);
            bool facing = sampleEmissive(refs, r, p, ns, ng, up, TEXTURES != 0u, toLight, f);
            if (facing) c = st.weight * kd * f;
            bool traced = facing && maxOf(c) >= args.minWeight;
            storeRay(args.shadowRays, entry, traced ? toLight : kInactive);
            args.shadowContribution.v[entry] = traced ? c : vec3(0.0);
            shadowsMade += traced ? 1u : 0u;
        }

        bool spawn = st.depth < args.maxDepth;
        bool keepR = false, keepT = false;
        vec3 wr = vec3(0.0), wt = vec3(0.0);
        if (REFLECTION != 0u || TRANSMISSION != 0u) {
            wr = st.weight * ((1.0 - t) * g * Fs + t * Fdv) + wcoat;
            keepR = spawn && maxOf(wr) >= args.minWeight;
        }
        if (TRANSMISSION != 0u) {
            wt = st.weight * t * (1.0 - Fdv) * base.rgb;
            keepT = spawn && !tir && maxOf(wt) >= args.minWeight;
        }
        if (blended) { // the continuation, carrying the refraction's weight with it (straight on)
            wt += wc;
            keepT = spawn && maxOf(wt) >= args.minWeight;
        }
        Ray rRay = kInactive, tRay = kInactive;
        if (keepR) {
            vec3 r = d + 2.0 * cosi * ns;
            if (dot(r, ng) <= 0.0) r = d - 2.0 * dot(d, ng) * ng;
            rRay = Ray(up, -0.0, normalize(r), kBig);
            ++reflectionsMade;
        }
        if (keepT) {
            vec3 tr = blended ? d : normalize(eta * d + (eta * cosi - cost) * ns);
            if (!blended && dot(tr, ng) >= 0.0) {
                float cg = clamp(dot(-d, ng), 0.0, 1.0);
                float s2g = eta * eta * (1.0 - cg * cg);
                tr = normalize(eta * d + (eta * cg - sqrt(max(1.0 - s2g, 0.0))) * ng);
            }
            tRay = Ray(offsetOrigin(tri, u, v, p, ng, -1.0), -0.0, tr, kBig);
            ++refractionsMade;
        }
        uint childDepth = st.depth + 1u;
        if (keepR && keepT) {
            args.pending.v[st.depth * args.slotCount + slot] = PendingRay(tRay, wt, coneWidth);
            st.pending |= 1u << st.depth;
        }
        if (keepR) {
            next = rRay;
            st.weight = wr;
        } else if (keepT) {
            next = tRay;
            st.weight = wt;
        }
        if (keepR || keepT) {
            haveNext = true;
            st.depth = childDepth;
            st.coneWidth = coneWidth;
        }
    }
    if (!haveNext) haveNext = popPending(slot, st, next);
    if (uint64_t(args.nextRays) != 0ul) storeRay(args.nextRays, slot, haveNext ? next : kInactive);
    storeState(args.states, slot, st);
    countRays(shadowsMade, reflectionsMade, refractionsMade);
    listLive(slot, haveNext);
}
