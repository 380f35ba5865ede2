// Image files (PNG, PFM), the error metrics, `canopy compare`, and the Cornell box asset.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <nlohmann/json.hpp>
#include <tiny_gltf.h>
#include <glm/glm.hpp>
#include "engine/core/error.h"
#include "engine/image/image.h"

namespace fs = std::filesystem;
using namespace canopy;

namespace {

const float kInf = std::numeric_limits<float>::infinity();

class ImageFiles : public ::testing::Test {
protected:
    void SetUp() override {
        dir = fs::temp_directory_path() / ("canopy_test_image_" + std::to_string(::getpid()));
        fs::create_directories(dir);
    }
    void TearDown() override { fs::remove_all(dir); }
    std::string path(const std::string& name) const { return (dir / name).string(); }
    fs::path dir;
};

Image8 pattern(uint32_t w, uint32_t h, int seed) {
    Image8 img{w, h, std::vector<uint8_t>(size_t(w) * h * 4)};
    for (uint32_t y = 0; y < h; ++y)
        for (uint32_t x = 0; x < w; ++x) {
            uint8_t* p = &img.rgba[(size_t(y) * w + x) * 4];
            p[0] = uint8_t(x * 37 + seed);
            p[1] = uint8_t(y * 91 + seed);
            p[2] = uint8_t((x ^ y) * 13);
            p[3] = uint8_t(255 - x * 3);
        }
    return img;
}

std::string readAll(const std::string& file) {
    std::ifstream in(file, std::ios::binary);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
}

// --------------------------------------------------------------------------------------------
// PNG

TEST_F(ImageFiles, PngRoundTripKeepsEveryByte) {
    Image8 img = pattern(13, 7, 5);
    writePng(path("p.png"), img);
    Image8 back = readPng(path("p.png"));
    EXPECT_EQ(back.width, 13u);
    EXPECT_EQ(back.height, 7u);
    EXPECT_EQ(back.rgba, img.rgba);
}

TEST_F(ImageFiles, PngErrorsNameTheFile) {
    std::string missing = path("missing.png");
    try {
        readPng(missing);
        FAIL() << "no throw";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find(missing), std::string::npos) << e.what();
    }
    std::string notPng = path("text.png");
    std::ofstream(notPng) << "not a png";
    EXPECT_THROW(readPng(notPng), Error);
    std::string badDir = path("no/such/dir/out.png");
    try {
        writePng(badDir, pattern(2, 2, 0));
        FAIL() << "no throw";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find(badDir), std::string::npos) << e.what();
    }
}

// --------------------------------------------------------------------------------------------
// PFM

TEST_F(ImageFiles, PfmRoundTripWithInfinityAndBottomRowFirst) {
    // 3x2, 3 channels; row 0 (top) holds 0..8, row 1 (bottom) holds 100.. and one +inf.
    std::vector<float> data(3 * 2 * 3);
    for (size_t i = 0; i < 9; ++i) data[i] = float(i);
    for (size_t i = 9; i < 18; ++i) data[i] = 100.0f + float(i) * 0.25f;
    data[4] = kInf;
    data[12] = -1.5e-7f;
    writePfm(path("c.pfm"), 3, 2, 3, data);

    std::string raw = readAll(path("c.pfm"));
    const std::string header = "PF\n3 2\n-1.0\n";
    ASSERT_EQ(raw.size(), header.size() + 18 * 4);
    EXPECT_EQ(raw.substr(0, header.size()), header);
    float stored[18];
    std::memcpy(stored, raw.data() + header.size(), sizeof stored);
    for (size_t i = 0; i < 9; ++i) {
        EXPECT_EQ(stored[i], data[9 + i]) << "first stored row must be the bottom row";
        EXPECT_EQ(stored[9 + i], data[i]);
    }

    ImageF back = readPfm(path("c.pfm"));
    EXPECT_EQ(back.width, 3u);
    EXPECT_EQ(back.height, 2u);
    EXPECT_EQ(back.channels, 3u);
    ASSERT_EQ(back.data.size(), data.size());
    EXPECT_EQ(0, std::memcmp(back.data.data(), data.data(), data.size() * 4));
    EXPECT_TRUE(std::isinf(back.data[4]) && back.data[4] > 0);
}

