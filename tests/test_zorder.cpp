// Z-order eye rays (engine/frame/zorder.h, --zorder on|off): the pixel table is a permutation in
// Morton order, raygen follows it, and the frame's image, hits and rays (as readPrimaryHits /
// readPrimaryRays return them, in pixel order) are bitwise the same with Z-order on and off.
#include <gtest/gtest.h>
#include <cstring>
#include <string>
#include <vector>
#include "engine/frame/camera.h"
#include "engine/frame/frame.h"
#include "engine/frame/zorder.h"
#include "support/built_scene.h"
#include "support/test_support.h"

using namespace canopy;
using namespace canopy::test;

namespace {

/// The oracle: every code of the S x S square in turn, de-interleaved bit by bit, kept when inside.
std::vector<uint32_t> naiveZorder(uint32_t w, uint32_t h) {
    uint64_t side = 1;
    while (side < w || side < h) side *= 2;
    std::vector<uint32_t> out;
    for (uint64_t code = 0; code < side * side; ++code) {
        uint32_t x = 0, y = 0;
        for (uint32_t bit = 0; bit < 32; ++bit) {
            x |= uint32_t((code >> (2 * bit)) & 1u) << bit;
            y |= uint32_t((code >> (2 * bit + 1)) & 1u) << bit;
        }
        if (x < w && y < h) out.push_back(y * w + x);
    }
    return out;
}

template <class T>
bool bytesEqual(const std::vector<T>& a, const std::vector<T>& b) {
    return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0);
}

bool sameRay(const gpu::Ray& a, const gpu::Ray& b) { return std::memcmp(&a, &b, sizeof(gpu::Ray)) == 0; }

const std::vector<std::pair<uint32_t, uint32_t>> kSizes = {
    {1, 1}, {1, 7}, {7, 1}, {2, 2}, {3, 2}, {3, 5}, {64, 48}, {64, 64}, {100, 37}, {257, 129}, {1, 1000}, {1000, 3}, {640, 480}};

TEST(Zorder, PixelsArePermutationOfTheImage) {
    for (auto [w, h] : kSizes) {
        std::vector<uint32_t> p = zorderPixels(w, h);
        ASSERT_EQ(p.size(), size_t(w) * h) << w << "x" << h;
        std::vector<uint8_t> seen(p.size(), 0);
        for (uint32_t v : p) {
            ASSERT_LT(v, p.size()) << w << "x" << h;
            EXPECT_EQ(seen[v], 0) << w << "x" << h << ": pixel " << v << " twice";
            seen[v] = 1;
        }
    }
    EXPECT_TRUE(zorderPixels(0, 5).empty());
    EXPECT_TRUE(zorderPixels(5, 0).empty());
}

TEST(Zorder, OrderIsTheSquaresMortonOrderClippedToTheImage) {
    for (auto [w, h] : kSizes) EXPECT_EQ(zorderPixels(w, h), naiveZorder(w, h)) << w << "x" << h;
    // Written out: a 3x2 image inside the 4x4 square.
    EXPECT_EQ(zorderPixels(3, 2), (std::vector<uint32_t>{0, 1, 3, 4, 2, 5}));
    EXPECT_EQ(zorderPixels(4, 4), (std::vector<uint32_t>{0, 1, 4, 5, 2, 3, 6, 7, 8, 9, 12, 13, 10, 11, 14, 15}));
}

TEST(Zorder, SquarePowerOfTwoRaysDeinterleaveTheirIndex) {
    for (uint32_t s : {1u, 2u, 8u, 64u, 256u}) {
        std::vector<uint32_t> p = zorderPixels(s, s);
        for (uint32_t i = 0; i < p.size(); ++i) {
            uint32_t x = 0, y = 0;
            for (uint32_t bit = 0; bit < 16; ++bit) {
                x |= ((i >> (2 * bit)) & 1u) << bit;
                y |= ((i >> (2 * bit + 1)) & 1u) << bit;
            }
            ASSERT_EQ(p[i], y * s + x) << s << ": ray " << i;
            ASSERT_EQ(mortonX(i), x);
            ASSERT_EQ(mortonY(i), y);
        }
    }
}

/// One frame of the Cornell box on a scene built once, both traversals, Z-order on or off.
struct ZorderFrames : ::testing::Test {
    static void SetUpTestSuite() {
        scene = new Scene(loadScene(sourcePath("assets/cornell_box.gltf")));
        built = buildOnGpu(*scene).release();
    }
    static void TearDownTestSuite() {
        delete built;
        delete scene;
    }
    static inline Scene* scene = nullptr;
    static inline BuiltScene* built = nullptr;

    FrameStats render(FrameTargets& t, bool zorder, bool treelets) {
        FrameSettings settings;
        settings.zorder = zorder;
        const gpu::CameraGpu camera = cameraToGpu(defaultFraming(*scene), t.width, t.height);
        if (treelets) return built->render(t, camera, settings);
        const BvhView view = viewOf(built->builder);
        std::unique_ptr<Tracer> stack = makeStackTracer(*built->ctx, built->renderer, built->scene, view);
        return renderFrame(*built->ctx, built->renderer, built->scene, *stack, t, camera, settings);
    }
};

