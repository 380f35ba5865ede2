// Buffers: uploads and readbacks through mapped memory (CPU devices) and through staging copies
// (the GPU path, forced here on lavapipe) give back what went in, at offsets too; with buffer
// guards on (as the tests run), a GPU write past a buffer's end or into a destroyed buffer is an
// error naming the buffer.
#include <gtest/gtest.h>
#include <numeric>
#include "engine/core/buffer_guard.h"
#include "engine/core/error.h"
#include "engine/core/gpu_buffer.h"
#include "engine/passes/prefix_scan.h"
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

// The scan of 4096 elements writes them all: into an output of 4000, past its end.
std::string scanError(const VulkanContext& ctx, PrefixScan& scan, const GpuBuffer& in, VkDeviceAddress out) {
    PassTimer timer = createPassTimer(ctx, 4);
    VkCommandBuffer cmd = beginCommands(ctx);
    resetPassTimer(cmd, timer);
    recordScan(ctx, cmd, timer, scan, in.address, out, 4096, false);
    std::string what;
    try {
        submitAndWait(ctx, cmd);
    } catch (const Error& e) {
        what = e.what();
    }
    destroyPassTimer(ctx, timer);
    return what;
}

TEST(GpuBuffer, GuardsNameAWriteBeyondTheEndAndAWriteAfterDestroy) {
    ASSERT_TRUE(bufferGuardsOn()) << "the tests run with CANOPY_VALIDATION=1 (tests/CMakeLists.txt), which turns guards on";
    const VulkanContext& ctx = test::lavapipe();
    PrefixScan scan = createPrefixScan(ctx, 4096);
    GpuBuffer in = createBuffer(ctx, 4096 * 4, "scan input");
    uploadVector(ctx, in, std::vector<uint32_t>(4096, 1u));
    GpuBuffer full = createBuffer(ctx, 4096 * 4, "full output");
    EXPECT_EQ(scanError(ctx, scan, in, full.address), "") << "a scan inside its buffers";
    GpuBuffer shortOut = createBuffer(ctx, 4000 * 4, "short output");
    std::string overrun = scanError(ctx, scan, in, shortOut.address);
    EXPECT_NE(overrun.find("buffer 'short output'"), std::string::npos) << overrun;
    EXPECT_NE(overrun.find("past its end"), std::string::npos) << overrun;

    GpuBuffer gone = createBuffer(ctx, 4096 * 4, "destroyed output");
    VkDeviceAddress stale = gone.address;
    destroyBuffer(ctx, gone);
    std::string afterDestroy = scanError(ctx, scan, in, stale);
    EXPECT_NE(afterDestroy.find("buffer 'destroyed output'"), std::string::npos) << afterDestroy;
    EXPECT_NE(afterDestroy.find("after it was destroyed"), std::string::npos) << afterDestroy;
    EXPECT_EQ(scanError(ctx, scan, in, full.address), "") << "each stray write is reported once";

    for (GpuBuffer* b : {&in, &full, &shortOut}) destroyBuffer(ctx, *b);
    destroyPrefixScan(ctx, scan);
    EXPECT_EQ(validationMessageCount(), 0u);
}

} // namespace
