#include "bench_error.h"
#include <cmath>
#include <limits>
#include "engine/frame/camera.h"
#include "engine/image/flip.h"

namespace canopy::cli {

float smallestMinWeight() { return std::numeric_limits<float>::min(); }

BenchError imageError(const Image8& reference, const Image8& image) {
    ImageMetrics m = compareImages(reference, image, 0.0);
    BenchError e;
    e.rmse = m.rmse;
    e.psnr = std::isfinite(m.psnr) ? std::min(m.psnr, kPsnrCapDb) : kPsnrCapDb;
    e.flip = flip(reference, image);
    return e;
}

FrameOptions referenceOptions(const FrameOptions& run) {
    FrameOptions ref = run; // the view: device, size, camera, time, animation, ambient, spp, exposure, tone map, the tree
    ref.settings.traversal = Traversal::Stack;
    ref.settings.depth = kMaxDepth;
    ref.settings.minWeight = smallestMinWeight();
    ref.settings.treelet = TreeletSettings{};
    ref.settings.zorder = FrameSettings{}.zorder;
    ref.settings.stats = false;
    return ref;
}

const ReferenceCache::Entry& ReferenceCache::get(FrameSession& session, const FrameOptions& run, const CameraPose& pose,
                                                 double time) {
    FrameOptions ref = referenceOptions(run);
    ref.time = time;
    nlohmann::json config = configJson(ref, pose);
    // The tree's shape changes no closest hit, so references are shared across the LBVH options;
    // the config records the tree that rendered it.
    nlohmann::json key = config;
    for (const char* k : {"morton_bits", "leaf_bits", "max_leaf_size"}) key.erase(k);
    if (!session.moving) key.erase("time");
    std::string id = key.dump();
    auto found = entries_.find(id);
    if (found != entries_.end()) return found->second;
    const double savedTime = session.time;
    session.time = time;
    session.render(cameraToGpu(pose, run.width, run.height, session.origin), ref.settings);
    session.time = savedTime;
    Entry& e = entries_[id];
    e.image = readFrameImage(session.ctx, session.targets);
    e.config = std::move(config);
    return e;
}

} // namespace canopy::cli
