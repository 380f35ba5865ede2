// Watertightness and robustness of the GPU stack traversal (shaders/traverse_stack.comp with
// shaders/shared/intersect.glsl) over the tree built on the GPU, on lavapipe with validation on.
//
// Tests followed (re-implemented, no code copied):
// - Woop, Benthin & Wald 2013, "Watertight Ray/Triangle Intersection", JCGT 2(1): the claim under
//   test, watertight at edges and vertices of adjoining triangles.
// - Vulkan CTS vktRayTracingWatertightnessTests: unit square at z = -1 split at random interior
//   points with random depth, 4 .. 65536 triangles, a 256x256 grid of rays from above, 0 misses.
// - Embree tutorials/verify WatertightTest: a radius-2 sphere at (148376, 1234, -223423) hit from
//   inside (Embree allows a 2e-5 miss rate; we allow none).
// - pbrt-v4 shapes_test TEST(Triangle, Watertight): rays from inside aimed exactly at vertices.
// - Ize 2013, "Robust BVH Ray Traversal": axis-parallel rays starting on box faces, grazing rays.
// Every case also compares a sample against the double-precision oracle (engine/reference) and
// checks that no t/u/v is NaN. Counts are printed ("[watertight] ...") and recorded as properties.
#include <gtest/gtest.h>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <sstream>
#include "engine/frame/frame.h"
#include "engine/scene/hard_cases.h"
#include "support/built_scene.h"
#include "support/ray_sets.h"
#include "support/test_support.h"

using namespace canopy;
using namespace canopy::test;

