#include "ray_sets.h"
#include <algorithm>
#include <cmath>
#include <random>
#include <sstream>
#include "engine/frame/camera.h"
#include "engine/reference/brute_force.h"
#include "engine/reference/cpu_lbvh.h"
#include "engine/reference/scene_query.h"

namespace canopy::test {

static glm::vec3 randomDirection(std::mt19937& rng) {
    std::uniform_real_distribution<float> u(-1.0f, 1.0f);
    for (;;) {
        glm::vec3 d(u(rng), u(rng), u(rng));
        float l = glm::length(d);
        if (l > 1e-3f && l <= 1.0f) return d / l;
    }
}

std::vector<gpu::Ray> makeRays(const Scene& scene, RayKind kind, uint32_t count, uint32_t seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> unit(0.0f, 1.0f);
    glm::vec3 lo = scene.boundsMin, hi = scene.boundsMax, ext = hi - lo;
    auto inBox = [&](float grow) {
        glm::vec3 a = lo - ext * grow, b = hi + ext * grow;
        return a + (b - a) * glm::vec3(unit(rng), unit(rng), unit(rng));
    };
    std::vector<gpu::Ray> rays(count);
    CameraPose pose = defaultFraming(scene);
    gpu::CameraGpu cam = cameraToGpu(pose, 1024, 1024);
    for (uint32_t i = 0; i < count; ++i) {
        gpu::Ray& r = rays[i];
        r.tmin = 0.0f;
        r.tmax = 3.0e38f;
        switch (kind) {
        case RayKind::Eye: {
            float sx = (unit(rng) * 2.0f - 1.0f) * cam.tanHalfFov * cam.aspect;
            float sy = (unit(rng) * 2.0f - 1.0f) * cam.tanHalfFov;
            r.origin = cam.eye;
            r.dir = glm::normalize(cam.forward + sx * cam.right + sy * cam.up);
            break;
        }
        case RayKind::Random:
            r.origin = inBox(0.25f);
            r.dir = randomDirection(rng);
            break;
        case RayKind::Inside:
            // From a random triangle's interior-ish point outward or inward: starts on the surface.
            if (!scene.triangles.empty()) {
                const gpu::Triangle& t = scene.triangles[rng() % scene.triangles.size()];
                float a = unit(rng), b = unit(rng) * (1.0f - a);
                r.origin = t.v0 + a * (t.v1 - t.v0) + b * (t.v2 - t.v0);
                r.origin += (inBox(0.0f) - r.origin) * 0.01f;
            } else {
                r.origin = inBox(0.0f);
            }
            r.dir = randomDirection(rng);
            break;
        case RayKind::AxisParallel: {
            r.origin = inBox(0.1f);
            int axis = int(rng() % 3);
            float sign = (rng() & 1) ? 1.0f : -1.0f;
            r.dir = glm::vec3(0.0f);
            r.dir[axis] = sign;
            break;
        }
        }
    }
    return rays;
}

// |t_gpu - t_ref| allowed: relTol relative to t, plus a first-order forward error bound of the
// float watertight test (16 ulps on each term):
//  - the coordinates: a float ray cannot place a hit more precisely than its coordinates (a ray 400
//    units from the origin carries ~3e-5 of absolute error whatever its t), and a grazing ray's t
//    is ill-conditioned by 1/cos;
//  - the edge functions: on a long sliver their products cancel, so det = U+V+W carries a relative
//    error of eps * sum|products| / |det|, and t = T/det inherits it.
static double tTolerance(const gpu::Ray& ray, const gpu::Triangle& tri, double t, double relTol) {
    const double eps = 5.9604645e-8;
    float m = 0.0f;
    for (const glm::vec3& v : {ray.origin, tri.v0, tri.v1, tri.v2})
        m = std::max({m, std::abs(v.x), std::abs(v.y), std::abs(v.z)});
    glm::dvec3 d(ray.dir), n = glm::cross(glm::dvec3(tri.v1 - tri.v0), glm::dvec3(tri.v2 - tri.v0));
    double cosine = glm::length(n) > 0.0 ? std::abs(glm::dot(glm::normalize(n), glm::normalize(d))) : 0.0;
    // The shear of Woop et al. in double: kz the dominant axis of d.
    glm::dvec3 ad = glm::abs(d);
    int kz = ad.x > ad.y ? (ad.x > ad.z ? 0 : 2) : (ad.y > ad.z ? 1 : 2), kx = (kz + 1) % 3, ky = (kx + 1) % 3;
    glm::dvec3 o(ray.origin), p[3] = {glm::dvec3(tri.v0) - o, glm::dvec3(tri.v1) - o, glm::dvec3(tri.v2) - o};
    double x[3], y[3];
    for (int i = 0; i < 3; ++i) {
        x[i] = p[i][kx] - d[kx] / d[kz] * p[i][kz];
        y[i] = p[i][ky] - d[ky] / d[kz] * p[i][kz];
    }
    double products = 0.0, det = 0.0;
    for (int i = 0; i < 3; ++i) {
        int j = (i + 1) % 3, k = (i + 2) % 3;
        products += std::abs(x[k] * y[j]) + std::abs(y[k] * x[j]);
        det += x[k] * y[j] - y[k] * x[j];
    }
    double conditioning = std::abs(det) > 0.0 ? products / std::abs(det) : 1e30;
    return relTol * t + 16.0 * eps * (double(m) / (glm::length(d) * std::max(cosine, 1e-6)) + t * conditioning);
}

Scene oneTriangleScene() {
    Scene one;
    gpu::Triangle t{};
    t.v0 = {-1, -1, 5};
    t.v1 = {1, -1, 5};
    t.v2 = {0, 1, 5};
    one.triangles = {t};
    one.boundsMin = {-1, -1, 5};
    one.boundsMax = {1, 1, 5};
    return one;
}

HitComparison compareWithOracle(const Scene& scene, const std::vector<gpu::Ray>& rays,
                                const std::vector<gpu::Hit>& gpuHits, bool closest, double relTol,
                                double tieMargin) {
    using namespace reference;
    // The oracle: double-precision brute force, accelerated by a conservative CPU BVH (the
    // reference tests show it returns exactly what plain brute force returns).
    Bvh bvh = buildLbvh(scene.triangles, LbvhOptions{});
    const double margin = tieMargin;
    HitComparison c;
    c.rays = uint32_t(rays.size());
    if (std::string invalid = validateBvh(bvh, scene.triangles); !invalid.empty()) {
        c.mismatches = c.rays; // an oracle on a broken tree proves nothing
        c.firstMismatch = "the oracle's BVH is invalid: " + invalid;
        return c;
    }
    auto note = [&](size_t i, const std::string& what) {
        if (!c.firstMismatch.empty()) return;
        std::ostringstream ss;
        const gpu::Ray& r = rays[i];
        ss << "ray " << i << " o=(" << r.origin.x << "," << r.origin.y << "," << r.origin.z << ") d=(" << r.dir.x
           << "," << r.dir.y << "," << r.dir.z << "): " << what;
        c.firstMismatch = ss.str();
    };
    // The GPU's float test decides edges to within float rounding of the coordinates, which in
    // barycentric terms of a small triangle far from the origin is more than `margin`: the GPU's
    // triangle is grown by that much too where a tie is considered.
    auto floatMargin = [&](size_t i, uint32_t prim) {
        const gpu::Triangle& gt = scene.triangles[prim];
        double extent = std::max({glm::length(gt.v1 - gt.v0), glm::length(gt.v2 - gt.v1), glm::length(gt.v0 - gt.v2)});
        double coord = 0.0;
        for (glm::vec3 p : {gt.v0, gt.v1, gt.v2, rays[i].origin})
            coord = std::max({coord, double(std::abs(p.x)), double(std::abs(p.y)), double(std::abs(p.z))});
        return extent > 0.0 ? 32.0 * 1.1920929e-7 * coord / extent : margin;
    };
    // A GPU hit closer to the origin than float rounding can tell from it (a ray that starts on a
    // surface): its triangle passes through the origin within rounding, whether or not the oracle
    // counts t = 0 as a hit.
    auto hitAtOrigin = [&](size_t i, const gpu::Hit& g) {
        if (g.prim == gpu::kInvalid || g.prim >= scene.triangles.size()) return false;
        const gpu::Triangle& gt = scene.triangles[g.prim];
        double t0Tol = tTolerance(rays[i], gt, 0.0, relTol);
        gpu::Ray fromBehind = rays[i];
        fromBehind.tmin = float(-t0Tol);
        RefHit alt;
        return double(g.t) <= t0Tol && intersectTriangle(gt, fromBehind, std::max(margin, floatMargin(i, g.prim)), alt) &&
               std::abs(alt.t) <= t0Tol;
    };
    // Triangles with flags (alpha mask, single-sided) are hits only where every traversal accepts
    // them (docs/shading.md): the oracle filters its candidates the same way.
    bool flagged = false;
    for (const gpu::Triangle& t : scene.triangles) flagged = flagged || t.flags != 0;
    for (size_t i = 0; i < rays.size(); ++i) {
        const gpu::Hit& g = gpuHits[i];
        // Any-hit (shadow) rays cross transmissive and BLEND triangles that let light through
        // (docs/shading.md "Shadow rays"): no hit for them.
        HitFilter accept = [&, dir = rays[i].dir](uint32_t prim, const RefHit& h) {
            if (!flagged) return true;
            if (!acceptsHit(scene, prim, dir, float(h.u), float(h.v))) return false;
            if (closest || (scene.triangles[prim].flags & gpu::kTriangleShadowTransmit) == 0) return true;
            const glm::vec3 tau = surfaceTransmittance(scene, prim, dir, float(h.u), float(h.v));
            return !(std::max(tau.r, std::max(tau.g, tau.b)) > 0.0f);
        };
        if (closest) {
            RefHit ref = closestHitBvh(bvh, scene.triangles, rays[i], accept);
            if (ref.prim != gpu::kInvalid) c.hits++;
            bool same = g.prim == ref.prim &&
                        (ref.prim == gpu::kInvalid ||
                         std::abs(double(g.t) - ref.t) <= tTolerance(rays[i], scene.triangles[ref.prim], ref.t, relTol));
            if (same) continue;
            // A tie: the answer depends on a margin at an edge, or the GPU's triangle is hit at the same t.
            RefHit grown = closestHitBvh(bvh, scene.triangles, rays[i], accept, margin);
            RefHit shrunk = closestHitBvh(bvh, scene.triangles, rays[i], accept, -margin);
            bool edgeTie = grown.prim != shrunk.prim;
            bool depthTie = hitAtOrigin(i, g);
            if (!depthTie && g.prim != gpu::kInvalid && ref.prim != gpu::kInvalid && g.prim < scene.triangles.size()) {
                // The GPU's triangle is hit at the oracle's t too (two triangles at one depth).
                RefHit alt;
                if (intersectTriangle(scene.triangles[g.prim], rays[i], std::max(margin, floatMargin(i, g.prim)), alt))
                    depthTie = std::abs(alt.t - ref.t) <= tTolerance(rays[i], scene.triangles[ref.prim], ref.t, relTol) &&
                               std::abs(double(g.t) - alt.t) <= tTolerance(rays[i], scene.triangles[g.prim], alt.t, relTol);
            }
            if (edgeTie || depthTie) {
                c.ties++;
                c.originTies += hitAtOrigin(i, g) ? 1u : 0u;
                continue;
            }
            c.mismatches++;
            std::ostringstream ss;
            ss << "gpu prim " << g.prim << " t " << g.t << ", oracle prim " << ref.prim << " t " << ref.t;
            note(i, ss.str());
        } else {
            bool ref = anyHitBvh(bvh, scene.triangles, rays[i], accept);
            if (ref) c.hits++;
            bool gpuBlocked = g.prim != gpu::kInvalid;
            if (gpuBlocked == ref) continue;
            bool grown = anyHitBvh(bvh, scene.triangles, rays[i], accept, margin);
            bool shrunk = anyHitBvh(bvh, scene.triangles, rays[i], accept, -margin);
            const bool atOrigin = gpuBlocked && hitAtOrigin(i, g);
            if (grown != shrunk || atOrigin) {
                c.ties++;
                c.originTies += atOrigin ? 1u : 0u;
                continue;
            }
            c.mismatches++;
            note(i, std::string("gpu ") + (gpuBlocked ? "blocked" : "clear") + ", oracle " + (ref ? "blocked" : "clear"));
        }
    }
    return c;
}

uint32_t differencesFromStack(const std::vector<gpu::Hit>& stack, const std::vector<gpu::Hit>& other, std::string& first) {
    uint32_t diff = 0;
    for (size_t i = 0; i < stack.size(); ++i) {
        bool same = stack[i].prim == other[i].prim ? stack[i].t == other[i].t
                                                   : stack[i].t == other[i].t && stack[i].prim != gpu::kInvalid &&
                                                         other[i].prim != gpu::kInvalid;
        if (!same && diff++ == 0)
            first = "ray " + std::to_string(i) + ": stack prim " + std::to_string(stack[i].prim) + " t " +
                    std::to_string(stack[i].t) + ", other prim " + std::to_string(other[i].prim) + " t " +
                    std::to_string(other[i].t);
    }
    return diff;
}

} // namespace canopy::test
