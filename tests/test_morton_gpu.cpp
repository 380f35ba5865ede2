// The GPU morton passes make the CPU reference's codes bit for bit, on random soups, shared
// centroids, extreme extents and a real scene.
#include <gtest/gtest.h>
#include <algorithm>
#include <random>
#include "engine/passes/morton.h"
#include "engine/reference/cpu_lbvh.h"
#include "engine/scene/scene.h"
#include "support/test_support.h"

using namespace canopy;
using namespace canopy::test;

namespace {

std::vector<uint64_t> gpuCodes(const std::vector<gpu::Triangle>& tris, uint32_t mortonBits) {
    VulkanContext& ctx = lavapipe();
    MortonPass pass = createMortonPass(ctx);
    PassTimer timer = createPassTimer(ctx, 8);
    uint32_t n = uint32_t(tris.size());
    GpuBuffer t = createBuffer(ctx, n * sizeof(gpu::Triangle), "tris");
    GpuBuffer codes = createBuffer(ctx, n * sizeof(uint64_t), "codes");
    GpuBuffer prims = createBuffer(ctx, n * sizeof(uint32_t), "prims");
    uploadVector(ctx, t, tris);
    VkCommandBuffer cmd = beginCommands(ctx);
    resetPassTimer(cmd, timer);
    recordMorton(ctx, cmd, timer, pass, t.address, n, mortonBits, codes.address, prims.address);
    submitAndWait(ctx, cmd);
    auto out = readbackVector<uint64_t>(ctx, codes, n);
    auto perm = readbackVector<uint32_t>(ctx, prims, n);
    for (uint32_t i = 0; i < n; ++i) EXPECT_EQ(perm[i], i);
    for (GpuBuffer* b : {&t, &codes, &prims}) destroyBuffer(ctx, *b);
    destroyPassTimer(ctx, timer);
    destroyMortonPass(ctx, pass);
    return out;
}

// The CPU codes in triangle order (the reference stores them in sorted order).
std::vector<uint64_t> cpuCodes(const std::vector<gpu::Triangle>& tris, uint32_t mortonBits) {
    reference::LbvhOptions o;
    o.mortonBits = mortonBits;
    o.leafBits = mortonBits;
    reference::Bvh bvh = reference::buildLbvh(tris, o);
    std::vector<uint64_t> codes(tris.size());
    for (size_t i = 0; i < tris.size(); ++i) codes[bvh.primIndices[i]] = bvh.mortonCodes[i];
    return codes;
}

std::vector<gpu::Triangle> soup(uint32_t n, uint32_t seed, float scale, glm::vec3 offset) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> u(-1.0f, 1.0f);
    std::vector<gpu::Triangle> tris(n);
    for (auto& t : tris) {
        glm::vec3 c = offset + scale * glm::vec3(u(rng), u(rng), u(rng));
        t.v0 = c + 0.01f * scale * glm::vec3(u(rng), u(rng), u(rng));
        t.v1 = c + 0.01f * scale * glm::vec3(u(rng), u(rng), u(rng));
        t.v2 = c + 0.01f * scale * glm::vec3(u(rng), u(rng), u(rng));
    }
    return tris;
}

void expectSameCodes(const std::vector<gpu::Triangle>& tris, const char* what) {
    for (uint32_t bits : {30u, 63u}) {
        auto g = gpuCodes(tris, bits), c = cpuCodes(tris, bits);
        ASSERT_EQ(g.size(), c.size());
        size_t differ = 0;
        for (size_t i = 0; i < g.size(); ++i) differ += g[i] != c[i];
        EXPECT_EQ(differ, 0u) << what << ", " << bits << "-bit codes";
        uint64_t top = bits == 30 ? (1ull << 30) : (1ull << 63);
        for (uint64_t code : g) EXPECT_LT(code, top);
    }
}

TEST(MortonGpu, RandomSoupsMatchTheReference) {
    expectSameCodes(soup(1, 1, 1.0f, {}), "one triangle");
    expectSameCodes(soup(1000, 2, 1.0f, {}), "unit soup");
    expectSameCodes(soup(50001, 3, 1e-3f, {148376.0f, 1234.0f, -223423.0f}), "far from the origin");
    expectSameCodes(soup(20000, 4, 1e6f, {}), "huge extent");
    expectSameCodes(soup(20000, 5, 1e-5f, {}), "tiny extent");
    EXPECT_EQ(validationMessageCount(), 0u);
}

TEST(MortonGpu, SharedCentroidAndFlatScenes) {
    std::vector<gpu::Triangle> same(10000);
    for (size_t i = 0; i < same.size(); ++i) {
        float s = float(i % 97) * 0.01f;
        same[i].v0 = {-s, 0, 0};
        same[i].v1 = {s, 0, 0};
        same[i].v2 = {0, 0, 0};
    }
    expectSameCodes(same, "one centroid");
    auto flat = soup(5000, 6, 1.0f, {});
    for (auto& t : flat) t.v0.z = t.v1.z = t.v2.z = 0.5f;
    expectSameCodes(flat, "flat in z");
    EXPECT_EQ(validationMessageCount(), 0u);
}

TEST(MortonGpu, ProjectScenesMatchTheReference) {
    for (const char* name : {"fixture:spheres", "asset:vertex_colors"}) expectSameCodes(loadScene(scenePathOf(name)).triangles, name);
    EXPECT_EQ(validationMessageCount(), 0u);
}

TEST(MortonGpu, RealScenesMatchTheReference) {
    CANOPY_SCENE(engine, "2CylinderEngine");
    CANOPY_SCENE(bunny, "StanfordBunny");
    expectSameCodes(loadScene(engine).triangles, "2CylinderEngine");
    expectSameCodes(loadScene(bunny).triangles, "StanfordBunny");
    EXPECT_EQ(validationMessageCount(), 0u);
}

} // namespace