TEST_F(ImageFiles, PfmSingleChannel) {
    std::vector<float> depth = {1.0f, kInf, 3.0f, 4.0f, 5.0f, kInf};
    writePfm(path("d.pfm"), 2, 3, 1, depth);
    EXPECT_EQ(readAll(path("d.pfm")).substr(0, 3), "Pf\n");
    ImageF back = readPfm(path("d.pfm"));
    EXPECT_EQ(back.channels, 1u);
    EXPECT_EQ(back.width, 2u);
    EXPECT_EQ(back.height, 3u);
    EXPECT_EQ(0, std::memcmp(back.data.data(), depth.data(), depth.size() * 4));
}

TEST_F(ImageFiles, PfmRejectsBadInput) {
    EXPECT_THROW(writePfm(path("x.pfm"), 2, 2, 2, std::vector<float>(8)), Error);
    EXPECT_THROW(writePfm(path("x.pfm"), 2, 2, 3, std::vector<float>(5)), Error);
    std::ofstream(path("bad.pfm")) << "P6\n2 2\n255\n";
    EXPECT_THROW(readPfm(path("bad.pfm")), Error);
    std::ofstream(path("short.pfm"), std::ios::binary) << "PF\n2 2\n-1.0\n1234";
    EXPECT_THROW(readPfm(path("short.pfm")), Error);
    EXPECT_THROW(readPfm(path("none.pfm")), Error);
}

// --------------------------------------------------------------------------------------------
// Metrics

TEST(ImageMetrics, HandComputedTwoPixels) {
    // A = black, white. B differs only in the first pixel's red, by 51/255 = 0.2 (and in alpha,
    // which must not count). Squared errors over the 6 RGB samples: 0.04 + 0 * 5, so
    // mse = 0.04 / 6, rmse = sqrt(1/150) = 0.0816497, psnr = 10 log10(150) = 21.7609 dB.
    Image8 a{2, 1, {0, 0, 0, 255, 255, 255, 255, 255}};
    Image8 b{2, 1, {51, 0, 0, 0, 255, 255, 255, 17}};
    ImageMetrics m = compareImages(a, b, 0.1);
    EXPECT_NEAR(m.rmse, 0.0816496580927726, 1e-12);
    EXPECT_NEAR(m.psnr, 21.760912590556812, 1e-9);
    EXPECT_NEAR(m.maxDiff, 0.2, 1e-12);
    EXPECT_DOUBLE_EQ(m.fractionOver, 0.5); // one of two pixels
    EXPECT_DOUBLE_EQ(compareImages(a, b, 0.2).fractionOver, 0.0) << "threshold is strict: > not >=";
}

TEST(ImageMetrics, HandComputedEveryChannel) {
    // One pixel off by (3, 4, 12)/255: mse = (9 + 16 + 144) / 3 / 255^2 = 169 / 3 / 65025.
    Image8 a{1, 1, {10, 20, 30, 255}};
    Image8 b{1, 1, {13, 16, 42, 255}};
    ImageMetrics m = compareImages(a, b, 2.0 / 255.0);
    EXPECT_NEAR(m.rmse, 13.0 / std::sqrt(3.0) / 255.0, 1e-12);
    EXPECT_NEAR(m.maxDiff, 12.0 / 255.0, 1e-12);
    EXPECT_DOUBLE_EQ(m.fractionOver, 1.0);
}

TEST(ImageMetrics, IdenticalImagesHaveInfinitePsnr) {
    Image8 a = pattern(9, 4, 1);
    ImageMetrics m = compareImages(a, a, 0.0);
    EXPECT_EQ(m.rmse, 0.0);
    EXPECT_TRUE(std::isinf(m.psnr) && m.psnr > 0);
    EXPECT_EQ(m.maxDiff, 0.0);
    EXPECT_EQ(m.fractionOver, 0.0);
}

TEST(ImageMetrics, SizeMismatchThrows) {
    EXPECT_THROW(compareImages(pattern(4, 4, 0), pattern(4, 5, 0), 0.0), Error);
    EXPECT_THROW(differenceImage(pattern(4, 4, 0), pattern(5, 4, 0), 1.0), Error);
}

TEST(ImageMetrics, DifferenceImageScalesClampsAndIsOpaque) {
    Image8 a{2, 1, {10, 200, 0, 0, 0, 0, 0, 9}};
    Image8 b{2, 1, {20, 100, 0, 255, 0, 0, 3, 9}};
    Image8 d = differenceImage(a, b, 4.0);
    std::vector<uint8_t> expected = {40, 255, 0, 255, 0, 0, 12, 255};
    EXPECT_EQ(d.rgba, expected);
}

