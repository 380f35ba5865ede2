// Re-centring far from the origin (engine/scene/scene_recentre.h; the rule beside kOriginKeptWithin
// in engine/scene/scene_pose.h): a scene of one model at the origin and a copy 1e7 away on no axis,
// written here with tools/fixtures/gltf_builder.h. The frame session re-expresses the scene about
// a centre near the camera, so the far copy renders as the model alone at the origin; a session
// that keeps the import's origin does not; a camera flying from one copy to the other re-centres
// once and builds its tree again, for every traversal and tree; animated copies are posed about
// the new centre on the GPU.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <glm/glm.hpp>
#include <nlohmann/json.hpp>

#include "engine/frame/camera.h"
#include "engine/frame/frame.h"
#include "engine/frame/session.h"
#include "engine/image/image.h"
#include "engine/reference/cpu_render.h"
#include "engine/scene/scene.h"
#include "engine/scene/scene_pose.h"
#include "engine/scene/scene_recentre.h"
#include "support/built_scene.h"
#include "support/test_support.h"
#include "tools/fixtures/gltf_builder.h"

using namespace canopy;
using namespace canopy::test;
namespace ref = canopy::reference;

namespace {

constexpr uint32_t kW = 64, kH = 48;
// The far copy: 1e7 from the origin, on no axis; each coordinate a multiple of 16 (the grid a new
// centre is rounded to for this model: scale 0.25, so T = 256 and q = 16), so that the centre
// lands on the copy's own origin and its floats equal the model's at the world origin.
const glm::dvec3 kFar{6e6, -5e6, 5.5e6};
// The camera relative to the copy it looks at.
const glm::dvec3 kEye{3.0, 2.5, 5.0}, kTarget{0.0, 1.0, 0.0};
// The regression tolerance (tests/test_regression.cpp) for the far copy against the model at the
// origin, and GPU against the CPU reference (tests/test_camera_gpu.cpp).
constexpr double kPixelThreshold = 8.0 / 255.0;
constexpr double kRegressionRmse = 1.0 / 255.0, kRegressionOver = 0.001;
constexpr double kCpuRmse = 2.0 / 255.0, kCpuOver = 0.01;

std::string metricsText(const ImageMetrics& m) {
    return "rmse " + std::to_string(m.rmse) + ", over " + std::to_string(m.fractionOver);
}

// A sphere of radius 1 centred at (0, 1, 0) (24 segments, 12 rings) on a 4 x 4 plate at y = 0:
// triangle extents about 0.26, so the detail scale is 0.25.
void addModel(fixtures::GltfBuilder& b) {
    std::vector<glm::vec3> p;
    std::vector<uint16_t> idx;
    const int seg = 24, rings = 12;
    for (int r = 0; r <= rings; ++r)
        for (int s = 0; s <= seg; ++s) {
            const double th = M_PI * r / rings, ph = 2.0 * M_PI * s / seg;
            p.push_back(glm::vec3(float(std::sin(th) * std::cos(ph)), float(1.0 + std::cos(th)), float(std::sin(th) * std::sin(ph))));
        }
    for (int r = 0; r < rings; ++r)
        for (int s = 0; s < seg; ++s) {
            const uint16_t a = uint16_t(r * (seg + 1) + s), c = uint16_t(a + seg + 1);
            idx.insert(idx.end(), {a, uint16_t(a + 1), c, uint16_t(a + 1), uint16_t(c + 1), c});
        }
    const uint16_t base = uint16_t(p.size());
    for (glm::vec3 q : {glm::vec3(-2, 0, -2), glm::vec3(2, 0, -2), glm::vec3(2, 0, 2), glm::vec3(-2, 0, 2)}) p.push_back(q);
    idx.insert(idx.end(), {base, uint16_t(base + 2), uint16_t(base + 1), base, uint16_t(base + 3), uint16_t(base + 2)});
    const int mat = b.material({{"pbrMetallicRoughness", {{"baseColorFactor", {0.8, 0.5, 0.3, 1.0}}, {"metallicFactor", 0.0},
                                                          {"roughnessFactor", 1.0}}},
                                {"doubleSided", true}});
    b.mesh({{"attributes", {{"POSITION", b.positions(p)}}}, {"indices", b.indices(idx)}, {"material", mat}}, "model");
}

// The model at each of `copies` (a parent node translated there, the mesh on its child). Animated:
// every child moves from y = 0 to y = 1 over 2 s (animation 0), so the triangles are posed on the GPU.
// With `light`, each copy has a point light of its own at (1.3, 3.1, 0.7) above it (KHR_lights_punctual).
std::string writeScene(const std::string& dir, const std::string& name, const std::vector<glm::dvec3>& copies, bool animated = false,
                       bool light = false) {
    fixtures::GltfBuilder b;
    addModel(b);
    if (light) {
        b.doc["extensionsUsed"] = {"KHR_lights_punctual"};
        b.doc["extensions"]["KHR_lights_punctual"]["lights"] = {{{"type", "point"}, {"intensity", 40.0}, {"color", {1.0, 0.9, 0.8}}}};
    }
    std::vector<int> roots;
    std::vector<fixtures::GltfBuilder::Channel> channels;
    for (const glm::dvec3& at : copies) {
        const int child = b.node({{"mesh", 0}});
        std::vector<int> children{child};
        if (light) children.push_back(b.node({{"translation", {1.3, 3.1, 0.7}}, {"extensions", {{"KHR_lights_punctual", {{"light", 0}}}}}}));
        roots.push_back(b.node({{"translation", {at.x, at.y, at.z}}, {"children", children}}));
        if (animated) channels.push_back({child, "translation", {0.0f, 2.0f}, {0, 0, 0, 0, 1, 0}});
    }
    if (animated) b.animation("rise", channels);
    b.scene(roots);
    return b.write(dir, name);
}

struct Frame {
    Image8 image;
    std::vector<gpu::Hit> hits;
    FrameStats stats;
    glm::dvec3 centre{0.0};
};

gpu::CameraGpu cameraAt(const Scene& scene, const glm::dvec3& at) {
    CameraPose pose;
    pose.eye = at + kEye;
    pose.target = at + kTarget;
    pose.fovDegrees = 50.0f;
    return cameraToGpu(pose, kW, kH, scene.origin);
}

FrameSettings frameSettings() {
    FrameSettings s;
    s.depth = 4;
    return s;
}

Frame renderOnce(const Scene& scene, const glm::dvec3& at, bool recentre = true, double time = 0.0) {
    SessionOptions o = lavapipeSession(scene, kW, kH);
    o.recentre = recentre;
    o.time = time;
    FrameSession session(o, scene);
    Frame f;
    f.stats = session.render(cameraAt(scene, at), frameSettings());
    f.image = readFrameImage(session.ctx, session.targets);
    f.hits = readPrimaryHits(session.ctx, session.targets);
    f.centre = session.centre();
    return f;
}

struct DepthDiff {
    size_t hits = 0, flips = 0;
    double worst = 0.0; // largest relative depth difference where both hit
};
DepthDiff compareDepth(const std::vector<gpu::Hit>& a, const std::vector<gpu::Hit>& b) {
    DepthDiff d;
    EXPECT_EQ(a.size(), b.size());
    for (size_t i = 0; i < a.size() && i < b.size(); ++i) {
        const bool ha = a[i].prim != gpu::kInvalid, hb = b[i].prim != gpu::kInvalid;
        if (ha != hb) ++d.flips;
        if (!ha || !hb) continue;
        ++d.hits;
        d.worst = std::max(d.worst, std::abs(double(a[i].t) - double(b[i].t)) / double(a[i].t));
    }
    return d;
}

// A frame that built its structure: the LBVH's passes, the wide collapse, the driver's, or the
// CPU SAH build's host time.
bool builtTree(const FrameStats& s) {
    for (const PassTime& p : s.passes)
        if (p.name == "hierarchy" || p.name == "wide_collapse" || p.name == "as_blas") return true;
    return s.treeletCpuMs > 0.0 || s.sahCpuMs > 0.0; // the treelet cut, or the CPU SAH build
}

class Recentre : public ::testing::Test {
protected:
    void SetUp() override {
        dir = tempDir(std::string("recentre_") + ::testing::UnitTest::GetInstance()->current_test_info()->name()); // ctest runs tests side by side
        alone = loadScene(writeScene(dir, "alone", {glm::dvec3(0.0)}));
        pair = loadScene(writeScene(dir, "pair", {glm::dvec3(0.0), kFar}));
    }
    std::string dir;
    Scene alone, pair;
};

TEST_F(Recentre, ImportKeepsResidualsOnlyForAScenePastTheThreshold) {
    EXPECT_EQ(pair.recentring.scale, 0.25);
    EXPECT_EQ(recentreThreshold(pair.recentring.scale), kOriginKeptWithin * 0.25);
    ASSERT_TRUE(canRecentre(pair));
    EXPECT_FALSE(canRecentre(alone)) << "a scene near its origin is precise everywhere and keeps nothing";
    EXPECT_TRUE(alone.recentring.triangles.empty());
    // The residuals keep the world positions to double precision: the far copy's corners,
    // re-expressed about its own origin, are the model's at the world origin bit for bit, but for
    // coordinates below double's grid at 1e7 (the sphere's cos(pi/2) = 6e-17 becomes 0).
    std::vector<gpu::Triangle> about;
    reexpressTriangles(pair, kFar, about);
    const size_t n = alone.triangles.size();
    ASSERT_EQ(pair.triangles.size(), 2 * n);
    size_t same = 0;
    double worst = 0.0, storedWorst = 0.0;
    for (size_t i = 0; i < n; ++i) {
        const gpu::Triangle &a = alone.triangles[i], &b = about[n + i], &s = pair.triangles[n + i];
        same += a.v0 == b.v0 && a.v1 == b.v1 && a.v2 == b.v2;
        for (int k = 0; k < 3; ++k) {
            const glm::vec3 va = k == 0 ? a.v0 : k == 1 ? a.v1 : a.v2, vb = k == 0 ? b.v0 : k == 1 ? b.v1 : b.v2;
            const glm::vec3 vs = k == 0 ? s.v0 : k == 1 ? s.v1 : s.v2;
            worst = std::max(worst, double(glm::length(glm::dvec3(va) - glm::dvec3(vb))));
            storedWorst = std::max(storedWorst, glm::length(glm::dvec3(vs) - kFar - glm::dvec3(va)));
        }
    }
    EXPECT_GT(same, n / 2);
    EXPECT_LT(worst, 1e-8) << "re-expressed corners off the model's";
    EXPECT_GT(storedWorst, 0.05) << "the floats stored at import are the far copy rounded at 1e7: re-centring needs the residuals";
    // The camera near the copy at the origin keeps the import's origin; at the far copy it wants
    // the copy's origin (its nearest bounds point rounded to 16); a camera beyond the scene keeps it.
    EXPECT_EQ(recentreFor(pair, pair.origin, kEye), pair.origin);
    EXPECT_EQ(recentreFor(pair, pair.origin, kFar + kEye), kFar);
    EXPECT_EQ(recentreFor(pair, kFar, kFar + glm::dvec3(-100.0, 100.0, -100.0)), kFar) << "within T of the centre";
    EXPECT_EQ(recentreFor(pair, kFar, kFar + glm::dvec3(-300.0, 0.0, 0.0)), kFar + glm::dvec3(-304.0, 0.0, 0.0)) << "past T: rounded to 16";
    EXPECT_EQ(recentreFor(pair, kFar, kFar + glm::dvec3(1e6, -1e6, 1e6)), kFar) << "beyond the bounds: the nearest point stays within T";
}

// (1) The far copy seen as the model alone at the origin: hit/miss identical, relative depth
// under 1e-6, the image within the regression tolerance and matching the CPU reference of the
// re-centred scene; the same session without re-centring is far off.
TEST_F(Recentre, FarCopyRendersAsTheModelAtTheOrigin) {
    const Frame origin = renderOnce(alone, glm::dvec3(0.0));
    EXPECT_EQ(origin.stats.recentres, 0u);
    const Frame far = renderOnce(pair, kFar);
    EXPECT_EQ(far.stats.recentres, 1u);
    EXPECT_EQ(far.centre, kFar);
    const DepthDiff d = compareDepth(origin.hits, far.hits);
    EXPECT_GT(d.hits, origin.hits.size() / 5);
    EXPECT_EQ(d.flips, 0u) << "pixels that hit in one and miss in the other";
    EXPECT_LT(d.worst, 1e-6) << "largest relative depth difference";
    const ImageMetrics m = compareImages(far.image, origin.image, kPixelThreshold);
    writePng(dir + "/far.png", far.image);
    writePng(dir + "/origin.png", origin.image);
    EXPECT_LE(m.rmse, kRegressionRmse) << metricsText(m) << "; see " << dir;
    EXPECT_LE(m.fractionOver, kRegressionOver) << metricsText(m);

    // The GPU frame against the CPU reference of the scene re-centred the same way.
    const Scene moved = recentredScene(pair, far.centre);
    ref::CpuRenderSettings cpu;
    cpu.depth = 4;
    const ref::CpuRender c = ref::renderReference(moved, cameraAbout(cameraAt(pair, kFar), pair.origin, far.centre), cpu);
    const ImageMetrics mc = compareImages(far.image, c.image, kPixelThreshold);
    EXPECT_LT(mc.rmse, kCpuRmse) << metricsText(mc);
    EXPECT_LT(mc.fractionOver, kCpuOver) << metricsText(mc);

    // Not vacuous: the import's origin (0 for this scene) leaves the far copy rounded at 1e7.
    const Frame kept = renderOnce(pair, kFar, false);
    EXPECT_EQ(kept.stats.recentres, 0u);
    EXPECT_EQ(kept.centre, pair.origin);
    const DepthDiff k = compareDepth(origin.hits, kept.hits);
    EXPECT_TRUE(k.flips > 20 || k.worst > 1e-3) << "without re-centring: flips " << k.flips << ", worst " << k.worst;
    const ImageMetrics mk = compareImages(kept.image, origin.image, kPixelThreshold);
    writePng(dir + "/kept.png", kept.image);
    EXPECT_GT(mk.fractionOver, 10 * kRegressionOver) << "without re-centring the image should be far off: " << metricsText(mk);
    EXPECT_EQ(validationMessageCount(), 0u);
}

// Point lights are re-expressed with the triangles: the far copy's own light, about the new
// centre, is where the model's light is at the origin, and lights the copy as it does the model.
TEST_F(Recentre, PointLightsAreReexpressedWithTheTriangles) {
    const Scene lit = loadScene(writeScene(dir, "lit_alone", {glm::dvec3(0.0)}, false, true));
    const Scene litPair = loadScene(writeScene(dir, "lit_pair", {glm::dvec3(0.0), kFar}, false, true));
    ASSERT_EQ(lit.lights.size(), 1u);
    ASSERT_EQ(litPair.lights.size(), 2u);
    ASSERT_TRUE(canRecentre(litPair));
    std::vector<gpu::Light> about;
    reexpressLights(litPair, kFar, about);
    EXPECT_EQ(about[1].position, lit.lights[0].position);
    EXPECT_NE(glm::vec3(glm::dvec3(litPair.lights[1].position) - kFar), lit.lights[0].position) << "rounded at 1e7 at import";
    const Frame origin = renderOnce(lit, glm::dvec3(0.0)), far = renderOnce(litPair, kFar);
    EXPECT_EQ(far.stats.recentres, 1u);
    const ImageMetrics m = compareImages(far.image, origin.image, kPixelThreshold);
    EXPECT_LE(m.rmse, kRegressionRmse) << metricsText(m);
    EXPECT_LE(m.fractionOver, kRegressionOver) << metricsText(m);
    EXPECT_EQ(validationMessageCount(), 0u);
}

// (2) A camera flying from the copy at the origin to the far one: one re-centring, the tree built
// again in that frame alone, and the frame right; a little more travel re-centres no more.
class RecentreTraversal : public Recentre, public ::testing::WithParamInterface<std::tuple<Traversal, TreeKind>> {};

TEST_P(RecentreTraversal, FlightToTheFarCopyRecentresOnceAndRebuildsOnce) {
    FrameSettings settings = frameSettings();
    settings.traversal = std::get<0>(GetParam());
    settings.tree = std::get<1>(GetParam());
    const Frame reference = renderOnce(alone, glm::dvec3(0.0));
    FrameSession session(lavapipeSession(pair, kW, kH), pair);
    const FrameStats first = session.render(cameraAt(pair, glm::dvec3(0.0)), settings);
    EXPECT_EQ(first.recentres, 0u) << "the camera near the import's origin keeps it";
    EXPECT_TRUE(builtTree(first));
    const FrameStats still = session.render(cameraAt(pair, glm::dvec3(0.0)), settings);
    EXPECT_FALSE(builtTree(still)) << "a static scene builds once";
    EXPECT_EQ(compareDepth(reference.hits, readPrimaryHits(session.ctx, session.targets)).flips, 0u);

    const FrameStats arrived = session.render(cameraAt(pair, kFar), settings);
    EXPECT_EQ(arrived.recentres, 1u);
    EXPECT_EQ(session.recentres(), 1u);
    EXPECT_EQ(session.centre(), kFar);
    EXPECT_TRUE(builtTree(arrived)) << "the re-centred triangles need their tree built again";
    const DepthDiff d = compareDepth(reference.hits, readPrimaryHits(session.ctx, session.targets));
    EXPECT_EQ(d.flips, 0u);
    EXPECT_LT(d.worst, 1e-6);

    for (const glm::dvec3 step : {glm::dvec3(0.5, 0.25, -0.5), glm::dvec3(6.0, -1.0, 4.0)}) {
        const FrameStats near = session.render(cameraAt(pair, kFar + step), settings);
        EXPECT_EQ(near.recentres, 1u) << "a camera that stays near never re-centres";
        EXPECT_FALSE(builtTree(near));
        EXPECT_EQ(session.centre(), kFar);
    }
    EXPECT_EQ(validationMessageCount(), 0u);
}

INSTANTIATE_TEST_SUITE_P(Trees, RecentreTraversal,
                         ::testing::Values(std::make_tuple(Traversal::Stack, TreeKind::Lbvh),
                                           std::make_tuple(Traversal::Stack, TreeKind::Sah),
                                           std::make_tuple(Traversal::Stack, TreeKind::Sbvh),
                                           std::make_tuple(Traversal::Treelet, TreeKind::Lbvh),
                                           std::make_tuple(Traversal::Wide, TreeKind::Lbvh),
                                           std::make_tuple(Traversal::Wide, TreeKind::Sah)),
                         [](const auto& p) {
                             const Traversal k = std::get<0>(p.param);
                             const char* name = k == Traversal::Stack ? "stack" : k == Traversal::Treelet ? "treelet" : "wide";
                             const TreeKind tree = std::get<1>(p.param);
                             return std::string(name) + (tree == TreeKind::Sah ? "_sah" : tree == TreeKind::Sbvh ? "_sbvh" : "_lbvh");
                         });

// Frames in flight (the viewer's and record's path): the re-centring frame waits for the frames
// before it, and every frame after it is right.
TEST_F(Recentre, FramesInFlightRecentreOnce) {
    const Frame reference = renderOnce(alone, glm::dvec3(0.0));
    FrameSettings settings = frameSettings();
    settings.framesInFlight = 2;
    FrameSession session(lavapipeSession(pair, kW, kH), pair);
    for (int i = 0; i < 3; ++i) session.submit(cameraAt(pair, glm::dvec3(0.0)), settings);
    for (int i = 0; i < 3; ++i) session.submit(cameraAt(pair, kFar), settings, i == 2);
    session.drain();
    const std::vector<FrameStats> frames = session.finished();
    ASSERT_EQ(frames.size(), 6u);
    for (size_t i = 0; i < frames.size(); ++i) EXPECT_EQ(frames[i].recentres, i < 3 ? 0u : 1u) << "frame " << i;
    EXPECT_EQ(compareDepth(reference.hits, readPrimaryHits(session.ctx, session.targets)).flips, 0u);
    ASSERT_TRUE(frames.back().image);
    EXPECT_LE(compareImages(*frames.back().image, reference.image, kPixelThreshold).fractionOver, kRegressionOver);
    EXPECT_EQ(validationMessageCount(), 0u);
}

// `canopy render` gets it through the session, and its stats say so; its depth and normal AOVs
// (the normals of the triangles traced, about the new centre) are the model's at the origin.
TEST_F(Recentre, RenderCommandRecentresAndCountsIt) {
    auto render = [&](const std::string& scene, const glm::dvec3& at, const std::string& name) {
        char cam[256];
        const glm::dvec3 eye = at + kEye, target = at + kTarget;
        std::snprintf(cam, sizeof cam, " --eye %.17g,%.17g,%.17g --target %.17g,%.17g,%.17g --fov 50", eye.x, eye.y, eye.z,
                      target.x, target.y, target.z);
        CommandResult r = runCanopy("render " + dir + "/" + scene + ".gltf -o " + dir + "/" + name +
                                    ".png --device lavapipe --validate --width 64 --height 48 --aov depth,normal --aov-prefix " + dir +
                                    "/" + name + " --stats " + dir + "/" + name + ".json" + cam);
        EXPECT_EQ(r.exitCode, 0) << r.err;
        std::ifstream in(dir + "/" + name + ".json");
        return nlohmann::json::parse(in);
    };
    EXPECT_EQ(render("alone", glm::dvec3(0.0), "cli_origin")["frame"]["recentres"], 0);
    EXPECT_EQ(render("pair", kFar, "cli_far")["frame"]["recentres"], 1);
    const ImageF na = readPfm(dir + "/cli_origin.normal.pfm"), nb = readPfm(dir + "/cli_far.normal.pfm");
    const ImageF da = readPfm(dir + "/cli_origin.depth.pfm"), db = readPfm(dir + "/cli_far.depth.pfm");
    ASSERT_EQ(na.data.size(), nb.data.size());
    ASSERT_EQ(da.data.size(), db.data.size());
    double normals = 0.0, depth = 0.0;
    for (size_t i = 0; i < na.data.size(); ++i) normals = std::max(normals, double(std::abs(na.data[i] - nb.data[i])));
    for (size_t i = 0; i < da.data.size(); ++i) {
        if (std::isfinite(da.data[i]) != std::isfinite(db.data[i])) depth = 1.0; // a hit in one, a miss in the other
        else if (std::isfinite(da.data[i])) depth = std::max(depth, double(std::abs(da.data[i] - db.data[i])) / double(da.data[i]));
    }
    EXPECT_LT(normals, 1e-5);
    EXPECT_LT(depth, 1e-6);
}

// (3) Animated copies: the GPU poses the far copy's triangles about the new centre (node matrices
// moved to it in double), so at every time it renders as the animated model at the origin.
TEST_F(Recentre, AnimatedFarCopyIsPosedAboutTheNewCentre) {
    const Scene movingAlone = loadScene(writeScene(dir, "moving_alone", {glm::dvec3(0.0)}, true));
    const Scene movingPair = loadScene(writeScene(dir, "moving_pair", {glm::dvec3(0.0), kFar}, true));
    ASSERT_TRUE(movingPair.animated);
    ASSERT_TRUE(canRecentre(movingPair));
    const Frame rest = renderOnce(movingAlone, glm::dvec3(0.0), true, 0.0);
    for (double t : {0.0, 1.3}) {
        const Frame origin = renderOnce(movingAlone, glm::dvec3(0.0), true, t);
        const Frame far = renderOnce(movingPair, kFar, true, t);
        EXPECT_EQ(far.stats.recentres, 1u);
        const DepthDiff d = compareDepth(origin.hits, far.hits);
        EXPECT_EQ(d.flips, 0u) << "t = " << t;
        EXPECT_LT(d.worst, 1e-6) << "t = " << t;
        EXPECT_LE(compareImages(far.image, origin.image, kPixelThreshold).fractionOver, kRegressionOver) << "t = " << t;
        if (t > 0.0) {
            const DepthDiff moved = compareDepth(rest.hits, origin.hits);
            EXPECT_GT(moved.flips, 20u) << "the animation must move the model";
            const DepthDiff kept = compareDepth(origin.hits, renderOnce(movingPair, kFar, false, t).hits);
            EXPECT_TRUE(kept.flips > 20 || kept.worst > 1e-3) << "without re-centring: flips " << kept.flips;
        }
    }
    EXPECT_EQ(validationMessageCount(), 0u);
}

} // namespace
