// LDR-FLIP (engine/image/flip.h) against numbers worked out here, with this file's own small
// colour code: an image against itself is 0; two constant images reduce FLIP to the re-mapped
// HyAB distance of their colours (the CSFs keep a constant, the feature detectors see nothing);
// a perfect step gives the edge detector's one-sided sum, 1; `canopy compare --json` reports it.
#include <gtest/gtest.h>
#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include "engine/core/error.h"
#include "engine/image/flip.h"
#include "engine/image/image.h"
#include "support/test_support.h"

using namespace canopy;

namespace {

Image8 constant(uint32_t w, uint32_t h, uint8_t r, uint8_t g, uint8_t b) {
    Image8 img{w, h, std::vector<uint8_t>(size_t(w) * h * 4)};
    for (size_t p = 0; p < size_t(w) * h; ++p) {
        img.rgba[p * 4] = r, img.rgba[p * 4 + 1] = g, img.rgba[p * 4 + 2] = b, img.rgba[p * 4 + 3] = 255;
    }
    return img;
}

Image8 noise(uint32_t w, uint32_t h, uint32_t seed) {
    Image8 img = constant(w, h, 0, 0, 0);
    uint32_t s = seed;
    for (size_t i = 0; i < img.rgba.size(); ++i) {
        s = s * 1664525u + 1013904223u;
        if (i % 4 != 3) img.rgba[i] = uint8_t(s >> 24);
    }
    return img;
}

// ---- The hand computation: FLIP of two constant colours, step by step --------------------------
// Written out here rather than taken from flip.cpp: sRGB decode, the sRGB/D65 matrix, CIELAB,
// Hunt, HyAB, the exponent qc and the pc/pt re-mapping of the paper.

double decode(uint8_t v) {
    double c = v / 255.0;
    return c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4);
}

struct Lab {
    double l, a, b;
};

Lab huntLabOfLinear(double r, double g, double b) {
    // XYZ of linear sRGB, and of its white (1, 1, 1): the row sums.
    double x = 0.4124564 * r + 0.3575761 * g + 0.1804375 * b;
    double y = 0.2126729 * r + 0.7151522 * g + 0.0721750 * b;
    double z = 0.0193339 * r + 0.1191920 * g + 0.9503041 * b;
    double xn = 0.4124564 + 0.3575761 + 0.1804375, yn = 0.2126729 + 0.7151522 + 0.0721750,
           zn = 0.0193339 + 0.1191920 + 0.9503041;
    auto f = [](double t) { return t > 216.0 / 24389.0 ? std::cbrt(t) : (24389.0 / 27.0 * t + 16.0) / 116.0; };
    double l = 116.0 * f(y / yn) - 16.0;
    double a = 500.0 * (f(x / xn) - f(y / yn)), bb = 200.0 * (f(y / yn) - f(z / zn));
    return {l, l / 100.0 * a, l / 100.0 * bb}; // Hunt: chroma scaled by L / 100
}

double hyabDistance(Lab p, Lab q) { return std::fabs(p.l - q.l) + std::sqrt((p.a - q.a) * (p.a - q.a) + (p.b - q.b) * (p.b - q.b)); }

double flipOfConstants(std::array<uint8_t, 3> c1, std::array<uint8_t, 3> c2) {
    Lab p = huntLabOfLinear(decode(c1[0]), decode(c1[1]), decode(c1[2]));
    Lab q = huntLabOfLinear(decode(c2[0]), decode(c2[1]), decode(c2[2]));
    double cmax = std::pow(hyabDistance(huntLabOfLinear(0, 1, 0), huntLabOfLinear(0, 0, 1)), 0.7);
    double e = std::pow(hyabDistance(p, q), 0.7);
    const double pc = 0.4, pt = 0.95;
    if (e < pc * cmax) return pt * e / (pc * cmax);
    return pt + (1.0 - pt) * (e - pc * cmax) / (cmax - pc * cmax);
}

TEST(Flip, AnImageAgainstItselfIsZero) {
    for (const Image8& img : {noise(37, 23, 1), constant(8, 8, 10, 200, 30), noise(1, 1, 7)}) {
        FlipMaps m = flipMaps(img, img);
        EXPECT_EQ(m.mean, 0.0);
        for (float e : m.error) EXPECT_EQ(e, 0.0f);
    }
}

