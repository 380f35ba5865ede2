// The error of a benchmarked frame: its image against a reference rendered by the same engine at
// its most exact settings (the stack traversal, --depth 8, --min-weight at its smallest value),
// of the same view (size, camera, animation time, ambient, exposure and tone mapping) on the same
// device, converged over samples per pixel: the reference accumulates 1, 2, 4, ... samples until
// one more doubling changes its FLIP by under kConvergedFlip (`bench --reference-flip F` sets
// another bound; at most kReferenceMaxSpp samples or --reference-max-spp, and a warning says when that is not enough).
// So the error of a run measures what its --spp, --depth and --min-weight lose together.
// `bench --reference-spp N` fixes the reference's samples instead (N = the run's --spp compares a
// run with its own exact settings). A reference is rendered once per view and kept for the whole
// bench.
//
// What the convergence test compares, exactly (ReferenceCache::get):
// - Rung N is the image of samples 0..N-1 of the pixel's sequence (docs/shading.md, "Samples per
//   pixel"): up to 64 samples one frame of --spp N; past that, frames of 64 samples accumulated
//   onto rung N/2's sum (FrameSession::accumulate, the same settings and camera, so the sequence
//   goes on at s = N/2), which is bit for bit one frame of --spp N. So rung 2N holds rung N's
//   samples and N more: FLIP(rung N, rung 2N) sees half the difference between the means of two
//   disjoint halves, the reference's own noise at N samples, not that of another estimate.
// - The sums are float (the accumulation buffer, one addition per sample), the mean is sum x (1 / n)
//   in float: n additions move the mean by at most n / 2 x 2^-24 of it (0.012% at 4096 samples,
//   0.2% at --reference-max-spp's 65536), under one 8-bit code (0.8% of the value at the top of
//   the sRGB range, more below).
// - The images compared are the displayed ones, as the runs' are: exposed, tone mapped, clamped
//   and rounded to 8-bit sRGB, then LDR-FLIP at 67 pixels per degree (engine/image/flip.h) over
//   the whole image. The 8-bit rounding hides differences under half a code value (a pixel
//   whose mean stays in one code is unchanged), so it never makes a rung look less converged
//   than its linear image is; FLIP's colour term grows as the difference^0.7 and its feature term
//   sharpens noise on edges, so the change per doubling falls more slowly than the RMSE's
//   1 / sqrt(2) for independent samples (by 2^-0.35 per doubling where the colour term rules).
// - The bound is the reference's own change per doubling (issue 18, point 9), never loosened to
//   what a scene reaches; a ladder that stops at the cap says so and records its last change
//   ("converged_flip"), so a plot's reader sees how far the reference is from converged.
#pragma once
#include <map>
#include <string>
#include <nlohmann/json.hpp>
#include "engine/image/image.h"
#include "frame_options.h"
#include "engine/frame/session.h"

namespace canopy::cli {

/// PSNR of identical images (rmse 0) as written in records and CSV, where JSON has no infinity:
/// above what any 8-bit difference gives, one code value in one channel of a 16384 x 16384 image
/// being 20 log10(255 sqrt(3 * 16384^2)) = 137 dB.
inline constexpr double kPsnrCapDb = 150.0;

/// --min-weight of the reference: the smallest normal float, the least value in (0, 1] that every
/// device keeps (a denormal may be flushed to 0 on a GPU).
float smallestMinWeight();

struct BenchError {
    double psnr = 0.0, rmse = 0.0, flip = 0.0;
};

/// PSNR (capped at kPsnrCapDb), RMSE over RGB in [0, 1] and LDR-FLIP of `image` against `reference`.
BenchError imageError(const Image8& reference, const Image8& image);

/// The reference's options for a run: the run's view, the most exact settings.
FrameOptions referenceOptions(const FrameOptions& run);

/// A doubling of the reference's samples that changes its FLIP by less than this ends the ladder.
inline constexpr double kConvergedFlip = 0.001;
/// The most samples a converging reference accumulates by default (the ladder's last rung;
/// `bench --reference-max-spp N` takes it up to 65536).
inline constexpr uint32_t kReferenceMaxSpp = 4096;

/// References rendered so far in one bench, by view.
class ReferenceCache {
public:
    /// fixedSpp 0: converge each reference (the ladder above, until a doubling changes FLIP by
    /// under convergedFlip); else render it at fixedSpp samples.
    explicit ReferenceCache(uint32_t fixedSpp = 0, double convergedFlip = kConvergedFlip,
                            uint32_t maxSpp = kReferenceMaxSpp)
        : fixedSpp_(fixedSpp), convergedFlip_(convergedFlip), maxSpp_(maxSpp) {}
    struct Entry {
        Image8 image;
        nlohmann::json config; ///< configJson of the options that rendered it; "spp" its samples,
                               ///< "converged_flip" the FLIP of its last doubling (null: fixed spp),
                               ///< "ladder" every doubling's: FLIP(rung 2^(i+1), rung 2^i) at i
    };
    /// The reference of `run`'s view at animation time `time` (that of the image it is compared
    /// with), rendered in `session` (whose targets have the run's size) the first time.
    const Entry& get(FrameSession& session, const FrameOptions& run, const CameraPose& pose, double time);
    size_t rendered() const { return entries_.size(); }

private:
    std::map<std::string, Entry> entries_;
    uint32_t fixedSpp_ = 0;
    double convergedFlip_ = kConvergedFlip;
    uint32_t maxSpp_ = kReferenceMaxSpp;
};

} // namespace canopy::cli