// --------------------------------------------------------------------------------------------
// canopy compare

struct RunResult {
    int exitCode = -1;
    std::string out, err;
};

class CompareCli : public ImageFiles {
protected:
    RunResult run(const std::string& args) {
        std::string cmd = std::string("'") + CANOPY_EXE + "' compare " + args + " >'" + path("out.txt") + "' 2>'" +
                          path("err.txt") + "'";
        int status = std::system(cmd.c_str());
        RunResult r;
        r.exitCode = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
        r.out = readAll(path("out.txt"));
        r.err = readAll(path("err.txt"));
        return r;
    }
    void SetUp() override {
        ImageFiles::SetUp();
        ASSERT_TRUE(fs::exists(CANOPY_EXE)) << "no canopy binary at " << CANOPY_EXE;
        a = pattern(16, 8, 0);
        b = a;
        for (size_t i = 0; i < b.rgba.size(); i += 28) b.rgba[i] = uint8_t(b.rgba[i] + 9); // some red off by 9
        writePng(path("a.png"), a);
        writePng(path("b.png"), b);
        rmse = compareImages(a, b, 0.0).rmse;
        ASSERT_GT(rmse, 0.0);
    }
    static int lines(const std::string& s) { return int(std::count(s.begin(), s.end(), '\n')); }
    Image8 a, b;
    double rmse = 0.0;
};