TEST(Flip, PixelsPerDegreeIsThePapersDefault) {
    EXPECT_NEAR(kFlipPixelsPerDegree, 67.02, 0.005); // 0.7 m from a 0.7 m wide 3840-pixel monitor
}

TEST(Flip, ConstantColoursGiveTheRemappedHyabDistance) {
    // By hand for the first pair, (200,30,40) against (60,180,90): linear RGB (0.578, 0.0130,
    // 0.0212) and (0.0452, 0.456, 0.102); Hunt-adjusted L*a*b* (43.31, 27.42, 17.31) and (65.23,
    // -34.31, 23.62); HyAB 21.92 + 62.05 = 83.97; ^0.7 = 22.23 > pc * cmax = 0.4 * 41.28 = 16.51,
    // so 0.95 + 0.05 * (22.23 - 16.51) / (41.28 - 16.51) = 0.9615.
    EXPECT_NEAR(flipOfConstants({200, 30, 40}, {60, 180, 90}), 0.9615, 0.0005) << "the hand computation itself";
    struct Pair {
        std::array<uint8_t, 3> a, b;
    };
    for (const Pair& pair : {Pair{{200, 30, 40}, {60, 180, 90}}, Pair{{128, 128, 128}, {138, 128, 128}},
                             Pair{{0, 0, 0}, {255, 255, 255}}, Pair{{90, 90, 200}, {95, 92, 190}},
                             Pair{{255, 255, 255}, {250, 250, 250}}}) {
        Image8 a = constant(24, 20, pair.a[0], pair.a[1], pair.a[2]);
        Image8 b = constant(24, 20, pair.b[0], pair.b[1], pair.b[2]);
        double expected = flipOfConstants(pair.a, pair.b);
        FlipMaps m = flipMaps(a, b);
        EXPECT_NEAR(m.mean, expected, 2e-4 * std::max(expected, 0.01))
            << int(pair.a[0]) << "," << int(pair.a[1]) << "," << int(pair.a[2]) << " vs " << int(pair.b[0]) << ","
            << int(pair.b[1]) << "," << int(pair.b[2]);
        for (float f : m.feature) EXPECT_LT(f, 1e-3f) << "a constant image has no edges or points";
    }
    // Pure green against pure blue is the largest colour error there is: exactly 1.
    EXPECT_NEAR(flip(constant(12, 12, 0, 255, 0), constant(12, 12, 0, 0, 255)), 1.0, 1e-4);
    EXPECT_NEAR(flipMaxColourError(), std::pow(hyabDistance(huntLabOfLinear(0, 1, 0), huntLabOfLinear(0, 0, 1)), 0.7),
                1e-9);
}

TEST(Flip, AStepEdgeGivesTheEdgeDetectorsOneSidedSum) {
    // Black | white against uniform grey. Next to the step the edge detector covers one side of
    // its taps, whose normalised weights sum to 1 (the point detector's to less), so there
    // dE_f = (1 / sqrt 2)^0.5; beyond the detector's radius, ceil(3 * 0.5 * 0.082 * 67.02) = 9
    // pixels, it sees a constant: 0.
    const uint32_t w = 64, h = 16, step = 32; // columns 0..31 black, 32..63 white
    Image8 test = constant(w, h, 0, 0, 0);
    for (uint32_t y = 0; y < h; ++y)
        for (uint32_t x = step; x < w; ++x)
            for (int c = 0; c < 3; ++c) test.rgba[(size_t(y) * w + x) * 4 + c] = 255;
    FlipMaps m = flipMaps(constant(w, h, 128, 128, 128), test);
    const double atStep = std::pow(1.0 / std::sqrt(2.0), 0.5);
    for (uint32_t y = 0; y < h; ++y) {
        const float* row = m.feature.data() + size_t(y) * w;
        EXPECT_NEAR(row[step - 1], atStep, 1e-4) << y;
        EXPECT_NEAR(row[step], atStep, 1e-4) << y;
        EXPECT_LT(row[step - 2], atStep - 0.01) << y;
        for (uint32_t x : {0u, 10u, 20u, 22u, 42u, 50u, 63u}) EXPECT_LT(row[x], 2e-3f) << x << "," << y;
        // dE = dE_c^(1 - dE_f): features raise the error where the colours differ by under 1.
        for (uint32_t x : {step - 1, step}) {
            size_t p = size_t(y) * w + x;
            EXPECT_NEAR(m.error[p], std::pow(m.colour[p], 1.0f - m.feature[p]), 1e-6);
            EXPECT_GT(m.error[p], m.colour[p]);
        }
    }
}