namespace {

constexpr float kFar = 1e30f;

struct Rng { // splitmix64, reproducible everywhere
    uint64_t s;
    explicit Rng(uint64_t seed) : s(seed * 0x9E3779B97F4A7C15ull + 12345) {}
    uint64_t next() {
        uint64_t z = (s += 0x9E3779B97F4A7C15ull);
        z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
        z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
        return z ^ (z >> 31);
    }
    double uniform() { return double(next() >> 11) * (1.0 / 9007199254740992.0); }
    glm::vec3 unit() {
        double z = 2.0 * uniform() - 1.0, phi = 6.283185307179586 * uniform();
        double r = std::sqrt(std::max(0.0, 1.0 - z * z));
        return glm::vec3(float(r * std::cos(phi)), float(r * std::sin(phi)), float(z));
    }
};

std::string describe(const gpu::Ray& r) {
    char buf[256];
    std::snprintf(buf, sizeof buf, "o=(%.9g,%.9g,%.9g) d=(%.9g,%.9g,%.9g)", r.origin.x, r.origin.y, r.origin.z, r.dir.x,
                  r.dir.y, r.dir.z);
    return buf;
}

uint32_t countNaN(const std::vector<gpu::Hit>& hits) {
    uint32_t n = 0;
    for (const gpu::Hit& h : hits) n += std::isnan(h.t) || std::isnan(h.u) || std::isnan(h.v);
    return n;
}

/// Rays that must hit: counts the leaks (misses) and keeps the first few for the message.
struct LeakCount {
    uint64_t rays = 0, leaks = 0;
    std::string first;
    void add(const std::vector<gpu::Ray>& rays_, const std::vector<gpu::Hit>& hits, size_t begin, size_t end) {
        for (size_t i = begin; i < end; ++i) {
            rays++;
            if (hits[i].prim != gpu::kInvalid) continue;
            if (leaks++ < 3) first += "\n  leak: " + describe(rays_[i]);
        }
    }
};

void report(const std::string& name, const char* what, const LeakCount& c) {
    std::printf("[watertight] %-34s %-28s rays %9llu  leaks %llu\n", name.c_str(), what, (unsigned long long)c.rays,
                (unsigned long long)c.leaks);
    std::fflush(stdout);
    ::testing::Test::RecordProperty(name + "." + what + ".rays", std::to_string(c.rays));
    ::testing::Test::RecordProperty(name + "." + what + ".leaks", std::to_string(c.leaks));
}

/// A sample (every `stride`-th ray) against the double oracle: closest hit, 0 mismatches.
void expectOracleAgrees(const std::string& name, const Scene& scene, const std::vector<gpu::Ray>& rays,
                        const std::vector<gpu::Hit>& hits, size_t stride, bool closest = true) {
    std::vector<gpu::Ray> r;
    std::vector<gpu::Hit> h;
    for (size_t i = 0; i < rays.size(); i += stride) {
        r.push_back(rays[i]);
        h.push_back(hits[i]);
    }
    HitComparison c = compareWithOracle(scene, r, h, closest);
    std::printf("[watertight] %-34s oracle %-21s rays %9u  mismatches %u  ties %u  hits %u\n", name.c_str(),
                closest ? "closest" : "any", c.rays, c.mismatches, c.ties, c.hits);
    std::fflush(stdout);
    EXPECT_EQ(c.mismatches, 0u) << name << ": " << c.firstMismatch;
}

void expectSane(const std::string& name, const Scene& scene, const std::vector<gpu::Hit>& hits) {
    EXPECT_EQ(countNaN(hits), 0u) << name << ": NaN in returned t/u/v";
    for (const gpu::Hit& h : hits)
        if (h.prim != gpu::kInvalid) {
            ASSERT_LT(h.prim, scene.triangles.size()) << name;
            ASSERT_TRUE(h.t > 0.0f) << name << ": t " << h.t;
        }
}

/// Every float triangle of the mesh has non-zero area (so the test is about watertightness, not
/// about triangles that float rounding has collapsed).
void expectNonDegenerate(const std::string& name, const Scene& scene) {
    uint32_t degenerate = 0;
    for (const gpu::Triangle& t : scene.triangles) {
        glm::dvec3 c = glm::cross(glm::dvec3(t.v1) - glm::dvec3(t.v0), glm::dvec3(t.v2) - glm::dvec3(t.v0));
        degenerate += glm::dot(c, c) == 0.0;
    }
    EXPECT_EQ(degenerate, 0u) << name << ": triangles collapsed by float rounding";
}

// --- Closed sphere seen from inside ----------------------------------------------------------

struct SphereCase {
    const char* name;
    glm::dvec3 center;
    double radius;
};

class ClosedSphere : public ::testing::TestWithParam<SphereCase> {};

TEST_P(ClosedSphere, NoRayFromInsideLeaks) {
    const SphereCase& sc = GetParam();
    const uint32_t subdivisions = 5; // 20480 triangles, 10242 vertices, 30720 edges
    hard::IndexedMesh mesh = hard::closedSphereMesh(sc.center, sc.radius, subdivisions);
    Scene scene = hard::sceneFromMesh(mesh);
    expectNonDegenerate(sc.name, scene);
    auto gpu = buildOnGpu(scene);

    const glm::vec3 o = glm::vec3(sc.center); // the centre in float: still deep inside
    std::vector<gpu::Ray> rays;
    auto aim = [&](glm::vec3 target) { rays.push_back(gpu::Ray{o, 0.0f, target - o, kFar}); };
    // 1. Exactly at every vertex (target - o is exact here: Sterbenz, or o = 0).
    for (glm::vec3 v : mesh.vertices) aim(v);
    const size_t endVertices = rays.size();
    // 2. At float midpoints of every shared edge, and 3. at two random float points along it.
    std::map<std::pair<uint32_t, uint32_t>, bool> edges;
    for (const glm::uvec3& f : mesh.faces)
        for (auto e : {std::minmax(f.x, f.y), std::minmax(f.y, f.z), std::minmax(f.z, f.x)}) edges[e] = true;
    for (auto& [e, unused] : edges) {
        (void)unused;
        glm::vec3 a = mesh.vertices[e.first], b = mesh.vertices[e.second];
        aim(0.5f * (a + b));
    }
    const size_t endMidpoints = rays.size();
    Rng rng(7);
    for (auto& [e, unused] : edges) {
        (void)unused;
        glm::vec3 a = mesh.vertices[e.first], b = mesh.vertices[e.second];
        for (int k = 0; k < 2; ++k) aim(a + float(rng.uniform()) * (b - a));
    }
    const size_t endEdges = rays.size();
    // 4. Random directions.
    for (int i = 0; i < 50000; ++i) rays.push_back(gpu::Ray{o, 0.0f, rng.unit(), kFar});

    // The stack traversal, then the treelet traversal on the same rays.
    for (bool treelets : {false, true}) {
        if (treelets) gpu->useTreelets(TreeletSettings{}, 1u << 16);
        const std::string name = std::string(sc.name) + (treelets ? "_treelet" : "");
        std::vector<gpu::Hit> hits = gpu->trace(rays, false);
        ASSERT_EQ(hits.size(), rays.size());
        LeakCount vertices, midpoints, along, random, all;
        vertices.add(rays, hits, 0, endVertices);
        midpoints.add(rays, hits, endVertices, endMidpoints);
        along.add(rays, hits, endMidpoints, endEdges);
        random.add(rays, hits, endEdges, rays.size());
        all.add(rays, hits, 0, rays.size());
        report(name, "at vertices", vertices);
        report(name, "at edge midpoints", midpoints);
        report(name, "at points along edges", along);
        report(name, "random directions", random);
        report(name, "closest-hit total", all);
        EXPECT_EQ(all.leaks, 0u) << name << ": rays from inside the closed mesh missed" << all.first;

        // Any-hit on the vertex and edge rays (the early-out path).
        std::vector<gpu::Ray> edgeRays(rays.begin(), rays.begin() + long(endEdges));
        std::vector<gpu::Hit> any = gpu->trace(edgeRays, true);
        LeakCount anyLeaks;
        anyLeaks.add(edgeRays, any, 0, edgeRays.size());
        report(name, "any-hit vertices+edges", anyLeaks);
        EXPECT_EQ(anyLeaks.leaks, 0u) << name << ": any-hit rays missed" << anyLeaks.first;

        expectSane(name, scene, hits);
        expectSane(name, scene, any);
        expectOracleAgrees(name, scene, rays, hits, 97);
    }
    gpu.reset();
    EXPECT_EQ(validationMessageCount(), 0u);
}

// Radius 2 as Embree's test, except far out: at 1e7 the float spacing is 1.0, so a radius-2 sphere
// would collapse onto a 5x5x5 lattice; radius 2048 keeps every edge of the level-5 icosphere above
// ~100 ulps (the non-degeneracy check above verifies it).
INSTANTIATE_TEST_SUITE_P(Offsets, ClosedSphere,
                         ::testing::Values(SphereCase{"sphere_at_0", {0, 0, 0}, 2.0},
                                           SphereCase{"sphere_at_1e3", {1e3, -5e2, 2.5e2}, 2.0},
                                           SphereCase{"sphere_at_1e5", {1e5, -5e4, 2.5e4}, 2.0},
                                           SphereCase{"sphere_at_1e7_r2048", {1e7, -5e6, 2.5e6}, 2048.0},
                                           SphereCase{"sphere_at_embree", {148376, 1234, -223423}, 2.0}),
                         [](const auto& p) { return std::string(p.param.name); });

// --- CTS subdivided square ----------------------------------------------------------------------

class SubdividedSquare : public ::testing::TestWithParam<uint32_t> {};

TEST_P(SubdividedSquare, EveryRayFromAboveHits) {
    const uint32_t count = GetParam();
    // The CTS runs 10 seeds per size; 4 here (fewer for the largest sizes), to keep the suite
    // under its time bound on 2 cores with the validation layer on.
    const uint32_t seeds = count <= 1024 ? 4 : count <= 4096 ? 2 : 1;
    LeakCount grid, gridAny, atVertices, atEdges;
    for (uint32_t seed = 1; seed <= seeds; ++seed) {
        std::string name = "square_" + std::to_string(count) + "_seed" + std::to_string(seed);
        hard::IndexedMesh mesh = hard::subdividedSquareMesh(count, seed);
        Scene scene = hard::sceneFromMesh(mesh);
        ASSERT_EQ(scene.triangles.size(), count);
        auto gpu = buildOnGpu(scene);
        std::vector<gpu::Ray> rays;
        const glm::vec3 down(0.0f, 0.0f, -1.0f);
        for (int y = 0; y < 256; ++y)
            for (int x = 0; x < 256; ++x)
                rays.push_back(gpu::Ray{glm::vec3((float(x) + 0.5f) / 256.0f, (float(y) + 0.5f) / 256.0f, 0.0f), 0.0f,
                                        down, kFar});
        const size_t endGrid = rays.size();
        auto interior = [](glm::vec3 p) { return p.x > 0.0f && p.x < 1.0f && p.y > 0.0f && p.y < 1.0f; };
        for (glm::vec3 v : mesh.vertices)
            if (interior(v)) rays.push_back(gpu::Ray{glm::vec3(v.x, v.y, 0.0f), 0.0f, down, kFar});
        const size_t endVertices = rays.size();
        for (const glm::uvec3& f : mesh.faces)
            for (auto e : {std::make_pair(f.x, f.y), std::make_pair(f.y, f.z), std::make_pair(f.z, f.x)}) {
                if (e.first > e.second) continue; // each shared edge once (its other face has it reversed)
                glm::vec3 m = 0.5f * (mesh.vertices[e.first] + mesh.vertices[e.second]);
                if (interior(m)) rays.push_back(gpu::Ray{glm::vec3(m.x, m.y, 0.0f), 0.0f, down, kFar});
            }
        std::vector<gpu::Hit> hits = gpu->trace(rays, false);
        std::vector<gpu::Hit> any = gpu->trace(std::vector<gpu::Ray>(rays.begin(), rays.begin() + long(endGrid)), true);
        grid.add(rays, hits, 0, endGrid);
        gridAny.add(rays, any, 0, endGrid);
        atVertices.add(rays, hits, endGrid, endVertices);
        atEdges.add(rays, hits, endVertices, rays.size());
        expectSane(name, scene, hits);
        expectSane(name, scene, any);
        if (seed == 1) expectOracleAgrees(name, scene, rays, hits, count >= 16384 ? 61 : 23);
        gpu.reset();
    }
    std::string name = "square_" + std::to_string(count) + "_x" + std::to_string(seeds) + "seeds";
    report(name, "256x256 grid closest", grid);
    report(name, "256x256 grid any-hit", gridAny);
    report(name, "at interior vertices", atVertices);
    report(name, "at edge midpoints", atEdges);
    EXPECT_EQ(grid.leaks, 0u) << grid.first;
    EXPECT_EQ(gridAny.leaks, 0u) << gridAny.first;
    EXPECT_EQ(atVertices.leaks, 0u) << atVertices.first;
    EXPECT_EQ(atEdges.leaks, 0u) << atEdges.first;
    EXPECT_EQ(validationMessageCount(), 0u);
}

INSTANTIATE_TEST_SUITE_P(Cts, SubdividedSquare, ::testing::Values(4u, 16u, 64u, 256u, 1024u, 4096u, 16384u, 65536u));

// --- Axis-parallel rays on box faces, grazing rays -------------------------------------------

struct BoxCase {
    const char* name;
    glm::vec3 lo, hi;
};

class BoxFaces : public ::testing::TestWithParam<BoxCase> {};

TEST_P(BoxFaces, AxisParallelAndGrazingRays) {
    const BoxCase& bc = GetParam();
    Scene scene = hard::box(bc.lo, bc.hi);
    auto gpu = buildOnGpu(scene);
    const int n = 24; // grid per face, boundary included: edges and corners of the box too
    std::vector<gpu::Ray> rays;
    std::vector<uint8_t> mustHit;
    for (int axis = 0; axis < 3; ++axis)
        for (int side = 0; side < 2; ++side)
            for (int i = 0; i <= n; ++i)
                for (int j = 0; j <= n; ++j) {
                    int a1 = (axis + 1) % 3, a2 = (axis + 2) % 3;
                    glm::vec3 p;
                    p[axis] = side ? bc.hi[axis] : bc.lo[axis];
                    p[a1] = bc.lo[a1] + (bc.hi[a1] - bc.lo[a1]) * float(i) / float(n);
                    p[a2] = bc.lo[a2] + (bc.hi[a2] - bc.lo[a2]) * float(j) / float(n);
                    bool inFace = i > 0 && i < n && j > 0 && j < n;
                    for (int dAxis = 0; dAxis < 3; ++dAxis)
                        for (float sign : {-1.0f, 1.0f}) {
                            glm::vec3 d(0.0f);
                            d[dAxis] = sign;
                            rays.push_back(gpu::Ray{p, 0.0f, d, kFar});
                            // Perpendicular into the box from inside a face: the opposite face, always.
                            bool inward = dAxis == axis && (side ? sign < 0.0f : sign > 0.0f);
                            mustHit.push_back(inFace && inward);
                        }
                }
    // Grazing: rays in the plane of a face (and one float step inside and outside), from outside
    // the box, along the face.
    Rng rng(3);
    for (int axis = 0; axis < 3; ++axis)
        for (int side = 0; side < 2; ++side)
            for (int k = 0; k < 400; ++k) {
                int a1 = (axis + 1) % 3, a2 = (axis + 2) % 3;
                float plane = side ? bc.hi[axis] : bc.lo[axis];
                float towards = side ? bc.lo[axis] : bc.hi[axis];
                float outside = side ? bc.hi[axis] + 1.0f : bc.lo[axis] - 1.0f;
                glm::vec3 p;
                p[a1] = bc.lo[a1] + (bc.hi[a1] - bc.lo[a1]) * float(0.02 + 0.96 * rng.uniform());
                p[a2] = bc.lo[a2] - (bc.hi[a2] - bc.lo[a2]); // before the box along a2
                glm::vec3 d(0.0f);
                d[a2] = 1.0f;
                for (int step = 0; step < 3; ++step) {
                    p[axis] = step == 0 ? plane : std::nextafter(plane, step == 1 ? towards : outside);
                    rays.push_back(gpu::Ray{p, 0.0f, d, kFar});
                    // One float step inside the face plane: enters through the a2 = lo face.
                    mustHit.push_back(step == 1);
                }
            }
    std::vector<gpu::Hit> hits = gpu->trace(rays, false);
    std::vector<gpu::Hit> any = gpu->trace(rays, true);
    LeakCount required;
    std::vector<gpu::Ray> need;
    std::vector<gpu::Hit> needHits;
    for (size_t i = 0; i < rays.size(); ++i)
        if (mustHit[i]) {
            need.push_back(rays[i]);
            needHits.push_back(hits[i]);
        }
    required.add(need, needHits, 0, need.size());
    report(bc.name, "must-hit face/grazing rays", required);
    EXPECT_EQ(required.leaks, 0u) << required.first;
    expectSane(bc.name, scene, hits);
    expectSane(bc.name, scene, any);
    expectOracleAgrees(bc.name, scene, rays, hits, 1);
    expectOracleAgrees(bc.name, scene, rays, any, 1, false);
    // The shared axis-parallel ray set too.
    std::vector<gpu::Ray> axisRays = makeRays(scene, RayKind::AxisParallel, 20000, 11);
    std::vector<gpu::Hit> axisHits = gpu->trace(axisRays, false);
    expectSane(bc.name, scene, axisHits);
    expectOracleAgrees(std::string(bc.name) + "_axis_set", scene, axisRays, axisHits, 1);
    gpu.reset();
    EXPECT_EQ(validationMessageCount(), 0u);
}

INSTANTIATE_TEST_SUITE_P(Boxes, BoxFaces,
                         ::testing::Values(BoxCase{"unit_box", {-1, -1, -1}, {1, 1, 1}},
                                           BoxCase{"offset_box", {1000.25f, -3.5f, 7.0f}, {1003.0f, 2.0f, 7.125f}}),
                         [](const auto& p) { return std::string(p.param.name); });

// --- Other hard scenes: oracle agreement, no NaN, closed parts never leak --------------------

/// excludeNearPlaneY > 0: rays whose origin lies within that distance of the plane y = 0 are left
/// out of the oracle comparison (counted and printed): their hit, if any, is at a t below the float
/// error of the watertight test's t on triangles whose coordinates are ~1e4 (t is computed from
/// vertex - origin differences with an absolute error of a few ulps of 1e4, ~1e-3), so whether
/// t > tmin = 0 is not decidable in float; spawning such rays is the job of the ray offset.
/// Both traversals in turn (the stack one, then the treelet one), unless the scene already traces
/// through treelets.
void traceGeneralSets(const std::string& name, const Scene& scene, BuiltScene& gpu, uint32_t perKind,
                      float excludeNearPlaneY = 0.0f);

void traceGeneralSetsOnce(const std::string& name, const Scene& scene, BuiltScene& gpu, uint32_t perKind,
                          float excludeNearPlaneY) {
    uint32_t seed = 21;
    for (RayKind kind : {RayKind::Eye, RayKind::Random, RayKind::Inside, RayKind::AxisParallel}) {
        std::vector<gpu::Ray> rays = makeRays(scene, kind, perKind, seed++);
        if (excludeNearPlaneY > 0.0f) {
            size_t before = rays.size();
            std::erase_if(rays, [&](const gpu::Ray& r) { return std::abs(r.origin.y) <= excludeNearPlaneY; });
            std::printf("[watertight] %-34s kind %d: %zu of %zu origins within %g of the ground plane left out\n",
                        name.c_str(), int(kind), before - rays.size(), before, double(excludeNearPlaneY));
        }
        std::vector<gpu::Hit> hits = gpu.trace(rays, false);
        expectSane(name, scene, hits);
        expectOracleAgrees(name + "_kind" + std::to_string(int(kind)), scene, rays, hits, 1);
    }
}

void traceGeneralSets(const std::string& name, const Scene& scene, BuiltScene& gpu, uint32_t perKind,
                      float excludeNearPlaneY) {
    if (gpu.settings.traversal == Traversal::Stack) {
        traceGeneralSetsOnce(name, scene, gpu, perKind, excludeNearPlaneY);
        gpu.useTreelets(TreeletSettings{}, 1u << 14);
        traceGeneralSetsOnce(name + "_treelet", scene, gpu, perKind, excludeNearPlaneY);
        gpu.useStack();
        return;
    }
    traceGeneralSetsOnce(name, scene, gpu, perKind, excludeNearPlaneY);
}

TEST(HardScenes, NeedlesAndZeroAreaTriangles) {
    Scene scene = hard::needlesAndDegenerates(20000, 5);
    auto gpu = buildOnGpu(scene);
    traceGeneralSets("needles_degenerate", scene, *gpu, 5000);
    gpu.reset();
    EXPECT_EQ(validationMessageCount(), 0u);
}

// 10^5 large triangles sharing one centroid: rays that start inside the cluster need ~50k node
// steps and ~90k triangle tests. Lavapipe ends a shader's loops after 65535 iterations in all
// (llvmpipe's LP_MAX_TGSI_LOOP_ITERATIONS, shared by every loop of an invocation) without any
// error; the stack traversal, which walks a ray's whole tree in one invocation, used to return a
// farther hit there (found in this project: the tree, the triangle test and a CPU port of the same
// loop are all right). Its step cap now stays below the driver's limit, so on lavapipe it reports
// an error instead; elsewhere it must agree with the oracle. The treelet traversal splits a ray's
// walk into rounds, one treelet per invocation, and its tail dispatch stops a ray before the
// limit, so it agrees with the oracle everywhere.
TEST(HardScenes, HundredThousandTrianglesSharingACentroidThroughTreelets) {
    Scene scene = hard::sharedCentroid(100000, glm::vec3(0.25f, -0.5f, 2.0f), 9);
    auto gpu = buildOnGpu(scene);
    gpu->useTreelets(TreeletSettings{}, 2000);
    traceGeneralSets("shared_centroid_1e5_treelets", scene, *gpu, 250);
    gpu.reset();
    EXPECT_EQ(validationMessageCount(), 0u);
}

TEST(HardScenes, HundredThousandTrianglesSharingACentroidThroughTheStack) {
    Scene scene = hard::sharedCentroid(100000, glm::vec3(0.25f, -0.5f, 2.0f), 9);
    auto gpu = buildOnGpu(scene);
    if (gpu->ctx->limits.shaderLoopLimit == 0) {
        traceGeneralSets("shared_centroid_1e5", scene, *gpu, 500);
    } else {
        std::vector<gpu::Ray> rays = makeRays(scene, RayKind::Inside, 500, 23);
        try {
            gpu->trace(rays, false);
            ADD_FAILURE() << "rays inside the cluster need more loop iterations than " << gpu->ctx->deviceName
                          << " runs; the traversal must say so";
        } catch (const Error& e) {
            EXPECT_NE(std::string(e.what()).find("loop limit"), std::string::npos) << e.what();
        }
    }
    gpu.reset();
    EXPECT_EQ(validationMessageCount(), 0u);
}

TEST(HardScenes, HugeGroundPlaneWithTinyObject) {
    const float radius = 0.01f;
    Scene scene = hard::groundPlaneWithTinyObject(1e4f, radius);
    auto gpu = buildOnGpu(scene);
    traceGeneralSets("ground_tiny_object", scene, *gpu, 5000, 1e-2f); // ~10 ulps of 1e4
    // Rays aimed at the tiny sphere from a nearby eye, and rays from its centre (must hit).
    Rng rng(4);
    std::vector<gpu::Ray> rays;
    const glm::vec3 c(0.0f, radius, 0.0f), eye(0.05f, 0.03f, 0.08f);
    for (int i = 0; i < 10000; ++i) rays.push_back(gpu::Ray{eye, 0.0f, c + 1.05f * radius * rng.unit() - eye, kFar});
    const size_t endAimed = rays.size();
    for (int i = 0; i < 10000; ++i) rays.push_back(gpu::Ray{c, 0.0f, rng.unit(), kFar});
    std::vector<gpu::Hit> hits = gpu->trace(rays, false);
    uint32_t onObject = 0;
    for (size_t i = 0; i < endAimed; ++i) onObject += hits[i].prim != gpu::kInvalid && hits[i].prim >= 2;
    EXPECT_GT(onObject, endAimed / 2) << "rays aimed at the tiny object should mostly hit it";
    LeakCount inside;
    inside.add(rays, hits, endAimed, rays.size());
    report("ground_tiny_object", "from the tiny sphere's centre", inside);
    EXPECT_EQ(inside.leaks, 0u) << inside.first;
    expectSane("ground_tiny_object", scene, hits);
    expectOracleAgrees("ground_tiny_object_aimed", scene, rays, hits, 1);
    gpu.reset();
    EXPECT_EQ(validationMessageCount(), 0u);
}

TEST(HardScenes, ExtentsFrom1eMinus4To1e6) {
    Scene scene = hard::wideExtents();
    auto gpu = buildOnGpu(scene);
    traceGeneralSets("wide_extents", scene, *gpu, 5000);
    // From each sphere's centre: must hit (closed meshes), and must hit that sphere.
    Rng rng(6);
    std::vector<gpu::Ray> rays;
    double x = 0.0;
    for (int k = -4; k <= 6; ++k) {
        x += 3.0 * std::pow(10.0, k);
        for (int i = 0; i < 2000; ++i) rays.push_back(gpu::Ray{glm::vec3(float(x), 0.0f, 0.0f), 0.0f, rng.unit(), kFar});
    }
    std::vector<gpu::Hit> hits = gpu->trace(rays, false);
    LeakCount inside;
    inside.add(rays, hits, 0, rays.size());
    report("wide_extents", "from each sphere's centre", inside);
    EXPECT_EQ(inside.leaks, 0u) << inside.first;
    const uint32_t perSphere = uint32_t(scene.triangles.size() / 11);
    uint32_t wrongSphere = 0;
    for (size_t i = 0; i < rays.size(); ++i)
        if (hits[i].prim != gpu::kInvalid) wrongSphere += hits[i].prim / perSphere != i / 2000;
    EXPECT_EQ(wrongSphere, 0u);
    expectSane("wide_extents", scene, hits);
    expectOracleAgrees("wide_extents_inside", scene, rays, hits, 1);
    gpu.reset();
    EXPECT_EQ(validationMessageCount(), 0u);
}

} // namespace