TEST_F(CompareCli, PrintsMetricsAndExitsZeroWithoutTolerance) {
    RunResult r = run(path("a.png") + " " + path("b.png"));
    EXPECT_EQ(r.exitCode, 0) << r.err;
    EXPECT_NE(r.out.find("rmse"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("psnr"), std::string::npos) << r.out;
    EXPECT_EQ(r.err, "");
}

TEST_F(CompareCli, ToleranceDecidesTheExitCode) {
    RunResult over = run(path("a.png") + " " + path("b.png") + " --tolerance " + std::to_string(rmse * 0.5));
    EXPECT_EQ(over.exitCode, 1);
    EXPECT_EQ(lines(over.err), 1) << over.err;
    EXPECT_NE(over.err.find("tolerance"), std::string::npos) << over.err;
    RunResult under = run(path("a.png") + " " + path("b.png") + " --tolerance " + std::to_string(rmse * 2.0));
    EXPECT_EQ(under.exitCode, 0) << under.err;
    EXPECT_EQ(under.err, "");
}

TEST_F(CompareCli, JsonHasTheMetrics) {
    RunResult r = run(path("a.png") + " " + path("b.png") + " --json --threshold 0.01");
    ASSERT_EQ(r.exitCode, 0) << r.err;
    nlohmann::json j = nlohmann::json::parse(r.out);
    for (const char* key : {"rmse", "psnr", "max_diff", "fraction_over", "threshold", "identical", "width", "height"})
        EXPECT_TRUE(j.contains(key)) << key;
    ImageMetrics m = compareImages(a, b, 0.01);
    EXPECT_NEAR(j["rmse"].get<double>(), m.rmse, 1e-12);
    EXPECT_NEAR(j["psnr"].get<double>(), m.psnr, 1e-9);
    EXPECT_NEAR(j["max_diff"].get<double>(), 9.0 / 255.0, 1e-12);
    EXPECT_NEAR(j["fraction_over"].get<double>(), m.fractionOver, 1e-12);
    EXPECT_EQ(j["identical"], false);

    RunResult same = run(path("a.png") + " " + path("a.png") + " --json");
    ASSERT_EQ(same.exitCode, 0) << same.err;
    nlohmann::json s = nlohmann::json::parse(same.out);
    EXPECT_TRUE(s["psnr"].is_null());
    EXPECT_EQ(s["identical"], true);
    EXPECT_EQ(s["rmse"].get<double>(), 0.0);
}

TEST_F(CompareCli, DiffWritesAnImageOfTheSameSize) {
    RunResult r = run(path("a.png") + " " + path("b.png") + " --diff " + path("diff.png"));
    ASSERT_EQ(r.exitCode, 0) << r.err;
    Image8 d = readPng(path("diff.png"));
    EXPECT_EQ(d.width, a.width);
    EXPECT_EQ(d.height, a.height);
    EXPECT_EQ(d.rgba[0], 36); // red off by 9, gain 4
    EXPECT_EQ(d.rgba[3], 255);
}

TEST_F(CompareCli, MissingFileAndSizeMismatchAreOneLineErrors) {
    std::string missing = path("nope.png");
    RunResult r = run(path("a.png") + " " + missing);
    EXPECT_EQ(r.exitCode, 1);
    EXPECT_EQ(lines(r.err), 1) << r.err;
    EXPECT_NE(r.err.find(missing), std::string::npos) << r.err;

    writePng(path("small.png"), pattern(8, 8, 0));
    RunResult s = run(path("a.png") + " " + path("small.png"));
    EXPECT_EQ(s.exitCode, 1);
    EXPECT_EQ(lines(s.err), 1) << s.err;
    EXPECT_NE(s.err.find(path("small.png")), std::string::npos) << s.err;

    EXPECT_EQ(run(path("a.png")).exitCode, 2);                                          // one image only: usage
    EXPECT_EQ(run(path("a.png") + " " + path("b.png") + " --tolerance -1").exitCode, 2); // bad option: usage
}

// --------------------------------------------------------------------------------------------
// assets/cornell_box.gltf, made by tools/make_cornell_box

const std::string kCornell = std::string(CANOPY_SOURCE_DIR) + "/assets/cornell_box.gltf";

TEST(CornellBoxAsset, LoadsWithTinygltfAndHoldsTheBox) {
    tinygltf::Model model;
    tinygltf::TinyGLTF loader;
    std::string err, warn;
    ASSERT_TRUE(loader.LoadASCIIFromFile(&model, &err, &warn, kCornell)) << err;
    EXPECT_EQ(warn, "");
    ASSERT_EQ(model.defaultScene, 0);
    EXPECT_EQ(model.scenes[0].nodes.size(), 9u);
    ASSERT_EQ(model.lights.size(), 1u);
    EXPECT_EQ(model.lights[0].type, "point");
    ASSERT_EQ(model.cameras.size(), 1u);
    EXPECT_NEAR(model.cameras[0].perspective.yfov, 2.0 * std::atan(0.0125 / 0.035), 1e-9);

    size_t triangles = 0;
    auto bytesOf = [&](int accessor) {
        const tinygltf::Accessor& a = model.accessors[accessor];
        const tinygltf::BufferView& v = model.bufferViews[a.bufferView];
        return model.buffers[v.buffer].data.data() + v.byteOffset + a.byteOffset;
    };
    const glm::vec3 inside(278.0f, 274.0f, 279.0f);
    for (const tinygltf::Mesh& mesh : model.meshes)
        for (const tinygltf::Primitive& p : mesh.primitives) {
            ASSERT_EQ(model.accessors[p.indices].componentType, TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT);
            const auto* pos = reinterpret_cast<const glm::vec3*>(bytesOf(p.attributes.at("POSITION")));
            const auto* nrm = reinterpret_cast<const glm::vec3*>(bytesOf(p.attributes.at("NORMAL")));
            const auto* idx = reinterpret_cast<const uint16_t*>(bytesOf(p.indices));
            size_t count = model.accessors[p.indices].count;
            for (size_t t = 0; t + 2 < count; t += 3, ++triangles) {
                glm::vec3 a = pos[idx[t]], b = pos[idx[t + 1]], c = pos[idx[t + 2]];
                glm::vec3 geometric = glm::normalize(glm::cross(b - a, c - a));
                for (int k = 0; k < 3; ++k)
                    EXPECT_GT(glm::dot(nrm[idx[t + k]], geometric), 0.9999f) << mesh.name << " triangle " << t / 3;
                if (mesh.name.find("block") == std::string::npos) { // room surfaces face the inside
                    EXPECT_GT(glm::dot(geometric, inside - a), 0.0f) << mesh.name << " faces outwards";
                }
            }
        }
    EXPECT_EQ(triangles, 30u); // 5 room quads + 2 blocks x 5 faces, two triangles each
}

TEST_F(ImageFiles, CornellBoxAssetMatchesItsGenerator) {
    std::string generator = std::string(CANOPY_BINARY_DIR) + "/tools/make_cornell_box";
    ASSERT_TRUE(fs::exists(generator)) << "generator not built: " << generator;
    std::string cmd = "'" + generator + "' '" + path("cb.gltf") + "' >/dev/null";
    ASSERT_EQ(std::system(cmd.c_str()), 0);
    EXPECT_EQ(readAll(path("cb.gltf")), readAll(kCornell)) << "assets/cornell_box.gltf is stale: regenerate it";
}

} // namespace