TEST(Flip, GrowsWithTheDistortionAndIsSymmetric) {
    Image8 ref = noise(48, 40, 3);
    double last = 0.0;
    for (int amplitude : {4, 16, 48, 128}) {
        Image8 test = ref;
        uint32_t s = 99;
        for (size_t i = 0; i < test.rgba.size(); ++i) {
            if (i % 4 == 3) continue;
            s = s * 1664525u + 1013904223u;
            int d = int(s >> 24) % (2 * amplitude + 1) - amplitude;
            test.rgba[i] = uint8_t(std::clamp(int(test.rgba[i]) + d, 0, 255));
        }
        double f = flip(ref, test);
        EXPECT_GT(f, last) << amplitude;
        EXPECT_LE(f, 1.0);
        EXPECT_EQ(f, flip(test, ref)) << "every term of FLIP is symmetric";
        last = f;
    }
    EXPECT_THROW(flip(noise(8, 8, 1), noise(8, 9, 1)), Error);
}

TEST(Flip, MatchesTheAuthorsImplementationOnASyntheticPair) {
    // Gradients over an 8-pixel checker; the test image adds noise of +-20 code values and a
    // white 16 x 16 block. 0.217841 is the mean of NVlabs' FLIP (v1.6, FLIP.h, LDR, 67.02 PPD)
    // for this pair, run once outside this repository on the same two PNGs.
    const uint32_t w = 64, h = 48;
    Image8 a = constant(w, h, 0, 0, 0), b = a;
    uint32_t s = 12345;
    for (uint32_t y = 0; y < h; ++y)
        for (uint32_t x = 0; x < w; ++x) {
            size_t i = (size_t(y) * w + x) * 4;
            bool check = ((x / 8) + (y / 8)) % 2;
            a.rgba[i] = uint8_t(x * 4), a.rgba[i + 1] = uint8_t(y * 5), a.rgba[i + 2] = check ? 200 : 40;
            for (int c = 0; c < 3; ++c) {
                s = s * 1664525u + 1013904223u;
                int d = int(s >> 24) % 41 - 20;
                b.rgba[i + c] = uint8_t(std::clamp(int(a.rgba[i + c]) + d, 0, 255));
            }
            if (x >= 20 && x < 36 && y >= 12 && y < 28) b.rgba[i] = b.rgba[i + 1] = b.rgba[i + 2] = 255;
        }
    EXPECT_NEAR(flip(a, b), 0.217841, 1e-5);
}

TEST(Flip, CompareJsonReportsFlip) {
    std::string dir = test::tempDir("flip-compare");
    writePng(dir + "/a.png", constant(16, 16, 200, 30, 40));
    writePng(dir + "/b.png", constant(16, 16, 60, 180, 90));
    test::CommandResult r = test::runCanopy("compare " + dir + "/a.png " + dir + "/b.png --json");
    ASSERT_EQ(r.exitCode, 0) << r.err;
    nlohmann::json j = nlohmann::json::parse(r.out);
    EXPECT_NEAR(j["flip"].get<double>(), flipOfConstants({200, 30, 40}, {60, 180, 90}), 1e-3);
    test::CommandResult same = test::runCanopy("compare " + dir + "/a.png " + dir + "/a.png --json");
    ASSERT_EQ(same.exitCode, 0) << same.err;
    EXPECT_EQ(nlohmann::json::parse(same.out)["flip"].get<double>(), 0.0);
    test::CommandResult text = test::runCanopy("compare " + dir + "/a.png " + dir + "/b.png");
    EXPECT_NE(text.out.find("flip 0.96"), std::string::npos) << text.out;
}

} // namespace
