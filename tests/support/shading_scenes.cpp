#include "shading_scenes.h"
#include <cmath>
#include <glm/gtc/matrix_transform.hpp>

namespace canopy::test {

using glm::vec3;
using glm::vec4;

gpu::Material diffuse(vec3 colour) {
    gpu::Material m;
    m.baseColor = vec4(colour, 1.0f);
    m.metallic = 0.0f;
    m.roughness = 1.0f;
    return m;
}

gpu::Material mirror(float roughness) {
    gpu::Material m;
    m.baseColor = vec4(1.0f);
    m.metallic = 1.0f;
    m.roughness = roughness;
    return m;
}

gpu::Material glass(float ior, float roughness) {
    gpu::Material m;
    m.metallic = 0.0f;
    m.roughness = roughness;
    m.transmission = 1.0f;
    m.ior = ior;
    return m;
}

uint32_t addMaterial(Scene& s, const gpu::Material& m) {
    s.materials.push_back(m);
    return uint32_t(s.materials.size() - 1);
}

void addTriangle(Scene& s, vec3 a, vec3 b, vec3 c, uint32_t material) {
    gpu::Triangle t{};
    t.v0 = a;
    t.v1 = b;
    t.v2 = c;
    t.material = material;
    s.triangles.push_back(t);
}

void addQuad(Scene& s, vec3 a, vec3 b, vec3 c, vec3 d, uint32_t material) {
    addTriangle(s, a, b, c, material);
    addTriangle(s, a, c, d, material);
}

void addBox(Scene& s, vec3 centre, vec3 half, const glm::mat3& axes, uint32_t material) {
    auto corner = [&](float x, float y, float z) { return centre + axes * (half * vec3(x, y, z)); };
    for (int axis = 0; axis < 3; ++axis)
        for (float sign : {-1.0f, 1.0f}) {
            vec3 n(0.0f), t1(0.0f), t2(0.0f);
            n[axis] = sign;
            t1[(axis + 1) % 3] = 1.0f;
            t2[(axis + 2) % 3] = sign; // t1 x t2 = sign * e_axis = n
            auto p = [&](float a, float b) {
                const vec3 q = n + a * t1 + b * t2;
                return corner(q.x, q.y, q.z);
            };
            addQuad(s, p(-1, -1), p(1, -1), p(1, 1), p(-1, 1), material);
        }
}

gpu::Light directional(vec3 direction, float intensity) {
    gpu::Light l{};
    l.type = gpu::kLightDirectional;
    l.direction = glm::normalize(direction);
    l.color = vec3(1.0f);
    l.intensity = intensity;
    return l;
}

gpu::Light pointLight(vec3 position, vec3 colour, float intensity) {
    gpu::Light l{};
    l.type = gpu::kLightPoint;
    l.position = position;
    l.color = colour;
    l.intensity = intensity;
    return l;
}

void finish(Scene& s) {
    s.boundsMin = s.triangles.empty() ? vec3(0.0f) : s.triangles[0].v0;
    s.boundsMax = s.boundsMin;
    for (const gpu::Triangle& t : s.triangles)
        for (vec3 v : {t.v0, t.v1, t.v2}) {
            s.boundsMin = glm::min(s.boundsMin, v);
            s.boundsMax = glm::max(s.boundsMax, v);
        }
    computeFeatures(s);
}

gpu::CameraGpu camera(vec3 eye, vec3 forward, vec3 up, vec3 right, float fovDegrees, uint32_t w, uint32_t h) {
    gpu::CameraGpu c{};
    c.eye = eye;
    c.forward = glm::normalize(forward);
    c.up = glm::normalize(up);
    c.right = glm::normalize(right);
    c.tanHalfFov = std::tan(fovDegrees * kShadingPi / 360.0f);
    c.aspect = float(w) / float(h);
    c.width = w;
    c.height = h;
    return c;
}

vec3 reflectAbout(vec3 v, vec3 n) { return v - 2.0f * glm::dot(v, n) * n; }

// ---- the mirror --------------------------------------------------------------------------

MirrorScenes mirrorScenes() {
    MirrorScenes m;
    auto addWall = [&](Scene& s) {
        const uint32_t wall = addMaterial(s, diffuse(m.wallColour));
        addQuad(s, vec3(5, -10, -20), vec3(5, -10, 10), vec3(5, 12, 10), vec3(5, 12, -20), wall); // faces -x
        s.lights.push_back(directional(vec3(0.3f, -1.0f, 0.0f), kShadingPi));
    };
    m.centre = vec3(0.037f, 0.021f, -5.0f);
    m.normal = glm::normalize(vec3(1, 0, 1));
    const vec3 t1 = glm::normalize(vec3(1, 0, -1)), t2(0, 1, 0);
    addWall(m.withMirror);
    addWall(m.direct);
    m.mirrorMaterial = addMaterial(m.withMirror, mirror());
    const float h = 1.2f;
    addQuad(m.withMirror, m.centre - h * t1 - h * t2, m.centre + h * t1 - h * t2, m.centre + h * t1 + h * t2,
            m.centre - h * t1 + h * t2, m.mirrorMaterial); // t1 x t2 = n: faces the camera
    finish(m.withMirror);
    finish(m.direct);
    return m;
}

gpu::CameraGpu MirrorScenes::camera(uint32_t w, uint32_t h) const {
    return test::camera(vec3(0), vec3(0, 0, -1), vec3(0, 1, 0), vec3(1, 0, 0), 30.0f, w, h);
}

gpu::CameraGpu MirrorScenes::mirroredCamera(uint32_t w, uint32_t h) const {
    const gpu::CameraGpu a = camera(w, h);
    const vec3 eye = a.eye - 2.0f * glm::dot(a.eye - centre, normal) * normal;
    return test::camera(eye, reflectAbout(a.forward, normal), reflectAbout(a.up, normal), reflectAbout(a.right, normal),
                        30.0f, w, h);
}

// ---- glass of IOR 1 ----------------------------------------------------------------------

GlassSlabScenes glassSlabScenes() {
    GlassSlabScenes g;
    const uint32_t m = addMaterial(g.slab, glass(1.0f, 0.0f));
    const glm::mat3 axes = glm::mat3(glm::rotate(glm::mat4(1.0f), 0.5f, glm::normalize(vec3(0.3f, 1.0f, 0.2f))));
    addBox(g.slab, vec3(0.1f, -0.2f, -4.0f), vec3(1.0f, 0.6f, 0.25f), axes, m);
    for (Scene* s : {&g.slab, &g.sky}) s->lights.push_back(directional(vec3(0.2f, -1.0f, -0.4f), 3.0f));
    finish(g.slab);
    finish(g.sky);
    return g;
}

gpu::CameraGpu GlassSlabScenes::camera(uint32_t w, uint32_t h) const {
    const vec3 forward = glm::normalize(vec3(0.0f, -0.5f, -4.0f)), right = glm::normalize(glm::cross(forward, vec3(0, 1, 0)));
    return test::camera(vec3(0, 0.5f, 0), forward, glm::cross(right, forward), right, 40.0f, w, h);
}

// ---- total internal reflection -----------------------------------------------------------

Scene tirScene() {
    Scene s;
    const uint32_t m = addMaterial(s, glass(1.5f));
    addQuad(s, vec3(-50, 0, 43), vec3(61, 0, 43), vec3(61, 0, -52), vec3(-50, 0, -52), m);
    finish(s);
    return s;
}

gpu::CameraGpu tirCamera(double degrees, float fovDegrees, uint32_t w, uint32_t h) {
    const double theta = degrees * 3.14159265358979323846 / 180.0;
    const vec3 forward(float(std::sin(theta)), float(std::cos(theta)), 0.0f);
    const vec3 up(-forward.y, forward.x, 0.0f); // in the plane of incidence, towards the normal's side
    return camera(vec3(0, -1, 0), forward, up, glm::cross(forward, up), fovDegrees, w, h);
}

// ---- glass before a metal ----------------------------------------------------------------

Scene glassBeforeMetalScene() {
    Scene s;
    const uint32_t g = addMaterial(s, glass(1.5f));
    const uint32_t metal = addMaterial(s, mirror(1.0f - std::sqrt(0.5f)));
    addQuad(s, vec3(-50, -37, -2), vec3(61, -37, -2), vec3(61, 52, -2), vec3(-50, 52, -2), g);
    addQuad(s, vec3(-50, -37, -2.5f), vec3(-50, 52, -2.5f), vec3(61, 52, -2.5f), vec3(61, -37, -2.5f), g);
    addQuad(s, vec3(-50, -37, -5), vec3(61, -37, -5), vec3(61, 52, -5), vec3(-50, 52, -5), metal);
    s.lights.push_back(directional(vec3(0, 0, -1), 1.0f));
    finish(s);
    return s;
}

gpu::CameraGpu glassBeforeMetalCamera(uint32_t w, uint32_t h) {
    return camera(vec3(0), vec3(0, 0, -1), vec3(0, 1, 0), vec3(1, 0, 0), 10.0f, w, h);
}

// ---- two glass panes --------------------------------------------------------------------

Scene glassPanesScene() {
    Scene s;
    const uint32_t pane = addMaterial(s, glass(1.5f));
    const uint32_t side = addMaterial(s, diffuse(vec3(0.25f, 0.6f, 0.3f)));
    const uint32_t back = addMaterial(s, diffuse(vec3(0.7f, 0.5f, 0.2f)));
    // Columns t1, y, n = t1 x y: the big faces face the camera (n) and away.
    const vec3 t1 = glm::normalize(vec3(1, 0, -1)), n = glm::normalize(vec3(1, 0, 1));
    addBox(s, vec3(0.037f, 0.021f, -5.0f), vec3(1.2f, 1.2f, 0.1f), glm::mat3(t1, vec3(0, 1, 0), n), pane);
    addBox(s, vec3(4.0f, 0.3f, -5.2f), vec3(0.15f, 2.5f, 3.0f), glm::mat3(1.0f), pane);
    addQuad(s, vec3(7, -10, -20), vec3(7, -10, 10), vec3(7, 12, 10), vec3(7, 12, -20), side);      // faces -x
    addQuad(s, vec3(-20, -10, -12), vec3(10, -10, -12), vec3(10, 12, -12), vec3(-20, 12, -12), back); // faces +z
    s.lights.push_back(directional(vec3(0.3f, -1.0f, -0.2f), kShadingPi));
    finish(s);
    return s;
}

gpu::CameraGpu glassPanesCamera(uint32_t w, uint32_t h) {
    return camera(vec3(0), vec3(0, 0, -1), vec3(0, 1, 0), vec3(1, 0, 0), 30.0f, w, h);
}

// ---- two lights --------------------------------------------------------------------------

Scene withoutEnvironment(Scene s) {
    s.environment = EnvironmentMap{EnvironmentKind::None, "", 0, 0, {}, {}, {}};
    return s;
}

Scene twoLightsScene() {
    Scene s;
    const uint32_t floor = addMaterial(s, diffuse(vec3(0.7f, 0.68f, 0.6f)));
    const uint32_t block = addMaterial(s, diffuse(vec3(0.2f, 0.45f, 0.7f)));
    gpu::Material glossy = diffuse(vec3(0.8f, 0.25f, 0.2f));
    glossy.roughness = 0.3f;
    const uint32_t shiny = addMaterial(s, glossy);
    addQuad(s, vec3(-6, 0, 5.3f), vec3(6.2f, 0, 5.3f), vec3(6.2f, 0, -6.1f), vec3(-6, 0, -6.1f), floor); // faces +y
    const glm::mat3 turn = glm::mat3(glm::rotate(glm::mat4(1.0f), 0.4f, vec3(0, 1, 0)));
    addBox(s, vec3(-1.3f, 0.8f, -0.4f), vec3(0.8f, 0.8f, 0.8f), turn, block);
    addBox(s, vec3(1.6f, 0.6f, 0.7f), vec3(0.6f, 0.6f, 0.9f), glm::transpose(turn), shiny);
    s.lights.push_back(directional(vec3(0.45f, -1.0f, 0.3f), 2.0f));
    s.lights.push_back(pointLight(vec3(-2.7f, 3.9f, 2.3f), vec3(1.0f, 0.85f, 0.7f), 30.0f));
    finish(s);
    return s;
}

gpu::CameraGpu twoLightsCamera(uint32_t w, uint32_t h) {
    const vec3 eye(0.9f, 5.2f, 7.5f), target(0.1f, 0.3f, 0.0f);
    const vec3 forward = glm::normalize(target - eye), right = glm::normalize(glm::cross(forward, vec3(0, 1, 0)));
    return camera(eye, forward, glm::cross(right, forward), right, 45.0f, w, h);
}

} // namespace canopy::test
