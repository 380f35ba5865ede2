// The GPU LBVH build (leaves -> hierarchy -> bounds; Karras 2012, "Maximizing Parallelism in the
// Construction of BVHs, Octrees, and k-d Trees", and the report seed/realtime-gpu-raytracing.md,
// section III.B) equals the CPU reference engine/reference/cpu_lbvh.cpp exactly: the CPU's sorted
// codes and prims go in, and the leaves, nodes (children, parents, every child box), leaf parents,
// root and bounds that come out must be the CPU's, and valid. On lavapipe with validation on.
#include <gtest/gtest.h>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <random>
#include "engine/core/scope_exit.h"
#include "engine/passes/lbvh_build.h"
#include "engine/reference/cpu_lbvh.h"
#include "engine/scene/scene.h"
#include "support/test_support.h"

using namespace canopy;
using namespace canopy::test;
using reference::Bvh;
using reference::LbvhOptions;

namespace {

LbvhOptions options(uint32_t mortonBits, uint32_t leafBits, uint32_t maxLeafSize) {
    LbvhOptions o;
    o.mortonBits = mortonBits;
    o.leafBits = leafBits;
    o.maxLeafSize = maxLeafSize;
    return o;
}

std::string str(const LbvhOptions& o) {
    return "morton " + std::to_string(o.mortonBits) + " leaf " + std::to_string(o.leafBits) + " max " +
           std::to_string(o.maxLeafSize);
}

// The build's input on the GPU: the CPU reference's sorted codes and prims, and the triangles.
struct Input {
    GpuBuffer codes, prims, triangles;
    uint32_t count = 0;
};

Input upload(const VulkanContext& ctx, const Bvh& cpu, const std::vector<gpu::Triangle>& tris) {
    Input in;
    in.count = uint32_t(tris.size());
    in.codes = createBuffer(ctx, tris.size() * sizeof(uint64_t), "test codes");
    in.prims = createBuffer(ctx, tris.size() * sizeof(uint32_t), "test prims");
    in.triangles = createBuffer(ctx, tris.size() * sizeof(gpu::Triangle), "test triangles");
    uploadVector(ctx, in.codes, cpu.mortonCodes);
    uploadVector(ctx, in.prims, cpu.primIndices);
    uploadVector(ctx, in.triangles, tris);
    return in;
}

void release(const VulkanContext& ctx, Input& in) {
    for (GpuBuffer* b : {&in.codes, &in.prims, &in.triangles}) destroyBuffer(ctx, *b);
}

// Records and runs one build; returns the pass times.
std::vector<PassTime> build(const VulkanContext& ctx, GpuLbvh& lbvh, const Input& in, const LbvhOptions& o) {
    PassTimer timer = createPassTimer(ctx, 8);
    ScopeExit freeTimer([&] { destroyPassTimer(ctx, timer); });
    VkCommandBuffer cmd = beginCommands(ctx);
    resetPassTimer(cmd, timer);
    recordLbvhTopology(ctx, cmd, timer, lbvh, in.codes.address, in.prims.address, in.triangles.address, in.count, o);
    submitAndWait(ctx, cmd);
    return readPassTimes(ctx, timer);
}

bool sameBox(glm::vec3 amin, glm::vec3 amax, glm::vec3 bmin, glm::vec3 bmax) {
    return amin == bmin && amax == bmax; // float ==: the sign of a zero is unspecified (rule 7)
}

// "" when the trees are equal, else the first difference.
std::string difference(const Bvh& cpu, const Bvh& gpu) {
    auto n = [](size_t v) { return std::to_string(v); };
    if (cpu.root != gpu.root) return "root " + n(gpu.root) + ", expected " + n(cpu.root);
    if (cpu.leaves.size() != gpu.leaves.size()) return n(gpu.leaves.size()) + " leaves, expected " + n(cpu.leaves.size());
    if (cpu.nodes.size() != gpu.nodes.size()) return n(gpu.nodes.size()) + " nodes, expected " + n(cpu.nodes.size());
    if (cpu.leafParent != gpu.leafParent) return "leafParent differs";
    if (cpu.primIndices != gpu.primIndices || cpu.mortonCodes != gpu.mortonCodes) return "input changed";
    for (size_t k = 0; k < cpu.leaves.size(); ++k) {
        const gpu::BvhLeaf &a = cpu.leaves[k], &b = gpu.leaves[k];
        if (a.first != b.first || a.count != b.count) return "leaf " + n(k) + " range";
        if (!sameBox(a.bmin, a.bmax, b.bmin, b.bmax)) return "leaf " + n(k) + " box";
    }
    for (size_t i = 0; i < cpu.nodes.size(); ++i) {
        const gpu::BvhNode &a = cpu.nodes[i], &b = gpu.nodes[i];
        if (a.left != b.left || a.right != b.right) return "node " + n(i) + " children";
        if (a.parent != b.parent) return "node " + n(i) + " parent " + n(b.parent) + ", expected " + n(a.parent);
        if (a.pad != b.pad) return "node " + n(i) + " pad";
        if (!sameBox(a.lmin, a.lmax, b.lmin, b.lmax)) return "node " + n(i) + " left box";
        if (!sameBox(a.rmin, a.rmax, b.rmin, b.rmax)) return "node " + n(i) + " right box";
    }
    if (!sameBox(cpu.boundsMin, cpu.boundsMax, gpu.boundsMin, gpu.boundsMax)) return "bounds";
    return "";
}

// CPU reference, GPU build of its sorted input, exact comparison and validity.
void expectSameTree(GpuLbvh& lbvh, const std::vector<gpu::Triangle>& tris, const LbvhOptions& o,
                    const std::string& what) {
    VulkanContext& ctx = lavapipe();
    Bvh cpu = reference::buildLbvh(tris, o);
    Input in = upload(ctx, cpu, tris);
    ScopeExit freeInput([&] { release(ctx, in); });
    build(ctx, lbvh, in, o);
    Bvh gpu = readbackLbvh(ctx, lbvh, in.codes, in.prims, in.count);
    EXPECT_EQ(difference(cpu, gpu), "") << what << ", " << str(o) << ", " << tris.size() << " triangles";
    EXPECT_EQ(reference::validateBvh(gpu, tris), "") << what << ", " << str(o);
}

void expectSameTree(const std::vector<gpu::Triangle>& tris, const LbvhOptions& o, const std::string& what) {
    VulkanContext& ctx = lavapipe();
    GpuLbvh lbvh = createGpuLbvh(ctx, uint32_t(tris.size()));
    ScopeExit freeLbvh([&] { destroyGpuLbvh(ctx, lbvh); });
    expectSameTree(lbvh, tris, o, what);
}

std::vector<gpu::Triangle> soup(uint32_t n, uint32_t seed, float size = 0.02f) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> u(-1.0f, 1.0f);
    std::vector<gpu::Triangle> tris(n);
    for (auto& t : tris) {
        glm::vec3 c(u(rng), u(rng), u(rng));
        t.v0 = c + size * glm::vec3(u(rng), u(rng), u(rng));
        t.v1 = c + size * glm::vec3(u(rng), u(rng), u(rng));
        t.v2 = c + size * glm::vec3(u(rng), u(rng), u(rng));
    }
    return tris;
}

