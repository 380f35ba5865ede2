// The sampled lights' numbers (shaders/shared/owen_sobol.h, light_sampling.h's lightRandoms):
// Sobol's first four dimensions, their stratification kept by the shuffle and the scrambles, each
// point uniform over the keys (pixels), and the keys' streams independent of one another.
#include <gtest/gtest.h>
#include <cmath>
#include <set>
#include <utility>
#include <vector>
#include "shaders/shared/light_sampling.h"

using namespace canopy;

namespace {

// The 2^k intervals of [0, 1) that the numbers fall in, each once: the first 2^k points stratify.
bool stratified(const std::vector<float>& x, uint32_t k) {
    std::set<uint32_t> cells;
    for (float v : x) cells.insert(uint32_t(v * float(1u << k)));
    return cells.size() == (size_t(1) << k) && x.size() == (size_t(1) << k);
}

// (0, k, 2)-net: every elementary box of area 2^-k (2^j by 2^(k-j) cells) holds one point.
bool net(const std::vector<float>& a, const std::vector<float>& b, uint32_t k) {
    for (uint32_t j = 0; j <= k; ++j) {
        std::set<std::pair<uint32_t, uint32_t>> cells;
        for (size_t i = 0; i < a.size(); ++i) cells.insert({uint32_t(a[i] * float(1u << j)), uint32_t(b[i] * float(1u << (k - j)))});
        if (cells.size() != a.size()) return false;
    }
    return true;
}

} // namespace

TEST(OwenSobol, SobolPointsAreTheSequencesOwn) {
    // The unscrambled sequence in natural order: dimension 0 the van der Corput sequence, 1-3 those
    // of x + 1, x^2 + x + 1 (m 1, 3) and x^3 + x + 1 (m 1, 3, 1).
    const float expect[8][4] = {{0, 0, 0, 0},           {0.5f, 0.5f, 0.5f, 0.5f},       {0.25f, 0.75f, 0.75f, 0.75f},
                                {0.75f, 0.25f, 0.25f, 0.25f}, {0.125f, 0.625f, 0.375f, 0.125f}, {0.625f, 0.125f, 0.875f, 0.625f},
                                {0.375f, 0.375f, 0.625f, 0.875f}, {0.875f, 0.875f, 0.125f, 0.375f}};
    for (uint32_t i = 0; i < 8; ++i) {
        const glm::uvec4 x = gpu::sobol4(i);
        for (int d = 0; d < 4; ++d) EXPECT_EQ(double(x[d]) / 4294967296.0, expect[i][d]) << "point " << i << " dimension " << d;
    }
    for (uint32_t i : {0u, 1u, 5u, 4095u, 123456789u, 0xFFFFFFFFu}) {
        const glm::uvec4 x = gpu::sobol4(i);
        EXPECT_EQ(gpu::sobol2(i), glm::uvec2(x.x, x.y)) << "point " << i;
    }
    EXPECT_EQ(gpu::reverseBits32(1u), 0x80000000u);
    EXPECT_EQ(gpu::reverseBits32(0x12345678u), 0x1E6A2C48u);
}

TEST(OwenSobol, APixelsFirstSamplesStratifyEveryDimensionAndTheFirstPair) {
    for (uint32_t pixel : {0u, 7u, 12345u}) {
        for (uint32_t stream : {gpu::kStreamEnvironment, gpu::kStreamEmissive}) {
            for (uint32_t k : {1u, 4u, 8u, 10u}) {
                std::vector<float> d[4];
                for (uint32_t s = 0; s < (1u << k); ++s) {
                    const glm::vec4 r = gpu::lightRandoms(pixel, s, 2, stream);
                    for (int c = 0; c < 4; ++c) {
                        ASSERT_GE(r[c], 0.0f);
                        ASSERT_LT(r[c], 1.0f);
                        d[c].push_back(r[c]);
                    }
                }
                for (int c = 0; c < 4; ++c) EXPECT_TRUE(stratified(d[c], k)) << "pixel " << pixel << " dimension " << c << " 2^" << k;
                EXPECT_TRUE(net(d[0], d[1], k)) << "pixel " << pixel << " (x, y) at 2^" << k;
            }
        }
    }
}

TEST(OwenSobol, EachSampleIsUniformOverPixelsAndItsStreamsIndependent) {
    // One sample index over many pixels: the scrambles make each point uniform (mean 1/2, variance
    // 1/12, every tenth of [0, 1) about as full), and the environment's numbers uncorrelated with
    // the emissive stream's and the next ray's.
    const uint32_t n = 1u << 16;
    for (uint32_t s : {0u, 1u, 37u, 4095u}) {
        double sum[4] = {}, sq[4] = {}, crossStream = 0, crossRay = 0;
        std::vector<uint32_t> bins(10, 0);
        for (uint32_t p = 0; p < n; ++p) {
            const glm::vec4 a = gpu::lightRandoms(p, s, 0, gpu::kStreamEnvironment);
            const glm::vec4 b = gpu::lightRandoms(p, s, 0, gpu::kStreamEmissive);
            const glm::vec4 c = gpu::lightRandoms(p, s, 1, gpu::kStreamEnvironment);
            for (int i = 0; i < 4; ++i) {
                sum[i] += a[i];
                sq[i] += double(a[i]) * a[i];
            }
            ++bins[std::min(9u, uint32_t(a.x * 10.0f))];
            crossStream += (a.x - 0.5) * (b.x - 0.5);
            crossRay += (a.x - 0.5) * (c.x - 0.5);
        }
        for (int i = 0; i < 4; ++i) {
            const double mean = sum[i] / n, var = sq[i] / n - mean * mean;
            EXPECT_NEAR(mean, 0.5, 0.01) << "sample " << s << " dimension " << i;
            EXPECT_NEAR(var, 1.0 / 12.0, 0.005) << "sample " << s << " dimension " << i;
        }
        for (uint32_t b : bins) EXPECT_NEAR(double(b) / n, 0.1, 0.01) << "sample " << s;
        EXPECT_LT(std::abs(crossStream / n), 0.002) << "sample " << s;
        EXPECT_LT(std::abs(crossRay / n), 0.002) << "sample " << s;
    }
}