TEST_F(ZorderFrames, ImageHitsAndRaysIdenticalWithZorderOnAndOff) {
    VulkanContext& ctx = *built->ctx;
    built->useTreelets(TreeletSettings{}, 1024);
    const uint32_t w = 64, h = 48;
    FrameTargets t = createFrameTargets(ctx, w, h, built->scene.shadowsPerSlot);
    for (bool treelets : {false, true}) {
        SCOPED_TRACE(treelets ? "treelet traversal" : "stack traversal");
        render(t, false, treelets);
        Image8 offImage = readFrameImage(ctx, t);
        std::vector<gpu::Hit> offHits = readPrimaryHits(ctx, t);
        std::vector<gpu::Ray> offRays = readPrimaryRays(ctx, t);
        std::vector<gpu::Hit> rawOffHits = readbackVector<gpu::Hit>(ctx, t.hits, size_t(w) * h);
        EXPECT_TRUE(bytesEqual(offHits, rawOffHits)) << "zorder off: rays are in pixel order";

        render(t, true, treelets);
        Image8 onImage = readFrameImage(ctx, t);
        std::vector<gpu::Hit> onHits = readPrimaryHits(ctx, t);
        std::vector<gpu::Ray> onRays = readPrimaryRays(ctx, t);
        std::vector<gpu::Hit> rawOnHits = readbackVector<gpu::Hit>(ctx, t.hits, size_t(w) * h);

        EXPECT_TRUE(onImage.rgba == offImage.rgba) << "the image does not depend on the ray order";
        EXPECT_TRUE(bytesEqual(onHits, offHits));
        EXPECT_TRUE(bytesEqual(onRays, offRays));
        EXPECT_FALSE(bytesEqual(rawOnHits, rawOffHits)) << "with zorder on the GPU's hits are in ray order";
        size_t misses = 0, hits = 0;
        for (const gpu::Hit& hit : onHits) (hit.prim == gpu::kInvalid ? misses : hits)++;
        EXPECT_GT(misses, 0u) << "the sky is part of the comparison";
        EXPECT_GT(hits, onHits.size() / 10) << "and the box";

        render(t, false, treelets); // readPrimaryHits follows the last frame's order
        EXPECT_TRUE(bytesEqual(readPrimaryHits(ctx, t), offHits));
    }
    destroyFrameTargets(ctx, t);
    EXPECT_EQ(validationMessageCount(), 0u);
}

TEST_F(ZorderFrames, GpuRayBufferIsInZorder) {
    VulkanContext& ctx = *built->ctx;
    const uint32_t w = 64, h = 64;
    FrameTargets t = createFrameTargets(ctx, w, h, built->scene.shadowsPerSlot);
    render(t, false, false);
    std::vector<gpu::Ray> rowMajor = readbackVector<gpu::Ray>(ctx, t.rays, size_t(w) * h);
    std::vector<gpu::Hit> rowMajorHits = readbackVector<gpu::Hit>(ctx, t.hits, size_t(w) * h);
    render(t, true, false);
    std::vector<gpu::Ray> raw = readbackVector<gpu::Ray>(ctx, t.rays, size_t(w) * h);
    std::vector<gpu::Hit> rawHits = readbackVector<gpu::Hit>(ctx, t.hits, size_t(w) * h);
    destroyFrameTargets(ctx, t);

    EXPECT_TRUE(sameRay(raw[0], rowMajor[0]));
    EXPECT_TRUE(sameRay(raw[1], rowMajor[1])) << "ray 1 through pixel (1,0)";
    EXPECT_TRUE(sameRay(raw[2], rowMajor[w])) << "ray 2 through pixel (0,1)";
    EXPECT_TRUE(sameRay(raw[3], rowMajor[w + 1])) << "ray 3 through pixel (1,1)";
    EXPECT_TRUE(sameRay(raw[4], rowMajor[2])) << "ray 4 through pixel (2,0)";
    EXPECT_FALSE(sameRay(raw[2], rowMajor[2])) << "raygen ignored the table";
    size_t wrongRays = 0, wrongHits = 0;
    for (uint32_t i = 0; i < w * h; ++i) {
        uint32_t pixel = mortonY(i) * w + mortonX(i);
        if (!sameRay(raw[i], rowMajor[pixel])) wrongRays++;
        if (std::memcmp(&rawHits[i], &rowMajorHits[pixel], sizeof(gpu::Hit)) != 0) wrongHits++;
    }
    EXPECT_EQ(wrongRays, 0u);
    EXPECT_EQ(wrongHits, 0u);
    EXPECT_EQ(validationMessageCount(), 0u);
}

} // namespace