// Triangles whose centroids are all exactly (1, 2, 3): v0 = c + d, v1 = c - d, v2 = c with d a
// multiple of 1/8, so every sum is exact.
std::vector<gpu::Triangle> sharedCentroid(uint32_t n, uint32_t seed) {
    std::mt19937 rng(seed);
    std::uniform_int_distribution<int> u(-800, 800);
    const glm::vec3 c(1.0f, 2.0f, 3.0f);
    std::vector<gpu::Triangle> tris(n);
    for (auto& t : tris) {
        glm::vec3 d(float(u(rng)) / 8.0f, float(u(rng)) / 8.0f, float(u(rng)) / 8.0f);
        t.v0 = c + d;
        t.v1 = c - d;
        t.v2 = c;
    }
    return tris;
}

} // namespace

TEST(LbvhGpu, TinyInputs) {
    for (uint32_t n : {0u, 1u, 2u, 3u})
        for (uint32_t maxLeaf : {1u, 4u})
            expectSameTree(soup(n, 7 + n), options(30, 30, maxLeaf), "tiny");
    // Two triangles in one leaf: a single-leaf tree.
    std::vector<gpu::Triangle> twins = sharedCentroid(2, 3);
    expectSameTree(twins, options(30, 30, 4), "two in one leaf");
    EXPECT_EQ(validationMessageCount(), 0u);
}

TEST(LbvhGpu, RandomSoupsAndOptions) {
    const LbvhOptions combos[] = {
        options(30, 30, 4), options(30, 30, 1), options(30, 12, 16), options(30, 6, 3),
        options(63, 63, 4), options(63, 24, 7), options(63, 1, 16),  options(30, 1, 2),
        options(63, 40, 1), options(31, 99, 0), // normalised: 30, 30, 1
    };
    uint32_t seed = 100;
    for (uint32_t n : {5u, 64u, 257u, 1000u, 4099u, 30001u})
        for (const LbvhOptions& o : combos) {
            expectSameTree(soup(n, seed), o, "soup seed " + std::to_string(seed));
            ++seed;
        }
    EXPECT_EQ(validationMessageCount(), 0u);
}

