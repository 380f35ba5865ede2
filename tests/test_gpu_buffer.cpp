// Buffers: uploads and readbacks through mapped memory (CPU devices) and through staging copies
// (the GPU path, forced here on lavapipe) give back what went in, at offsets too.
#include <gtest/gtest.h>
#include <numeric>
#include "engine/core/error.h"
#include "engine/core/gpu_buffer.h"
#include "support/test_support.h"

using namespace canopy;

namespace {

void roundTrip(const VulkanContext& ctx, bool expectMapped) {
    std::vector<uint32_t> data(100000);
    std::iota(data.begin(), data.end(), 7u);
    GpuBuffer b = createBuffer(ctx, data.size() * 4, "round trip");
    EXPECT_EQ(b.mapped != nullptr, expectMapped);
    EXPECT_NE(b.address, 0u);
    uploadVector(ctx, b, data);
    EXPECT_EQ(readbackVector<uint32_t>(ctx, b, data.size()), data);
    uint32_t patch[3] = {1, 2, 3};
    uploadBuffer(ctx, b, patch, sizeof(patch), 400);
    uint32_t back[5];
    readbackBuffer(ctx, b, back, sizeof(back), 396);
    EXPECT_EQ(back[0], data[99]);
    EXPECT_EQ(back[1], 1u);
    EXPECT_EQ(back[3], 3u);
    EXPECT_EQ(back[4], data[103]);
    EXPECT_THROW(uploadBuffer(ctx, b, patch, sizeof(patch), b.size - 4), Error);
    destroyBuffer(ctx, b);
}

TEST(GpuBuffer, MappedRoundTrip) {
    roundTrip(test::lavapipe(), true);
    EXPECT_EQ(validationMessageCount(), 0u);
}

TEST(GpuBuffer, StagingRoundTrip) {
    ContextOptions o;
    o.device = "lavapipe";
    o.validation = true;
    o.stagingOnly = true;
    VulkanContext ctx = createContext(o);
    roundTrip(ctx, false);
    destroyContext(ctx);
    EXPECT_EQ(validationMessageCount(), 0u);
}

} // namespace
