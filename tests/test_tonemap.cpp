// Exposure and the tone mapping operators on the CPU (engine/image/tonemap.h): each operator at
// values worked out by hand from its definition (the Khronos PBR Neutral specification's
// equations, Narkowicz's ACES fit), the properties the PBR Neutral specification promises, and the
// CPU reference applying exposure then the operator before the sRGB encode (docs/shading.md). The
// linear image files and their relative error (engine/image/linear_image.h) too.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "engine/core/error.h"
#include "engine/image/image.h"
#include "engine/image/linear_image.h"
#include "engine/image/tonemap.h"
#include "engine/reference/cpu_render.h"
#include "engine/reference/texture_sampling.h"
#include "support/shading_scenes.h"
#include "support/test_support.h"

using namespace canopy;
using namespace canopy::test;
namespace ref = canopy::reference;
using glm::dvec3;
using glm::vec3;

namespace {

void expectNear(vec3 got, dvec3 want, double tolerance, const char* what) {
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(got[c], want[c], tolerance) << what << ", channel " << c;
}

/// The PBR Neutral specification's equations as it writes them (in double): f, p, p_n, g and the
/// two cases of c_out, g being the weight of the compressed colour.
dvec3 neutralAsSpecified(dvec3 c) {
    const double f90 = 0.04, ks = 0.8 - f90, kd = 0.15;
    const double x = std::min(c.r, std::min(c.g, c.b));
    const double f = x <= 2.0 * f90 ? x - x * x / (4.0 * f90) : f90;
    const double p = std::max(c.r - f, std::max(c.g - f, c.b - f));
    if (p <= ks) return c - f;
    const double pn = 1.0 - (1.0 - ks) * (1.0 - ks) / (p + 1.0 - 2.0 * ks);
    const double g = 1.0 / (kd * (p - pn) + 1.0);
    return (c - f) * (pn / p) * g + dvec3(pn) * (1.0 - g);
}

TEST(ToneMap, ExposureIsPowersOfTwo) {
    EXPECT_EQ(exposureScale(0.0f), 1.0f);
    EXPECT_EQ(exposureScale(1.0f), 2.0f) << "+1 EV doubles";
    EXPECT_EQ(exposureScale(-1.0f), 0.5f);
    EXPECT_EQ(exposureScale(3.0f), 8.0f);
    EXPECT_NEAR(exposureScale(0.5f), std::sqrt(2.0), 1e-6);
}

TEST(ToneMap, ClampLeavesTheColourToTheEncode) {
    const vec3 c(2.5f, 0.3f, -0.1f);
    EXPECT_EQ(toneMap(ToneMap::Clamp, c), c) << "the sRGB encode clamps";
}

TEST(ToneMap, KhrNeutralBelowTheShoulderTakesAwayTheOffsetOnly) {
    // Every channel in [0.08, 0.8]: c - F90 exactly (the specification's first note).
    expectNear(khrPbrNeutral(vec3(0.5f, 0.3f, 0.2f)), dvec3(0.46, 0.26, 0.16), 1e-6, "(0.5, 0.3, 0.2)");
    expectNear(khrPbrNeutral(vec3(0.8f, 0.08f, 0.5f)), dvec3(0.76, 0.04, 0.46), 1e-6, "peak 0.8: at the shoulder");
    // The smallest channel below 2 F90: f = x - x^2 / 0.16 = 0.05 - 0.015625 = 0.034375.
    expectNear(khrPbrNeutral(vec3(0.05f, 0.5f, 0.6f)), dvec3(0.015625, 0.465625, 0.565625), 1e-6, "x = 0.05");
    expectNear(khrPbrNeutral(vec3(0.0f)), dvec3(0.0), 0.0, "black stays black");
}

TEST(ToneMap, KhrNeutralCompressesHighlightsAsSpecified) {
    // Grey 1: f = 0.04, p = 0.96, p_n = 1 - 0.24^2 / (0.96 + 1 - 1.52) = 1 - 0.0576 / 0.44.
    const double pn = 1.0 - 0.0576 / 0.44;
    EXPECT_NEAR(pn, 0.869090909, 1e-9);
    expectNear(khrPbrNeutral(vec3(1.0f)), dvec3(pn), 1e-6, "grey 1");
    // Pure red 2: f = 0, p = 2, p_n = 1 - 0.0576 / 1.48; g = 1 / (0.15 (2 - p_n) + 1); the red
    // channel is p_n, green and blue p_n (1 - g).
    const double pr = 1.0 - 0.0576 / 1.48, g = 1.0 / (0.15 * (2.0 - pr) + 1.0);
    expectNear(khrPbrNeutral(vec3(2.0f, 0.0f, 0.0f)), dvec3(pr, pr * (1.0 - g), pr * (1.0 - g)), 1e-6, "red 2");
    EXPECT_NEAR(pr, 0.961081081, 1e-9);
    EXPECT_NEAR(pr * (1.0 - g), 0.1295794, 1e-6);
    // Colours across the whole range against the equations as written.
    for (vec3 c : {vec3(0.9f, 0.9f, 0.1f), vec3(3.0f, 1.0f, 0.02f), vec3(0.07f, 5.0f, 40.0f), vec3(0.79f, 0.81f, 0.2f),
                   vec3(1e4f, 1e4f, 1e4f), vec3(0.2f, 0.2f, 0.95f)})
        expectNear(khrPbrNeutral(c), neutralAsSpecified(dvec3(c)), 2e-6, "against the specification");
}

TEST(ToneMap, KhrNeutralIsBoundedMonotoneAndKeepsTheHue) {
    float previous = -1.0f;
    for (float v = 0.0f; v < 64.0f; v = v < 1.0f ? v + 0.01f : v * 1.1f) {
        const vec3 out = khrPbrNeutral(vec3(v, 0.5f * v, 0.25f * v));
        EXPECT_LE(out.r, 1.0f) << v;
        EXPECT_GE(out.b, 0.0f) << v;
        EXPECT_GE(out.r, previous) << "the peak grows with the input, " << v;
        previous = out.r;
        // No hue shift: the output stays in the plane of the input and the white axis, so the
        // channels keep their order.
        EXPECT_GE(out.r, out.g) << v;
        EXPECT_GE(out.g, out.b) << v;
    }
    EXPECT_GT(khrPbrNeutral(vec3(1e6f)).r, 0.999f) << "white in the limit";
}

TEST(ToneMap, AcesNarkowiczAtKnownPoints) {
    // x (2.51 x + 0.03) / (x (2.43 x + 0.59) + 0.14).
    expectNear(acesNarkowicz(vec3(0.0f)), dvec3(0.0), 1e-7, "0");
    expectNear(acesNarkowicz(vec3(1.0f)), dvec3(2.54 / 3.16), 1e-6, "1 maps to about 0.8 (pre-exposed)");
    expectNear(acesNarkowicz(vec3(0.18f)), dvec3(0.18 * 0.4818 / (0.18 * 1.0274 + 0.14)), 1e-6, "mid grey");
    expectNear(acesNarkowicz(vec3(10.0f)), dvec3(1.0), 0.0, "clamped to 1 (the curve's limit is 2.51 / 2.43)");
    expectNear(acesNarkowicz(vec3(0.5f, 2.0f, 0.02f)),
               dvec3(0.5 * 1.285 / (0.5 * 1.805 + 0.14), 2.0 * 5.05 / (2.0 * 5.45 + 0.14), 0.02 * 0.0802 / (0.02 * 0.6386 + 0.14)),
               1e-6, "per channel");
    EXPECT_EQ(toneMap(ToneMap::Aces, vec3(1.0f)), acesNarkowicz(vec3(1.0f)));
    EXPECT_EQ(toneMap(ToneMap::KhrNeutral, vec3(1.0f)), khrPbrNeutral(vec3(1.0f)));
}

// The CPU reference: the linear image is the radiance before exposure; the 8-bit image is the
// encode of the operator of the exposed radiance, for every operator.
TEST(ToneMapReference, ExposureThenOperatorThenEncode) {
    const Scene scene = twoLightsScene();
    const gpu::CameraGpu cam = twoLightsCamera(24, 24);
    ref::CpuRenderSettings base;
    base.toneMap = ToneMap::Clamp;
    const ref::CpuRender plain = ref::renderReference(scene, cam, base);
    size_t bright = 0;
    for (ToneMap op : {ToneMap::Clamp, ToneMap::Aces, ToneMap::KhrNeutral})
        for (float ev : {0.0f, 1.5f, -1.0f}) {
            SCOPED_TRACE(std::to_string(int(op)) + " at " + std::to_string(ev) + " EV");
            ref::CpuRenderSettings s = base;
            s.toneMap = op;
            s.exposure = ev;
            const ref::CpuRender r = ref::renderReference(scene, cam, s);
            ASSERT_EQ(r.linear.size(), plain.linear.size());
            for (size_t i = 0; i < r.linear.size(); ++i) {
                ASSERT_EQ(r.linear[i], plain.linear[i]) << "the linear image is the same at every exposure";
                const vec3 shown = toneMap(op, r.linear[i] * exposureScale(ev));
                for (int k = 0; k < 3; ++k)
                    ASSERT_EQ(r.image.rgba[i * 4 + size_t(k)], uint8_t(ref::linearToSrgb(shown[k]) * 255.0f + 0.5f)) << i;
                if (ev > 1.0f && op == ToneMap::Clamp) {
                    const vec3 c = r.linear[i] * exposureScale(ev);
                    bright += std::max(c.r, std::max(c.g, c.b)) > 1.0f;
                }
            }
        }
    EXPECT_GT(bright, size_t(24 * 24 / 4)) << "at +1.5 EV a good part of the image is past 1: the shoulder is exercised";
    ref::CpuRenderSettings defaults;
    EXPECT_EQ(defaults.toneMap, ToneMap::KhrNeutral) << "the frame's default";
    EXPECT_EQ(defaults.exposure, 0.0f);
}

// ---- linear image files ----------------------------------------------------------------------

class LinearFiles : public ::testing::Test {
protected:
    void SetUp() override { dir = tempDir("tonemap-linear-files"); }
    std::string path(const std::string& name) const { return dir + "/" + name; }
    std::string dir;
};

ImageF ramp(uint32_t w, uint32_t h) {
    ImageF img{w, h, 3, std::vector<float>(size_t(w) * h * 3)};
    for (uint32_t y = 0; y < h; ++y)
        for (uint32_t x = 0; x < w; ++x) {
            float* p = &img.data[(size_t(y) * w + x) * 3];
            p[0] = 0.01f * float(x * x);      // up to 2.25 at x = 15
            p[1] = 0.5f * float(y) + 0.001f;  // rows differ: the file's row order shows
            p[2] = x == y ? 37.0f : 0.0f;
        }
    return img;
}

TEST_F(LinearFiles, HdrRoundTripWithinRgbePrecisionAndInRowOrder) {
    const ImageF img = ramp(16, 9);
    writeLinearImage(path("r.hdr"), img);
    const ImageF back = readLinearImage(path("r.hdr"));
    ASSERT_EQ(back.width, 16u);
    ASSERT_EQ(back.height, 9u);
    ASSERT_EQ(back.channels, 3u);
    for (size_t p = 0; p < size_t(16) * 9; ++p) {
        const float peak = std::max(img.data[p * 3], std::max(img.data[p * 3 + 1], img.data[p * 3 + 2]));
        for (int c = 0; c < 3; ++c)
            EXPECT_NEAR(back.data[p * 3 + c], img.data[p * 3 + c], peak / 128.0f + 1e-7f) << "pixel " << p << ", channel " << c;
    }
    const LinearMetrics m = compareLinear(img, back, 0.01);
    EXPECT_LT(m.maxRelative, 1.0 / 128.0);
    EXPECT_EQ(m.fractionOver, 0.0);
    writeLinearImage(path("r.pfm"), img);
    EXPECT_EQ(readLinearImage(path("r.pfm")).data, img.data) << "PFM keeps the floats";
}

TEST_F(LinearFiles, RelativeErrorOfKnownDifferences) {
    ImageF a = ramp(4, 4), b = a;
    EXPECT_EQ(compareLinear(a, b, 0.01).maxRelative, 0.0);
    // One pixel of 10 at 11: 1 / (11 + 0.01); the other 15 pixels equal.
    a.data[0] = 10.0f, a.data[1] = 0.0f, a.data[2] = 0.0f;
    b.data[0] = 11.0f, b.data[1] = 0.0f, b.data[2] = 0.0f;
    const LinearMetrics m = compareLinear(a, b, 0.05);
    EXPECT_NEAR(m.maxRelative, 1.0 / 11.01, 1e-6);
    EXPECT_NEAR(m.relativeRmse, std::sqrt((1.0 / 11.01) * (1.0 / 11.01) / 16.0), 1e-6);
    EXPECT_NEAR(m.fractionOver, 1.0 / 16.0, 1e-12);
    b.data[5] = NAN;
    EXPECT_EQ(compareLinear(a, b, 0.05).maxRelative, 1.0) << "NaN is the largest error";
    EXPECT_THROW(compareLinear(a, ramp(4, 5), 0.01), Error);
}

TEST_F(LinearFiles, ErrorsNameTheFile) {
    for (const std::string& name : {std::string("missing.hdr"), std::string("missing.pfm"), std::string("x.exr")}) {
        try {
            readLinearImage(path(name));
            FAIL() << name << ": no throw";
        } catch (const Error& e) {
            EXPECT_NE(std::string(e.what()).find(name), std::string::npos) << e.what();
        }
    }
    const std::string notHdr = path("text.hdr");
    std::ofstream(notHdr) << "not an hdr";
    EXPECT_THROW(readHdr(notHdr), Error);
    writeLinearImage(path("r.hdr"), ramp(3, 3));
    EXPECT_THROW(readPng(path("r.hdr")), Error) << "an HDR file is no PNG";
    EXPECT_THROW(writeLinearImage(path("no/such/dir/x.hdr"), ramp(3, 3)), Error);
}

} // namespace
