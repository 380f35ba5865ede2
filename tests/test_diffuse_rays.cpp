// bench --rays diffuse (engine/frame/bench_rays.h, diffuseRays): one bounce per eye hit from the
// hit point, off the surface on the side the ray came from, cosine-distributed, seeded; and the
// set on the command line (a record of fewer rays than pixels where some eye rays miss).
#include <gtest/gtest.h>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include "engine/frame/bench_rays.h"
#include "support/test_support.h"

using namespace canopy;
using namespace canopy::test;

namespace {

// A floor (y = 0, two triangles, wound to face down) under rays from above, some of which miss.
struct Floor {
    std::vector<gpu::Triangle> tris;
    std::vector<gpu::Ray> rays;
    std::vector<gpu::Hit> hits;
};

Floor floorScene(uint32_t n) {
    Floor f;
    gpu::Triangle a{}, b{};
    a.v0 = {-1, 0, -1}; a.v1 = {1, 0, 1}; a.v2 = {1, 0, -1};  // normal (0, -1, 0)
    b.v0 = {-1, 0, -1}; b.v1 = {-1, 0, 1}; b.v2 = {1, 0, 1};
    f.tris = {a, b};
    for (uint32_t i = 0; i < n; ++i) {
        const float x = -0.9f + 1.8f * float(i % 37) / 36.0f, z = -0.9f + 1.8f * float(i / 37 % 37) / 36.0f;
        f.rays.push_back(gpu::Ray{glm::vec3(x, 2.0f, z), 0.0f, glm::vec3(0, -1, 0), 3e38f});
        const bool miss = i % 5 == 4;
        f.hits.push_back(miss ? gpu::Hit{3e38f, gpu::kInvalid, 0, 0} : gpu::Hit{2.0f, i % 2, 0.2f, 0.3f});
    }
    return f;
}

TEST(DiffuseRays, OneBounceFromEachHitOffTheSurfaceCosineDistributed) {
    const Floor f = floorScene(5000);
    const std::vector<gpu::Ray> rays = diffuseRays(f.rays, f.hits, f.tris, 7);
    size_t hits = 0;
    for (const gpu::Hit& h : f.hits) hits += h.prim != gpu::kInvalid;
    ASSERT_EQ(rays.size(), hits) << "misses make no ray";
    double meanCos = 0.0;
    size_t k = 0;
    for (size_t i = 0; i < f.rays.size(); ++i) {
        if (f.hits[i].prim == gpu::kInvalid) continue;
        const gpu::Ray& r = rays[k++];
        const glm::vec3 p = f.rays[i].origin + f.hits[i].t * f.rays[i].dir;
        EXPECT_NEAR(r.origin.x, p.x, 1e-6f);
        EXPECT_NEAR(r.origin.z, p.z, 1e-6f);
        EXPECT_GT(r.origin.y, 0.0f) << "moved off the floor toward the side the ray came from";
        EXPECT_LT(r.origin.y, 1e-4f);
        EXPECT_TRUE(std::signbit(r.tmin) && r.tmin == 0.0f) << "marked as leaving a surface";
        EXPECT_NEAR(glm::length(r.dir), 1.0f, 1e-5f);
        EXPECT_GT(r.dir.y, 0.0f) << "the hemisphere above the floor, though its normal faces down";
        meanCos += r.dir.y;
    }
    meanCos /= double(rays.size());
    EXPECT_NEAR(meanCos, 2.0 / 3.0, 0.02) << "a cosine distribution has mean cos theta 2/3 (uniform: 1/2)";
    const std::vector<gpu::Ray> again = diffuseRays(f.rays, f.hits, f.tris, 7), other = diffuseRays(f.rays, f.hits, f.tris, 8);
    ASSERT_EQ(again.size(), rays.size());
    EXPECT_EQ(again[100].dir, rays[100].dir) << "seeded";
    EXPECT_NE(other[100].dir, rays[100].dir);
}

TEST(DiffuseRays, OnTheCommandLine) {
    const std::string dir = tempDir("diffuse-rays");
    CommandResult r = runCanopy("bench city:3000 --device lavapipe --validate --width 24 --height 16 --frames 1 --warmup 0 "
                                "--rays diffuse --sweep traversal=stack,treelet --json " + dir + "/d.json");
    ASSERT_EQ(r.exitCode, 0) << r.err;
    nlohmann::json records = nlohmann::json::parse(std::ifstream(dir + "/d.json"));
    ASSERT_EQ(records.size(), 2u);
    for (const auto& rec : records) {
        EXPECT_EQ(rec["config"]["rays"], "diffuse");
        const uint64_t total = rec["rays"]["total"].get<uint64_t>();
        EXPECT_GT(total, 24u * 16u / 10u) << "the city fills a good part of the default view";
        EXPECT_LT(total, 24u * 16u) << "the sky's pixels make no bounce";
    }
    EXPECT_EQ(records[0]["rays"]["total"], records[1]["rays"]["total"]) << "the same set for both traversals";
}

} // namespace
