#include "bench_error.h"
#include <algorithm>
#include <cmath>
#include <cstdio>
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
    key.erase("spp"); // the reference's samples are its own, whatever the run's
    std::string id = key.dump();
    auto found = entries_.find(id);
    if (found != entries_.end()) return found->second;
    const double savedTime = session.time;
    const bool savedAccumulate = session.accumulate;
    const uint32_t savedCap = session.accumulationCap;
    session.accumulationCap = std::max(maxSpp_, kMaxAccumulatedSamples);
    session.time = time;
    const gpu::CameraGpu camera = cameraToGpu(pose, run.width, run.height, session.origin);
    Entry& e = entries_[id];
    if (fixedSpp_) {
        ref.settings.spp = fixedSpp_;
        session.accumulate = false;
        session.render(camera, ref.settings);
        e.image = readFrameImage(session.ctx, session.targets);
        config["spp"] = fixedSpp_;
        config["converged_flip"] = nullptr;
        config["ladder"] = nullptr;
    } else {
        // The rungs 1, 2, 4, ... each a frame of its own up to kChunk samples; past it, frames of
        // kChunk samples accumulate onto the rung before (the sample sequence goes on), so the
        // ladder costs about its last rung plus 2 kChunk samples and no frame is long.
        constexpr uint32_t kChunk = 64;
        Image8 previous;
        uint32_t samples = 0;
        double change = 1.0;
        nlohmann::json ladder = nlohmann::json::array();
        for (uint32_t rung = 1; rung <= maxSpp_; rung *= 2) {
            ref.settings.spp = std::min(rung, kChunk);
            session.accumulate = rung > kChunk;
            for (uint32_t done = rung > kChunk ? samples : 0; done < rung; done += ref.settings.spp)
                session.render(camera, ref.settings);
            samples = rung;
            if (session.targets.samplesInSum != rung) // the sum stopped at a cap: no rung past it would change
                throw Error("bench: the reference's sum holds " + std::to_string(session.targets.samplesInSum) +
                            " samples, not the rung's " + std::to_string(rung));
            Image8 next = readFrameImage(session.ctx, session.targets);
            if (rung > 1) {
                change = flip(previous, next);
                ladder.push_back(change);
            }
            previous = std::move(next);
            if (rung > 1 && change < convergedFlip_) break;
        }
        if (change >= convergedFlip_)
            std::fprintf(stderr, "canopy bench: warning: the reference did not converge by %u samples (its last doubling changed FLIP by %.4f, not under %g)\n",
                         samples, change, convergedFlip_);
        e.image = std::move(previous);
        config["spp"] = samples;
        config["converged_flip"] = change;
        config["ladder"] = std::move(ladder);
    }
    session.accumulate = savedAccumulate;
    session.accumulationCap = savedCap;
    session.time = savedTime;
    e.config = std::move(config);
    return e;
}

} // namespace canopy::cli
