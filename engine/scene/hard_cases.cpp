// Hard-case scene generators; see hard_cases.h for the constructions followed (Vulkan CTS
// watertightness, Embree verify WatertightTest, pbrt-v4 Triangle.Watertight, Woop et al. 2013).
#include "hard_cases.h"
#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <utility>

namespace canopy::hard {
namespace {

// A small seeded generator (splitmix64) so scenes are identical on every standard library.
struct Rng {
    uint64_t state;
    explicit Rng(uint64_t seed) : state(seed * 0x9E3779B97F4A7C15ull + 0x632BE59BD9B4E019ull) {}
    uint64_t next() {
        uint64_t z = (state += 0x9E3779B97F4A7C15ull);
        z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
        z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
        return z ^ (z >> 31);
    }
    double uniform() { return double(next() >> 11) * (1.0 / 9007199254740992.0); } // [0,1)
    double range(double lo, double hi) { return lo + (hi - lo) * uniform(); }
    uint32_t below(uint32_t n) { return uint32_t(next() % n); }
};

glm::dvec3 randomUnit(Rng& rng) {
    double z = rng.range(-1.0, 1.0), phi = rng.range(0.0, 6.283185307179586);
    double s = std::sqrt(std::max(0.0, 1.0 - z * z));
    return {s * std::cos(phi), s * std::sin(phi), z};
}

double orient2d(glm::dvec2 a, glm::dvec2 b, glm::dvec2 c) {
    return (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
}

gpu::Triangle makeTriangle(glm::vec3 a, glm::vec3 b, glm::vec3 c) {
    gpu::Triangle t{};
    t.v0 = a;
    t.v1 = b;
    t.v2 = c;
    t.material = 0;
    t.mesh = 0;
    return t;
}

void appendMesh(Scene& scene, const IndexedMesh& mesh) {
    for (const glm::uvec3& f : mesh.faces)
        scene.triangles.push_back(makeTriangle(mesh.vertices[f.x], mesh.vertices[f.y], mesh.vertices[f.z]));
}

} // namespace

void finishScene(Scene& scene) {
    if (scene.materials.empty()) {
        // Double-sided: the hard cases test what a ray hits, from either side (no culling).
        gpu::Material grey{glm::vec4(0.8f, 0.8f, 0.8f, 1.0f)};
        grey.doubleSided = 1;
        scene.materials.push_back(grey);
    }
    scene.meshCount = 1;
    computeFeatures(scene);
    if (scene.triangles.empty()) {
        scene.boundsMin = scene.boundsMax = glm::vec3(0.0f);
        return;
    }
    glm::vec3 lo(std::numeric_limits<float>::max()), hi(-std::numeric_limits<float>::max());
    for (const gpu::Triangle& t : scene.triangles)
        for (glm::vec3 v : {t.v0, t.v1, t.v2}) {
            lo = glm::min(lo, v);
            hi = glm::max(hi, v);
        }
    scene.boundsMin = lo;
    scene.boundsMax = hi;
}

Scene sceneFromMesh(const IndexedMesh& mesh) {
    Scene scene;
    appendMesh(scene, mesh);
    finishScene(scene);
    return scene;
}

IndexedMesh subdividedSquareMesh(uint32_t triangleCount, uint32_t seed) {
    IndexedMesh m;
    m.vertices = {{0.0f, 0.0f, -1.0f}, {1.0f, 0.0f, -1.0f}, {1.0f, 1.0f, -1.0f}, {0.0f, 1.0f, -1.0f}};
    m.faces = {{0, 1, 2}, {0, 2, 3}};
    Rng rng(seed);
    while (m.faces.size() + 2 <= triangleCount) {
        uint32_t which = rng.below(uint32_t(m.faces.size()));
        glm::uvec3 f = m.faces[which];
        glm::vec3 a = m.vertices[f.x], b = m.vertices[f.y], c = m.vertices[f.z];
        // A random interior point (barycentrics bounded away from 0); its xy rounded to float
        // must stay strictly inside the projected triangle, so the split keeps a partition.
        glm::vec3 p;
        bool inside = false;
        for (int attempt = 0; attempt < 64 && !inside; ++attempt) {
            double wa = rng.range(0.05, 1.0), wb = rng.range(0.05, 1.0), wc = rng.range(0.05, 1.0);
            double s = wa + wb + wc;
            wa /= s;
            wb /= s;
            wc /= s;
            p = glm::vec3(float(wa * a.x + wb * b.x + wc * c.x), float(wa * a.y + wb * b.y + wc * c.y),
                          float(rng.range(-0.99, -0.01)));
            glm::dvec2 A(a), B(b), C(c), P(p);
            double o = orient2d(A, B, C);
            inside = orient2d(A, B, P) * o > 0.0 && orient2d(B, C, P) * o > 0.0 && orient2d(C, A, P) * o > 0.0;
        }
        if (!inside) continue; // a sliver too thin to split in float: pick another triangle
        uint32_t pi = uint32_t(m.vertices.size());
        m.vertices.push_back(p);
        m.faces[which] = {f.x, f.y, pi};
        m.faces.push_back({f.y, f.z, pi});
        m.faces.push_back({f.z, f.x, pi});
    }
    return m;
}

Scene subdividedSquare(uint32_t triangleCount, uint32_t seed) { return sceneFromMesh(subdividedSquareMesh(triangleCount, seed)); }

IndexedMesh closedSphereMesh(glm::dvec3 center, double radius, uint32_t subdivisions) {
    const double g = (1.0 + std::sqrt(5.0)) / 2.0;
    std::vector<glm::dvec3> unit = {{-1, g, 0}, {1, g, 0}, {-1, -g, 0}, {1, -g, 0}, {0, -1, g}, {0, 1, g},
                                    {0, -1, -g}, {0, 1, -g}, {g, 0, -1}, {g, 0, 1}, {-g, 0, -1}, {-g, 0, 1}};
    for (auto& p : unit) p = glm::normalize(p);
    std::vector<glm::uvec3> faces = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11},
                                     {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                                     {3, 9, 4},  {3, 4, 2},  {3, 2, 6},   {3, 6, 8},  {3, 8, 9},
                                     {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}};
    for (uint32_t level = 0; level < subdivisions; ++level) {
        std::map<std::pair<uint32_t, uint32_t>, uint32_t> midpoints;
        auto mid = [&](uint32_t i, uint32_t j) {
            auto key = std::minmax(i, j);
            auto it = midpoints.find(key);
            if (it != midpoints.end()) return it->second;
            uint32_t k = uint32_t(unit.size());
            unit.push_back(glm::normalize(unit[i] + unit[j]));
            midpoints.emplace(key, k);
            return k;
        };
        std::vector<glm::uvec3> next;
        next.reserve(faces.size() * 4);
        for (const glm::uvec3& f : faces) {
            uint32_t a = mid(f.x, f.y), b = mid(f.y, f.z), c = mid(f.z, f.x);
            next.push_back({f.x, a, c});
            next.push_back({f.y, b, a});
            next.push_back({f.z, c, b});
            next.push_back({a, b, c});
        }
        faces = std::move(next);
    }
    IndexedMesh m;
    m.faces = std::move(faces);
    m.vertices.reserve(unit.size());
    for (const glm::dvec3& p : unit) m.vertices.push_back(glm::vec3(center + radius * p)); // rounded once
    return m;
}

Scene closedSphere(glm::dvec3 center, double radius, uint32_t subdivisions) {
    return sceneFromMesh(closedSphereMesh(center, radius, subdivisions));
}

IndexedMesh boxMesh(glm::vec3 lo, glm::vec3 hi) {
    IndexedMesh m;
    for (uint32_t i = 0; i < 8; ++i) m.vertices.push_back({i & 1 ? hi.x : lo.x, i & 2 ? hi.y : lo.y, i & 4 ? hi.z : lo.z});
    // Two triangles per face, all split along a diagonal.
    m.faces = {{0, 2, 6}, {0, 6, 4}, {1, 5, 7}, {1, 7, 3},  // x = lo, x = hi
               {0, 4, 5}, {0, 5, 1}, {2, 3, 7}, {2, 7, 6},  // y = lo, y = hi
               {0, 1, 3}, {0, 3, 2}, {4, 6, 7}, {4, 7, 5}}; // z = lo, z = hi
    return m;
}

Scene box(glm::vec3 lo, glm::vec3 hi) { return sceneFromMesh(boxMesh(lo, hi)); }

Scene needlesAndDegenerates(uint32_t count, uint32_t seed) {
    Rng rng(seed);
    Scene scene;
    for (uint32_t i = 0; i < count; ++i) {
        glm::dvec3 c(rng.uniform(), rng.uniform(), rng.uniform());
        glm::dvec3 d = randomUnit(rng), e = randomUnit(rng);
        double len = rng.range(0.02, 0.2);
        glm::vec3 a, b, cc;
        switch (i % 5) {
        case 0: // needle: long thin sliver, width 1e-6 of its length
        case 1:
            a = glm::vec3(c - 0.5 * len * d);
            b = glm::vec3(c + 0.5 * len * d);
            cc = glm::vec3(c + 1e-6 * len * e);
            break;
        case 2: // zero area: three collinear vertices
            a = glm::vec3(c);
            b = glm::vec3(c + len * d);
            cc = glm::vec3(c + 0.5 * len * d);
            break;
        case 3: // zero area: two coincident vertices, or all three (every fourth)
            a = b = glm::vec3(c);
            cc = (i % 4 == 3) ? a : glm::vec3(c + len * d);
            break;
        default: // ordinary
            a = glm::vec3(c);
            b = glm::vec3(c + len * d);
            cc = glm::vec3(c + len * e);
            break;
        }
        scene.triangles.push_back(makeTriangle(a, b, cc));
    }
    finishScene(scene);
    return scene;
}

Scene sharedCentroid(uint32_t count, glm::vec3 centroid, uint32_t seed) {
    Rng rng(seed);
    Scene scene;
    glm::dvec3 g(centroid);
    for (uint32_t i = 0; i < count; ++i) {
        // Vertices g + p, g + q, g - p - q: centroid g exactly (in real arithmetic).
        double s = rng.range(0.05, 1.0);
        glm::dvec3 p = s * randomUnit(rng), q = s * randomUnit(rng);
        scene.triangles.push_back(makeTriangle(glm::vec3(g + p), glm::vec3(g + q), glm::vec3(g - p - q)));
    }
    finishScene(scene);
    return scene;
}

Scene groundPlaneWithTinyObject(float groundHalf, float objectRadius) {
    Scene scene;
    IndexedMesh ground;
    ground.vertices = {{-groundHalf, 0.0f, -groundHalf}, {groundHalf, 0.0f, -groundHalf},
                       {groundHalf, 0.0f, groundHalf}, {-groundHalf, 0.0f, groundHalf}};
    ground.faces = {{0, 2, 1}, {0, 3, 2}};
    appendMesh(scene, ground);
    appendMesh(scene, closedSphereMesh(glm::dvec3(0.0, objectRadius, 0.0), objectRadius, 3));
    finishScene(scene);
    return scene;
}

Scene wideExtents() {
    Scene scene;
    double x = 0.0;
    for (int k = -4; k <= 6; ++k) {
        double r = std::pow(10.0, k);
        x += 3.0 * r;
        appendMesh(scene, closedSphereMesh(glm::dvec3(x, 0.0, 0.0), r, 2));
    }
    finishScene(scene);
    return scene;
}

} // namespace canopy::hard