TEST(LbvhGpu, SharedCentroid) {
    std::vector<gpu::Triangle> tris = sharedCentroid(100000, 5);
    Bvh cpu = reference::buildLbvh(tris, options(30, 30, 4));
    for (uint64_t c : cpu.mortonCodes) ASSERT_EQ(c, 0u);
    for (uint32_t maxLeaf : {1u, 4u, 16u}) expectSameTree(tris, options(30, 30, maxLeaf), "shared centroid");
    expectSameTree(tris, options(63, 20, 5), "shared centroid");
    EXPECT_EQ(validationMessageCount(), 0u);
}

TEST(LbvhGpu, DegenerateTriangles) {
    std::vector<gpu::Triangle> tris = soup(5000, 11);
    for (size_t i = 0; i < tris.size(); i += 3) {
        gpu::Triangle& t = tris[i];
        if (i % 2) t.v1 = t.v2 = t.v0;                     // a point
        else t.v2 = t.v0 + 2.0f * (t.v1 - t.v0);           // collinear
    }
    for (size_t i = 1; i < 40; ++i) tris[i] = tris[0];     // duplicates
    tris[40].v0 = tris[40].v1 = tris[40].v2 = glm::vec3(0.0f, -0.0f, 0.0f); // signed zeros
    tris[41].v0 = tris[41].v1 = tris[41].v2 = glm::vec3(-0.0f, 0.0f, -0.0f);
    for (const LbvhOptions& o : {options(30, 30, 4), options(63, 18, 2)}) expectSameTree(tris, o, "degenerate");
    EXPECT_EQ(validationMessageCount(), 0u);
}

TEST(LbvhGpu, HugeGroundPlaneWithATinyObject) {
    std::vector<gpu::Triangle> tris = soup(6000, 21, 0.1f);
    for (auto& t : tris)
        for (glm::vec3* v : {&t.v0, &t.v1, &t.v2}) *v = *v * 1e-3f + glm::vec3(0.5f, 0.0f, 0.5f);
    gpu::Triangle a{}, b{};
    a.v0 = {-1e5f, 0.0f, -1e5f}; a.v1 = {1e5f, 0.0f, -1e5f}; a.v2 = {1e5f, 0.0f, 1e5f};
    b.v0 = {-1e5f, 0.0f, -1e5f}; b.v1 = {1e5f, 0.0f, 1e5f};  b.v2 = {-1e5f, 0.0f, 1e5f};
    tris.push_back(a);
    tris.insert(tris.begin() + 3000, b);
    for (const LbvhOptions& o : {options(30, 30, 4), options(63, 63, 1), options(63, 30, 8)})
        expectSameTree(tris, o, "ground plane");
    EXPECT_EQ(validationMessageCount(), 0u);
}

void expectSameTrees(const std::vector<std::string>& paths) {
    for (const std::string& name : paths) {
        Scene scene = loadScene(name);
        ASSERT_FALSE(scene.triangles.empty()) << name;
        for (const LbvhOptions& o : {options(30, 30, 4), options(63, 63, 4), options(30, 18, 8)})
            expectSameTree(scene.triangles, o, name);
    }
    EXPECT_EQ(validationMessageCount(), 0u);
}

TEST(LbvhGpu, ProjectScenes) { expectSameTrees({scenePathOf("fixture:spheres"), scenePathOf("asset:glass_prism")}); }

TEST(LbvhGpu, RealScenes) {
    CANOPY_SCENE(transmission, "TransmissionTest");
    CANOPY_SCENE(engine, "2CylinderEngine");
    expectSameTrees({transmission, engine});
}

// One GpuLbvh sized once serves builds of every size up to its capacity: nothing of an earlier,
// larger or smaller, build shows through.
TEST(LbvhGpu, BuffersSizedOnceServeEveryBuild) {
    VulkanContext& ctx = lavapipe();
    GpuLbvh lbvh = createGpuLbvh(ctx, 70000);
    ScopeExit freeLbvh([&] { destroyGpuLbvh(ctx, lbvh); });
    uint32_t seed = 300;
    for (uint32_t n : {70000u, 3u, 65537u, 0u, 1u, 2u, 1025u, 70000u})
        expectSameTree(lbvh, soup(n, seed++), options(30, 30, 1 + n % 5), "reused buffers");
    expectSameTree(lbvh, sharedCentroid(70000, 9), options(30, 30, 3), "reused buffers");
    EXPECT_EQ(validationMessageCount(), 0u);
}

