// "city:N": a generated scene with real structure for traversal benchmarks at millions of
// triangles (issue 19, point 5): exactly N triangles of many distinct procedural meshes, clustered
// in blocks with streets between them and parks among them, tall towers downtown that hide the
// blocks behind them. Unlike soup:N (uniform random triangles) its tree has the shape of a real
// scene's: large empty spaces, dense clusters, long thin facade triangles, a ground plane under
// everything. Deterministic (a fixed seed); the y axis is up.
//
// Layout: about N / 600 lots on a square grid, 4x4 lots per block, streets between blocks; one
// block in 7 is a park of trees. Each lot holds one building of one of four kinds (a box tower
// with a facade grid, a round tower, a stepped tower of three boxes, a box with a dome), its
// height falling off with the distance from the centre, and a triangle budget drawn around the
// mean (what a building does not use goes to the next). The ground takes the triangles left,
// so that the total is exactly N.
#include <algorithm>
#include <cmath>
#include <random>
#include "core/error.h"
#include "generated_scene.h"

namespace canopy {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr uint32_t kTrianglesPerLot = 600;  // the mean budget of a building
constexpr uint32_t kLotsPerBlock = 4;       // per side
constexpr float kLot = 1.0f, kStreet = 0.7f;

enum Material : uint32_t { kConcrete, kSandstone, kGlass, kBrick, kLeaves, kTrunk, kGround, kMaterialCount };

struct Builder {
    Scene& s;
    uint32_t material = 0;
    void tri(glm::vec3 a, glm::vec3 b, glm::vec3 c) {
        gpu::Triangle t{};
        t.v0 = a;
        t.v1 = b;
        t.v2 = c;
        t.material = material;
        t.mesh = s.meshCount;
        s.triangles.push_back(t);
    }
    void quad(glm::vec3 a, glm::vec3 b, glm::vec3 c, glm::vec3 d) { // counter-clockwise seen from outside
        tri(a, b, c);
        tri(a, c, d);
    }
    /// A wall from corner p along `across` (width) and up to height h, cols x rows quads: 2 cols rows triangles.
    void wall(glm::vec3 p, glm::vec3 across, float h, uint32_t cols, uint32_t rows) {
        for (uint32_t r = 0; r < rows; ++r)
            for (uint32_t c = 0; c < cols; ++c) {
                glm::vec3 a = p + across * (float(c) / cols) + glm::vec3(0, h * float(r) / rows, 0);
                glm::vec3 b = p + across * (float(c + 1) / cols) + glm::vec3(0, h * float(r) / rows, 0);
                glm::vec3 up(0, h / rows, 0);
                quad(a, b, b + up, a + up);
            }
    }
    /// A box on y = y0 of footprint [x0,x1] x [z0,z1] and height h: 8 cols rows + 2 triangles (no floor).
    void box(float x0, float z0, float x1, float z1, float y0, float h, uint32_t cols, uint32_t rows) {
        glm::vec3 p00(x0, y0, z0), p10(x1, y0, z0), p11(x1, y0, z1), p01(x0, y0, z1);
        wall(p01, p11 - p01, h, cols, rows);
        wall(p11, p10 - p11, h, cols, rows);
        wall(p10, p00 - p10, h, cols, rows);
        wall(p00, p01 - p00, h, cols, rows);
        glm::vec3 up(0, h, 0);
        quad(p01 + up, p11 + up, p10 + up, p00 + up);
    }
    /// A cylinder about (cx, cz) of radius r from y0 up h: 2 segments rings + segments triangles (a capped top).
    void cylinder(float cx, float cz, float r, float y0, float h, uint32_t segments, uint32_t rings) {
        auto at = [&](uint32_t k, float y) {
            double phi = 2.0 * kPi * double(k % segments) / segments;
            return glm::vec3(cx + r * float(std::cos(phi)), y, cz + r * float(std::sin(phi)));
        };
        for (uint32_t j = 0; j < rings; ++j)
            for (uint32_t k = 0; k < segments; ++k) {
                float ya = y0 + h * float(j) / rings, yb = y0 + h * float(j + 1) / rings;
                quad(at(k, ya), at(k, yb), at(k + 1, yb), at(k + 1, ya));
            }
        glm::vec3 top(cx, y0 + h, cz);
        for (uint32_t k = 0; k < segments; ++k) tri(top, at(k + 1, y0 + h), at(k, y0 + h));
    }
    /// The upper half of an ellipsoid about (cx, y0, cz), radius r, height hy: segments (2 rings - 1) triangles.
    void dome(float cx, float cz, float r, float y0, float hy, uint32_t segments, uint32_t rings) {
        auto at = [&](uint32_t k, uint32_t j) {
            double phi = 2.0 * kPi * double(k % segments) / segments, theta = 0.5 * kPi * double(j) / rings;
            float ring = r * float(std::cos(theta));
            return glm::vec3(cx + ring * float(std::cos(phi)), y0 + hy * float(std::sin(theta)), cz + ring * float(std::sin(phi)));
        };
        for (uint32_t j = 0; j + 1 < rings; ++j)
            for (uint32_t k = 0; k < segments; ++k) quad(at(k, j), at(k, j + 1), at(k + 1, j + 1), at(k + 1, j));
        glm::vec3 top(cx, y0 + hy, cz);
        for (uint32_t k = 0; k < segments; ++k) tri(top, at(k + 1, rings - 1), at(k, rings - 1));
    }
};

/// Columns and rows of a facade grid for a box of 8 cols rows + 2 triangles within `budget`,
/// rows about as many as the height asks for (floors of 0.08).
void facadeGrid(uint64_t budget, float h, uint32_t& cols, uint32_t& rows) {
    const uint64_t quads = budget > 10 ? (budget - 2) / 8 : 1;
    rows = uint32_t(std::clamp<uint64_t>(uint64_t(h / 0.08f), 1, quads));
    cols = uint32_t(std::max<uint64_t>(1, quads / rows));
}

/// One building of `kind` on the lot at (x, z) (lot corner), within `budget` triangles; returns
/// the triangles it made.
uint64_t building(Builder& b, uint32_t kind, float x, float z, float h, uint64_t budget, std::mt19937& rng) {
    std::uniform_real_distribution<float> u(0.0f, 1.0f);
    const size_t before = b.s.triangles.size();
    const float w = kLot * (0.55f + 0.35f * u(rng)), d = kLot * (0.55f + 0.35f * u(rng));
    const float x0 = x + (kLot - w) * u(rng), z0 = z + (kLot - d) * u(rng);
    // The round and domed kinds need more triangles than a box at their coarsest: a budget too
    // small for them makes a box (10 triangles at least), so that no building overspends.
    const uint64_t seg = std::clamp<uint64_t>(uint64_t(std::sqrt(double(budget) / 4.0)), 6, 128);
    if ((kind == 1 && budget < 3 * seg) || (kind == 2 && budget < 60) || (kind == 3 && budget < 20 + 6 * seg)) kind = 0;
    switch (kind) {
    case 0: { // a box tower, its facade a grid of windows
        uint32_t cols, rows;
        facadeGrid(budget, h, cols, rows);
        b.box(x0, z0, x0 + w, z0 + d, 0.0f, h, cols, rows);
        break;
    }
    case 1: { // a round tower
        const uint64_t rings = (budget - seg) / (2 * seg); // >= 1: budget >= 3 seg
        float r = 0.5f * std::min(w, d);
        b.cylinder(x0 + 0.5f * w, z0 + 0.5f * d, r, 0.0f, h, uint32_t(seg), uint32_t(rings));
        break;
    }
    case 2: { // a stepped tower: three boxes, each narrower and shorter
        float y = 0.0f, cx = x0 + 0.5f * w, cz = z0 + 0.5f * d;
        const float shares[3] = {0.5f, 0.3f, 0.2f};
        for (int k = 0; k < 3; ++k) {
            float hw = 0.5f * w * (1.0f - 0.25f * k), hd = 0.5f * d * (1.0f - 0.25f * k), hk = h * (k == 0 ? 0.5f : 0.25f);
            uint32_t cols, rows;
            facadeGrid(uint64_t(double(budget) * shares[k]), hk, cols, rows);
            b.box(cx - hw, cz - hd, cx + hw, cz + hd, y, hk, cols, rows);
            y += hk;
        }
        break;
    }
    default: { // a low box under a dome
        // The dome: seg (2 rings - 1) <= 2 seg rings triangles, rings >= 2 (budget >= 20 + 6 seg).
        const uint64_t rings = std::clamp<uint64_t>((budget / 2) / (2 * seg), 2, 256);
        uint32_t cols, rows;
        float hb = std::min(h, 0.8f);
        facadeGrid(budget - seg * (2 * rings - 1), hb, cols, rows);
        b.box(x0, z0, x0 + w, z0 + d, 0.0f, hb, cols, rows);
        b.material = kGlass;
        b.dome(x0 + 0.5f * w, z0 + 0.5f * d, 0.45f * std::min(w, d), hb, 0.4f * std::min(w, d), uint32_t(seg), uint32_t(rings));
        break;
    }
    }
    return b.s.triangles.size() - before;
}

/// A tree at (x, z): a trunk and a crown, `segments` around: 18 + 3 segments + segments (2 rings - 1) triangles.
uint64_t tree(Builder& b, float x, float z, float size, uint32_t segments, uint32_t rings) {
    const size_t before = b.s.triangles.size();
    b.material = kTrunk;
    b.cylinder(x, z, 0.03f * size, 0.0f, 0.3f * size, 6, 1);
    b.material = kLeaves;
    b.cylinder(x, z, 0.15f * size, 0.3f * size, 0.05f * size, segments, 1);
    b.dome(x, z, 0.15f * size, 0.35f * size, 0.35f * size, segments, rings);
    return b.s.triangles.size() - before;
}

/// The ground over [x0, x1] x [z0, z1] in exactly `count` triangles: count / 2 quads in rows
/// across the whole width (the last row has fewer, wider quads), and where count is odd the last
/// quad of the last row in three triangles (a midpoint on the far edge, where no row meets it).
void ground(Builder& b, float x0, float z0, float x1, float z1, uint64_t count) {
    b.material = kGround;
    if (count == 0) return;
    if (count == 1) {
        b.tri({x0, 0, z0}, {x0, 0, z1}, {x1, 0, z1});
        return;
    }
    const uint64_t quads = count / 2;
    const uint64_t perRow = std::max<uint64_t>(1, uint64_t(std::ceil(std::sqrt(double(quads)))));
    const uint64_t rows = (quads + perRow - 1) / perRow;
    for (uint64_t r = 0; r < rows; ++r) {
        const uint64_t n = r + 1 < rows ? perRow : quads - perRow * (rows - 1);
        const float za = z0 + (z1 - z0) * float(r) / rows, zb = z0 + (z1 - z0) * float(r + 1) / rows;
        for (uint64_t c = 0; c < n; ++c) {
            const float xa = x0 + (x1 - x0) * float(c) / n, xb = x0 + (x1 - x0) * float(c + 1) / n;
            if (count % 2 == 1 && r + 1 == rows && c + 1 == n) { // the far edge z = zb is the ground's border
                glm::vec3 m(0.5f * (xa + xb), 0, zb);
                b.tri({xa, 0, za}, {xa, 0, zb}, m);
                b.tri({xa, 0, za}, m, {xb, 0, za});
                b.tri({xb, 0, za}, m, {xb, 0, zb});
            } else {
                b.quad({xa, 0, za}, {xa, 0, zb}, {xb, 0, zb}, {xb, 0, za});
            }
        }
    }
}

} // namespace

