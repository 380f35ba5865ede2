// The sampled lights' convergence across a pixel's samples (shaders/shared/owen_sobol.h): in a room
// made here, lit by the default sky through a hole in its roof (each floor point sees the sky through
// a small part of its hemisphere, the case that speckles), the stratified numbers of one pixel's
// samples estimate the same value as independent numbers (each sample drawn under another key) with
// a smaller error; and the GPU frame of the room equals the CPU reference's, sample for sample.
#include <gtest/gtest.h>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <vector>
#include "engine/reference/cpu_render.h"
#include "engine/scene/environment_map.h"
#include "support/built_scene.h"
#include "support/reference_settings.h"
#include "support/shading_scenes.h"
#include "support/test_support.h"

using namespace canopy;
using namespace canopy::test;
namespace ref = canopy::reference;
using glm::vec3;

namespace {

// A 6 x 3 x 6 room, its walls and roof facing in, a 2 x 2 hole in the roof's middle; the default
// sky (and its sun, which lights the floor through the hole).
Scene roomWithSkylight() {
    Scene s;
    gpu::Material wall = diffuse(vec3(0.7f, 0.7f, 0.7f));
    wall.doubleSided = 1;
    const uint32_t m = addMaterial(s, wall);
    const float a = 3.0f, h = 3.0f, o = 1.0f;
    addQuad(s, vec3(-a, 0, a), vec3(a, 0, a), vec3(a, 0, -a), vec3(-a, 0, -a), m);  // floor, up
    addQuad(s, vec3(-a, 0, -a), vec3(a, 0, -a), vec3(a, h, -a), vec3(-a, h, -a), m); // back
    addQuad(s, vec3(a, 0, a), vec3(-a, 0, a), vec3(-a, h, a), vec3(a, h, a), m);     // front
    addQuad(s, vec3(-a, 0, a), vec3(-a, 0, -a), vec3(-a, h, -a), vec3(-a, h, a), m); // left
    addQuad(s, vec3(a, 0, -a), vec3(a, 0, a), vec3(a, h, a), vec3(a, h, -a), m);     // right
    // The roof, four quads around the hole [-o, o]^2, facing down.
    addQuad(s, vec3(-a, h, -a), vec3(a, h, -a), vec3(a, h, -o), vec3(-a, h, -o), m);
    addQuad(s, vec3(-a, h, o), vec3(a, h, o), vec3(a, h, a), vec3(-a, h, a), m);
    addQuad(s, vec3(-a, h, -o), vec3(-o, h, -o), vec3(-o, h, o), vec3(-a, h, o), m);
    addQuad(s, vec3(o, h, -o), vec3(a, h, -o), vec3(a, h, o), vec3(o, h, o), m);
    finish(s);
    setEnvironment(s, "sky");
    return s;
}

std::string outDir() {
    const std::string dir = binaryPath("test-output/sampled_convergence");
    std::filesystem::create_directories(dir);
    return dir;
}

double luminance(vec3 c) { return 0.2126 * c.r + 0.7152 * c.g + 0.0722 * c.b; }

} // namespace