// The race of the bounds pass decides only which thread climbs, never the result: hierarchy +
// bounds recorded again and again on the same leaves give byte-identical nodes and header.
TEST(LbvhGpu, BoundsRaceIsDeterministic) {
    VulkanContext& ctx = lavapipe();
    std::vector<gpu::Triangle> tris = soup(50000, 41);
    const LbvhOptions o = normalisedLbvhOptions(options(30, 30, 2));
    Bvh cpu = reference::buildLbvh(tris, o);
    GpuLbvh lbvh = createGpuLbvh(ctx, uint32_t(tris.size()));
    ScopeExit freeLbvh([&] { destroyGpuLbvh(ctx, lbvh); });
    Input in = upload(ctx, cpu, tris);
    ScopeExit freeInput([&] { release(ctx, in); });
    build(ctx, lbvh, in, o);
    const size_t nodeBytes = cpu.nodes.size() * sizeof(gpu::BvhNode);
    std::vector<uint8_t> first(nodeBytes), again(nodeBytes);
    readbackBuffer(ctx, lbvh.nodes, first.data(), nodeBytes);
    const gpu::LbvhHeader header = readLbvhHeader(ctx, lbvh);
    PassTimer timer = createPassTimer(ctx, 16);
    ScopeExit freeTimer([&] { destroyPassTimer(ctx, timer); });
    for (int round = 0; round < 12; ++round) {
        VkCommandBuffer cmd = beginCommands(ctx);
        resetPassTimer(cmd, timer);
        // Spoil the previous round's output; hierarchy and bounds must write all of it again.
        for (const GpuBuffer* b : {&lbvh.nodes, &lbvh.leafParent, &lbvh.arrivals})
            vkCmdFillBuffer(cmd, b->buffer, 0, VK_WHOLE_SIZE, 0x7F7F7F7Fu + uint32_t(round));
        computeBarrier(cmd);
        recordHierarchy(ctx, cmd, timer, lbvh, in.count, o);
        recordBounds(ctx, cmd, timer, lbvh, in.count);
        submitAndWait(ctx, cmd);
        readbackBuffer(ctx, lbvh.nodes, again.data(), nodeBytes);
        const gpu::LbvhHeader h = readLbvhHeader(ctx, lbvh);
        EXPECT_EQ(std::memcmp(first.data(), again.data(), nodeBytes), 0) << "round " << round;
        EXPECT_EQ(std::memcmp(&h, &header, sizeof(h)), 0) << "round " << round;
    }
    Bvh gpu = readbackLbvh(ctx, lbvh, in.codes, in.prims, in.count);
    EXPECT_EQ(difference(cpu, gpu), "");
    EXPECT_EQ(validationMessageCount(), 0u);
}

TEST(LbvhGpu, MillionTriangles) {
    VulkanContext& ctx = lavapipe();
    const uint32_t n = 1u << 20;
    std::vector<gpu::Triangle> tris = soup(n, 77, 0.002f);
    for (uint32_t i = 0; i < 4096; ++i) tris[n - 1 - i] = tris[i * 7]; // some runs of equal codes
    const LbvhOptions o = options(63, 48, 4);
    Bvh cpu = reference::buildLbvh(tris, o);
    GpuLbvh lbvh = createGpuLbvh(ctx, n + 123);
    ScopeExit freeLbvh([&] { destroyGpuLbvh(ctx, lbvh); });
    Input in = upload(ctx, cpu, tris);
    ScopeExit freeInput([&] { release(ctx, in); });
    std::vector<PassTime> times;
    for (int run = 0; run < 3; ++run) times = build(ctx, lbvh, in, o); // the last run is timed warm
    Bvh gpu = readbackLbvh(ctx, lbvh, in.codes, in.prims, in.count);
    EXPECT_EQ(difference(cpu, gpu), "");
    EXPECT_EQ(reference::validateBvh(gpu, tris), "");
    std::printf("[ %s, 2^20 triangles, %zu leaves ]", ctx.deviceName.c_str(), cpu.leaves.size());
    for (const PassTime& t : times) std::printf(" %s %.3f ms (%u dispatches);", t.name.c_str(), t.ms, t.dispatches);
    std::printf("\n");
    EXPECT_EQ(validationMessageCount(), 0u);
}