Scene cityScene(const std::string& name, uint64_t n) {
    Scene s;
    s.path = name;
    s.triangles.reserve(size_t(n));
    const glm::vec4 colours[kMaterialCount] = {{0.62f, 0.62f, 0.60f, 1}, {0.76f, 0.66f, 0.48f, 1}, {0.35f, 0.45f, 0.55f, 1},
                                               {0.58f, 0.30f, 0.22f, 1}, {0.22f, 0.48f, 0.18f, 1}, {0.35f, 0.24f, 0.14f, 1},
                                               {0.30f, 0.30f, 0.32f, 1}};
    for (const glm::vec4& c : colours) {
        gpu::Material m{c};
        m.metallic = 0.0f;
        m.roughness = 1.0f; // diffuse: no reflection rays
        m.doubleSided = 1;  // a roof seen from below through a gap is still a surface
        s.materials.push_back(m);
    }
    std::mt19937 rng(20261222u);
    std::uniform_real_distribution<float> u(0.0f, 1.0f);
    // The ground keeps about 1% (at least 2 triangles where n allows): the buildings the rest.
    const uint64_t groundReserve = std::min<uint64_t>(n, 2 + n / 100);
    const uint64_t lots = (n - groundReserve) / kTrianglesPerLot;
    const uint32_t blocks = uint32_t(std::ceil(std::sqrt(double(lots) / (kLotsPerBlock * kLotsPerBlock))));
    const float blockSpan = kLotsPerBlock * kLot + kStreet;
    const float extent = std::max(1.0f, blocks * blockSpan);
    const float centre = 0.5f * extent, downtown = 0.35f * extent;
    Builder b{s};
    uint64_t left = n - groundReserve, carry = 0, placed = 0;
    for (uint32_t bz = 0; bz < blocks && placed < lots; ++bz)
        for (uint32_t bx = 0; bx < blocks && placed < lots; ++bx) {
            const float ox = bx * blockSpan + 0.5f * kStreet, oz = bz * blockSpan + 0.5f * kStreet;
            const bool park = (bx * 7 + bz * 3) % 7 == 3;
            for (uint32_t l = 0; l < kLotsPerBlock * kLotsPerBlock && placed < lots; ++l, ++placed) {
                const float x = ox + float(l % kLotsPerBlock) * kLot, z = oz + float(l / kLotsPerBlock) * kLot;
                uint64_t budget = uint64_t(kTrianglesPerLot * (0.3f + 1.4f * u(rng))) + carry;
                budget = std::min(budget, left);
                uint64_t used = 0;
                if (park) { // trees of about 100 triangles, as many as the budget holds
                    while (budget - used >= 160) {
                        const uint32_t segments = 6 + uint32_t(6 * u(rng));
                        float tx = x + kLot * u(rng), tz = z + kLot * u(rng), size = 0.6f + 0.8f * u(rng);
                        used += tree(b, tx, tz, size, segments, 3);
                    }
                } else if (budget >= 10) {
                    const float r = glm::length(glm::vec2(x + 0.5f - centre, z + 0.5f - centre)) / downtown;
                    const float h = 0.3f + 0.6f * u(rng) + 7.0f * std::exp(-r * r) * u(rng) * u(rng);
                    const uint32_t kind = uint32_t(4 * u(rng)) % 4;
                    b.material = h > 3.0f ? kGlass : uint32_t(u(rng) * 3.0f) % 2 == 0 ? kConcrete : (u(rng) < 0.5f ? kSandstone : kBrick);
                    used = building(b, kind, x, z, h, budget, rng);
                }
                ++s.meshCount;
                left -= used;
                carry = budget - used;
            }
        }
    // The ground under every block takes what the buildings left: the total is exactly n.
    const uint64_t rest = n - s.triangles.size();
    if (rest > 0) ++s.meshCount;
    ground(b, 0.0f, 0.0f, extent, extent, rest);
    if (s.triangles.size() != n)
        throw Error(name + ": generated " + std::to_string(s.triangles.size()) + " triangles (a bug in city_scene.cpp)");
    finishGeneratedScene(s);
    return s;
}

} // namespace canopy