TEST(SampledConvergence, StratifiedSamplesEstimateTheSameValueWithLessError) {
    const Scene s = roomWithSkylight();
    ASSERT_EQ(s.environment.kind, EnvironmentKind::Sky);
    const ref::CpuScene cs = ref::prepareCpuScene(s);
    ref::CpuRenderSettings settings;
    // Floor points seen from above, in a grid over the floor: the rays start inside the room.
    const uint32_t kGrid = 4, kKeys = 16, kN = 256;
    double errSobol = 0.0, errIndependent = 0.0, worstZ = 0.0;
    for (uint32_t gy = 0; gy < kGrid; ++gy)
        for (uint32_t gx = 0; gx < kGrid; ++gx) {
            const vec3 p(-2.5f + 5.0f * gx / (kGrid - 1), 0.0f, -2.5f + 5.0f * gy / (kGrid - 1));
            const gpu::Ray ray{p + vec3(0.0f, 1.0f, 0.0f), 0.0f, vec3(0.0f, -1.0f, 0.0f), 1e30f};
            const uint32_t point = gy * kGrid + gx;
            // Stratified: key k's samples 0..N-1. Independent: sample 0 of N keys of their own.
            std::vector<double> sobol(kKeys), independent(kKeys);
            double sumSq = 0.0;
            for (uint32_t k = 0; k < kKeys; ++k) {
                double a = 0.0, b = 0.0;
                for (uint32_t i = 0; i < kN; ++i) {
                    a += luminance(ref::tracePath(cs, ray, 0.0f, settings, point * kKeys + k, i).radiance);
                    const double x =
                        luminance(ref::tracePath(cs, ray, 0.0f, settings, 1000000u + (point * kKeys + k) * kN + i, 0).radiance);
                    b += x;
                    sumSq += x * x;
                }
                sobol[k] = a / kN;
                independent[k] = b / kN;
            }
            double meanA = 0.0, meanB = 0.0;
            for (uint32_t k = 0; k < kKeys; ++k) {
                meanA += sobol[k] / kKeys;
                meanB += independent[k] / kKeys;
            }
            // The same expectation: the means of all samples agree within the independent ones'
            // standard error (the stratified mean's is smaller still).
            const double n = double(kKeys) * kN;
            const double var = sumSq / n - meanB * meanB;
            const double z = std::abs(meanA - meanB) / std::sqrt(var / n + 1e-12);
            worstZ = std::max(worstZ, z);
            for (uint32_t k = 0; k < kKeys; ++k) {
                const double truth = 0.5 * (meanA + meanB);
                errSobol += (sobol[k] - truth) * (sobol[k] - truth);
                errIndependent += (independent[k] - truth) * (independent[k] - truth);
            }
        }
    std::printf("mean squared error of %u samples: stratified %.3g, independent %.3g (ratio %.2f); worst |z| %.2f\n", kN,
                errSobol, errIndependent, errIndependent / errSobol, worstZ);
    EXPECT_LT(worstZ, 4.5) << "the stratified samples estimate what independent ones do";
    // Independent numbers in one key (the numbers before owen_sobol.h) have the independent error;
    // the stratified ones cut it by over 2.5 here (about 7 when written).
    EXPECT_LT(errSobol, 0.4 * errIndependent);
}

TEST(SampledConvergence, GpuFrameOfTheRoomMatchesTheReference) {
    const Scene s = roomWithSkylight();
    const uint32_t w = 48, h = 36;
    const gpu::CameraGpu cam = camera(vec3(0.0f, 1.5f, 2.9f), vec3(0.0f, -0.35f, -1.0f), vec3(0.0f, 1.0f, 0.0f),
                                      vec3(1.0f, 0.0f, 0.0f), 70.0f, w, h);
    FrameSettings fs;
    fs.spp = 16;
    const ref::CpuRender cpu = ref::renderReference(s, cam, cpuSettings(fs));
    auto b = buildOnGpu(s);
    const BuiltScene::Rendered g = b->renderFresh(cam, fs);
    writePng(outDir() + "/skylight_room.gpu.png", g.image);
    writePng(outDir() + "/skylight_room.cpu.png", cpu.image);
    const ImageMetrics m = compareImages(g.image, cpu.image, 8.0 / 255.0);
    std::printf("skylight room, 16 samples: rmse %.3f/255, fraction over 8/255 %.4f\n", m.rmse * 255.0, m.fractionOver);
    EXPECT_LT(m.rmse, 2.0 / 255.0);
    EXPECT_LT(m.fractionOver, 0.01);
    EXPECT_EQ(g.stats.nanPixels, 0u);
    EXPECT_EQ(validationMessageCount(), 0u);
}
