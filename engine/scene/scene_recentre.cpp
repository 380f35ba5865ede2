#include "scene_recentre.h"
#include <algorithm>
#include <cmath>
#include "scene_pose.h"

namespace canopy {

double detailScale(std::vector<float>& extents) {
    auto usable = std::partition(extents.begin(), extents.end(), [](float e) { return e > 0.0f && std::isfinite(e); });
    const size_t n = size_t(usable - extents.begin());
    if (n == 0) return 0.0;
    auto mid = extents.begin() + ptrdiff_t(n / 2);
    std::nth_element(extents.begin(), mid, usable);
    return std::exp2(std::ceil(std::log2(double(*mid))));
}

glm::vec3 residualOf(const glm::dvec3& relative) {
    // Each float through memory: GCC 12 at -O2 folded double(float(x)) back to x here when inlined
    // into the importer (the residual came out 0), so the rounding is forced to happen.
    glm::vec3 out;
    for (int k = 0; k < 3; ++k) {
        volatile float rounded = float(relative[k]);
        out[k] = float(relative[k] - double(rounded));
    }
    return out;
}

double recentreThreshold(double scale) { return kOriginKeptWithin * scale; }
double recentreGrid(double scale) { return recentreThreshold(scale) * kRecentreGridFraction; }

bool reachesBeyondThreshold(const glm::dvec3& lo, const glm::dvec3& hi, const glm::dvec3& origin, double scale) {
    if (!(scale > 0.0) || !(lo.x <= hi.x && lo.y <= hi.y && lo.z <= hi.z)) return false;
    const glm::dvec3 reach = glm::max(glm::abs(lo - origin), glm::abs(hi - origin));
    const double t = recentreThreshold(scale);
    return reach.x > t || reach.y > t || reach.z > t;
}

bool canRecentre(const Scene& scene) {
    return scene.recentring.scale > 0.0 && scene.recentring.triangles.size() == scene.triangles.size() &&
           scene.recentring.lights.size() == scene.lights.size();
}

glm::dvec3 recentreFor(const Scene& scene, const glm::dvec3& centre, const glm::dvec3& eye) {
    if (!canRecentre(scene) || scene.triangles.empty()) return centre;
    const glm::dvec3 lo = scene.origin + glm::dvec3(scene.boundsMin), hi = scene.origin + glm::dvec3(scene.boundsMax);
    const glm::dvec3 nearest = glm::clamp(eye, lo, hi);
    const glm::dvec3 away = glm::abs(nearest - centre);
    const double t = recentreThreshold(scene.recentring.scale);
    if (!(away.x > t || away.y > t || away.z > t)) return centre; // NaN stays
    const double q = recentreGrid(scene.recentring.scale);
    return glm::round(nearest / q) * q;
}

// The residuals of triangle i (zero where the scene kept none: it then moves at float precision).
static SceneRecentring::Residual triangleResidual(const Scene& scene, size_t i) {
    return i < scene.recentring.triangles.size() ? scene.recentring.triangles[i] : SceneRecentring::Residual{};
}
static glm::vec3 lightResidual(const Scene& scene, size_t i) {
    return i < scene.recentring.lights.size() ? scene.recentring.lights[i] : glm::vec3(0.0f);
}

void reexpressTriangles(const Scene& scene, const glm::dvec3& centre, std::vector<gpu::Triangle>& out) {
    out = scene.triangles;
    if (centre == scene.origin) return;
    const glm::dvec3 shift = scene.origin - centre;
    // stored + residual is exact in double (the residual sits below the float's last bit).
    auto at = [&](const glm::vec3& v, const glm::vec3& r) { return glm::vec3(shift + (glm::dvec3(v) + glm::dvec3(r))); };
    for (size_t i = 0; i < out.size(); ++i) {
        gpu::Triangle& t = out[i];
        const SceneRecentring::Residual r = triangleResidual(scene, i);
        t.v0 = at(t.v0, r.r0);
        t.v1 = at(t.v1, r.r1);
        t.v2 = at(t.v2, r.r2);
    }
}

void reexpressLights(const Scene& scene, const glm::dvec3& centre, std::vector<gpu::Light>& out) {
    out = scene.lights;
    if (centre == scene.origin) return;
    const glm::dvec3 shift = scene.origin - centre;
    for (size_t i = 0; i < out.size(); ++i)
        if (out[i].type != gpu::kLightDirectional)
            out[i].position = glm::vec3(shift + (glm::dvec3(out[i].position) + glm::dvec3(lightResidual(scene, i))));
}

Scene recentredScene(const Scene& scene, const glm::dvec3& centre) {
    Scene s = scene;
    if (centre == scene.origin) return s;
    s.recentring.triangles.resize(s.triangles.size());
    s.recentring.lights.resize(s.lights.size());
    const glm::dvec3 shift = scene.origin - centre;
    for (size_t i = 0; i < s.triangles.size(); ++i) {
        gpu::Triangle& t = s.triangles[i];
        SceneRecentring::Residual& r = s.recentring.triangles[i];
        glm::vec3* v[3] = {&t.v0, &t.v1, &t.v2};
        glm::vec3* rr[3] = {&r.r0, &r.r1, &r.r2};
        for (int k = 0; k < 3; ++k) {
            const glm::dvec3 p = shift + (glm::dvec3(*v[k]) + glm::dvec3(*rr[k]));
            *v[k] = glm::vec3(p);
            *rr[k] = residualOf(p);
        }
    }
    for (size_t i = 0; i < s.lights.size(); ++i)
        if (s.lights[i].type != gpu::kLightDirectional) {
            const glm::dvec3 p = shift + (glm::dvec3(s.lights[i].position) + glm::dvec3(s.recentring.lights[i]));
            s.lights[i].position = glm::vec3(p);
            s.recentring.lights[i] = residualOf(p);
        }
    if (!s.triangles.empty()) {
        glm::vec3 lo(INFINITY), hi(-INFINITY);
        for (const gpu::Triangle& t : s.triangles)
            for (const glm::vec3& p : {t.v0, t.v1, t.v2}) lo = glm::min(lo, p), hi = glm::max(hi, p);
        s.boundsMin = lo, s.boundsMax = hi;
    }
    s.origin = centre;
    return s;
}

} // namespace canopy
